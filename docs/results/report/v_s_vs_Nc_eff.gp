# written by sweep (orchestrator/plot.c); `gnuplot THIS_FILE` redraws the PNG beside it
if (strstrt(GPVAL_TERMINALS, "pngcairo") > 0) {
  set terminal pngcairo size 1000,700 enhanced font "Sans,11"
} else {
  set terminal png size 1000,700 enhanced
}
set output "v_s_vs_Nc_eff.png"
set title "free-surface velocity"
set xlabel "N_c^{eff} / (m g)"
set ylabel "v^s / (g d)^{1/2}"
set grid
set key outside right top spacing 1.1 font ",9"
set logscale x
set logscale y
$d0 << EOD
0.460320372 4.655721419
EOD
$d1 << EOD
0.04117230573 11.01646021
0.1627478283 10.5018797
0.460320372 9.308134775
1.301982626 3.642235083
1.164528663 5.16029733
EOD
$d2 << EOD
0.460320372 12.2945569
1.301982626 5.761744763
EOD
plot $d0 using 1:2 with points pt 1 ps 1.2 title "theta = 27 deg" noenhanced, \
     $d1 using 1:2 with points pt 2 ps 1.2 title "theta = 29 deg" noenhanced, \
     $d2 using 1:2 with points pt 3 ps 1.2 title "theta = 30 deg" noenhanced
