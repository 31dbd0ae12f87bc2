#!/bin/sh
# Regenerates docs/mars_earth/ (docs/VALIDATION.md, "Figs. 3.19-3.20"): the nonlinear Mars-Earth
# transfer and the linear theories' J against the departure point on Mars' orbit, 49 departures
# each. Run from the repository root with the CLI built in build/: sh docs/mars_earth/run.sh
set -e
here=docs/mars_earth
grid=tau0=0:6.283185307179586:49
./build/primer map $here/fig319.yaml --grid $grid --out $here/fig319_90d
for days in 90 180 270; do
  ./build/primer map $here/fig320.yaml --grid $grid --set T_days=$days --out $here/fig320_${days}d
done
for d in $here/fig319_90d $here/fig320_90d $here/fig320_180d $here/fig320_270d; do rm -f $d/map.gp $d/map.png; done
(cd $here && gnuplot figures.gp)
python3 $here/summarise.py $here > $here/summary.md
