#!/usr/bin/env bash
# test_params_table.sh: invalid parameters through the real `dem` binary, table-driven from
# `dem SCENE --describe` (issue 9). For every parameter of every scene (the YAML parsed with awk):
#   - a value just outside the range (the minimum itself when it is exclusive): exit 2, and stderr names
#     --NAME and the allowed range as dem prints it ("[lo, hi]" or "(lo, hi]", %g);
#   - one malformed or non-finite value, rotating over the kinds so that each kind meets the binary on many
#     parameters: negative, NaN, inf, -inf, huge (1e308), just above the maximum, "abc", a unit suffix
#     ("20d", "0.5deg"), "1.5" for ints, and the strict number syntax of finding #8 (docs/hardening.md):
#     hexadecimal "0x10", a blank before or after (" 1", "1 "), a NaN payload "nan(1)", texts that underflow
#     to 0 ("1e-400") or to a subnormal double ("4e-320"), the parameter given twice: exit 2, stderr names
#     --NAME (and the range, or "given twice");
#   - per scene, every parameter at its lower bound in one --check, and at its upper bound in another: exit 0
#     (an exclusive minimum is replaced by a value just above it; incline theta stays below 90).
# The exhaustive walk (every kind on every parameter, values read back) is the C test test_params.c; this
# script proves the same outcomes reach the exit status and stderr of the program.
# Named cases: incline theta >= 90, Q <= 0, k_n <= 0, polydispersity >= 1 (the range caps it at 0.5, so
# diameters stay in [0.5, 1.5] d), and boxes smaller than a grain, which only a run can see (--check
# validates the table alone): `dem incline --Lx 1` must exit 2 with a message naming Lx, write no
# summary.yaml; likewise Ly, a pile, and a pile height H too small to hold one grain. And a box too large for
# memory: refused with exit 2, not an allocation abort.
# Scratch files live in a private temporary directory, removed at exit.
set -u
source "$COHESIM_ROOT/tests/lib.sh"
DEM="$BUILD/dem"
TMP=$(mktemp -d "${TMPDIR:-/tmp}/cohesim-ptable.XXXXXX")
trap 'rm -rf "$TMP"' EXIT

run_dem() { # args... -> $RC, $TMP/err
    "$DEM" "$@" >"$TMP/out" 2>"$TMP/err"; RC=$?
}
err1() { head -c 300 "$TMP/err" | head -1; }

# refused DESC WANT... -- ARGS: exit 2 and every WANT string in stderr
refused() {
    local what=$1; shift
    local want=()
    while [ "$1" != "--" ]; do want+=("$1"); shift; done
    shift
    run_dem "$@"
    local okmsg=1 w
    for w in "${want[@]}"; do grep -qF -- "$w" "$TMP/err" || okmsg=0; done
    if [ "$RC" -eq 2 ] && [ "$okmsg" -eq 1 ]; then ok "$what: exit 2 '$(err1)'"
    else fail "$what: exit $RC, stderr '$(err1)' (wanted exit 2 and: ${want[*]})"; fi
}

# describe SCENE -> one line per numeric parameter (choices skipped), computed in one awk pass (mawk or
# gawk: IEEE doubles, C printf):
#   name type excl range outside above low high
# range: as dem prints it, "[lo, hi]" / "(lo, hi]" with %g; outside: the exclusive minimum, else just below
# the minimum (1e-9 relative, 1 for ints); above: just above the maximum ("-" when it is .inf); low/high:
# accepted bounds (just above an exclusive minimum; "inf" for an infinite maximum). Text "%.17g" or "%.0f".
describe() {
    "$DEM" "$1" --describe | awk '
        function num(x, isint) { return isint ? sprintf("%.0f", x) : sprintf("%.17g", x) }
        function step(x, isint) { if (isint) return 1; a = x < 0 ? -x : x; return (a < 1 ? 1 : a) * 1e-9 }
        function flush() {
            if (name == "" || type == "choice") return
            if (lo == "" || hi == "") { print name, type, "missing-bounds"; return }
            isint = type == "int"; inf = hi == ".inf"
            range = (ex ? "(" : "[") sprintf("%g", lo + 0) ", " (inf ? "inf" : sprintf("%g", hi + 0)) "]"
            outside = ex ? num(lo + 0, isint) : num(lo - step(lo + 0, isint), isint)
            above = inf ? "-" : num(hi + step(hi + 0, isint), isint)
            low = ex ? num(lo + 1e3 * step(lo + 0, 0), 0) : num(lo + 0, isint)
            high = inf ? "inf" : num(hi + 0, isint)
            print name, type, ex, range, outside, above, low, high
        }
        /^  - name: / { flush(); name = $3; type = ""; lo = ""; hi = ""; ex = 0; next }
        /^    type: / { type = $2 }
        /^    min: / { lo = $2 }
        /^    max: / { hi = $2 }
        /^    min_exclusive: true/ { ex = 1 }
        END { flush() }'
}

kinds=(negative nan inf -inf huge above abc 20d 0.5deg int-fraction hex blank-before blank-after nan-payload
       underflow subnormal repeat)
k=0
for scene in collision incline ramp pile; do
    describe "$scene" >"$TMP/table_$scene"
    n=$(wc -l <"$TMP/table_$scene")
    check "$scene --describe: $n numeric parameters, each with min and max" \
        awk 'NF != 9 { bad = 1 } END { exit bad || NR < 10 }' "$TMP/table_$scene"
    lows=() highs=()
    # the range has a space in it: read it as two words
    while read -r name type ex r1 r2 outside above low high; do
        range="$r1 $r2"
        isint=0; [ "$type" = int ] && isint=1
        why="just below the minimum"; [ "$ex" = 1 ] && why="the exclusive minimum"
        refused "$scene --$name $outside ($why)" "--$name" "$range" -- "$scene" --check "--$name" "$outside"
        # one rotating kind
        kind=${kinds[$((k % ${#kinds[@]}))]}; k=$((k + 1))
        [ "$kind" = int-fraction ] && [ $isint = 0 ] && kind=abc
        [ "$kind" = above ] && [ "$above" = - ] && kind=-inf
        want=("--$name")
        case $kind in
        negative) v=-1 ;; nan) v=nan ;; inf) v=inf ;; -inf) v=-inf ;; huge) v=1e308 ;;
        above) v=$above ;; abc) v=abc ;; 20d) v=20d ;; 0.5deg) v=0.5deg ;; int-fraction) v=1.5 ;;
        hex) v=0x10 ;; blank-before) v=" 1" ;; blank-after) v="1 " ;; nan-payload) v="nan(1)" ;;
        underflow) v=1e-400 ;; subnormal) v=4e-320 ;; repeat) v=$low ;;
        esac
        case $kind in
        negative | inf | -inf | huge | above | hex | blank-before | blank-after | nan-payload | underflow | subnormal)
            want+=("$range") ;;
        esac
        if [ "$kind" = repeat ]; then
            refused "$scene --$name $v --$name=$v (given twice)" "--$name given twice" -- \
                "$scene" --check "--$name" "$v" "--$name=$v"
        elif { [ "$kind" = inf ] || [ "$kind" = huge ]; } && [ "$high" = inf ]; then
            run_dem "$scene" --check "--$name=$v"
            check "$scene --$name=$v (the maximum is inf): accepted" test "$RC" -eq 0
        else
            refused "$scene --$name=$v ($kind)" "${want[@]}" -- "$scene" --check "--$name=$v"
        fi
        # the bounds, gathered for one --check per scene (incline theta stays below 90: the cross rule)
        lows+=("--$name" "$low")
        highs+=("--$name" "$high")
    done <"$TMP/table_$scene"
    run_dem "$scene" --check "${lows[@]}"
    check "$scene: every parameter at its lower bound at once is accepted ('$(err1)')" test "$RC" -eq 0
    run_dem "$scene" --check "${highs[@]}"
    # all at their maxima the box holds ~1e12 grains: the documented cross rule (PARAMS_MAX_GRAINS) refuses it
    if [ "$scene" = collision ]; then
        check "$scene: every parameter at its upper bound at once is accepted ('$(err1)')" test "$RC" -eq 0
    else
        check "$scene: every parameter at its upper bound at once: accepted, or refused by the grain limit ('$(err1)')" \
            sh -c "[ $RC -eq 0 ] || { [ $RC -eq 2 ] && grep -q 'grains, more than the limit' '$TMP/err'; }"
    fi
done

# --- named cases --------------------------------------------------------------------------------------------
refused "incline --theta 90" "--theta" "90" -- incline --check --theta 90
refused "incline --theta 135" "--theta" "[0, 89.99]" -- incline --check --theta 135
refused "ramp --theta 90.5" "--theta" "[0, 89.99]" -- ramp --check --theta 90.5
run_dem incline --check --theta 89.9
check "incline --theta 89.9 accepted" test "$RC" -eq 0
refused "--Q 0" "--Q" "(0, inf]" -- incline --check --Q 0
refused "--Q -8.7" "--Q" "(0, inf]" -- pile --check --Q -8.7
refused "--kn 0" "--kn" "(0, 1e+12]" -- collision --check --kn 0
refused "--kn -2e5" "--kn" "(0, 1e+12]" -- ramp --check --kn -2e5
refused "--polydispersity 1 (the range caps it at 0.5)" "--polydispersity" "[0, 0.5]" -- incline --check --polydispersity 1
refused "--polydispersity 0.6" "--polydispersity" "[0, 0.5]" -- pile --check --polydispersity 0.6
# finding #8 (docs/hardening.md): strict number syntax, the cases as the finding names them
refused "incline --theta 0x10 (hexadecimal)" "--theta = '0x10': not a number" "[0, 89.99] (deg)" -- incline --check --theta 0x10
refused "incline --theta ' 30' (leading blank)" "--theta = ' 30': not a number" "[0, 89.99]" -- incline --check --theta ' 30'
refused "incline --theta '30 ' (trailing blank)" "--theta = '30 ': not a number" "[0, 89.99]" -- incline --check --theta '30 '
refused "incline --theta 'nan(1)' (NaN payload)" "--theta = 'nan(1)': not a number" "[0, 89.99]" -- incline --check --theta 'nan(1)'
refused "incline --Nc 1e-400 (underflows to 0)" "--Nc = 1e-400: out of range" "[0, 1e+06] (m g)" -- incline --check --Nc 1e-400
refused "incline --Nc 1e-310 (a subnormal double)" "--Nc = 1e-310: out of range" "[0, 1e+06]" -- incline --check --Nc 1e-310
refused "incline --theta 30 --theta 40 (repeated)" "--theta given twice ('30', then '40')" -- incline --check --theta 30 --theta 40
refused "incline --out a --out b (repeated)" "--out given twice" -- incline --check --out a --out b
for v in 30 3e1 3.0E+01 +30 30. .3e2 0030; do
    run_dem incline --check --theta "$v"
    check "incline --theta $v (plain decimal or exponent) accepted" test "$RC" -eq 0
done
for v in inf INF Infinity +infinity; do
    run_dem incline --check --Q "$v"
    check "incline --Q $v (the range allows inf) accepted" test "$RC" -eq 0
done
refused "incline --theta NAN (a word the range refuses)" "--theta" "[0, 89.99]" -- incline --check --theta NAN

# boxes smaller than a grain: only a run sees them (the cell list needs 3 cells of 2 R_max + skin)
small() { # DESC WANT -- ARGS: a short run that must be refused with exit 2, WANT in stderr, no summary.yaml
    local what=$1 want=$2; shift 3
    rm -rf "$TMP/run"
    run_dem "$@" --out "$TMP/run" --t-max 0.2 --checkpoint-every 1e6
    if [ "$RC" -eq 2 ] && grep -q -- "$want" "$TMP/err" && [ ! -e "$TMP/run/summary.yaml" ]; then
        ok "$what: exit 2 '$(err1)'"
    else
        fail "$what: exit $RC, stderr '$(err1)'$([ -e "$TMP/run/summary.yaml" ] && echo ', summary.yaml written') (wanted exit 2 naming $want)"
    fi
}
small "incline --Lx 1 (box shorter than 3 grain cells)" Lx -- incline --Lx 1 --Ly 5 --H 2 --t-collapse 0
small "incline --Ly 0.8 (box narrower than a grain)" Ly -- incline --Lx 5 --Ly 0.8 --H 2 --t-collapse 0
small "incline --Lx 0.5 --Ly 0.5 (footprint smaller than a grain)" L -- incline --Lx 0.5 --Ly 0.5 --H 2 --t-collapse 0
small "ramp --Lx 1" Lx -- ramp --Lx 1 --Ly 5 --H 2
small "pile --Lx 1 --Ly 1 --H 1" L -- pile --Lx 1 --Ly 1 --H 1
# a pile height below one grain leaves no mobile grain at all: nothing to simulate or measure
small "incline --H 0.01 (pile height far below one grain: no mobile grain)" H -- incline --Lx 5 --Ly 5 --H 0.01 --t-collapse 0
# the other end: a box far too large for memory (Lx = Ly = 1e4 within range: ~3e8 base grains, and the mobile
# count 2.2e9 overflows an int) must be refused as bad input (exit 2), not abort on allocation failure (134,
# which sweep would classify as a crash and retry). Under a 1 GB address-space limit so it cannot hurt.
rm -rf "$TMP/run"
(ulimit -v 1000000; timeout 60 "$DEM" incline --out "$TMP/run" --Lx 1e4 --Ly 1e4 --H 20 --t-max 0.001 --t-collapse 0) \
    >"$TMP/out" 2>"$TMP/err"
RC=$?
check "incline --Lx 1e4 --Ly 1e4 --H 20 (billions of grains): exit 2 before allocating, got $RC '$(err1)'" test "$RC" -eq 2
# the polydispersity cap runs
rm -rf "$TMP/run"
run_dem incline --out "$TMP/run" --Lx 5 --Ly 5 --H 2 --polydispersity 0.5 --t-max 0.2 --t-collapse 0
check "incline --polydispersity 0.5 (the cap) runs: exit 0 ('$(err1)')" test "$RC" -eq 0
# dem resume takes --t-max once, in the same strict syntax
refused "resume --t-max 1 --t-max 2 (repeated)" "--t-max given twice ('1', then '2')" -- resume "$TMP/run" --t-max 1 --t-max 2
refused "resume --t-max 0x10 (hexadecimal)" "--t-max = '0x10': not a number" "(0, 1e+09]" -- resume "$TMP/run" --t-max 0x10
refused "resume --threads 0 (below the range)" "--threads" "[1, 1024]" -- resume "$TMP/run" --threads 0
refused "resume --threads 1 --threads 2 (repeated)" "--threads given twice ('1', then '2')" -- resume "$TMP/run" --threads 1 --threads 2
refused "resume --seed 3 (not resumable)" "resume accepts only --t-max T and --threads N, not '--seed'" -- resume "$TMP/run" --seed 3
run_dem resume "$TMP/run" --t-max 2e-1 --threads 2
check "resume --t-max 2e-1 (exponent form) --threads 2 accepted: exit 0 ('$(err1)')" test "$RC" -eq 0
check "the resume logs its thread count" grep -q "resumed at t = .*, threads 2" "$TMP/run/log"

finish
