# Figs. 3.19-3.20 analogues from the maps of run.sh (run in docs/mars_earth). J in kW/kg: the
# nonlinear J_SI (full line, as Melbourne's and Saltzer's numerical results in the seed) and the
# linear theories' J scaled by the same factor of eq. 3.79 (dashed: the element theory, the seed's
# eq. 3.77 / 3.79; others for comparison).
set terminal pngcairo size 1000,700 noenhanced font ',11'
set datafile separator ','
set datafile columnheaders
set key top left
set grid
deg = 180 / pi
si(c) = column(c) * column('J_SI') / column('cost')

set output 'fig319.png'
set title 'Mars orbit (i = 1.850 deg, node 49.2 deg) to circular Earth orbit, T = 90 days (Fig. 3.19 analogue)'
set xlabel 'heliocentric angle from the line of nodes to the Mars point (deg)'
set ylabel 'J (kW/kg)'
set xrange [0:360]
set xtics 45
plot 'fig319_90d/map.csv' using (column('departure_argument_of_latitude') * deg):'J_SI' smooth unique with lines lw 2 lc rgb 'black' title 'nonlinear (primer)', \
     '' using (column('departure_argument_of_latitude') * deg):(si('linear_models.elements.cost')) smooth unique with lines dt 2 lw 2 lc rgb 'blue' title 'element theory, eq. 3.79', \
     '' using (column('departure_argument_of_latitude') * deg):(si('linear_models.rotating_frame_seed.cost')) smooth unique with lines dt 3 lc rgb 'dark-green' title 'rotating frame, J0 + eps J1', \
     '' using (column('departure_argument_of_latitude') * deg):(si('linear_models.elliptic_linear.cost')) smooth unique with lines dt 4 lc rgb 'red' title 'elliptic_linear (Tschauner-Hempel, first order in separation)'

set output 'fig320.png'
set title 'Mars orbit (in the ecliptic) to circular Earth orbit (Fig. 3.20 analogue)'
set xlabel 'heliocentric angle from the perihelion of Mars to the Mars point (deg)'
set logscale y
set xrange [0:360]
f(c) = (column(c) < 0 ? column(c) + 2 * pi : column(c)) * deg
days = '90 180 270'
set yrange [5e-4:0.3]
plot for [i=1:3] 'fig320_'.word(days, i).'d/map.csv' using (f('departure_true_anomaly')):'J_SI' smooth unique with lines lw 2 lc i title 'nonlinear, '.word(days, i).' days', \
     for [i=1:3] 'fig320_'.word(days, i).'d/map.csv' using (f('departure_true_anomaly')):(si('linear_models.elements.cost')) smooth unique with lines dt 2 lw 2 lc i title 'element theory, '.word(days, i).' days'
