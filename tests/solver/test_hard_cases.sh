#!/usr/bin/env bash
# test_hard_cases.sh: hard corners of the parameter space through $BUILD/dem (issue 8; docs/speed-accuracy.md).
# Each case must run stably (exit 0 with finite summary values and bounded kinetic energy / overlap), be
# refused (exit 2, the message naming the parameter), or be stopped (exit 3, the message naming the cause).
#
# Incline cases, all in a tiny box: --Lx 5 --Ly 5 --t-collapse 1 (at theta0 = 45) --window 1
# --sample-every 0.1 --seed 1, defaults otherwise (k_n 2e5, Q 8.7, mu 0.5, N_c 0, p 0.2, dt = t_c/50):
#   stiff     --kn 2e7 --theta 26 --H 5 --t-max 2           damped    --Q 0.94 --theta 26 --H 5 --t-max 5
#   Nc200/500/1000  --Nc N --theta 29 --H 5 --t-max 4       steep     --theta 34 --H 5 --t-max 5
#   shallow   --theta 20 --H 5 --t-max 5                     thin      --theta 29 --H 2 --t-max 5
#   poly0.4/0.5  --polydispersity P --theta 26 --H 5 --t-max 5
#   stiff+damped+cohesive  --kn 2e7 --Q 0.94 --Nc 200 --dt-factor 10 --theta 29 --H 4 --t-max 4
#   hertz_dmt: stiff N_c = 400 (k_n 1.1e8), damped N_c = 200 (Q 0.94); hooke_dmt_hyst: N_c = 500, stiff +
#   damped N_c = 200; poured piles (N_c 500, stiff + damped, hertz_dmt N_c 400, polydispersity 0.5) and
#   flow-prepared ramps (N_c 200; hysteretic, stiff) in the same box, stability only (not settled by then).
# Checks per run: exit 0; summary keys n_grains, steps, sim_time, dt, wall_s, particle_steps_per_s, v_s,
# phi_bulk, z_surface finite; /timeseries/ke_per_grain (h5dump) non-empty, finite, and at most
# B = 0.5 t_max^2 + 60 + W m g d per grain: the work of gravity on a grain free-falling for t_max
# (g = 1) plus a drop from the top of the initial lattice (below 60 d in these boxes), plus the cohesive well
# depth W of 3 contacts per grain (hooke_jkr: (8/3) N_c^2/k_n each, REFERENCE 2.1: U(delta_eq) = -(8/3)
# N_c^2/k_n; the other laws: `well` below).
# A blow-up exceeds B by orders of magnitude (exit 3 would then be the right outcome, not exit 0).
#
# Collision cases (head-on, two d = 1 grains, m_eff = 1/2, dt = t_c/50): max_overlap finite and within the
# energy bound: with E0 = m_eff v^2/2 and dissipation only, U(delta_max) <= E0; N_c = 0 gives
# delta_max <= sqrt(2 E0/k_n) = v/sqrt(2 k_n); with adhesion U = k delta^2/2 - (4/3) sqrt(k N_c) delta^1.5 >=
# (N_c^2/k)(8/3) a^2 for a = delta/delta_eq >= 4, so delta_max <= max(16 N_c/k_n, sqrt(6 E0/k_n)).
# Refusals: --polydispersity 0.6 (range cap 0.5) and an explicit --dt beyond the stability bound (exit 2);
# impacts beyond --overlap-limit (v = 100; N_c = 1000 with k_n = 2e4, delta_eq = 0.2 d) stop with exit 3.
# Run by tests/run.sh (BUILD and COHESIM_ROOT exported). Scratch in a private temporary directory. ~35 s.
set -u
source "$COHESIM_ROOT/tests/lib.sh"
DEM="$BUILD/dem"
require_tool h5dump hdf5-tools
TMP=$(mktemp -d "${TMPDIR:-/tmp}/test_hard_cases.XXXXXX")
trap 'rm -rf "$TMP"' EXIT

key() { awk -v k="$2" -F': ' '$1 == k { print $2 }' "$1/summary.yaml"; }
finite() { awk -v x="$1" 'BEGIN { exit !(x != "" && x + 0 == x + 0 && x !~ /nan|inf/) }'; }

# well NC KN MODEL: the cohesive well depth of 3 contacts per grain, m g d (REFERENCE 2): hooke_jkr
# (8/3) N_c^2/k_n each; hertz_dmt, U = (2/5) k_n delta^5/2 - N_c delta at delta_eq = (N_c/k_n)^2/3,
# (3/5) N_c delta_eq each; hooke_dmt_hyst 0 (its attraction acts only while a contact opens: it takes
# kinetic energy, never gives it).
well() {
    awk -v nc="$1" -v kn="$2" -v m="$3" 'BEGIN { w = 8 * nc * nc / kn
        if (m == "hertz_dmt") w = 3 * 0.6 * nc * (nc / kn) ^ (2 / 3); else if (m == "hooke_dmt_hyst") w = 0
        printf "%.6g", w }'
}

# run_case SCENE NAME TMAX NC KN ARGS...: one run of SCENE (incline, pile, ramp) in the 5 x 5 box, then the
# checks above (the summary keys of its scene; incline also v_s, phi_bulk, z_surface); the KE bound uses the
# well of the --model in ARGS (default hooke_jkr). Prints outcome, wall time, ps/s, KE max.
run_case() {
    local scene=$1 name=$2 tmax=$3 nc=$4 kn=$5; shift 5
    local dir=$TMP/$name rc k bad="" kemax n model=hooke_jkr a prev="" extra=()
    for a in "$@"; do [ "$prev" = --model ] && model=$a; prev=$a; done
    [ "$scene" = incline ] && extra=(--t-collapse 1 --window 1)
    "$DEM" "$scene" --out "$dir" --Lx 5 --Ly 5 "${extra[@]}" --sample-every 0.1 --seed 1 \
        --t-max "$tmax" --Nc "$nc" --kn "$kn" "$@" >"$dir.out" 2>"$dir.err"
    rc=$?
    if [ $rc -ne 0 ]; then fail "$name: exit $rc (want 0): $(tail -1 "$dir.err")"; return; fi
    ok "$name: exit 0"
    local keys="n_grains steps sim_time dt wall_s particle_steps_per_s"
    [ "$scene" = incline ] && keys="$keys v_s phi_bulk z_surface"
    for k in $keys; do
        finite "$(key "$dir" $k)" || bad="$bad $k=$(key "$dir" $k)"
    done
    check "$name: summary values finite${bad:+ (not:$bad)}" test -z "$bad"
    h5dump -d /timeseries/ke_per_grain -y -w 0 -o "$dir/ke.txt" "$dir/result.h5" >/dev/null 2>&1
    read -r n kemax < <(tr ',' '\n' <"$dir/ke.txt" | awk 'NF { n++; x = $1; if (x !~ /^-?[0-9.]+(e[-+]?[0-9]+)?$/) nf++;
        else if (x + 0 > m) m = x + 0 } END { print (nf ? -1 : n), (n ? m : "nan") }')
    local bound
    bound=$(awk -v t="$tmax" -v w="$(well "$nc" "$kn" "$model")" 'BEGIN { printf "%.6g", 0.5 * t * t + 60 + w }')
    check "$name: ke_per_grain: $n finite samples, max $kemax <= $bound" \
        awk -v n="$n" -v m="$kemax" -v b="$bound" 'BEGIN { exit !(n > 0 && m + 0 == m + 0 && m <= b) }'
    echo "     $name: n_grains $(key "$dir" n_grains), steps $(key "$dir" steps), dt $(key "$dir" dt), wall_s" \
        "$(key "$dir" wall_s), particle_steps_per_s $(key "$dir" particle_steps_per_s), v_s $(key "$dir" v_s)," \
        "phi_bulk $(key "$dir" phi_bulk), KE max $kemax"
}
incline() { run_case incline "$@"; }

incline stiff 6 0 2e7 --theta 26 --H 5
incline damped 5 0 2e5 --Q 0.94 --theta 26 --H 5
incline Nc200 4 200 2e5 --theta 29 --H 5
incline Nc500 4 500 2e5 --theta 29 --H 5
incline Nc1000 4 1000 2e5 --theta 29 --H 5
incline steep 5 0 2e5 --theta 34 --H 5
incline shallow 5 0 2e5 --theta 20 --H 5
incline thin 5 0 2e5 --theta 29 --H 2
incline poly0.4 5 0 2e5 --polydispersity 0.4 --theta 26 --H 5
incline poly0.5 5 0 2e5 --polydispersity 0.5 --theta 26 --H 5
incline stiff-damped-Nc200 4 200 2e7 --Q 0.94 --dt-factor 10 --theta 29 --H 4
# the other two contact laws (k_n of hertz_dmt in m g/d^3/2: 1.1e8 has hooke_jkr 2e6's collision time)
incline hertz-stiff-Nc400 3 400 1.1e8 --model hertz_dmt --theta 29 --H 5
incline hertz-damped-Nc200 5 200 6.4e6 --model hertz_dmt --Q 0.94 --theta 29 --H 5
incline hyst-Nc500 5 500 2e5 --model hooke_dmt_hyst --theta 29 --H 5
incline hyst-stiff-damped 3 200 2e7 --model hooke_dmt_hyst --Q 0.94 --theta 29 --H 5
# the poured pile and the flow-start ramp (not settled in these times: stability only)
run_case pile pile-Nc500 10 500 2e5 --H 5
run_case pile pile-stiff-damped-Nc200 3 200 2e7 --Q 0.94 --H 5
run_case pile pile-hertz-Nc400 10 400 6.4e6 --model hertz_dmt --H 5
run_case pile pile-poly0.5 10 0 2e5 --polydispersity 0.5 --H 5
run_case ramp ramp-flow-Nc200 8 200 2e5 --H 5 --prepare flow --theta-flow 40 --t-flow 2 --t-step 1 --dtheta 4
run_case ramp ramp-hyst-stiff 3 200 2e7 --model hooke_dmt_hyst --H 5 --prepare flow --theta-flow 40 --t-flow 1 \
    --t-step 0.5 --dtheta 4

# collide NAME NC KN Q V [ARGS]: head-on pair; exit 0, finite restitution/contact_time, overlap bound.
collide() {
    local name=$1 nc=$2 kn=$3 q=$4 v=$5; shift 5
    local dir=$TMP/c-$name rc ov bound
    "$DEM" collision --out "$dir" --Nc "$nc" --kn "$kn" --Q "$q" --v "$v" "$@" >"$dir.out" 2>"$dir.err"
    rc=$?
    if [ $rc -ne 0 ]; then fail "collision $name: exit $rc (want 0): $(tail -1 "$dir.err")"; return; fi
    ov=$(key "$dir" max_overlap)
    bound=$(awk -v nc="$nc" -v kn="$kn" -v v="$v" 'BEGIN { e0 = 0.25 * v * v
        b = nc > 0 ? sqrt(6 * e0 / kn) : sqrt(2 * e0 / kn); if (nc > 0 && 16 * nc / kn > b) b = 16 * nc / kn
        printf "%.6g", b }')
    check "collision $name: finite restitution $(key "$dir" restitution), contact_time, max_overlap $ov <= $bound" \
        awk -v e="$(key "$dir" restitution)" -v c="$(key "$dir" contact_time)" -v o="$ov" -v b="$bound" \
        'BEGIN { exit !(e + 0 == e + 0 && e >= 0 && e <= 1 && c + 0 > 0 && o + 0 > 0 && o <= b) }'
}
collide stiff 0 2e7 8.7 1
collide damped 0 2e5 0.94 1
collide Nc1000-slow 1000 2e5 8.7 1
collide Nc1000-fast 1000 2e5 8.7 30
collide stiff-damped-Nc1000 1000 2e7 0.94 3
# the damped restitution against exp(-pi/sqrt(8 Q^2 - 1)) = 0.27936 (ACCEPTANCE A5, 3% at t_c/50)
e=$(key "$TMP/c-damped" restitution)
check "collision damped: restitution $e within 3% of 0.27936" \
    awk -v e="$e" 'BEGIN { x = e / 0.27936 - 1; exit !(x < 0.03 && x > -0.03) }'
check "collision stiff-damped-Nc1000 (v = 3): stuck" test "$(key "$TMP/c-stiff-damped-Nc1000" stuck)" = 1

# expect NAME RC PATTERN ARGS...: the run ends with status RC, its last stderr line matching PATTERN, and
# writes no summary.yaml.
expect() {
    local name=$1 want=$2 pat=$3; shift 3
    local dir=$TMP/x-$name rc msg
    "$DEM" "$@" --out "$dir" >"$dir.out" 2>"$dir.err"
    rc=$?
    msg=$(tail -1 "$dir.err")
    check "$name: exit $rc (want $want), message '$msg' matches /$pat/, no summary" \
        eval '[ $rc -eq $want ] && echo "$msg" | grep -Eq -- "$pat" && [ ! -f "$dir/summary.yaml" ]'
}
expect poly0.6 2 "polydispersity.*0\.5" incline --Lx 5 --Ly 5 --H 5 --polydispersity 0.6
expect dt-beyond-bound 2 "stability" incline --Lx 5 --Ly 5 --H 5 --kn 2e7 --dt 1e-3
expect collision-v100 3 "overlap" collision --v 100
expect collision-deq-beyond-limit 2 "equilibrium overlap" collision --v 0.5 --Nc 1000 --kn 2e4
expect incline-deq-beyond-limit 2 "equilibrium overlap" incline --Lx 5 --Ly 5 --H 5 --t-collapse 1 --window 1 \
    --Nc 1000 --kn 2e4 --t-max 3
finish
