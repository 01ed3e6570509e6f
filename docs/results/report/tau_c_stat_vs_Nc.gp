# written by sweep (orchestrator/plot.c); `gnuplot THIS_FILE` redraws the PNG beside it
if (strstrt(GPVAL_TERMINALS, "pngcairo") > 0) {
  set terminal pngcairo size 1000,700 enhanced font "Sans,11"
} else {
  set terminal png size 1000,700 enhanced
}
set output "tau_c_stat_vs_Nc.png"
set title "static cohesive stress"
set xlabel "N_c / (m g)"
set ylabel "{/Symbol t}_c^{stat} d^2/(m g)"
set grid
set key inside left top spacing 1.1 font ",9"
set xrange [0:]
set yrange [0:]
$d1 << EOD
0 0.9139375458 0.3334614804
50 7.308813699 1.306209091
100 14.61435062 2.020967662
EOD
plot $d1 using 1:2:3 with yerrorlines pt 1 title "hooke_jkr" noenhanced, \
     0.14615006*x with lines dt 2 lw 2 title "hooke_jkr fit: 0.1462 x" noenhanced, \
     0.07*x with lines dt 2 lw 2 title "paper Eq. 4: 0.07 N_c" noenhanced
