#!/usr/bin/env bash
# test_regress.sh: replays the inputs that fuzzing (fuzz/, docs/hardening.md) or its review found harmful.
#   tests/solver/regress/params-*.args   argv for dem, one token a line ('#' lines are comments; @OUT@ becomes
#                                        a fresh run directory): `dem TOKENS...` must end within 10 s with
#                                        exit 0 or 2 and no sanitizer report on stderr.
#   tests/solver/regress/summary-*.yaml  summary.yaml inputs: dem has no command that reads one (summary_read
#                                        serves tests and tools), so they are replayed by fuzz_summary only.
#   tests/orch/regress/campaign-*.yaml   `sweep plan FILE` (fresh database): within 20 s exit 0 or 2, no sanitizer
#                                        report, and on exit 2 every stderr line is "FILE:..." (campaign.h: one
#                                        problem a line).
# When the libFuzzer binaries exist (bash fuzz/run.sh build; $FUZZ_BUILD/fuzz, default build-fuzz/fuzz) every
# file is also run once through its target (sanitizers and the target's contract checks: exit 0); without them
# those replays are counted as skipped. With a SANITIZE=address,undefined build in BUILD the program runs
# are sanitizer runs too. Ends "N passed, N failed, N skipped". Scratch in a private temporary directory.
set -u
source "$COHESIM_ROOT/tests/lib.sh"
TMP=$(mktemp -d "${TMPDIR:-/tmp}/cohesim-regress.XXXXXX")
trap 'rm -rf "$TMP"' EXIT
DEM="$BUILD/dem" SWEEP="$BUILD/sweep"
FUZZ="${FUZZ_BUILD:-$COHESIM_ROOT/build-fuzz}/fuzz"
case $FUZZ in /*) ;; *) FUZZ="$COHESIM_ROOT/$FUZZ" ;; esac
SAN='AddressSanitizer|LeakSanitizer|UndefinedBehaviorSanitizer|runtime error:|MemorySanitizer'
n_files=0

# fuzz_replay TARGET FILE: one run of the libFuzzer binary on FILE (skipped when not built)
fuzz_replay() {
    local t=$1 f=$2
    if [ ! -x "$FUZZ/fuzz_$t" ]; then
        skip "fuzz_$t $(basename "$f"): $FUZZ/fuzz_$t not built (bash fuzz/run.sh build)"
        return
    fi
    if (cd "$TMP" && timeout 20 "$FUZZ/fuzz_$t" -runs=1 "$f") >"$TMP/fz.log" 2>&1; then
        ok "fuzz_$t replays $(basename "$f") cleanly"
    elif [ $? -eq 124 ]; then
        fail "fuzz_$t on $(basename "$f"): still running after 20 s (killed)"
    else
        fail "fuzz_$t on $(basename "$f"): $(grep -m1 -E "$SAN|ERROR|abort|round trip|report line" "$TMP/fz.log")"
    fi
}

for f in "$COHESIM_ROOT"/tests/solver/regress/params-*.args; do
    [ -f "$f" ] || continue
    n_files=$((n_files + 1))
    name=$(basename "$f" .args)
    args=()
    while IFS= read -r line || [ -n "$line" ]; do
        case $line in '#'*) continue ;; esac
        [ "$line" = @OUT@ ] && line="$TMP/run-$name"
        args+=("$line")
    done <"$f"
    timeout 10 "$DEM" "${args[@]}" >"$TMP/out" 2>"$TMP/err"
    rc=$?
    what="dem ${args[*]} ($name)"
    if { [ $rc -eq 0 ] || [ $rc -eq 2 ]; } && ! grep -Eq "$SAN" "$TMP/err"; then
        ok "$what: exit $rc"
    elif [ $rc -eq 124 ]; then
        fail "$what: still running after 10 s (killed)"
    else
        fail "$what: exit $rc, stderr '$(grep -m1 -E "$SAN" "$TMP/err" || head -1 "$TMP/err")'"
    fi
    # fuzz_params reads the same one-token-a-line form, without the scene word and the comments
    grep -v '^#' "$f" | tail -n +2 >"$TMP/$name.tokens"
    fuzz_replay params "$TMP/$name.tokens"
done

for f in "$COHESIM_ROOT"/tests/solver/regress/summary-*.yaml; do
    [ -f "$f" ] || continue
    n_files=$((n_files + 1))
    fuzz_replay summary "$f"
done

for f in "$COHESIM_ROOT"/tests/orch/regress/campaign-*.yaml; do
    [ -f "$f" ] || continue
    n_files=$((n_files + 1))
    name=$(basename "$f")
    if [ ! -x "$SWEEP" ]; then
        skip "sweep plan $name: $SWEEP not built"
    else
        timeout 20 "$SWEEP" plan "$f" --db "$TMP/$name.db" --dem "$DEM" >"$TMP/out" 2>"$TMP/err"
        rc=$?
        if { [ $rc -eq 0 ] || [ $rc -eq 2 ]; } && ! grep -Eq "$SAN" "$TMP/err"; then
            ok "sweep plan $name: exit $rc"
        elif [ $rc -eq 124 ]; then
            fail "sweep plan $name: still running after 20 s (killed)"
        else
            fail "sweep plan $name: exit $rc, stderr '$(grep -m1 -E "$SAN" "$TMP/err" || head -1 "$TMP/err")'"
        fi
        if [ $rc -eq 2 ]; then
            stray=$(grep -vc "^$f:" "$TMP/err")
            check "sweep plan $name: every report line names the file ($stray stray lines: $(grep -v "^$f:" "$TMP/err" | head -2 | tr '\n' '|'))" \
                test "$stray" -eq 0
        fi
    fi
    fuzz_replay campaign "$f"
done
check "regression inputs found ($n_files)" test "$n_files" -gt 0
echo "$T_PASS passed, $T_FAIL failed, $T_SKIP skipped"
[ "$T_FAIL" -eq 0 ]
