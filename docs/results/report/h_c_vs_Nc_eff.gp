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
1.301982626 14.89037485
1.164184113 14.27421174
1.590541458 18.0862999
1.164528663 13.33304246
EOD
$d2 << EOD
0.460320372 0
1.301982626 12.18292105
1.164184113 10.67653476
1.590541458 15.19136393
1.164528663 10.85045111
EOD
$d4 << EOD
1.164528663 4.589595975
1.301982626 11.24912804
1.164184113 8.83822171
1.590541458 11.93526343
1.164528663 7.674187388
EOD
$d6 << EOD
0.04117230573 0
0.1627478283 0
0.460320372 0
1.301982626 6.296655786
1.164528663 3.733605626
1.301982626 5.798644377
1.164184113 4.612494787
1.164184113 4.39500562
1.164528663 3.800523358
1.301588604 4.89633272
1.301588604 5.224726485
0.6287167148 0
0.1988176822 0
0.1455660829 0
0.5623413252 0
0.4117230573 0
1.000571504 3.656555403
1.000097675 2.217068312
0.9993570208 3.213433358
1.000205143 1.970280713
1.165812641 5.558291831
1.164278878 4.686006402
1.301170007 5.868881305
1.301838386 4.5326834
0.3682562976 0
1.227780579 8.775648933
0.8997554062 6.861860229
1.100735841 9.072647013
EOD
$d8 << EOD
0.460320372 0
1.301982626 6.034951706
1.164184113 3.857034945
1.590541458 5.596835471
1.164528663 2.523438452
EOD
$d10 << EOD
1.164184113 2.628947014
1.590541458 4.453324495
EOD
$d11 << EOD
0.6 0
0.6 18.0862999
EOD
plot $d0 using 1:2 with points pt 1 ps 1.2 title "theta = 26 deg" noenhanced, \
     [x=1.164184113:1.590541458] 12.0323*x**(0.866221) with lines dt 2 lw 2 title "26 deg plug flow: 12 Nc_eff^0.866 (R2 0.948)" noenhanced, \
     $d2 using 1:2 with points pt 2 ps 1.2 title "theta = 27 deg" noenhanced, \
     [x=1.164184113:1.590541458] 9.09849*x**(1.1049) with lines dt 2 lw 2 title "27 deg plug flow: 9.1 Nc_eff^1.105 (R2 0.998)" noenhanced, \
     $d4 using 1:2 with points pt 3 ps 1.2 title "theta = 28 deg" noenhanced, \
     [x=1.164184113:1.590541458] 5.32342*x**(1.92463) with lines dt 2 lw 2 title "28 deg plug flow: 5.32 Nc_eff^1.925 (R2 0.468)" noenhanced, \
     $d6 using 1:2 with points pt 4 ps 1.2 title "theta = 29 deg" noenhanced, \
     [x=0.8997554062:1.301982626] 3.82851*x**(1.40288) with lines dt 2 lw 2 title "29 deg plug flow: 3.83 Nc_eff^1.403 (R2 0.166)" noenhanced, \
     $d8 using 1:2 with points pt 5 ps 1.2 title "theta = 30 deg" noenhanced, \
     [x=1.164184113:1.590541458] 2.59889*x**(1.91315) with lines dt 2 lw 2 title "30 deg plug flow: 2.6 Nc_eff^1.913 (R2 0.495)" noenhanced, \
     $d10 using 1:2 with points pt 6 ps 1.2 title "theta = 32 deg" noenhanced, \
     $d11 using 1:2 with lines lw 2 title "paper: plug onset Nc_eff = 0.6 (29 deg)" noenhanced
