# Heat maps of the linear models' relative error |J_linear / J_nonlinear - 1| from a `primer map`
# of study.yaml over (lambda, eps0) (docs/ACCURACY.md). Run in the map's folder:
#   gnuplot -e "T='pi'; dx=0.025; dy=0.02" /path/to/heatmap.gp
# (dx, dy: half the grid steps). Writes errors.png. Grey: no value (no J from that model).
if (!exists("T")) T = "?"
if (!exists("dx")) dx = 0.025
if (!exists("dy")) dy = 0.02
set terminal pngcairo size 1800,1000 noenhanced font ',10'
set output 'errors.png'
set datafile separator ','
set datafile missing ''
set datafile columnheaders
set multiplot layout 2,3 title 'relative error |J_linear / J_nonlinear - 1|, T = '.T.', tau0 = 0, aligned apse lines, e_f = e0 (framed: within 1 %)'
set xlabel 'lambda = a_f / a0 - 1'
set ylabel 'eps0 = e0 = e_f'
set logscale cb
set cbrange [1e-4:1]
set format cb '%.0e'
set palette defined (0 'dark-green', 2 'yellow', 3 'orange', 4 'red')
set xrange [*:*]
set yrange [*:*]
set offsets dx, dx, dy, dy
m(c) = abs(column(c))
ok(c) = abs(column(c)) <= 0.01 ? 1 : NaN
do for [name in 'elliptic_linear tschauner_hempel rotating_frame_exact rotating_frame_seed elements'] {
  c = 'linear_models.'.name.'.relative_error'
  set title name
  plot 'map.csv' using 1:2:(dx):(dy):(m(c) < 1e-4 ? 1e-4 : m(c)) with boxxyerror fs solid 1.0 lc palette notitle, \
       '' using 1:2:(dx*ok(c)):(dy) with boxxyerror fs empty border lc rgb 'black' lw 2 notitle
}
unset multiplot
