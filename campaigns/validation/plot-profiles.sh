#!/usr/bin/env bash
# plot-profiles.sh OUT.png TITLE LABEL=RUN_DIR ...: velocity v_x(z) and volume fraction phi(z) profiles of
# finished runs (result.h5 /profiles), z measured from the base surface (summary base_top), side by side.
# Needs h5dump (hdf5-tools) and gnuplot. Units: z in d, v_x in (g d)^1/2.
set -eu
out=$1 title=$2; shift 2
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
col() { h5dump -d "/profiles/$2" -y -w 0 -m %.8g "$1/result.h5" | awk '/DATA \{/{on=1; next} on && /^ *\}/{exit} on' |
    tr ',' '\n' | tr -d ' ' | grep -E '^-?[0-9.]+(e[-+]?[0-9]+)?$|^-?nan$|^-?inf$'; }
plots_v="" plots_p="" k=0
for arg in "$@"; do
    label=${arg%=*} dir=${arg##*=}; k=$((k + 1))
    zb=$(awk -F': ' '$1 == "base_top" { print $2 }' "$dir/summary.yaml")
    paste <(col "$dir" z) <(col "$dir" v_x) <(col "$dir" phi) | awk -v zb="$zb" '{ printf "%.6g %s %s\n", $1 - zb, $2, $3 }' \
        >"$tmp/$k.dat"
    plots_v="$plots_v${plots_v:+, }'$tmp/$k.dat' using 2:1 with lines lw 2 title '$label'"
    plots_p="$plots_p${plots_p:+, }'$tmp/$k.dat' using 3:1 with lines lw 2 title '$label'"
done
gnuplot <<G
set terminal pngcairo size 1100,520 font ',11'
set output '$out'
set multiplot layout 1,2 title '$title'
set ylabel 'z - base top (d)'
set yrange [0:*]
set key bottom right
set xlabel 'v_x ((g d)^{1/2})'
plot $plots_v
set xlabel 'volume fraction {/Symbol f}'
set xrange [0.3:0.7]
set key bottom left
plot $plots_p
unset multiplot
G
