set datafile separator ','
set grid
row(s, m, v) = (strcol(1) eq s && strcol(2) eq m) ? v : NaN
budget_row(s, v) = (strcol(1) eq s && strcol(2) eq 'twolevel' && strstrt(strcol(3), ' ') == 0) ? v : NaN
set terminal pngcairo size 1320,1180 noenhanced font ',10'
set output 'pareto.png'
set multiplot layout 3,3 title 'Frame time against error (exact reference), 1024x1024: every configuration and the Pareto front (none both faster and less wrong)'
exact = 0.1
err(e) = e > 0 ? e : exact
set logscale xy
set xlabel 'frame ms (median)'
set ylabel 'mismatched pixels (% of traced)'
set yrange [exact / 2:*]
set format y '%g'
set ytics add ('exact' exact)
set key top right font ',9' samplen 2
set title 'teapot'
plot 'results.csv' skip 1 using 7:(row('teapot', 'twolevel', err($14))) with points pt 7 ps 1.1 lc rgb '#8b1fa9' title 'twolevel', \
  'results.csv' skip 1 using 7:(row('teapot', 'uniform', err($14))) with points pt 5 ps 0.9 lc rgb '#1b9e77' title 'uniform', \
  'pareto_front.csv' skip 1 using 4:(strcol(1) eq 'teapot' ? err($5) : NaN) with steps lw 1.5 lc rgb 'black' title 'Pareto front', \
  '' skip 1 using 4:(strcol(1) eq 'teapot' ? err($5) : NaN):(sprintf('%s %s', strcol(2), strcol(3))) with labels left offset char 0.6,0.6 font ',7' notitle
unset key
set title 'five_cubes'
plot 'results.csv' skip 1 using 7:(row('five_cubes', 'twolevel', err($14))) with points pt 7 ps 1.1 lc rgb '#8b1fa9' title 'twolevel', \
  'results.csv' skip 1 using 7:(row('five_cubes', 'uniform', err($14))) with points pt 5 ps 0.9 lc rgb '#1b9e77' title 'uniform', \
  'pareto_front.csv' skip 1 using 4:(strcol(1) eq 'five_cubes' ? err($5) : NaN) with steps lw 1.5 lc rgb 'black' title 'Pareto front', \
  '' skip 1 using 4:(strcol(1) eq 'five_cubes' ? err($5) : NaN):(sprintf('%s %s', strcol(2), strcol(3))) with labels left offset char 0.6,0.6 font ',7' notitle
set title 'teapot_100k'
plot 'results.csv' skip 1 using 7:(row('teapot_100k', 'twolevel', err($14))) with points pt 7 ps 1.1 lc rgb '#8b1fa9' title 'twolevel', \
  'results.csv' skip 1 using 7:(row('teapot_100k', 'uniform', err($14))) with points pt 5 ps 0.9 lc rgb '#1b9e77' title 'uniform', \
  'pareto_front.csv' skip 1 using 4:(strcol(1) eq 'teapot_100k' ? err($5) : NaN) with steps lw 1.5 lc rgb 'black' title 'Pareto front', \
  '' skip 1 using 4:(strcol(1) eq 'teapot_100k' ? err($5) : NaN):(sprintf('%s %s', strcol(2), strcol(3))) with labels left offset char 0.6,0.6 font ',7' notitle
set title 'teapot_1m'
plot 'results.csv' skip 1 using 7:(row('teapot_1m', 'twolevel', err($14))) with points pt 7 ps 1.1 lc rgb '#8b1fa9' title 'twolevel', \
  'results.csv' skip 1 using 7:(row('teapot_1m', 'uniform', err($14))) with points pt 5 ps 0.9 lc rgb '#1b9e77' title 'uniform', \
  'pareto_front.csv' skip 1 using 4:(strcol(1) eq 'teapot_1m' ? err($5) : NaN) with steps lw 1.5 lc rgb 'black' title 'Pareto front', \
  '' skip 1 using 4:(strcol(1) eq 'teapot_1m' ? err($5) : NaN):(sprintf('%s %s', strcol(2), strcol(3))) with labels left offset char 0.6,0.6 font ',7' notitle
set title 'stadium'
plot 'results.csv' skip 1 using 7:(row('stadium', 'twolevel', err($14))) with points pt 7 ps 1.1 lc rgb '#8b1fa9' title 'twolevel', \
  'results.csv' skip 1 using 7:(row('stadium', 'uniform', err($14))) with points pt 5 ps 0.9 lc rgb '#1b9e77' title 'uniform', \
  'pareto_front.csv' skip 1 using 4:(strcol(1) eq 'stadium' ? err($5) : NaN) with steps lw 1.5 lc rgb 'black' title 'Pareto front', \
  '' skip 1 using 4:(strcol(1) eq 'stadium' ? err($5) : NaN):(sprintf('%s %s', strcol(2), strcol(3))) with labels left offset char 0.6,0.6 font ',7' notitle
set title 'city_block'
plot 'results.csv' skip 1 using 7:(row('city_block', 'twolevel', err($14))) with points pt 7 ps 1.1 lc rgb '#8b1fa9' title 'twolevel', \
  'results.csv' skip 1 using 7:(row('city_block', 'uniform', err($14))) with points pt 5 ps 0.9 lc rgb '#1b9e77' title 'uniform', \
  'pareto_front.csv' skip 1 using 4:(strcol(1) eq 'city_block' ? err($5) : NaN) with steps lw 1.5 lc rgb 'black' title 'Pareto front', \
  '' skip 1 using 4:(strcol(1) eq 'city_block' ? err($5) : NaN):(sprintf('%s %s', strcol(2), strcol(3))) with labels left offset char 0.6,0.6 font ',7' notitle
set title 'room'
plot 'results.csv' skip 1 using 7:(row('room', 'twolevel', err($14))) with points pt 7 ps 1.1 lc rgb '#8b1fa9' title 'twolevel', \
  'results.csv' skip 1 using 7:(row('room', 'uniform', err($14))) with points pt 5 ps 0.9 lc rgb '#1b9e77' title 'uniform', \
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
scenes = 'teapot five_cubes teapot_100k teapot_1m stadium city_block room'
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
set terminal pngcairo size 1000,560 noenhanced font ',10'
set output 'peers.png'
set title 'Shadow rays per second on the same rays (each scene: its twolevel frame at the default light)'
set style data histograms
set style histogram clustered gap 1
set style fill solid 0.85 border -1
set xlabel 'scene'
set logscale y
set ylabel 'Mrays/s (median)'
set yrange [0.5:8000]
set key inside top left font ',9'
set xtics rotate by -20
plot 'peers.csv' skip 1 using 2:xtic(1) title 'twolevel (GLSL)', '' skip 1 using 3 title 'bvh (GLSL)', '' skip 1 using 4 title 'uniform, best at <= memory (GLSL)', '' skip 1 using 5 title 'Embree rtcOccluded1', '' skip 1 using 6 title 'Embree packets'
unset logscale
unset yrange
unset style
set xtics norotate
