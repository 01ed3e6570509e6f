# written by sweep (orchestrator/plot.c); `gnuplot THIS_FILE` redraws the PNG beside it
if (strstrt(GPVAL_TERMINALS, "pngcairo") > 0) {
  set terminal pngcairo size 1000,700 enhanced font "Sans,11"
} else {
  set terminal png size 1000,700 enhanced
}
set output "h_c_vs_Nc_eff.png"
set title "plug thickness"
set xlabel "N_c^{eff} / (m g)"
set ylabel "h_c / d"
set grid
set key outside right top spacing 1.1 font ",9"
set logscale x
$d0 << EOD
0.460320372 0
EOD
$d1 << EOD
0.04117230573 0
0.1627478283 0
0.460320372 0
1.301982626 6.296655786
1.164528663 3.733605626
EOD
$d2 << EOD
0.460320372 0
1.301982626 6.034951706
EOD
$d3 << EOD
0.6 0
0.6 6.296655786
EOD
plot $d0 using 1:2 with points pt 1 ps 1.2 title "theta = 27 deg" noenhanced, \
     $d1 using 1:2 with points pt 2 ps 1.2 title "theta = 29 deg" noenhanced, \
     $d2 using 1:2 with points pt 3 ps 1.2 title "theta = 30 deg" noenhanced, \
     $d3 using 1:2 with lines lw 2 title "paper: plug onset Nc_eff = 0.6 (29 deg)" noenhanced
