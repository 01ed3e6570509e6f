# written by sweep (orchestrator/plot.c); `gnuplot THIS_FILE` redraws the PNG beside it
if (strstrt(GPVAL_TERMINALS, "pngcairo") > 0) {
  set terminal pngcairo size 1000,700 enhanced font "Sans,11"
} else {
  set terminal png size 1000,700 enhanced
}
set output "mu_I_hertz_dmt.png"
set title "{/Symbol m}(I) by C^{eff} bin (hertz\\_dmt)"
set xlabel "I"
set ylabel "{/Symbol m}"
set grid
set key outside right top spacing 1.1 font ",9"
$d0 << EOD
0.2121773806 0.5565048521 0
0.2377650647 0.5547127991 0
EOD
$d1 << EOD
0.08541278731 0.5534326182 0
0.1232228786 0.5575150197 0
0.1365642413 0.5514736628 0
0.1751718207 0.5616449455 0
0.2358756082 0.5638830758 0
EOD
$d2 << EOD
0.02510096634 0.5575687286 0
0.04504743129 0.5533842317 0
0.0752480061 0.5416788087 0.008899199884
0.1640341206 0.5561252628 0
EOD
$d3 << EOD
0.01013978757 0.5551923468 0
0.02637512582 0.5178612155 0
0.03814651022 0.5436320945 0
EOD
$d4 << EOD
0.0164617326 0.5452884077 0
EOD
plot $d0 using 1:2:3 with yerrorlines pt 1 title "C_eff in [0.08, 0.1)" noenhanced, \
     $d1 using 1:2:3 with yerrorlines pt 2 title "C_eff in [0.1, 0.12)" noenhanced, \
     $d2 using 1:2:3 with yerrorlines pt 3 title "C_eff in [0.12, 0.14)" noenhanced, \
     $d3 using 1:2:3 with yerrorlines pt 4 title "C_eff in [0.14, 0.16)" noenhanced, \
     $d4 using 1:2:3 with yerrorlines pt 5 title "C_eff in [0.16, 0.18)" noenhanced
