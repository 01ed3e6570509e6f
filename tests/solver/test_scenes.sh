#!/usr/bin/env bash
# test_scenes.sh: the flow scenes end to end through $BUILD/dem, read back from result.h5 with h5dump
# (schema/result-h5.md): a settled pile and a thin ramp in 5 x 5 d boxes (k_n = 2e4, dt = t_c/10: the checks
# are static balances, independent of the stiffness). Checks:
#   - exit 0, summary.yaml and a complete result.h5 (layout cohesim-result); every numeric summary key equals
#     the root attribute of the same name (NaN = .nan); /params holds the command-line values;
#   - pile: every /profiles dataset has the length of z; C1 from the file: sum rho dz = m_above at the bottom
#     node (the mass per area above the whole grid), 1e-10 relative; C3 from the file: sigma_zz = m_above
#     within 1% and |tau_xz|, |sigma_yz| < 1% of sigma_zz over [base_top + 2c, z_surface - 2c]; the six
#     time series have one length; the KE per grain of the last sample is below 1e-7;
#   - pile --ke-rest: a ringing cohesive pile does not settle by t-max under the default 1e-8 and settles,
#     averages and ends early under --ke-rest 1e-3 (4 samples below it first);
#   - ramp: flow_started = 1, theta_start in [15, 35], base_tau / base_sigma = tan(theta_start) (1e-12), the
#     theta series climbs in steps of dtheta from theta to theta_start.
# Run by tests/run.sh (BUILD and COHESIM_ROOT exported). Scratch in a private temporary directory.
set -u
source "$COHESIM_ROOT/tests/lib.sh"
DEM="$BUILD/dem"
require_tool h5dump hdf5-tools
TMP=$(mktemp -d "${TMPDIR:-/tmp}/cohesim-scenes.XXXXXX")
trap 'rm -rf "$TMP"' EXIT

# h5col FILE DATASET: the dataset's values, one per line, full precision
h5col() {
    h5dump -m %.17g -y -w 0 -d "$2" -o "$TMP/col.txt" "$1" >/dev/null 2>&1 || return 1
    tr -s ', \n' '\n\n\n' <"$TMP/col.txt" | grep -v '^$'
}
# h5attr FILE PATH: one scalar attribute (numbers at full precision, strings without quotes)
h5attr() {
    h5dump -m %.17g -y -w 0 -a "$2" "$1" 2>/dev/null | awk '/DATA \{/ {getline; gsub(/^ +| +$|"/, ""); print; exit}'
}
# ykey FILE KEY: a summary.yaml value
ykey() { sed -n "s/^$2: //p" "$1" | tr -d '"'; }

# same_numbers A B: equal as doubles (relative 1e-15), or both NaN
same_numbers() {
    awk -v a="$1" -v b="$2" 'function isnan(x) { return x != x || tolower(x) ~ /nan/ }
        BEGIN { if (isnan(a) || isnan(b)) exit !(isnan(a) && isnan(b));
                d = a - b; if (d < 0) d = -d; m = a < 0 ? -a : a; exit !(d <= 1e-15 * m || d == 0) }'
}

# summary_matches_h5 DIR: every numeric summary key equals the result.h5 root attribute
summary_matches_h5() {
    local dir=$1 bad="" k v a
    while IFS= read -r line; do
        k=${line%%: *}; v=${line#*: }
        case "$v" in \"*) continue ;; esac
        a=$(h5attr "$dir/result.h5" "/$k")
        if [ -z "$a" ]; then bad="$bad $k(absent)"; continue; fi
        same_numbers "$v" "$a" || bad="$bad $k($v vs $a)"
    done < <(grep -vE '^#|^$' "$dir/summary.yaml")
    [ -z "$bad" ] || { echo "    summary vs result.h5:$bad"; return 1; }
}

# --- pile ------------------------------------------------------------------------------------------------
P="$TMP/pile"
t0=$SECONDS
"$DEM" pile --out "$P" --Lx 5 --Ly 5 --H 7 --kn 2e4 --dt-factor 10 --t-avg 5 --t-max 150 >"$TMP/pile.out" 2>&1
RC=$?
echo "pile: exit $RC, $((SECONDS - t0)) s"
check "pile exits 0" test "$RC" -eq 0
check "pile wrote summary.yaml and result.h5" test -s "$P/summary.yaml" -a -s "$P/result.h5"
check "result.h5 is a complete cohesim-result" \
    bash -c "[ \"\$(h5dump -a /layout -y -w 0 '$P/result.h5' | grep -c cohesim-result)\" -ge 1 ]"
check "result.h5 complete = 1" same_numbers "$(h5attr "$P/result.h5" /complete)" 1
check "pile settled" test "$(ykey "$P/summary.yaml" settled)" = 1
check "pile summary keys equal the result.h5 attributes" summary_matches_h5 "$P"
check "/params keeps --H 7" same_numbers "$(h5attr "$P/result.h5" /params/H)" 7
check "/params keeps --kn 2e4" same_numbers "$(h5attr "$P/result.h5" /params/kn)" 20000

for d in z rho phi m_above sigma_zz sigma_yz tau_xz v_x; do h5col "$P/result.h5" "/profiles/$d" >"$TMP/p_$d" || : >"$TMP/p_$d"; done
NZ=$(wc -l <"$TMP/p_z")
lens_ok=1
for d in rho phi m_above sigma_zz sigma_yz tau_xz v_x; do [ "$(wc -l <"$TMP/p_$d")" -eq "$NZ" ] || lens_ok=0; done
check "pile profiles: $NZ nodes, every dataset as long as z" test "$NZ" -gt 20 -a "$lens_ok" -eq 1

# C1 from the file: sum_k rho_k dz = m_above(z_0) (grid below every support, so that is the column mass)
c1=$(paste "$TMP/p_z" "$TMP/p_rho" "$TMP/p_m_above" | awk 'NR == 1 {z0 = $1; m0 = $3} NR == 2 {dz = $1 - z0}
    {s += $2} END {s *= dz; e = s / m0 - 1; if (e < 0) e = -e; printf "%.3e %.10g %.10g", e, s, m0}')
echo "pile C1 from result.h5: rel err, sum rho dz, m_above(z0) = $c1"
check "C1 (file): sum rho dz = m_above(z0) within 1e-10 [$c1]" awk -v e="${c1%% *}" 'BEGIN { exit !(e <= 1e-10) }'

# C3 from the file: above the highest base grain (base_peak; base_top is the mean height of the base surface)
BASE=$(ykey "$P/summary.yaml" base_peak); ZS=$(ykey "$P/summary.yaml" z_surface)
C=$(h5attr "$P/result.h5" /params/cg-width)
c3=$(paste "$TMP/p_z" "$TMP/p_m_above" "$TMP/p_sigma_zz" "$TMP/p_tau_xz" "$TMP/p_sigma_yz" |
    awk -v b="$BASE" -v zs="$ZS" -v c="$C" '
    function abs(x) { return x < 0 ? -x : x }
    $1 >= b + 2 * c && $1 <= zs - 2 * c { n++; e = abs($3 / $2 - 1); if (e > ezz) ezz = e;
        e = abs($4) / $3; if (e > exz) exz = e; e = abs($5) / $3; if (e > eyz) eyz = e }
    END { printf "%d %.3e %.3e %.3e", n, ezz, exz, eyz }')
read -r n3 ezz exz eyz <<<"$c3"
echo "pile C3 from result.h5 over [$BASE + 2c, $ZS - 2c], c = $C: nodes $n3, max |szz/m_above - 1| $ezz, max |tau|/szz $exz, max |syz|/szz $eyz"
check "C3 (file): window of >= 10 nodes ($n3)" test "${n3:-0}" -ge 10
check "C3 (file): sigma_zz = g m_above within 1% ($ezz)" awk -v e="$ezz" 'BEGIN { exit !(e <= 0.01) }'
check "C3 (file): |tau_xz| < 0.01 sigma_zz ($exz)" awk -v e="$exz" 'BEGIN { exit !(e < 0.01) }'
check "C3 (file): |sigma_yz| < 0.01 sigma_zz ($eyz)" awk -v e="$eyz" 'BEGIN { exit !(e < 0.01) }'

ts_ok=1; NTS=""
for d in t theta ke_per_grain base_balance_x base_balance_z; do
    h5col "$P/result.h5" "/timeseries/$d" >"$TMP/ts_$d" || ts_ok=0
    [ -z "$NTS" ] && NTS=$(wc -l <"$TMP/ts_$d")
    [ "$(wc -l <"$TMP/ts_$d")" -eq "$NTS" ] || ts_ok=0
done
check "pile time series: $NTS samples, one length for all" test "$ts_ok" -eq 1 -a "${NTS:-0}" -gt 10
KEL=$(tail -1 "$TMP/ts_ke_per_grain")
check "pile: KE per grain of the last sample below 1e-7 ($KEL)" awk -v k="$KEL" 'BEGIN { exit !(k < 1e-7) }'

# --- pile, --ke-rest ------------------------------------------------------------------------------------
# A cohesive pile (N_c = 50, k_n = 2e4) rings: its KE per grain stays near 1e-4..1e-3 m g d for hundreds of
# time units, so the C3 criterion (1e-8) is not reached by t-max 60 and nothing is averaged (phi_bulk NaN);
# with --ke-rest 1e-3 it settles (4 samples below it), averages for t-avg 5 and ends before t-max.
for kr in default 1e-3; do
    d="$TMP/pile_kr_$kr"; extra=(); [ "$kr" != default ] && extra=(--ke-rest "$kr")
    "$DEM" pile --out "$d" --Lx 5 --Ly 5 --H 7 --kn 2e4 --dt-factor 10 --t-avg 5 --t-max 60 --Nc 50 \
        "${extra[@]}" >"$d.out" 2>&1
    check "pile --ke-rest $kr exits 0" test $? -eq 0
done
D0="$TMP/pile_kr_default" D1="$TMP/pile_kr_1e-3"
check "cohesive pile, default --ke-rest 1e-8: not settled by t-max 60 (settled $(ykey "$D0/summary.yaml" settled), timed_out $(ykey "$D0/summary.yaml" timed_out), phi_bulk $(ykey "$D0/summary.yaml" phi_bulk))" \
    test "$(ykey "$D0/summary.yaml" settled)" = 0 -a "$(ykey "$D0/summary.yaml" timed_out)" = 1
T1=$(ykey "$D1/summary.yaml" sim_time) P1=$(ykey "$D1/summary.yaml" phi_bulk)
check "cohesive pile, --ke-rest 1e-3: settled, averaged, ended at t = $T1 < 60, phi_bulk $P1 in (0.4, 0.7)" \
    eval '[ "$(ykey "$D1/summary.yaml" settled)" = 1 ] && [ "$(ykey "$D1/summary.yaml" timed_out)" = 0 ] &&
        awk -v t="$T1" -v p="$P1" "BEGIN { exit !(t < 60 && p > 0.4 && p < 0.7) }"'
h5col "$D1/result.h5" /timeseries/ke_per_grain >"$TMP/kr_ke" || : >"$TMP/kr_ke"
check "cohesive pile, --ke-rest 1e-3: 4 consecutive samples below 1e-3 before the average" \
    awk 'BEGIN { r = 0; ok = 0 } { r = ($1 < 1e-3) ? r + 1 : 0; if (r >= 4) ok = 1 } END { exit !ok }' "$TMP/kr_ke"
check "cohesive pile: --ke-rest recorded in the run's params file" grep -qx "ke-rest: 0.001" "$D1/params"

# --- ramp ------------------------------------------------------------------------------------------------
R="$TMP/ramp"
t0=$SECONDS
"$DEM" ramp --out "$R" --Lx 5 --Ly 5 --H 4 --kn 2e4 --dt-factor 10 --theta 15 --dtheta 2 --t-step 5 \
    --t-max 300 >"$TMP/ramp.out" 2>&1
RC=$?
echo "ramp: exit $RC, $((SECONDS - t0)) s"
check "ramp exits 0" test "$RC" -eq 0
check "ramp summary keys equal the result.h5 attributes" summary_matches_h5 "$R"
TS=$(ykey "$R/summary.yaml" theta_start); SIG=$(ykey "$R/summary.yaml" base_sigma); TAU=$(ykey "$R/summary.yaml" base_tau)
echo "ramp: flow_started $(ykey "$R/summary.yaml" flow_started) theta_start $TS base_sigma $SIG base_tau $TAU"
check "ramp: flow started" test "$(ykey "$R/summary.yaml" flow_started)" = 1
check "ramp: theta_start $TS in [15, 35]" awk -v t="$TS" 'BEGIN { exit !(t >= 15 && t <= 35) }'
check "ramp: base_tau / base_sigma = tan(theta_start)" awk -v t="$TS" -v s="$SIG" -v u="$TAU" \
    'BEGIN { a = t * atan2(0, -1) / 180; r = u / s / (sin(a) / cos(a)) - 1; if (r < 0) r = -r; exit !(r <= 1e-12) }'
h5col "$R/result.h5" /timeseries/theta >"$TMP/r_theta" || : >"$TMP/r_theta"
check "ramp: theta climbs from 15 in steps of 2 to theta_start" \
    awk -v ts="$TS" 'NR == 1 { if ($1 != 15) bad = 1 } NR > 1 { d = $1 - p; if (d != 0 && (d < 2 - 1e-9 || d > 2 + 1e-9)) bad = 1 }
        { p = $1 } END { exit !(NR > 0 && !bad && (p - ts < 1e-9 && ts - p < 1e-9)) }' "$TMP/r_theta"
finish
