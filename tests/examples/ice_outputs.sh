#!/usr/bin/env bash
# ice_structure's --vtk and --png: a short run writes a ParaView series (a frame at the start,
# every --vtk-every samples and at the end) and, with gnuplot, a picture at each crack, one of
# the end and the load against time, each a PNG with its data and script. A run resumed from a
# checkpoint continues the series: its last frame is the same bytes as the uninterrupted run's.
#   ice_outputs.sh ICE_STRUCTURE WORK_DIR [png]   (png: gnuplot is there, check the pictures)
set -euo pipefail
ice="$1"
work="$2"
pictures="${3:-}"
. "$(dirname "${BASH_SOURCE[0]}")/work_dir.sh"
enter_work_dir "${work}"

non_empty() {
    for f in "$@"; do [[ -s ${f} ]] || fail "${f} is missing or empty"; done
}

run=(--length 8 --quiet --json --vtk-every 100 --threads 1)
png=()
[[ ${pictures} == png ]] && png=(--png png)
"${ice}" "${run[@]}" --max-time 0.6 --vtk vtk "${png[@]}" >whole.json
# 300 samples: frames at 0, 100, 200 and 300 (the end)
frames=$(grep -c '<DataSet .*part="0"' vtk/ice.pvd)
((frames == 4)) || fail "vtk/ice.pvd lists ${frames} frames, not 4"
for k in 0 1 2 3; do non_empty "vtk/ice_particles_00000${k}.vtp" "vtk/ice_bonds_00000${k}.vtp"; done
grep -q '<VTKFile type="PolyData"' vtk/ice_particles_000003.vtp || fail "the last frame is not VTK PolyData"
echo "vtk: 4 frames"

if [[ ${pictures} == png ]]; then
    non_empty png/crack_01_sxx.png png/crack_01.dat png/crack_01_breaks.dat png/crack_01_lines.dat png/crack_01.gp \
        png/end_sxx.png png/end.gp png/load.png png/load.csv png/load.gp
    for f in png/*.png; do
        [[ $(head -c 8 "${f}" | od -An -tx1 | tr -d ' \n') == 89504e470d0a1a0a ]] || fail "${f} is not a PNG"
    done
    # the load record beside the plot has every sample; the lines are the water line, the slope, the back wall
    (($(wc -l <png/load.csv) == 301)) || fail "png/load.csv has $(wc -l <png/load.csv) lines, not 301"
    (($(grep -c '^$' png/end_lines.dat) == 4)) || fail "png/end_lines.dat does not hold three lines"
    echo "png: a picture of the crack and of the end, the load plot"
fi

# half the time with a checkpoint, then resumed into the same series
"${ice}" "${run[@]}" --max-time 0.3 --vtk resumed --checkpoint part.ckpt >/dev/null
"${ice}" --restart part.ckpt --max-time 0.6 --vtk resumed --vtk-every 100 --threads 1 --quiet --json >resumed.json
# kept: 0, 100 and the first part's end (150); written: 200 and 300
frames=$(grep -c '<DataSet .*part="0"' resumed/ice.pvd)
((frames == 5)) || fail "resumed/ice.pvd lists ${frames} frames, not 5"
cmp vtk/ice_particles_000003.vtp resumed/ice_particles_000004.vtp || fail "the resumed run's last particles differ"
cmp vtk/ice_bonds_000003.vtp resumed/ice_bonds_000004.vtp || fail "the resumed run's last bonds differ"
echo "vtk resumed: the series goes on, its last frame the same bytes"
