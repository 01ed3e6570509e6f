# written by sweep (orchestrator/plot.c); `gnuplot THIS_FILE` redraws the PNG beside it
if (strstrt(GPVAL_TERMINALS, "pngcairo") > 0) {
  set terminal pngcairo size 1000,700 enhanced font "Sans,11"
} else {
  set terminal png size 1000,700 enhanced
}
set output "yield_loci_stat.png"
set title "static yield loci (ramp), pooled per N_c"
set xlabel "{/Symbol s}_{zz}^{yield} d^2/(m g)"
set ylabel "{/Symbol t}_{xz}^{yield} d^2/(m g)"
set grid
set key inside left top spacing 1.1 font ",9"
set xrange [0:]
set yrange [0:]
$d0 << EOD
10.00685013 4.56038434
20.34927035 8.221638897
9.969465906 4.6488383
20.41248304 8.664584986
EOD
$d2 << EOD
15.09037588 16.18244692
4.822255958 9.887089915
15.96173867 15.41407186
EOD
$d4 << EOD
10.10789499 19.41708561
23.04380804 23.86256177
11.95093135 18.40282048
EOD
$d6 << EOD
9.929095291 4.630013173
9.784588836 4.878416036
19.48353363 9.927356228
19.79784209 9.443086275
EOD
plot $d0 using 1:2 with points pt 1 ps 1.2 title "hooke_jkr Nc=0: 0.914 + 0.369 sigma" noenhanced, \
     [x=0:21.43310719] 0.91393755 + 0.36945027*x with lines dt 2 lw 2 title "" noenhanced, \
     $d2 using 1:2 with points pt 2 ps 1.2 title "hooke_jkr Nc=50: 7.31 + 0.545 sigma" noenhanced, \
     [x=0:16.75982561] 7.3088137 + 0.54515709*x with lines dt 2 lw 2 title "" noenhanced, \
     $d4 using 1:2 with points pt 3 ps 1.2 title "hooke_jkr Nc=100: 14.6 + 0.396 sigma" noenhanced, \
     [x=0:24.19599844] 14.614351 + 0.39552936*x with lines dt 2 lw 2 title "" noenhanced, \
     $d6 using 1:2 with points pt 4 ps 1.2 title "left out (thin-pile tail, no start)" noenhanced
