#!/usr/bin/env bash
# Runs every unit binary (build/tests/*) and every shell test (tests/*/test_*.sh); each ends with a line
# "N passed, N failed". Sums them and ends with the same line; exits non-zero if anything failed or a test
# printed no summary. Shell tests get BUILD (absolute) and COHESIM_ROOT in the environment.
set -u
BUILD=$(cd "${1:-build}" && pwd)
ROOT=$(cd "$(dirname "$0")/.." && pwd)
export BUILD COHESIM_ROOT="$ROOT"
LOGDIR="$BUILD/test-logs"; mkdir -p "$LOGDIR"
total_p=0; total_f=0; total_s=0
run_one() { # name, command...
    local name=$1; shift
    local log="$LOGDIR/$name.log" t0=$SECONDS
    "$@" >"$log" 2>&1; local rc=$?
    local line; line=$(grep -E '^[0-9]+ passed, [0-9]+ failed' "$log" | tail -1)
    local p=0 f=0 s=0
    if [ -n "$line" ]; then
        p=$(echo "$line" | sed -E 's/^([0-9]+) passed.*/\1/')
        f=$(echo "$line" | sed -E 's/^[0-9]+ passed, ([0-9]+) failed.*/\1/')
        s=$(echo "$line" | sed -nE 's/.*, ([0-9]+) skipped.*/\1/p'); s=${s:-0}
    fi
    if [ -z "$line" ] || { [ "$rc" -ne 0 ] && [ "$f" -eq 0 ]; }; then f=$((f + 1)); fi
    total_p=$((total_p + p)); total_f=$((total_f + f)); total_s=$((total_s + s))
    printf '%-40s %4d passed %3d failed %3d skipped  (%ds)\n' "$name" "$p" "$f" "$s" $((SECONDS - t0))
    if [ "$f" -ne 0 ]; then grep -E '^FAIL|error|Error' "$log" | head -20 | sed 's/^/    /'; fi
}
for t in "$BUILD"/tests/test_* "$BUILD"/tests/otest_*; do
    [ -x "$t" ] && [ -f "$t" ] || continue
    case "$t" in *.o|*.d) continue;; esac
    run_one "$(basename "$t")" "$t"
done
for t in "$ROOT"/tests/*/test_*.sh; do
    [ -f "$t" ] || continue
    run_one "$(basename "$t" .sh)" bash "$t"
done
if [ "$total_s" -gt 0 ]; then
    echo "$total_p passed, $total_f failed, $total_s skipped"
else
    echo "$total_p passed, $total_f failed"
fi
[ "$total_f" -eq 0 ]
