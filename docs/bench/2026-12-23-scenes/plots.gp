set datafile separator ','
set grid
row(s, m, v) = (strcol(1) eq s && strcol(2) eq m) ? v : NaN
budget_row(s, v) = (strcol(1) eq s && strcol(2) eq 'twolevel' && strstrt(strcol(3), ' ') == 0) ? v : NaN
set terminal pngcairo size 880,420 noenhanced font ',10'
set output 'pareto.png'
set multiplot layout 1,2 title 'Frame time against error (exact reference), 1024x1024: every configuration and the Pareto front (none both faster and less wrong)'
exact = 0.001
err(e) = e > 0 ? e : exact
set logscale xy
set xlabel 'frame ms (median)'
set ylabel 'mismatched pixels (% of traced)'
set yrange [exact / 2:*]
set format y '%g'
set ytics add ('exact' exact)
set key top right font ',9' samplen 2
set title 'city_block'
plot 'results.csv' skip 1 using 7:(row('city_block', 'twolevel', err($14))) with points pt 7 ps 1.1 lc rgb '#8b1fa9' title 'twolevel', \
  'results.csv' skip 1 using 7:(row('city_block', 'uniform', err($14))) with points pt 5 ps 0.9 lc rgb '#1b9e77' title 'uniform', \
  'results.csv' skip 1 using 7:(row('city_block', 'brute', err($14))) with points pt 9 ps 1.2 lc rgb '#d62728' title 'brute', \
  'results.csv' skip 1 using 7:(row('city_block', 'shadowmap', err($14))) with points pt 13 ps 1.0 lc rgb '#e69f00' title 'shadowmap', \
  'pareto_front.csv' skip 1 using 4:(strcol(1) eq 'city_block' ? err($5) : NaN) with steps lw 1.5 lc rgb 'black' title 'Pareto front', \
  '' skip 1 using 4:(strcol(1) eq 'city_block' ? err($5) : NaN):(sprintf('%s %s', strcol(2), strcol(3))) with labels left offset char 0.6,0.6 font ',7' notitle
unset key
set title 'room'
plot 'results.csv' skip 1 using 7:(row('room', 'twolevel', err($14))) with points pt 7 ps 1.1 lc rgb '#8b1fa9' title 'twolevel', \
  'results.csv' skip 1 using 7:(row('room', 'uniform', err($14))) with points pt 5 ps 0.9 lc rgb '#1b9e77' title 'uniform', \
  'results.csv' skip 1 using 7:(row('room', 'brute', err($14))) with points pt 9 ps 1.2 lc rgb '#d62728' title 'brute', \
  'results.csv' skip 1 using 7:(row('room', 'shadowmap', err($14))) with points pt 13 ps 1.0 lc rgb '#e69f00' title 'shadowmap', \
  'pareto_front.csv' skip 1 using 4:(strcol(1) eq 'room' ? err($5) : NaN) with steps lw 1.5 lc rgb 'black' title 'Pareto front', \
  '' skip 1 using 4:(strcol(1) eq 'room' ? err($5) : NaN):(sprintf('%s %s', strcol(2), strcol(3))) with labels left offset char 0.6,0.6 font ',7' notitle
unset multiplot
unset logscale
set yrange [*:*]
set format y
set ytics autofreq
unset title
set terminal pngcairo size 900,760 noenhanced font ',10'
set output 'budget.png'
scenes = 'city_block room'
set multiplot layout 2,1 title 'twolevel: frame time and GPU memory against the triangle budget'
set logscale x 2
set xrange [3:180]
set xtics (4, 8, 16, 32, 64, 128)
set key outside right font ',9'
unset logscale y
set ylabel 'frame ms (median)'
unset xlabel
plot for [i=1:words(scenes)] 'results.csv' skip 1 using 3:(budget_row(word(scenes, i), $7)) with linespoints pt 7 lc i title word(scenes, i)
set logscale y
set offsets 0, 0, graph 0.04, graph 0.04
set ylabel 'GPU memory (MB)'
set xlabel 'budget (most triangles per voxel)'
plot for [i=1:words(scenes)] 'results.csv' skip 1 using 3:(budget_row(word(scenes, i), $6 / 1e6)) with linespoints pt 5 dt 2 lc i title word(scenes, i)
unset multiplot
unset logscale
unset offsets
unset xrange
set xtics autofreq
set terminal pngcairo size 800,600 noenhanced font ',10'
set output 'scaling.png'
set title sprintf('Grid build time against triangles: log-log slope %.3f', 0.8883031233582009)
set xlabel 'triangles'
set ylabel 'build seconds (median)'
set logscale xy
set key inside top left
fit_line(x) = exp(-13.311261791987551) * x**0.8883031233582009
plot 'scaling.csv' skip 1 using 1:2 with points pt 7 ps 1.2 lc rgb '#8b1fa9' title 'grid build (budget 32)', \
  fit_line(x) with lines lc rgb 'black' dt 2 title sprintf('least-squares fit, slope %.3f', 0.8883031233582009)
