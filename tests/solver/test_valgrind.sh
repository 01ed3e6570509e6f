#!/usr/bin/env bash
# test_valgrind.sh: `dem` under valgrind memcheck (issue 9): a short collision, a short pile in a tiny box,
# a resume of that pile, and two refused inputs (a bad value; a box too small, refused after set-up), each
# with --leak-check=full. A case passes when valgrind reports no invalid access (read, write, free, use of
# uninitialised values: ERROR SUMMARY 0) and nothing "definitely lost" or "indirectly lost", and dem exits as
# it would natively. "still reachable" and "possibly lost" blocks are not counted: HDF5 and libgomp keep
# library-lifetime allocations until exit.
#
# valgrind 3.19 cannot execute AVX-512 code, which `-march=native` (the default OPT) emits on this kind of
# machine, so when $BUILD/dem was built with -march=native the script builds a portable copy first with the
# project's own Makefile: `make BUILD=$BUILD/valgrind OPT='-O1 -g' $BUILD/valgrind/dem` (incremental: only
# the first run pays, about a minute of compiling on a loaded machine). A sanitizer build is rebuilt the same
# way (valgrind and ASan cannot share a process).
# Without valgrind every case is counted as skipped, with a message. Ends "N passed, N failed, N skipped".
# Scratch files live in a private temporary directory, removed at exit.
set -u
source "$COHESIM_ROOT/tests/lib.sh"
CASES=5

if ! command -v valgrind >/dev/null 2>&1; then
    for ((i = 1; i <= CASES; i++)); do skip "valgrind not installed (apt-get install valgrind): memcheck case $i not run"; done
    finish
    exit
fi
TMP=$(mktemp -d "${TMPDIR:-/tmp}/cohesim-vg.XXXXXX")
trap 'rm -rf "$TMP"' EXIT

DEM="$BUILD/dem"
if "$DEM" --version | grep -Eq 'march=native|fsanitize'; then
    t0=$SECONDS
    if ! (cd "$COHESIM_ROOT" && env -u SANITIZE -u CFLAGS -u MAKEFLAGS -u MFLAGS -u MAKELEVEL make -s BUILD="$BUILD/valgrind" OPT='-O1 -g' SANITIZE= \
        WERROR= "$BUILD/valgrind/dem") >"$TMP/make.log" 2>&1; then
        fail "build a portable dem for valgrind (make BUILD=$BUILD/valgrind OPT='-O1 -g'): $(tail -3 "$TMP/make.log")"
        finish
        exit
    fi
    DEM="$BUILD/valgrind/dem"
    echo "note: using $DEM ($("$DEM" --version)), built in $((SECONDS - t0)) s"
fi

# vg NAME WANT_RC dem-args...: runs dem under memcheck, checks its status and the valgrind summary
vg() {
    local name=$1 want=$2; shift 2
    local log="$TMP/$name.vg" t0=$SECONDS
    valgrind --leak-check=full --errors-for-leak-kinds=definite,indirect --error-exitcode=99 --num-callers=24 \
        --log-file="$log" "$DEM" "$@" >"$TMP/$name.out" 2>"$TMP/$name.err"
    local rc=$?
    local errs def ind
    errs=$(sed -nE 's/.*ERROR SUMMARY: ([0-9]+) errors.*/\1/p' "$log" | tail -1)
    def=$(sed -nE 's/.*definitely lost: ([0-9,]+) bytes.*/\1/p' "$log" | tail -1 | tr -d ,)
    ind=$(sed -nE 's/.*indirectly lost: ([0-9,]+) bytes.*/\1/p' "$log" | tail -1 | tr -d ,)
    # no LEAK SUMMARY at all means nothing was left allocated
    def=${def:-0} ind=${ind:-0}
    local what="valgrind dem $* -> exit $rc, $errs errors, definitely lost $def B, indirectly lost $ind B ($((SECONDS - t0)) s)"
    if [ "$rc" = "$want" ] && [ "${errs:-x}" = 0 ] && [ "$def" = 0 ] && [ "$ind" = 0 ]; then
        ok "$what"
    else
        fail "$what; wanted exit $want, 0 errors, nothing lost"
        grep -E '^==[0-9]+== (Invalid|Conditional|Use of|Mismatched|Syscall|   (at|by) 0x|.*definitely lost in|.*indirectly lost in)' "$log" |
            head -30 | sed 's/^/    /'
        head -3 "$TMP/$name.err" | sed 's/^/    stderr: /'
    fi
}

vg collision 0 collision --out "$TMP/coll" --t-max 0.5 --v 1
# a tiny pile: about 40 mobile grains on a 50-grain base, a few thousand steps, writes checkpoint/result HDF5
vg pile 0 pile --out "$TMP/pile" --Lx 5 --Ly 5 --H 2 --t-max 0.3 --t-avg 0.1 --window 0.1 --checkpoint-every 0.1
vg resume 0 resume "$TMP/pile" --t-max 0.4
vg badvalue 2 incline --check --kn -1
vg smallbox 2 incline --out "$TMP/small" --Lx 1 --Ly 5 --H 2 --t-max 0.1
finish
