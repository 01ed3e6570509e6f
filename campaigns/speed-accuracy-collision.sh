#!/usr/bin/env bash
# speed-accuracy-collision.sh: dt study of the binary collision (issue 8, speed against error).
#
# For dt = t_c/n, n in DTF (default 10 20 50 100 200), and Q in QS (default 0.94 2.5 8.7), over SEEDS
# contact phases (--seed 1..SEEDS of `dem collision`: the initial gap puts the contact onset at a random
# point of the step grid), it measures with `dem collision` (k_n = 2e5, head-on, two d = 1 grains):
#   - restitution e at N_c = 0, v = 0.5, against e = exp(-pi/sqrt(8 Q^2 - 1)) (ACCEPTANCE A5);
#   - the sticking threshold at N_c = 100 by bisection on v, as G = E_c/(N_c delta_eq) with
#     E_c = 1/2 m_eff v_c^2, m_eff = 1/2, delta_eq = 4 N_c/k_n, against the G(Q) table of ACCEPTANCE A8
#     (99.205, 5.2243, 0.70884 at Q = 0.94, 2.5, 8.7; REFERENCE 4.2). "Stuck" is the scene's flag with
#     t-max = 401 t_c (400 t_c of contact after an approach of at most 2 dt), t_c = pi/sqrt(2 k_n - g^2/4),
#     g = sqrt(k_n)/Q. Bisection from [0.6, 1.6] v_ref (widened if that does not bracket) down to
#     2e-5 v_ref, v_ref = 4 N_c sqrt(G/k_n);
#   - the cost: steps per collision (the scene's `steps` of the cohesionless run, approach included).
# Mean and worst (largest |error|) relative error over the phases are tabulated; a run that exits
# non-zero is counted as "bad" and reported with its message.
#
# Usage: campaigns/speed-accuracy-collision.sh [--dem PATH] [--work DIR] [--seeds N] [--png FILE]
#            [--dtf "10 20 ..."] [--Q "0.94 ..."] [--plot-only]
# (--plot-only: redraw the table and the plot from an existing WORK/collision.dat, run nothing.)
# Writes WORK/collision.dat (one line per (Q, n)), WORK/table.md (markdown table, also printed) and the
# PNG plot (gnuplot) of |mean error| against n. Sequential: one dem process at a time (nice).
# Cost: about 2,700 short dem runs, 3-5 minutes on one core.
set -u
ROOT=$(cd "$(dirname "$0")/.." && pwd)
DEM=$ROOT/build/dem
WORK=/tmp/speed-accuracy-collision
SEEDS=10
PNG=$ROOT/docs/speed-accuracy-collision.png
DTF="10 20 50 100 200"
QS="0.94 2.5 8.7"
PLOT_ONLY=0
while [ $# -gt 0 ]; do
    case $1 in
    --dem) DEM=$2; shift 2 ;;
    --work) WORK=$2; shift 2 ;;
    --seeds) SEEDS=$2; shift 2 ;;
    --png) PNG=$2; shift 2 ;;
    --dtf) DTF=$2; shift 2 ;;
    --Q) QS=$2; shift 2 ;;
    --plot-only) PLOT_ONLY=1; shift ;;
    *) echo "speed-accuracy-collision.sh: unknown argument '$1'" >&2; exit 2 ;;
    esac
done
[ -x "$DEM" ] || { echo "speed-accuracy-collision.sh: no dem executable at $DEM (build first)" >&2; exit 2; }
mkdir -p "$WORK" || exit 1
RUN=$WORK/run
KN=200000
NC=100

# G(Q) of ACCEPTANCE A8 (exact ODE, REFERENCE 4.2).
gref() {
    case $1 in
    0.94) echo 99.205 ;; 2.5) echo 5.2243 ;; 8.7 | 8.70) echo 0.70884 ;;
    *) echo "speed-accuracy-collision.sh: no G(Q) reference for Q = $1" >&2; exit 2 ;;
    esac
}
calc() { awk "BEGIN { printf \"%.12g\", $1 }"; }
key() { awk -v k="$1" -F': ' '$1 == k { print $2 }' "$RUN/summary.yaml"; }

# collide NC V Q N SEED TMAX: one dem collision into $RUN; sets RC and, on success, reads the summary.
collide() {
    rm -rf "$RUN"
    local tm=()
    [ -n "$6" ] && tm=(--t-max "$6")
    nice "$DEM" collision --out "$RUN" --kn $KN --Nc "$1" --v "$2" --Q "$3" --dt-factor "$4" --seed "$5" "${tm[@]}" \
        >/dev/null 2>"$WORK/err"
    RC=$?
    if [ $RC -ne 0 ]; then echo "  dem exit $RC (Nc=$1 v=$2 Q=$3 n=$4 seed=$5): $(tail -1 "$WORK/err")" >&2; fi
}

# threshold Q N SEED: bisection; prints v_c or "nan".
threshold() {
    local Q=$1 n=$2 seed=$3 G vref lo hi tc tmax mid k
    G=$(gref "$Q")
    vref=$(calc "4 * $NC * sqrt($G / $KN)")
    tc=$(calc "3.14159265358979 / sqrt(2 * $KN - 0.25 * $KN / ($Q * $Q))")
    tmax=$(calc "401 * $tc")
    lo=$(calc "0.6 * $vref"); hi=$(calc "1.6 * $vref")
    for k in 1 2 3; do # the low end must stick, the high end rebound; widen if not
        collide $NC "$lo" "$Q" "$n" "$seed" "$tmax"; [ $RC -eq 0 ] || { echo nan; return; }
        [ "$(key stuck)" = 1 ] && break
        lo=$(calc "0.5 * $lo")
    done
    [ "$(key stuck)" = 1 ] || { echo nan; return; }
    for k in 1 2 3; do
        collide $NC "$hi" "$Q" "$n" "$seed" "$tmax"; [ $RC -eq 0 ] || { echo nan; return; }
        [ "$(key stuck)" = 0 ] && break
        hi=$(calc "2 * $hi")
    done
    [ "$(key stuck)" = 0 ] || { echo nan; return; }
    while awk "BEGIN { exit !($hi - $lo > 2e-5 * $vref) }"; do
        mid=$(calc "0.5 * ($lo + $hi)")
        collide $NC "$mid" "$Q" "$n" "$seed" "$tmax"; [ $RC -eq 0 ] || { echo nan; return; }
        if [ "$(key stuck)" = 1 ]; then lo=$mid; else hi=$mid; fi
    done
    calc "0.5 * ($lo + $hi)"
}

DAT=$WORK/collision.dat
[ $PLOT_ONLY = 1 ] && { [ -f "$DAT" ] || { echo "speed-accuracy-collision.sh: no $DAT" >&2; exit 2; }; }
[ $PLOT_ONLY = 1 ] || {
echo "# Q n e_ref e_mean_err e_worst_err G_ref G_mean_err G_worst_err steps_per_collision contact_steps bad" >"$DAT"
for Q in $QS; do
    eref=$(calc "exp(-3.14159265358979 / sqrt(8 * $Q * $Q - 1))")
    G=$(gref "$Q")
    for n in $DTF; do
        es=""; gs=""; steps=""; csteps=""; bad=0
        for seed in $(seq 1 "$SEEDS"); do
            collide 0 0.5 "$Q" "$n" "$seed" ""
            if [ $RC -eq 0 ]; then
                es="$es $(key restitution)"; steps="$steps $(key steps)"
                csteps="$csteps $(calc "$(key contact_time) / $(key dt)")"
            else bad=$((bad + 1)); fi
            vc=$(threshold "$Q" "$n" "$seed")
            if [ "$vc" = nan ]; then bad=$((bad + 1)); else gs="$gs $(calc "0.25 * $vc * $vc / ($NC * 4 * $NC / $KN)")"; fi
        done
        line=$(awk -v Q="$Q" -v n="$n" -v er="$eref" -v gr="$G" -v es="$es" -v gs="$gs" -v st="$steps" \
            -v cs="$csteps" -v bad=$bad 'function stat(list, ref,   a, k, i, s, w, x) {
                k = split(list, a, " "); s = 0; w = 0
                for (i = 1; i <= k; i++) { x = a[i] / ref - 1; s += x; if (x * x > w * w) w = x }
                return (k ? sprintf("%.4e %.4e", s / k, w) : "nan nan") }
            function mean(list,   a, k, i, s) { k = split(list, a, " "); s = 0
                for (i = 1; i <= k; i++) s += a[i]; return k ? s / k : "nan" }
            BEGIN { printf "%s %s %.5f %s %.5f %s %.1f %.1f %d\n", Q, n, er, stat(es, er), gr, stat(gs, gr),
                    mean(st), mean(cs), bad }')
        echo "$line" >>"$DAT"
        echo "$line" >&2
    done
done
}

TABLE=$WORK/table.md
{
    echo "| Q | dt | steps per collision (contact steps) | e exact | e: mean err | e: worst phase | G exact | G: mean err | G: worst phase | bad runs |"
    echo "| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |"
    awk '!/^#/ { printf "| %s | t_c/%s | %.1f (%.1f) | %s | %+.2e | %+.2e | %s | %+.2e | %+.2e | %d |\n",
        $1, $2, $9, $10, $3, $4, $5, $6, $7, $8, $11 }' "$DAT"
} >"$TABLE"
cat "$TABLE"

if command -v gnuplot >/dev/null; then
    gnuplot <<EOF
set terminal pngcairo size 1100,480 font ",10"
set output "$PNG"
set multiplot layout 1,2 title "binary collision, k_n = 2e5, head-on, $SEEDS contact phases (dem collision)"
set logscale xy
set xrange [8:250]
set xlabel "dt-factor n (dt = t_c/n)"
set grid
set key bottom left font ",9"
set format y "10^{%L}"
set title "restitution e (N_c = 0): |error| vs exp(-pi/sqrt(8Q^2-1))"
set ylabel "relative error"
nq = words("$QS")
plot for [i=1:nq] "< awk '\$1 == \"".word("$QS", i)."\"' $DAT" u 2:(abs(\$4)) w lp lc i pt 7 t "mean, Q = ".word("$QS", i), \
     for [i=1:nq] "< awk '\$1 == \"".word("$QS", i)."\"' $DAT" u 2:(abs(\$5)) w lp lc i dt 2 pt 6 t "worst phase, Q = ".word("$QS", i)
set title "sticking threshold G = E_c/(N_c δ_{eq}) (N_c = 100): |error| vs ACCEPTANCE A8"
plot for [i=1:nq] "< awk '\$1 == \"".word("$QS", i)."\"' $DAT" u 2:(abs(\$7)) w lp lc i pt 7 t "mean, Q = ".word("$QS", i), \
     for [i=1:nq] "< awk '\$1 == \"".word("$QS", i)."\"' $DAT" u 2:(abs(\$8)) w lp lc i dt 2 pt 6 t "worst phase, Q = ".word("$QS", i)
unset multiplot
EOF
    echo "plot: $PNG" >&2
fi
