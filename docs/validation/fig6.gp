set terminal pngcairo size 1000,420 font ",10"
set output 'fig6.png'
set grid
set key bottom right
set multiplot layout 1,2
set title "Fig. 6c: E_s/E_b against E_b (d = 10 mm)"
set xlabel "E_b (GPa)"; set ylabel "E_s / E_b"; set yrange [0:2]
plot 'fig6_bending.dat' w lp pt 7 t 'floe bending', 'fig6_compression.dat' w lp pt 5 t 'floe compression', 1.5 w l dt 2 t 'paper bending (1.5)', 1.258 w l dt 3 t 'paper compression (1.258)'
set title "Fig. 6a-b: strength / sigma_b against E_b"; set ylabel "strength / sigma_b"; set yrange [0:6]
plot 'fig6_bending.dat' u 1:3 w lp pt 7 t 'floe sigma_f', 'fig6_compression.dat' u 1:3 w lp pt 5 t 'floe sigma_c', 1.52 w l dt 2 t 'paper 1.52', 4.04 w l dt 3 t 'paper 4.04'
unset multiplot
