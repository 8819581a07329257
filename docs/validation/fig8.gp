set terminal pngcairo size 1000,420 font ",10"
set output 'fig8.png'
set grid
set key bottom right
set multiplot layout 1,2
set title "Figs. 7-8: flexural strength against sigma_b"
set xlabel "sigma_b (MPa)"; set ylabel "sigma_f (MPa)"; set yrange [0:*]
plot 'fig8_bending.dat' w lp pt 7 t 'floe', 1.52*x w l dt 2 t 'paper: 1.52 sigma_b'
set title "compressive strength against sigma_b"; set ylabel "sigma_c (MPa)"
plot 'fig8_compression.dat' w lp pt 5 t 'floe', 4.04*x w l dt 2 t 'paper: 4.04 sigma_b'
unset multiplot
