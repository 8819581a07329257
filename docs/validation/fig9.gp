set terminal pngcairo size 1000,420 font ",10"
set output 'fig9.png'
set grid
set key bottom right
set multiplot layout 1,2
set title "Fig. 9a: bending E_s/E_b against h/d"
set xlabel "h/d"; set ylabel "E_s / E_b"; set yrange [0.8:1.8]
plot 'fig9_bending.dat' w lp pt 7 t 'floe', 1.5 w l dt 2 t 'paper (converged 1.5)', 1.4846 w l dt 3 t 'lattice theory 1.485'
set title "Fig. 9b: compression E_s/E_b against h/d"
plot 'fig9_compression.dat' w lp pt 5 t 'floe', -0.603*exp(-0.129*x)+1.414 w l dt 2 t 'paper eq. 22', 1.4846 w l dt 3 t 'lattice theory 1.485'
unset multiplot
