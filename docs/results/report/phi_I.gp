# written by sweep (orchestrator/plot.c); `gnuplot THIS_FILE` redraws the PNG beside it
if (strstrt(GPVAL_TERMINALS, "pngcairo") > 0) {
  set terminal pngcairo size 1000,700 enhanced font "Sans,11"
} else {
  set terminal png size 1000,700 enhanced
}
set output "phi_I.png"
set title "{/Symbol f}(I) by C^{eff} bin (hooke\\_jkr)"
set xlabel "I"
set ylabel "{/Symbol f}"
set grid
set key outside right top spacing 1.1 font ",9"
$d0 << EOD
0.2950285232 0.5280915161 0.001115911381
0.3018806045 0.5295686746 0.0003931465485
0.3125856921 0.5267178346 5.212019728e-05
0.4196637924 0.5184349371 0
0.4272878966 0.5175692871 0.0005079806453
0.4323375176 0.5169469504 0
EOD
$d1 << EOD
0.2870813972 0.5288311977 0.0007612173295
0.2923363669 0.5261668403 0.0006764102505
EOD
$d2 << EOD
0.2778255759 0.5180187087 0
0.2855668073 0.5177189859 0.001217279132
EOD
$d3 << EOD
0.2637045369 0.5133596091 0
0.2796350221 0.5152710973 0
EOD
$d4 << EOD
0.2358173256 0.5151831911 0
EOD
$d5 << EOD
0.1188337483 0.5033178243 0
0.1413582763 0.5048793362 0
EOD
$d6 << EOD
0.06871031716 0.5088587519 0
0.09304009923 0.5059757537 0
EOD
$d7 << EOD
0.0535690109 0.5018432389 0
EOD
plot $d0 using 1:2:3 with yerrorlines pt 1 title "C_eff in [0, 0.02)" noenhanced, \
     $d1 using 1:2:3 with yerrorlines pt 2 title "C_eff in [0.02, 0.04)" noenhanced, \
     $d2 using 1:2:3 with yerrorlines pt 3 title "C_eff in [0.04, 0.06)" noenhanced, \
     $d3 using 1:2:3 with yerrorlines pt 4 title "C_eff in [0.06, 0.08)" noenhanced, \
     $d4 using 1:2:3 with yerrorlines pt 5 title "C_eff in [0.08, 0.1)" noenhanced, \
     $d5 using 1:2:3 with yerrorlines pt 6 title "C_eff in [0.12, 0.14)" noenhanced, \
     $d6 using 1:2:3 with yerrorlines pt 7 title "C_eff in [0.14, 0.16)" noenhanced, \
     $d7 using 1:2:3 with yerrorlines pt 8 title "C_eff in [0.16, 0.18)" noenhanced
