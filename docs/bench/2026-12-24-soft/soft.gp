set datafile separator ','
set grid
set terminal pngcairo size 1200,420 noenhanced
set output 'soft.png'
set logscale xy
set xlabel 'frame ms'
set ylabel 'RMSE of visibility'
set key top right
set multiplot layout 1,3
set title 'teapot'
plot 'soft.csv' using ((strcol(1) eq 'teapot' && strcol(2) eq 'twolevel') ? $4 : 1/0):7 with linespoints title 'twolevel', '' using ((strcol(1) eq 'teapot' && strcol(2) eq 'pcss') ? $4 : 1/0):7 with linespoints title 'pcss', '' using ((strcol(1) eq 'teapot') ? $4 : 1/0):7:(sprintf('%d', $3)) with labels offset 1,1 notitle
set title 'stadium'
plot 'soft.csv' using ((strcol(1) eq 'stadium' && strcol(2) eq 'twolevel') ? $4 : 1/0):7 with linespoints title 'twolevel', '' using ((strcol(1) eq 'stadium' && strcol(2) eq 'pcss') ? $4 : 1/0):7 with linespoints title 'pcss', '' using ((strcol(1) eq 'stadium') ? $4 : 1/0):7:(sprintf('%d', $3)) with labels offset 1,1 notitle
set title 'five_cubes'
plot 'soft.csv' using ((strcol(1) eq 'five_cubes' && strcol(2) eq 'twolevel') ? $4 : 1/0):7 with linespoints title 'twolevel', '' using ((strcol(1) eq 'five_cubes' && strcol(2) eq 'pcss') ? $4 : 1/0):7 with linespoints title 'pcss', '' using ((strcol(1) eq 'five_cubes') ? $4 : 1/0):7:(sprintf('%d', $3)) with labels offset 1,1 notitle
unset multiplot
