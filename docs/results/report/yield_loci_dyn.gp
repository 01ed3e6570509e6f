# written by sweep (orchestrator/plot.c); `gnuplot THIS_FILE` redraws the PNG beside it
if (strstrt(GPVAL_TERMINALS, "pngcairo") > 0) {
  set terminal pngcairo size 1000,700 enhanced font "Sans,11"
} else {
  set terminal png size 1000,700 enhanced
}
set output "yield_loci_dyn.png"
set title "dynamic yield loci (steady inclines with a plug)"
set xlabel "{/Symbol s}_{zz}^{yield} d^2/(m g)"
set ylabel "{/Symbol t}_{xz}^{yield} d^2/(m g)"
set grid
set key inside left top spacing 1.1 font ",9"
set xrange [0:]
set yrange [0:]
$d0 << EOD
4.96898626 2.69752995
4.876493686 2.797900036
EOD
$d2 << EOD
5.601365432 3.105568219
EOD
plot $d0 using 1:2 with points pt 1 ps 1.2 title "hooke_jkr Nc=100 kn=200000 Q=8.7: 8.09 + -1.085 sigma" noenhanced, \
     [x=0:5.217435573] 8.0897204 + -1.0851691*x with lines dt 2 lw 2 title "" noenhanced, \
     $d2 using 1:2 with points pt 2 ps 1.2 title "left out (see locus_points.reason)" noenhanced
