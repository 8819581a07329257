# bending: |error| against CPU time per knob, log scales (written by trade_study; the data in bending_*.dat)
set terminal pngcairo size 1400,560 font ",10"
set output 'bending.png'
set grid
set logscale xy
set format y '%g'
set format x '%g'
set xlabel "CPU time (s, one thread)"
set yrange [0.0005:*]
set arrow 1 from graph 0, first 1 to graph 1, first 1 nohead dt 2 lc rgb 'red'
set arrow 2 from graph 0, first 5 to graph 1, first 5 nohead dt 2 lc rgb 'orange'
set multiplot layout 1,2 margins 0.05, 0.8, 0.1, 0.92 spacing 0.07
set title "bending: |error of E_s| against CPU time"
set ylabel "|error of E_s| (%)"
unset key
plot 'bending_dt.dat' u 1:2 w lp lc rgb '#1f77b4' pt 7 ps 0.9 t 'dt fraction', 'bending_dt.dat' u 1:2:4 w labels font ',7' offset 0,0.8 notitle, 'bending_speed.dat' u 1:2 w lp lc rgb '#ff7f0e' pt 5 ps 0.9 t 'loading speed (m/s)', 'bending_speed.dat' u 1:2:4 w labels font ',7' offset 0,0.8 notitle, 'bending_size.dat' u 1:2 w lp lc rgb '#2ca02c' pt 9 ps 0.9 t 'd (vs the finest)', 'bending_size.dat' u 1:2:4 w labels font ',7' offset 0,0.8 notitle, 'bending_precision.dat' u 1:2 w lp lc rgb '#d62728' pt 11 ps 0.9 t 'float (vs double, same speed)', 'bending_precision.dat' u 1:2:4 w labels font ',7' offset 0,0.8 notitle, 'bending_integrator.dat' u 1:2 w lp lc rgb '#9467bd' pt 13 ps 0.9 t 'integrator', 'bending_integrator.dat' u 1:2:4 w labels font ',7' offset 0,0.8 notitle, 'bending_damping.dat' u 1:2 w lp lc rgb '#8c564b' pt 15 ps 0.9 t 'local damping', 'bending_damping.dat' u 1:2:4 w labels font ',7' offset 0,0.8 notitle, 'bending_contacts.dat' u 1:2 w lp lc rgb '#e377c2' pt 4 ps 0.9 t 'bonded contacts', 'bending_contacts.dat' u 1:2:4 w labels font ',7' offset 0,0.8 notitle, 'bending_drive.dat' u 1:2 w lp lc rgb '#17becf' pt 6 ps 0.9 t 'adaptive drive (vs constant, same d)', 'bending_drive.dat' u 1:2:4 w labels font ',7' offset 0,0.8 notitle, 'bending_combination.dat' u 1:2 w p pt 3 ps 2.5 lc rgb 'black' t 'recommended (verified)', 'bending_combination.dat' u 1:2:4 w labels font ',8' offset 0,-1.1 notitle, '+' u (18.52):(0.001) every ::0::0 w p pt 6 ps 2.5 lc rgb 'black' t 'base', '+' u (18.52):(0.001):("base") every ::0::0 w labels font ',8' offset 0,1.3 notitle, NaN w l dt 2 lc rgb 'red' t '1 %', NaN w l dt 2 lc rgb 'orange' t '5 %'
set title "bending: |error of sigma_f| against CPU time"
set ylabel "|error of sigma_f| (%)"
set key at screen 0.81, screen 0.9 left top Left reverse
plot 'bending_dt.dat' u 1:3 w lp lc rgb '#1f77b4' pt 7 ps 0.9 t 'dt fraction', 'bending_dt.dat' u 1:3:4 w labels font ',7' offset 0,0.8 notitle, 'bending_speed.dat' u 1:3 w lp lc rgb '#ff7f0e' pt 5 ps 0.9 t 'loading speed (m/s)', 'bending_speed.dat' u 1:3:4 w labels font ',7' offset 0,0.8 notitle, 'bending_size.dat' u 1:3 w lp lc rgb '#2ca02c' pt 9 ps 0.9 t 'd (vs the finest)', 'bending_size.dat' u 1:3:4 w labels font ',7' offset 0,0.8 notitle, 'bending_precision.dat' u 1:3 w lp lc rgb '#d62728' pt 11 ps 0.9 t 'float (vs double, same speed)', 'bending_precision.dat' u 1:3:4 w labels font ',7' offset 0,0.8 notitle, 'bending_integrator.dat' u 1:3 w lp lc rgb '#9467bd' pt 13 ps 0.9 t 'integrator', 'bending_integrator.dat' u 1:3:4 w labels font ',7' offset 0,0.8 notitle, 'bending_damping.dat' u 1:3 w lp lc rgb '#8c564b' pt 15 ps 0.9 t 'local damping', 'bending_damping.dat' u 1:3:4 w labels font ',7' offset 0,0.8 notitle, 'bending_contacts.dat' u 1:3 w lp lc rgb '#e377c2' pt 4 ps 0.9 t 'bonded contacts', 'bending_contacts.dat' u 1:3:4 w labels font ',7' offset 0,0.8 notitle, 'bending_drive.dat' u 1:3 w lp lc rgb '#17becf' pt 6 ps 0.9 t 'adaptive drive (vs constant, same d)', 'bending_drive.dat' u 1:3:4 w labels font ',7' offset 0,0.8 notitle, 'bending_combination.dat' u 1:3 w p pt 3 ps 2.5 lc rgb 'black' t 'recommended (verified)', 'bending_combination.dat' u 1:3:4 w labels font ',8' offset 0,-1.1 notitle, '+' u (18.52):(0.001) every ::0::0 w p pt 6 ps 2.5 lc rgb 'black' t 'base', '+' u (18.52):(0.001):("base") every ::0::0 w labels font ',8' offset 0,1.3 notitle, NaN w l dt 2 lc rgb 'red' t '1 %', NaN w l dt 2 lc rgb 'orange' t '5 %'
unset multiplot
