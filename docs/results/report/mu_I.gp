# written by sweep (orchestrator/plot.c); `gnuplot THIS_FILE` redraws the PNG beside it
if (strstrt(GPVAL_TERMINALS, "pngcairo") > 0) {
  set terminal pngcairo size 1000,700 enhanced font "Sans,11"
} else {
  set terminal png size 1000,700 enhanced
}
set output "mu_I.png"
set title "{/Symbol m}(I) by C^{eff} bin (hooke\\_jkr)"
set xlabel "I"
set ylabel "{/Symbol m}"
set grid
set key outside right top spacing 1.1 font ",9"
$d0 << EOD
0.2950285232 0.5532660774 0.001034671318
0.3018806045 0.5538775848 0.002916944545
0.3125856921 0.5489995105 0.001366354766
0.4196637924 0.5557975528 0
0.4272878966 0.5529169576 0.003947695958
0.4323375176 0.5640408572 0
EOD
$d1 << EOD
0.2870813972 0.5616037424 0.001889382598
0.2923363669 0.5551860257 0.001276980222
EOD
$d2 << EOD
0.2778255759 0.5530795096 0
0.2855668073 0.5440688191 0.003983305653
EOD
$d3 << EOD
0.2637045369 0.564979516 0
0.2796350221 0.5476613291 0
EOD
$d4 << EOD
0.2358173256 0.5573205007 0
EOD
$d5 << EOD
0.1188337483 0.5532667171 0
0.1413582763 0.5562399631 0
EOD
$d6 << EOD
0.06871031716 0.5641837905 0
0.09304009923 0.556080948 0
EOD
$d7 << EOD
0.0535690109 0.5626768355 0
EOD
plot $d0 using 1:2:3 with yerrorlines pt 1 title "C_eff in [0, 0.02)" noenhanced, \
     $d1 using 1:2:3 with yerrorlines pt 2 title "C_eff in [0.02, 0.04)" noenhanced, \
     $d2 using 1:2:3 with yerrorlines pt 3 title "C_eff in [0.04, 0.06)" noenhanced, \
     $d3 using 1:2:3 with yerrorlines pt 4 title "C_eff in [0.06, 0.08)" noenhanced, \
     $d4 using 1:2:3 with yerrorlines pt 5 title "C_eff in [0.08, 0.1)" noenhanced, \
     $d5 using 1:2:3 with yerrorlines pt 6 title "C_eff in [0.12, 0.14)" noenhanced, \
     $d6 using 1:2:3 with yerrorlines pt 7 title "C_eff in [0.14, 0.16)" noenhanced, \
     $d7 using 1:2:3 with yerrorlines pt 8 title "C_eff in [0.16, 0.18)" noenhanced
