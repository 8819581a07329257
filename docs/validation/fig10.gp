set terminal pngcairo size 1000,420 font ",10"
set output 'fig10.png'
set grid
set key bottom right
set multiplot layout 1,2
set title "Fig. 10a: sigma_f/sigma_b against h/d"
set xlabel "h/d"; set ylabel "sigma_f / sigma_b"; set yrange [1:2]
plot 'fig9_bending.dat' u 1:3 w lp pt 7 t 'floe', 1.55 w l dt 2 t 'paper (1.55)'
set title "Fig. 10b: sigma_c/sigma_b against h/d"; set ylabel "sigma_c / sigma_b"; set yrange [2:6]
plot 'fig9_compression.dat' u 1:3 w lp pt 5 t 'floe', 4.04 w l dt 2 t 'paper (4.04)'
unset multiplot
