# written by sweep (orchestrator/plot.c); `gnuplot THIS_FILE` redraws the PNG beside it
if (strstrt(GPVAL_TERMINALS, "pngcairo") > 0) {
  set terminal pngcairo size 1000,700 enhanced font "Sans,11"
} else {
  set terminal png size 1000,700 enhanced
}
set output "tau_c_dyn_vs_Nc_eff.png"
set title "dynamic cohesive stress"
set xlabel "N_c^{eff} / (m g)"
set ylabel "{/Symbol t}_c^{dyn} d^2/(m g)"
set grid
set key inside left top spacing 1.1 font ",9"
set xrange [0:]
set yrange [0:]
$d1 << EOD
1.301982626 0.495294722 0.1076116097
1.164184113 0.3490522559 0.04749125028
1.590541458 0.5624034076 0.1529409919
1.164528663 0.2682948462 0.1300439087
1.301588604 1.386014502 0
EOD
plot $d1 using 1:2:3 with yerrorlines pt 1 title "hooke_jkr" noenhanced, \
     0.31269807*x with lines dt 2 lw 2 title "hooke_jkr fit: 0.3127 x" noenhanced, \
     1.31*x with lines dt 2 lw 2 title "paper Eq. 3: 1.31 N_c^eff" noenhanced
