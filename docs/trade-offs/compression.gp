# compression: |error| against CPU time per knob, log scales (written by trade_study; the data in compression_*.dat)
set terminal pngcairo size 1400,560 font ",10"
set output 'compression.png'
set grid
set logscale xy
set format y '%g'
set format x '%g'
set xlabel "CPU time (s, one thread)"
set yrange [0.0005:*]
set arrow 1 from graph 0, first 1 to graph 1, first 1 nohead dt 2 lc rgb 'red'
set arrow 2 from graph 0, first 5 to graph 1, first 5 nohead dt 2 lc rgb 'orange'
set multiplot layout 1,2 margins 0.05, 0.8, 0.1, 0.92 spacing 0.07
set title "compression: |error of E_s| against CPU time"
set ylabel "|error of E_s| (%)"
unset key
plot 'compression_dt.dat' u 1:2 w lp lc rgb '#1f77b4' pt 7 ps 0.9 t 'dt fraction', 'compression_dt.dat' u 1:2:4 w labels font ',7' offset 0,0.8 notitle, 'compression_speed.dat' u 1:2 w lp lc rgb '#ff7f0e' pt 5 ps 0.9 t 'loading speed (m/s)', 'compression_speed.dat' u 1:2:4 w labels font ',7' offset 0,0.8 notitle, 'compression_size.dat' u 1:2 w lp lc rgb '#2ca02c' pt 9 ps 0.9 t 'd (vs the finest)', 'compression_size.dat' u 1:2:4 w labels font ',7' offset 0,0.8 notitle, 'compression_precision.dat' u 1:2 w lp lc rgb '#d62728' pt 11 ps 0.9 t 'float (vs double, same speed)', 'compression_precision.dat' u 1:2:4 w labels font ',7' offset 0,0.8 notitle, 'compression_integrator.dat' u 1:2 w lp lc rgb '#9467bd' pt 13 ps 0.9 t 'integrator', 'compression_integrator.dat' u 1:2:4 w labels font ',7' offset 0,0.8 notitle, 'compression_damping.dat' u 1:2 w lp lc rgb '#8c564b' pt 15 ps 0.9 t 'local damping', 'compression_damping.dat' u 1:2:4 w labels font ',7' offset 0,0.8 notitle, 'compression_contacts.dat' u 1:2 w lp lc rgb '#e377c2' pt 4 ps 0.9 t 'bonded contacts', 'compression_contacts.dat' u 1:2:4 w labels font ',7' offset 0,0.8 notitle, 'compression_combination.dat' u 1:2 w p pt 3 ps 2.5 lc rgb 'black' t 'recommended (verified)', 'compression_combination.dat' u 1:2:4 w labels font ',8' offset 0,-1.1 notitle, '+' u (57.61):(0.001024) every ::0::0 w p pt 6 ps 2.5 lc rgb 'black' t 'base', '+' u (57.61):(0.001024):("base") every ::0::0 w labels font ',8' offset 0,1.3 notitle, NaN w l dt 2 lc rgb 'red' t '1 %', NaN w l dt 2 lc rgb 'orange' t '5 %'
set title "compression: |error of sigma_c| against CPU time"
set ylabel "|error of sigma_c| (%)"
set key at screen 0.81, screen 0.9 left top Left reverse
plot 'compression_dt.dat' u 1:3 w lp lc rgb '#1f77b4' pt 7 ps 0.9 t 'dt fraction', 'compression_dt.dat' u 1:3:4 w labels font ',7' offset 0,0.8 notitle, 'compression_speed.dat' u 1:3 w lp lc rgb '#ff7f0e' pt 5 ps 0.9 t 'loading speed (m/s)', 'compression_speed.dat' u 1:3:4 w labels font ',7' offset 0,0.8 notitle, 'compression_size.dat' u 1:3 w lp lc rgb '#2ca02c' pt 9 ps 0.9 t 'd (vs the finest)', 'compression_size.dat' u 1:3:4 w labels font ',7' offset 0,0.8 notitle, 'compression_precision.dat' u 1:3 w lp lc rgb '#d62728' pt 11 ps 0.9 t 'float (vs double, same speed)', 'compression_precision.dat' u 1:3:4 w labels font ',7' offset 0,0.8 notitle, 'compression_integrator.dat' u 1:3 w lp lc rgb '#9467bd' pt 13 ps 0.9 t 'integrator', 'compression_integrator.dat' u 1:3:4 w labels font ',7' offset 0,0.8 notitle, 'compression_damping.dat' u 1:3 w lp lc rgb '#8c564b' pt 15 ps 0.9 t 'local damping', 'compression_damping.dat' u 1:3:4 w labels font ',7' offset 0,0.8 notitle, 'compression_contacts.dat' u 1:3 w lp lc rgb '#e377c2' pt 4 ps 0.9 t 'bonded contacts', 'compression_contacts.dat' u 1:3:4 w labels font ',7' offset 0,0.8 notitle, 'compression_combination.dat' u 1:3 w p pt 3 ps 2.5 lc rgb 'black' t 'recommended (verified)', 'compression_combination.dat' u 1:3:4 w labels font ',8' offset 0,-1.1 notitle, '+' u (57.61):(0.001904) every ::0::0 w p pt 6 ps 2.5 lc rgb 'black' t 'base', '+' u (57.61):(0.001904):("base") every ::0::0 w labels font ',8' offset 0,1.3 notitle, NaN w l dt 2 lc rgb 'red' t '1 %', NaN w l dt 2 lc rgb 'orange' t '5 %'
unset multiplot
