#!/bin/sh
# Regenerates docs/accuracy/ (docs/ACCURACY.md): for each T, a full grid over lambda in
# [0.001, 0.5] x eps0 in [0, 0.4] and a small-parameter grid [0.001, 0.05] x [0, 0.1], 11 x 11 each.
# Run from the repository root with the CLI built in build/: sh docs/accuracy/run.sh
# `sh docs/accuracy/run.sh optimal` does the same at the nonlinear transfer's optimal departure
# (tau0: optimal, every linear model's J at that tau0) into docs/accuracy/optimal/.
set -e
here=docs/accuracy
root=$here
extra=
if [ "${1:-}" = optimal ]; then root=$here/optimal; extra="--set tau0=optimal"; mkdir -p $root; fi
for spec in 'T0.5 0.5 0.5' 'Tpi 3.141592653589793 pi' 'T2pi 6.283185307179586 2pi' 'T4pi 12.566370614359172 4pi'; do
  set -- $spec
  for grid in full small; do
    if [ $grid = full ]; then l=0.001:0.5:11; e=0:0.4:11; dx=0.02495; dy=0.02; else l=0.001:0.05:11; e=0:0.1:11; dx=0.00245; dy=0.005; fi
    out=$root/$1_$grid
    ./build/primer map $here/study.yaml --grid lambda=$l --grid eps0=$e --set T=$2 $extra --out $out
    (cd $out && gnuplot -e "T='$3'; dx=$dx; dy=$dy" "$OLDPWD/$here/heatmap.gp" && rm -f map.gp)
  done
done
python3 $here/summarise.py $root > $root/summary.md
