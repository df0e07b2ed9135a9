set datafile separator ','
set grid
set output 'docs/bench/2026-12-18/run8/pareto.png'
set terminal pngcairo size 1320,800 noenhanced font ',10'
set multiplot layout 2,3 title 'Frame time against error (exact reference), 1024x1024: every configuration and the Pareto front (none both faster and less wrong)'
exact = 0.0001
err(e) = e > 0 ? e : exact
set logscale xy
set xlabel 'frame ms (median)'
set ylabel 'mismatched pixels (% of traced)'
set yrange [exact / 2:*]
set format y '%g'
set ytics add ('exact' exact)
set key top right font ',9' samplen 2
set title 'teapot'
plot '< grep "^teapot,twolevel," docs/bench/2026-12-18/run8/results.csv' using 7:(err($14)) with points pt 7 ps 1.1 lc rgb '#8b1fa9' title 'twolevel', \
  '< grep "^teapot,uniform," docs/bench/2026-12-18/run8/results.csv' using 7:(err($14)) with points pt 5 ps 0.9 lc rgb '#1b9e77' title 'uniform', \
  '< grep "^teapot,brute," docs/bench/2026-12-18/run8/results.csv' using 7:(err($14)) with points pt 9 ps 1.2 lc rgb '#d62728' title 'brute', \
  '< grep "^teapot,shadowmap," docs/bench/2026-12-18/run8/results.csv' using 7:(err($14)) with points pt 13 ps 1.0 lc rgb '#e69f00' title 'shadowmap', \
  '< grep "^teapot," docs/bench/2026-12-18/run8/pareto_front.csv' using 4:(err($5)) with steps lw 1.5 lc rgb 'black' title 'Pareto front', \
  '' using 4:(err($5)):(sprintf('%s %s', strcol(2), strcol(3))) with labels left offset char 0.6,0.6 font ',7' notitle
unset key
set title 'five_cubes'
plot '< grep "^five_cubes,twolevel," docs/bench/2026-12-18/run8/results.csv' using 7:(err($14)) with points pt 7 ps 1.1 lc rgb '#8b1fa9' title 'twolevel', \
  '< grep "^five_cubes,uniform," docs/bench/2026-12-18/run8/results.csv' using 7:(err($14)) with points pt 5 ps 0.9 lc rgb '#1b9e77' title 'uniform', \
  '< grep "^five_cubes,brute," docs/bench/2026-12-18/run8/results.csv' using 7:(err($14)) with points pt 9 ps 1.2 lc rgb '#d62728' title 'brute', \
  '< grep "^five_cubes,shadowmap," docs/bench/2026-12-18/run8/results.csv' using 7:(err($14)) with points pt 13 ps 1.0 lc rgb '#e69f00' title 'shadowmap', \
  '< grep "^five_cubes," docs/bench/2026-12-18/run8/pareto_front.csv' using 4:(err($5)) with steps lw 1.5 lc rgb 'black' title 'Pareto front', \
  '' using 4:(err($5)):(sprintf('%s %s', strcol(2), strcol(3))) with labels left offset char 0.6,0.6 font ',7' notitle
set title 'teapot_100k'
plot '< grep "^teapot_100k,twolevel," docs/bench/2026-12-18/run8/results.csv' using 7:(err($14)) with points pt 7 ps 1.1 lc rgb '#8b1fa9' title 'twolevel', \
  '< grep "^teapot_100k,uniform," docs/bench/2026-12-18/run8/results.csv' using 7:(err($14)) with points pt 5 ps 0.9 lc rgb '#1b9e77' title 'uniform', \
  '< grep "^teapot_100k,brute," docs/bench/2026-12-18/run8/results.csv' using 7:(err($14)) with points pt 9 ps 1.2 lc rgb '#d62728' title 'brute', \
  '< grep "^teapot_100k,shadowmap," docs/bench/2026-12-18/run8/results.csv' using 7:(err($14)) with points pt 13 ps 1.0 lc rgb '#e69f00' title 'shadowmap', \
  '< grep "^teapot_100k," docs/bench/2026-12-18/run8/pareto_front.csv' using 4:(err($5)) with steps lw 1.5 lc rgb 'black' title 'Pareto front', \
  '' using 4:(err($5)):(sprintf('%s %s', strcol(2), strcol(3))) with labels left offset char 0.6,0.6 font ',7' notitle
set title 'teapot_1m'
plot '< grep "^teapot_1m,twolevel," docs/bench/2026-12-18/run8/results.csv' using 7:(err($14)) with points pt 7 ps 1.1 lc rgb '#8b1fa9' title 'twolevel', \
  '< grep "^teapot_1m,uniform," docs/bench/2026-12-18/run8/results.csv' using 7:(err($14)) with points pt 5 ps 0.9 lc rgb '#1b9e77' title 'uniform', \
  '< grep "^teapot_1m,brute," docs/bench/2026-12-18/run8/results.csv' using 7:(err($14)) with points pt 9 ps 1.2 lc rgb '#d62728' title 'brute', \
  '< grep "^teapot_1m,shadowmap," docs/bench/2026-12-18/run8/results.csv' using 7:(err($14)) with points pt 13 ps 1.0 lc rgb '#e69f00' title 'shadowmap', \
  '< grep "^teapot_1m," docs/bench/2026-12-18/run8/pareto_front.csv' using 4:(err($5)) with steps lw 1.5 lc rgb 'black' title 'Pareto front', \
  '' using 4:(err($5)):(sprintf('%s %s', strcol(2), strcol(3))) with labels left offset char 0.6,0.6 font ',7' notitle
set title 'stadium'
plot '< grep "^stadium,twolevel," docs/bench/2026-12-18/run8/results.csv' using 7:(err($14)) with points pt 7 ps 1.1 lc rgb '#8b1fa9' title 'twolevel', \
  '< grep "^stadium,uniform," docs/bench/2026-12-18/run8/results.csv' using 7:(err($14)) with points pt 5 ps 0.9 lc rgb '#1b9e77' title 'uniform', \
  '< grep "^stadium,brute," docs/bench/2026-12-18/run8/results.csv' using 7:(err($14)) with points pt 9 ps 1.2 lc rgb '#d62728' title 'brute', \
  '< grep "^stadium,shadowmap," docs/bench/2026-12-18/run8/results.csv' using 7:(err($14)) with points pt 13 ps 1.0 lc rgb '#e69f00' title 'shadowmap', \
  '< grep "^stadium," docs/bench/2026-12-18/run8/pareto_front.csv' using 4:(err($5)) with steps lw 1.5 lc rgb 'black' title 'Pareto front', \
  '' using 4:(err($5)):(sprintf('%s %s', strcol(2), strcol(3))) with labels left offset char 0.6,0.6 font ',7' notitle
unset multiplot
unset logscale
set yrange [*:*]
set format y
set ytics autofreq
unset title
set output 'docs/bench/2026-12-18/run8/budget.png'
set terminal pngcairo size 900,760 noenhanced font ',10'
scenes = 'teapot five_cubes teapot_100k teapot_1m stadium'
budget_rows(s) = sprintf('< grep "^%s,twolevel,[0-9]*," docs/bench/2026-12-18/run8/results.csv', s)
set multiplot layout 2,1 title 'twolevel: frame time and GPU memory against the triangle budget'
set logscale x 2
set xrange [3:180]
set xtics (4, 8, 16, 32, 64, 128)
set key outside right font ',9'
unset logscale y
set ylabel 'frame ms (median)'
unset xlabel
plot for [i=1:words(scenes)] budget_rows(word(scenes, i)) using 3:7 with linespoints pt 7 lc i title word(scenes, i)
set logscale y
set offsets 0, 0, graph 0.04, graph 0.04
set ylabel 'GPU memory (MB)'
set xlabel 'budget (most triangles per voxel)'
plot for [i=1:words(scenes)] budget_rows(word(scenes, i)) using 3:($6/1e6) with linespoints pt 5 dt 2 lc i title word(scenes, i)
unset multiplot
unset logscale
unset offsets
unset xrange
set xtics autofreq
set output 'docs/bench/2026-12-18/run8/scaling.png'
set terminal pngcairo size 800,600 noenhanced font ',10'
set title sprintf('Grid build time against triangles: log-log slope %.3f', 0.9068635106546178)
set xlabel 'triangles'
set ylabel 'build seconds (median)'
set logscale xy
set key inside top left
fit_line(x) = exp(-13.266310262878482) * x**0.9068635106546178
plot 'docs/bench/2026-12-18/run8/scaling.csv' using 1:2 skip 1 with points pt 7 ps 1.2 lc rgb '#8b1fa9' title 'grid build (budget 32)', \
  fit_line(x) with lines lc rgb 'black' dt 2 title sprintf('least-squares fit, slope %.3f', 0.9068635106546178)
