#!/usr/bin/env bash
# The V1 picture of docs/ice-structure.md: the deflection of a floating sheet under an end load
# against Hetenyi's e^(-beta x) cos(beta x), from the V1 test's own run (ctest "level ice V1"),
# written to docs/images/ice_v1_profile.png.
# Usage: scripts/ice-ladder-plot.sh [build dir, default build/release]
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
build=${1:-build/release}
tests="${FLOE_TESTS:-$build/tests/floe_tests}"
[ -x "$tests" ] || { echo "error: $tests not built (cmake --workflow --preset release)" >&2; exit 2; }
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
FLOE_LADDER_DIR="$work" "$tests" "-tc=level ice V1: a point load at the free end*" >/dev/null
mkdir -p docs/images
gnuplot <<GP
set terminal pngcairo size 900,480 font "sans,11"
set output "docs/images/ice_v1_profile.png"
set datafile separator ","
set xlabel "beta x (distance from the load in characteristic lengths)"
set ylabel "deflection / deflection under the load"
set key top right
set grid
set xzeroaxis
plot "$work/v1_profile.csv" every ::1 using 1:2 with points pt 7 ps 0.8 lc rgb "#1f77b4" title "floe: the sheet's mean height, loaded against unloaded", \
     "$work/v1_profile.csv" every ::1 using 1:3 with lines lw 2 lc rgb "#d62728" title "Hetenyi: exp(-beta x) cos(beta x)"
GP
echo "wrote docs/images/ice_v1_profile.png"
