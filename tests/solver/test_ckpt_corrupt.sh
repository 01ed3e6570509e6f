#!/usr/bin/env bash
# test_ckpt_corrupt.sh: `dem resume` on a damaged or missing checkpoint (schema/checkpoint-h5.md "What dem
# resume checks", docs/durability.md). Each damaged checkpoint.h5 must be refused with exit status 2 and one
# message on stderr that names RUN_DIR/checkpoint.h5 and says what is wrong, and the run directory must be
# left exactly as it was (every file's name, size, mtime and SHA-256; the broken file is neither removed
# nor overwritten). Damage: truncation at 10 sizes (0 bytes to one byte short), a flipped byte inside the
# raw data of 7 datasets (one of each role: grains, ids, flags, contacts, RNG, scene series, CG
# accumulator), the complete marker removed or 0, a newer layout_version, another layout (result.h5 in its
# place), a text file, a missing file, a missing directory, a collision run directory (no checkpoint).
# Then a sweep: one byte flipped at 30 positions spread over the whole file (metadata included); each must
# be refused as above or, where the byte matters to nothing (free space, padding), the resumed run must
# equal a resume of the intact file bit for bit: a damaged checkpoint never yields garbage. The checkpoint:
# a small incline (110 grains) past its collapse stage (CG accumulators present). Scratch files live in a
# private temporary directory, removed at exit.
set -u
source "$COHESIM_ROOT/tests/lib.sh"
DEM="$BUILD/dem"
CK="$BUILD/tests/test_ckpt_compare"
TMP=$(mktemp -d "${TMPDIR:-/tmp}/cohesim-corrupt.XXXXXX")
trap 'rm -rf "$TMP"' EXIT
[ -x "$CK" ] || { fail "missing $CK (make BUILD=...)"; finish; exit 1; }

ARGS=(incline --Lx 5 --Ly 5 --H 4 --sample-every 0.05 --Nc 5 --t-collapse 0.2 --window 0.2 --steady-tol 1
      --t-avg 2)
T0=1.53 T1=1.6
"$DEM" "${ARGS[@]}" --out "$TMP/run" --t-max "$T0" >"$TMP/run.log" 2>&1
check "a checkpoint to damage (t = $T0) is written" test $? -eq 0 -a -s "$TMP/run/checkpoint.h5"
GOOD="$TMP/good.h5"
cp "$TMP/run/checkpoint.h5" "$GOOD"
SIZE=$(stat -c %s "$GOOD")
check "it holds CG accumulators" test "$("$CK" rows "$GOOD" /scene/cg 2>/dev/null)" -gt 0 2>/dev/null
# the reference: the intact checkpoint resumed to T1
cp -r "$TMP/run" "$TMP/ref"
"$DEM" resume "$TMP/ref" --t-max "$T1" >"$TMP/ref.log" 2>&1
check "the intact checkpoint resumes (to t = $T1)" test $? -eq 0

# snapshot DIR: name, size, mtime (ns) and SHA-256 of every file, hidden ones included (two processes)
snapshot() {
    local f=("$1"/* "$1"/.[!.]*)
    stat -c '%n %s %y' "${f[@]}" && sha256sum "${f[@]}"
}
shopt -s nullglob

# refused NAME DIR KEYWORD: `dem resume DIR` exits 2, its stderr names DIR/checkpoint.h5 and contains
# KEYWORD (case-insensitive), and DIR is unchanged.
refused() {
    local name=$1 dir=$2 key=$3 before after rc
    before=$(snapshot "$dir" 2>/dev/null)
    "$DEM" resume "$dir" >"$TMP/out" 2>"$TMP/err"; rc=$?
    after=$(snapshot "$dir" 2>/dev/null)
    check "$name: exit 2 (got $rc)" test "$rc" -eq 2
    check "$name: message names $dir/checkpoint.h5 and says '$key': $(head -c 200 "$TMP/err")" \
        bash -c "grep -qF '$dir/checkpoint.h5' '$TMP/err' && grep -qi -- '$key' '$TMP/err'"
    check "$name: run directory untouched" test "$before" = "$after"
}
# damaged NAME: a fresh copy of the run directory with the intact checkpoint, in $TMP/NAME; prints its path
damaged() { rm -rf "$TMP/$1"; cp -rp "$TMP/run" "$TMP/$1"; cp "$GOOD" "$TMP/$1/checkpoint.h5"; echo "$TMP/$1"; }
# flip FILE OFFSET: replace the byte at OFFSET by its complement
flip() {
    local b
    b=$(od -An -tu1 -j "$2" -N1 "$1" | tr -d ' ')
    printf "\\$(printf '%03o' $((255 - b)))" | dd of="$1" bs=1 seek="$2" conv=notrunc status=none
}

d=$(damaged control)
s0=$(snapshot "$d"); sleep 0.01; cp "$d/log" "$d/log.x"; mv "$d/log.x" "$d/log"
check "control: the directory snapshot sees a file rewritten with the same content" test "$s0" != "$(snapshot "$d")"

# --- truncated --------------------------------------------------------------------------------------------
for n in 0 1 8 96 512 2048 4096 $((SIZE / 3)) $((SIZE / 2)) $((SIZE - 1)); do
    d=$(damaged "trunc$n")
    truncate -s "$n" "$d/checkpoint.h5"
    refused "truncated to $n of $SIZE bytes" "$d" truncated
done

# --- a flipped byte inside a dataset's raw data --------------------------------------------------------------
for ds in /grains/vx /grains/id /grains/frozen /contacts/spring /rng /scene/series /scene/cg; do
    d=$(damaged "flip${ds//\//_}")
    off=$("$CK" offset "$d/checkpoint.h5" "$ds")
    flip "$d/checkpoint.h5" $((off + 3))
    refused "byte 3 of $ds flipped (file offset $((off + 3)))" "$d" "checksum mismatch"
done

# --- complete marker missing, newer layout version, another layout -----------------------------------------
d=$(damaged nocomplete)
"$CK" delattr "$d/checkpoint.h5" /complete
refused "no 'complete' attribute" "$d" complete
d=$(damaged complete0)
"$CK" seti64 "$d/checkpoint.h5" /complete 0
refused "complete = 0" "$d" complete
d=$(damaged newer)
"$CK" seti64 "$d/checkpoint.h5" /layout_version 99
refused "layout_version 99" "$d" newer
d=$(damaged result)
cp "$d/result.h5" "$d/checkpoint.h5"
refused "result.h5 in place of the checkpoint" "$d" layout

# --- not HDF5, missing -------------------------------------------------------------------------------------
d=$(damaged text)
printf 'time: 1.53\nstep: 21830\n' >"$d/checkpoint.h5"
refused "a text file" "$d" "not an HDF5 file"
d=$(damaged missing)
rm "$d/checkpoint.h5"
refused "no checkpoint.h5" "$d" "no such file"
"$DEM" resume "$TMP/nowhere" >/dev/null 2>"$TMP/err"; rc=$?
check "missing run directory: exit 2 naming $TMP/nowhere/checkpoint.h5 (got $rc)" \
    bash -c "[ $rc -eq 2 ] && grep -qF '$TMP/nowhere/checkpoint.h5' '$TMP/err'"
check "missing run directory: not created" test ! -e "$TMP/nowhere"

"$DEM" collision --out "$TMP/collision" >/dev/null 2>&1
check "a collision run writes no checkpoint (it runs in milliseconds)" test ! -e "$TMP/collision/checkpoint.h5"
refused "collision run directory" "$TMP/collision" "no such file"

# --- sweep: one flipped byte anywhere is refused or harmless ----------------------------------------------
refusals=0 harmless=0 bad=()
for k in $(seq 0 29); do
    off=$(((k * SIZE) / 30 + 17 * k % 97))
    d=$(damaged sweep)
    flip "$d/checkpoint.h5" "$off"
    before=$(snapshot "$d")
    "$DEM" resume "$d" --t-max "$T1" >"$TMP/out" 2>"$TMP/err"; rc=$?
    if [ "$rc" -eq 2 ]; then
        if grep -qF "$d/checkpoint.h5" "$TMP/err" && [ "$before" = "$(snapshot "$d")" ]; then
            refusals=$((refusals + 1))
        else
            bad+=("offset $off: refused without naming the file or with the directory changed: $(head -c 160 "$TMP/err")")
        fi
    elif [ "$rc" -eq 0 ] && "$CK" cmp "$TMP/ref/checkpoint.h5" "$d/checkpoint.h5" wall_s >/dev/null &&
        diff <(grep -Ev '^(wall_s|particle_steps_per_s):' "$TMP/ref/summary.yaml") \
            <(grep -Ev '^(wall_s|particle_steps_per_s):' "$d/summary.yaml") >/dev/null; then
        harmless=$((harmless + 1))
    else
        bad+=("offset $off: accepted (status $rc) and the result differs from the intact resume: $(head -c 160 "$TMP/err")")
    fi
done
echo "    sweep over $SIZE bytes: $refusals refused, $harmless harmless"
for b in "${bad[@]}"; do echo "    $b"; done
check "sweep: every flipped byte is refused (exit 2, path named, directory untouched) or changes nothing" \
    test "${#bad[@]}" -eq 0
check "sweep: most flips are caught ($refusals of 30)" test "$refusals" -ge 15

finish
