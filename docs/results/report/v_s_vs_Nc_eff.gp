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
1.301982626 4.27943925
1.164184113 3.717226161
1.590541458 2.805334172
1.164528663 5.848872936
EOD
$d2 << EOD
0.460320372 4.655721419
1.301982626 9.172139524
1.164184113 7.275189291
1.590541458 6.511019703
1.164528663 10.4298838
EOD
$d4 << EOD
1.164528663 2.792849196
1.301982626 14.06843393
1.164184113 11.34561345
1.590541458 11.03481356
1.164528663 15.71777109
EOD
$d6 << EOD
0.04117230573 11.01646021
0.1627478283 10.5018797
0.460320372 9.308134775
1.301982626 3.642235083
1.164528663 5.16029733
1.301982626 3.215368493
1.164184113 2.957030622
1.164184113 2.665297702
1.164528663 5.484339628
1.301588604 4.237724347
1.301588604 4.13941253
0.6287167148 7.206243956
0.1988176822 9.49807457
0.1455660829 9.852335811
0.5623413252 7.607869327
0.4117230573 9.25070874
1.000571504 5.527836849
1.000097675 5.88486787
0.9993570208 4.878805073
1.000205143 5.34398902
1.165812641 4.310762602
1.164278878 3.573039316
1.301170007 2.970461924
1.301838386 3.472059504
0.3682562976 9.409767125
1.227780579 4.988123833
0.8997554062 5.277404553
1.100735841 3.486047371
EOD
$d8 << EOD
0.460320372 12.2945569
1.301982626 5.761744763
1.164184113 4.559409623
1.590541458 4.218906357
1.164528663 7.76419264
EOD
$d10 << EOD
1.164184113 8.628535195
1.590541458 9.153452976
EOD
plot $d0 using 1:2 with points pt 1 ps 1.2 title "theta = 26 deg" noenhanced, \
     [x=1.164184113:1.590541458] 6.10466*x**(-1.61934) with lines dt 2 lw 2 title "26 deg plug flow: 6.1 Nc_eff^-1.619 (R2 0.608)" noenhanced, \
     $d2 using 1:2 with points pt 2 ps 1.2 title "theta = 27 deg" noenhanced, \
     [x=1.164184113:1.590541458] 10.3992*x**(-0.918436) with lines dt 2 lw 2 title "27 deg plug flow: 10.4 Nc_eff^-0.918 (R2 0.397)" noenhanced, \
     $d4 using 1:2 with points pt 3 ps 1.2 title "theta = 28 deg" noenhanced, \
     [x=1.164184113:1.590541458] 7.10471*x**(1.22561) with lines dt 2 lw 2 title "28 deg plug flow: 7.1 Nc_eff^1.226 (R2 0.057)" noenhanced, \
     $d6 using 1:2 with points pt 4 ps 1.2 title "theta = 29 deg" noenhanced, \
     [x=0.8997554062:1.301982626] 4.9688*x**(-1.26211) with lines dt 2 lw 2 title "29 deg plug flow: 4.97 Nc_eff^-1.262 (R2 0.343)" noenhanced, \
     $d8 using 1:2 with points pt 5 ps 1.2 title "theta = 30 deg" noenhanced, \
     [x=1.164184113:1.590541458] 7.18083*x**(-1.09283) with lines dt 2 lw 2 title "30 deg plug flow: 7.18 Nc_eff^-1.093 (R2 0.344)" noenhanced, \
     $d10 using 1:2 with points pt 6 ps 1.2 title "theta = 32 deg" noenhanced
