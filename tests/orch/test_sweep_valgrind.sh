#!/usr/bin/env bash
# test_sweep_valgrind.sh: `sweep` under valgrind memcheck (issue 9; the solver's twin is
# tests/solver/test_valgrind.sh). A short real sweep: `sweep run` of 3 tiny dem jobs (-j 2: the pool, the
# forked and exec'd shims `sweep __shim`, which are traced too, SQLite, ingest of summary.yaml and
# result.h5), then `sweep status -v`, `sweep aggregate`, `sweep query`, `sweep resume` with nothing left to
# do, `sweep plan` of an extended campaign, and a refused campaign (exit 2, error path). dem itself runs
# natively (--trace-children-skip): it has its own memcheck test. Every process of the command is checked:
# sweep, its zygote (spawner.c) and each shim it forks, and the children forked to exec dem (their logs end
# at the exec, without a summary: counted apart). A case passes when every log with a summary reports
# ERROR SUMMARY 0 and nothing "definitely" or "indirectly lost", and sweep exits as it would natively.
# "still reachable" and "possibly lost" blocks are not counted (SQLite, libyaml and HDF5 keep
# library-lifetime allocations until exit). One known leak is suppressed and reported: the shim never frees
# the strings of shim_main / run_shim (orchestrator/shim.c, spawner.c; ~1 kB per shim, freed by its exit a
# moment later; see docs/hardening.md); any other leak or error fails.
#
# valgrind 3.19 cannot run AVX-512 code (-march=native, the default OPT, emits it here), so a portable
# sweep is built first with the project's Makefile: `make BUILD=$BUILD/valgrind OPT='-O1 -g'
# $BUILD/valgrind/sweep` (incremental; the same directory as test_valgrind.sh's portable dem).
# Without valgrind every case is counted as skipped. Ends "N passed, N failed, N skipped". About 30 s.
set -u
source "$COHESIM_ROOT/tests/lib.sh"
CASES=9

if ! command -v valgrind >/dev/null 2>&1; then
    for ((i = 1; i <= CASES; i++)); do skip "valgrind not installed (apt-get install valgrind): memcheck case $i not run"; done
    finish
    exit
fi
DEM="$BUILD/dem"
[ -x "$DEM" ] || { fail "missing $DEM"; finish; exit; }
TMP=$(mktemp -d "${TMPDIR:-/tmp}/cohesim-vgsweep.XXXXXX")
trap 'cd /; [ -n "${KEEP:-}" ] || rm -rf "$TMP"' EXIT

SWEEP="$BUILD/sweep"
if "$SWEEP" --version | grep -Eq 'march=native|fsanitize'; then
    t0=$SECONDS
    if ! (cd "$COHESIM_ROOT" && env -u SANITIZE -u CFLAGS -u MAKEFLAGS -u MFLAGS -u MAKELEVEL make -s BUILD="$BUILD/valgrind" \
        OPT='-O1 -g' SANITIZE= WERROR= "$BUILD/valgrind/sweep") >"$TMP/make.log" 2>&1; then
        fail "build a portable sweep for valgrind (make BUILD=$BUILD/valgrind OPT='-O1 -g'): $(tail -3 "$TMP/make.log")"
        finish
        exit
    fi
    SWEEP="$BUILD/valgrind/sweep"
    echo "note: using $SWEEP ($("$SWEEP" --version)), built in $((SECONDS - t0)) s"
fi
cd "$TMP" || exit 1
export SWEEP_DB="$TMP/c.db"
# the shim's strings, lost when shim_main returns and run_shim _exits (definite leaks at exit only)
cat >"$TMP/shim.supp" <<'S'
{
   shim-exit-strings
   Memcheck:Leak
   match-leak-kinds: definite
   ...
   fun:run_shim
}
S

# vg NAME WANT_RC sweep-args...: sweep under memcheck (its shims traced, dem not); checks the status and
# every log the command left
vg() {
    local name=$1 want=$2; shift 2
    local t0=$SECONDS
    mkdir -p "$TMP/vg.$name"
    valgrind --leak-check=full --errors-for-leak-kinds=definite,indirect --error-exitcode=99 --num-callers=24 \
        --trace-children=yes --trace-children-skip="$DEM,*/dem,*/bash,*/sh" --suppressions="$TMP/shim.supp" \
        --log-file="$TMP/vg.$name/%p.log" "$SWEEP" "$@" >"$TMP/$name.out" 2>"$TMP/$name.err"
    local rc=$? nlog=0 nexec=0 bad=0 sup=0 errs def ind log s
    for log in "$TMP/vg.$name"/*.log; do
        [ -f "$log" ] || continue
        if ! grep -q 'ERROR SUMMARY' "$log"; then nexec=$((nexec + 1)); continue; fi # exec'd dem
        nlog=$((nlog + 1))
        s=$(sed -nE 's/.*suppressed: ([0-9,]+) bytes.*/\1/p' "$log" | tail -1 | tr -d ,)
        sup=$((sup + ${s:-0}))
        errs=$(sed -nE 's/.*ERROR SUMMARY: ([0-9]+) errors.*/\1/p' "$log" | tail -1)
        def=$(sed -nE 's/.*definitely lost: ([0-9,]+) bytes.*/\1/p' "$log" | tail -1 | tr -d ,)
        ind=$(sed -nE 's/.*indirectly lost: ([0-9,]+) bytes.*/\1/p' "$log" | tail -1 | tr -d ,)
        if [ "${errs:-x}" != 0 ] || [ "${def:-0}" != 0 ] || [ "${ind:-0}" != 0 ]; then
            bad=$((bad + 1))
            echo "    $(basename "$log"): ${errs:-no} errors, definitely lost ${def:-0} B, indirectly lost ${ind:-0} B"
            grep -E '^==[0-9]+== (Command:|Invalid|Conditional|Use of|Mismatched|Syscall|   (at|by) 0x|.*definitely lost in|.*indirectly lost in)' "$log" |
                head -30 | sed 's/^/    /'
        fi
    done
    local what="valgrind sweep $* -> exit $rc, $nlog process(es) checked ($nexec more exec'd dem), $bad with errors or leaks"
    what+=", $sup B of shim strings suppressed ($((SECONDS - t0)) s)"
    if [ "$rc" = "$want" ] && [ "$nlog" -ge 1 ] && [ "$bad" = 0 ]; then
        ok "$what"
    else
        fail "$what; wanted exit $want, 0 errors, nothing lost"
        tail -3 "$TMP/$name.err" | sed 's/^/    stderr: /'
    fi
}

cat >c.yaml <<'Y'
campaign: vg
scene: pile
params: {Lx: 5, Ly: 5, H: 2, t-max: 0.3, t-avg: 0.1, window: 0.1, checkpoint-every: 0.1}
axes:
  Nc: [0, 1, 2]
Y
vg run 0 run c.yaml -j 2 --dem "$DEM"
check "the 3 jobs are done and ingested" [ "$("$BUILD/sweep" query "SELECT count(*) FROM job_results")" = 3 ]
check "sweep, its zygote and the 3 shims were each checked ($(grep -l 'ERROR SUMMARY' "$TMP"/vg.run/*.log | wc -l) logs)" \
    [ "$(grep -l 'ERROR SUMMARY' "$TMP"/vg.run/*.log | wc -l)" -ge 5 ]
vg status 0 status -v
vg aggregate 0 aggregate
vg query 0 query --header "SELECT Nc, phi_bulk, wall_s FROM job_results ORDER BY Nc"
vg resume 0 resume -j 2 --dem "$DEM"
sed 's/Nc: \[0, 1, 2\]/Nc: [0, 1, 2, 3]/' c.yaml >c2.yaml
vg plan 0 plan c2.yaml --dem "$DEM"
printf 'campaign: bad\nscene: pile\naxes:\n  Nc: [1, "x"]\n' >bad.yaml
vg refused 2 plan bad.yaml --dem "$DEM"
finish
