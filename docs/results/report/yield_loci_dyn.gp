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
3.727488685 2.07115486
3.397501434 1.917569905
3.047385939 1.773836505
2.01987517 1.289381433
12.23954931 6.048311382
9.181104446 4.610574972
7.5001826 3.993465446
EOD
$d2 << EOD
3.201474155 1.703011445
3.3111605 1.74156328
3.805237374 2.03743783
1.972982462 1.174792397
11.83733239 5.728643393
9.430809732 4.728612196
6.359401547 3.623002281
EOD
$d4 << EOD
4.96898626 2.69752995
4.876493686 2.797900036
4.586835091 2.545803826
12.62614632 6.185041929
10.1169449 5.211979693
9.092346092 4.761400329
EOD
$d6 << EOD
4.614963131 2.551944572
3.565803891 2.234085814
15.39615617 7.512861209
12.66155247 6.464280907
9.988596048 5.319639646
EOD
$d8 << EOD
3.791327288 2.200985421
4.372573859 2.325928223
EOD
$d10 << EOD
5.601365432 3.105568219
3.685474462 2.346243308
1.005218999 0.7229687718
7.781457835 4.322079
3.883596392 2.076591444
7.263976696 3.967831294
5.75828857 2.905130694
EOD
plot $d0 using 1:2 with points pt 1 ps 1.2 title "hooke_jkr Nc=138 kn=2e+06 Q=0.94: 0.349 + 0.468 sigma" noenhanced, \
     [x=0:12.85152677] 0.34905226 + 0.46848655*x with lines dt 2 lw 2 title "" noenhanced, \
     $d2 using 1:2 with points pt 2 ps 1.2 title "hooke_jkr Nc=200 kn=2e+06 Q=8.7: 0.268 + 0.472 sigma" noenhanced, \
     [x=0:12.42919901] 0.26829485 + 0.47243877*x with lines dt 2 lw 2 title "" noenhanced, \
     $d4 using 1:2 with points pt 3 ps 1.2 title "hooke_jkr Nc=100 kn=200000 Q=8.7: 0.495 + 0.459 sigma" noenhanced, \
     [x=0:13.25745364] 0.49529472 + 0.45880524*x with lines dt 2 lw 2 title "" noenhanced, \
     $d6 using 1:2 with points pt 4 ps 1.2 title "hooke_jkr Nc=200 kn=2e+06 Q=2.5: 0.562 + 0.460 sigma" noenhanced, \
     [x=0:16.16596398] 0.56240341 + 0.46013719*x with lines dt 2 lw 2 title "" noenhanced, \
     $d8 using 1:2 with points pt 5 ps 1.2 title "hooke_jkr Nc=215.4 kn=2e+06 Q=8.7: 1.39 + 0.215 sigma" noenhanced, \
     [x=0:4.591202552] 1.3860145 + 0.21495663*x with lines dt 2 lw 2 title "" noenhanced, \
     $d10 using 1:2 with points pt 6 ps 1.2 title "left out (see locus_points.reason)" noenhanced
