#!/usr/bin/env bash
# The load-time picture of docs/ice-structure.md and the README: ice_structure against a 45 and
# a 60 degree slope at 0.1 m/s (the V3 runs), the horizontal load per metre on the slope
# against time with Croasdale's H_B, written to docs/images/ice_structure_load.png.
# Usage: scripts/ice-structure-plot.sh [build dir, default build/release]
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
build=${1:-build/release}
program="$build/examples/ice_structure"
[ -x "$program" ] || { echo "error: $program not built (cmake --workflow --preset release)" >&2; exit 2; }
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
for angle in 45 60; do
  "$program" --angle "$angle" --speed 0.1 --length 20 --max-time 3 --quiet --json --csv "$work/load_$angle.csv" > "$work/run_$angle.json"
done
hb() { python3 -c 'import json,sys; print(json.load(open(sys.argv[1]))["croasdale_H_B"])' "$1"; }
hb45=$(hb "$work/run_45.json")
hb60=$(hb "$work/run_60.json")
mkdir -p docs/images
gnuplot <<GP
set terminal pngcairo size 900,480 font "sans,11"
set output "docs/images/ice_structure_load.png"
set datafile separator ","
set xlabel "time (s)"
set ylabel "horizontal load on the slope (kN per m)"
set key top left
set grid
plot "$work/load_45.csv" every ::1 using 1:(\$2/1000) with lines lw 1 lc rgb "#1f77b4" title "45 degrees", \
     "$work/load_60.csv" every ::1 using 1:(\$2/1000) with lines lw 1 lc rgb "#d62728" title "60 degrees", \
     $hb45/1000 with lines dt 2 lw 2 lc rgb "#1f77b4" title "Croasdale H_B, 45 degrees", \
     $hb60/1000 with lines dt 2 lw 2 lc rgb "#d62728" title "Croasdale H_B, 60 degrees"
GP
echo "wrote docs/images/ice_structure_load.png"
