set datafile separator ','
set grid
row(s, m, v) = (strcol(1) eq s && strcol(2) eq m) ? v : NaN
budget_row(s, v) = (strcol(1) eq s && strcol(2) eq 'twolevel' && strstrt(strcol(3), ' ') == 0) ? v : NaN
set terminal pngcairo size 440,420 noenhanced font ',10'
set output 'pareto.png'
set multiplot layout 1,1 title 'Frame time against error (exact reference), 1024x1024: every configuration and the Pareto front (none both faster and less wrong)'
exact = 0.1
err(e) = e > 0 ? e : exact
set logscale xy
set xlabel 'frame ms (median)'
set ylabel 'mismatched pixels (% of traced)'
set yrange [exact / 2:*]
set format y '%g'
set ytics add ('exact' exact)
set key top right font ',9' samplen 2
set title 'teapot_1m'
plot 'results.csv' skip 1 using 7:(row('teapot_1m', 'uniform', err($14))) with points pt 5 ps 0.9 lc rgb '#1b9e77' title 'uniform', \
  'pareto_front.csv' skip 1 using 4:(strcol(1) eq 'teapot_1m' ? err($5) : NaN) with steps lw 1.5 lc rgb 'black' title 'Pareto front', \
  '' skip 1 using 4:(strcol(1) eq 'teapot_1m' ? err($5) : NaN):(sprintf('%s %s', strcol(2), strcol(3))) with labels left offset char 0.6,0.6 font ',7' notitle
unset multiplot
unset logscale
set yrange [*:*]
set format y
set ytics autofreq
unset title
