#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# floe side by side with two established DEM codes, one thread each, in one run:
#
#   bending  the paper's three-point-bending beam (d = 10 and 5 mm; 2.5 mm with --all):
#            floe (bench/peers/floe_twin.cpp) against Yade 2023.02a (bench/peers/yade_bending.py:
#            CohFrictMat + Ip2_CohFrictMat_CohFrictMat_CohFrictPhys +
#            Law2_ScGeom6D_CohFrictPhys_CohesionMoment, spheres in one plane, out-of-plane
#            motion blocked, floe's bond stiffness and strength mapped onto Yade's cohesive
#            contact). Rate: bond-steps/s = bonds x timed steps / seconds.
#   box      the dense granular box of bench/dense_pack.hpp (no bonds, 3D Hertz spheres):
#            floe against LAMMPS 20220106 (bench/peers/lammps_box.in: pair_style granular,
#            hertz/material). Rate: particle-steps/s = free particles x timed steps / seconds.
#
# floe writes each scene (--export) and the peer reads it, so both step the identical
# particles with the identical time step. Warm-up steps are not timed. Every pair of runs is
# repeated --repeat times, alternating the two codes, and the best rate of each is kept (the
# least disturbed run on a shared machine); the ratio floe/peer is taken from these runs.
# The pin force (bending) and the kinetic energy (box) at the end are printed for both codes, a
# check that they simulate the same thing.
#
#   scripts/peers.sh [--steps N] [--warmup W] [--box-n N] [--box-steps N] [--repeat R] [--all]
#                    [--out DIR] [--build-dir DIR] [--no-install]
#
# Installs Debian's yade and lammps with apt-get when missing (as root or with sudo), builds
# floe_twin with the release preset (or in --build-dir), writes DIR/peers.md (the table) and
# DIR/raw.txt (the machine-readable line of every run); DIR defaults to build/peers.
set -euo pipefail

root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
cd "$root"

steps=2000
warmup=100
box_n=10000
box_steps=""
repeat=3
all=0
out=build/peers
build_dir=""
install=1

usage() { sed -n '2,28p' "$0" | sed 's/^# \{0,1\}//'; }

while (($#)); do
    case "$1" in
        --steps) steps=$2; shift 2 ;;
        --warmup) warmup=$2; shift 2 ;;
        --box-n) box_n=$2; shift 2 ;;
        --box-steps) box_steps=$2; shift 2 ;;
        --repeat) repeat=$2; shift 2 ;;
        --all) all=1; shift ;;
        --out) out=$2; shift 2 ;;
        --build-dir) build_dir=$2; shift 2 ;;
        --no-install) install=0; shift ;;
        -h | --help) usage; exit 0 ;;
        *) echo "error: unknown option $1" >&2; exit 2 ;;
    esac
done
box_steps=${box_steps:-$steps}

# --- peers ------------------------------------------------------------------------------------
if ((install)) && { ! command -v yade > /dev/null || ! command -v lmp > /dev/null; }; then
    sudo=""
    if [ "$(id -u)" -ne 0 ]; then sudo=sudo; fi
    $sudo apt-get update
    DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y --no-install-recommends yade lammps
fi
command -v yade > /dev/null || { echo "error: yade not found" >&2; exit 1; }
command -v lmp > /dev/null || { echo "error: lmp (lammps) not found" >&2; exit 1; }

# --- floe -------------------------------------------------------------------------------------
if [ -z "$build_dir" ]; then
    cmake --preset release > /dev/null
    cmake --build --preset release --target floe_twin
    build_dir=build/release
else
    [ -f "$build_dir/CMakeCache.txt" ] || cmake -S . -B "$build_dir" -G Ninja -DCMAKE_BUILD_TYPE=Release > /dev/null
    cmake --build "$build_dir" --target floe_twin
fi
twin="$build_dir/bench/floe_twin"

mkdir -p "$out"
out=$(cd "$out" && pwd)
raw="$out/raw.txt"
: > "$raw"
export OMP_NUM_THREADS=1

# value of key=... in a line of key=value pairs
field() { tr ' ' '\n' <<< "$1" | sed -n "s/^$2=//p" | head -n 1; }
# the line with the larger value of key
best() { if awk -v a="$(field "$1" "$3")" -v b="$(field "$2" "$3")" 'BEGIN { exit !(a >= b) }'; then echo "$1"; else echo "$2"; fi; }
fmt() { awk -v v="$1" 'BEGIN { printf "%.3g", v }'; }

rows=()

# --- bending: floe against Yade ---------------------------------------------------------------
ds=(0.01 0.005)
((all)) && ds+=(0.0025)
for d in "${ds[@]}"; do
    scene="$out/bending_d$d.csv"
    fb="" yb=""
    for ((r = 1; r <= repeat; r++)); do
        f=$("$twin" --scene bending --d "$d" --steps "$steps" --warmup "$warmup" --threads 1 --export "$scene" | grep '^floe scene=')
        y=$(yade -j1 -n -x bench/peers/yade_bending.py --scene "$scene" --steps "$steps" --warmup "$warmup" 2> /dev/null | grep '^yade scene=')
        echo "$f" | tee -a "$raw"
        echo "$y" | tee -a "$raw"
        fb=${fb:-$f} yb=${yb:-$y}
        fb=$(best "$fb" "$f" bond_steps_per_s)
        yb=$(best "$yb" "$y" bond_steps_per_s)
    done
    [ "$(field "$fb" bonds)" = "$(field "$yb" bonds)" ] || echo "warning: d=$d: floe and Yade count different bonds" >&2
    ratio=$(awk -v a="$(field "$fb" bond_steps_per_s)" -v b="$(field "$yb" bond_steps_per_s)" 'BEGIN { printf "%.1f", a / b }')
    rows+=("| bending d = $(awk -v d="$d" 'BEGIN { print d * 1000 }') mm | Yade 2023.02a | $(field "$fb" particles) | $(field "$fb" bonds) | $steps | bond-steps/s | $(fmt "$(field "$fb" bond_steps_per_s)") | $(fmt "$(field "$yb" bond_steps_per_s)") | $ratio | pin force $(fmt "$(field "$fb" pin_force)") N / $(fmt "$(field "$yb" pin_force)") N |")
done

# --- box: floe against LAMMPS -----------------------------------------------------------------
data="$out/box.data"
fb="" lb=""
for ((r = 1; r <= repeat; r++)); do
    f=$("$twin" --scene box --n "$box_n" --steps "$box_steps" --warmup "$warmup" --threads 1 --export "$data" | grep '^floe scene=')
    # the time step, skin, contact parameters and damping mapping floe wrote in the title line
    hdr() { head -n 1 "$data" | sed 's/[ ,][ ,]*/\n/g' | sed -n "s/^$1=//p"; }
    dt=$(hdr dt)
    log="$out/lammps_box.log"
    lmp -in bench/peers/lammps_box.in -log "$log" -screen none \
        -var data "$data" -var dt "$dt" -var skin "$(hdr skin)" -var steps "$box_steps" -var warmup "$warmup" \
        -var E "$(hdr E)" -var nu "$(hdr nu)" -var mu "$(hdr mu)" \
        -var e "$(hdr lammps_tsuji_e)" -var xgt "$(hdr lammps_x_gamma_t)"
    loop=$(grep '^Loop time of' "$log" | tail -n 1)   # "Loop time of X on 1 procs for N steps with M atoms"
    secs=$(awk '{ print $4 }' <<< "$loop")
    atoms=$(awk '{ print $(NF - 1) }' <<< "$loop")
    ke=$(sed -n 's/^lammps_end ke=//p' "$log" | tail -n 1)
    free=$(field "$f" particles)
    rate=$(awk -v n="$free" -v s="$box_steps" -v t="$secs" 'BEGIN { printf "%.6g", n * s / t }')
    l="lammps scene=box particles=$free atoms=$atoms threads=1 dt=$dt warmup=$warmup steps=$box_steps seconds=$secs particle_steps_per_s=$rate ke=$ke"
    echo "$f" | tee -a "$raw"
    echo "$l" | tee -a "$raw"
    fb=${fb:-$f} lb=${lb:-$l}
    fb=$(best "$fb" "$f" particle_steps_per_s)
    lb=$(best "$lb" "$l" particle_steps_per_s)
done
ratio=$(awk -v a="$(field "$fb" particle_steps_per_s)" -v b="$(field "$lb" particle_steps_per_s)" 'BEGIN { printf "%.1f", a / b }')
rows+=("| box, 3D, no bonds | LAMMPS 20220106 | $(field "$fb" particles) free + $(field "$fb" walls) wall | 0 | $box_steps | particle-steps/s | $(fmt "$(field "$fb" particle_steps_per_s)") | $(fmt "$(field "$lb" particle_steps_per_s)") | $ratio | kinetic energy $(fmt "$(field "$fb" ke)") J / $(fmt "$(field "$lb" ke)") J |")

# --- table ------------------------------------------------------------------------------------
{
    echo "# floe and its peers, one thread each"
    echo
    echo "$(date -u +%Y-%m-%dT%H:%MZ), $(uname -m), $(getconf _NPROCESSORS_ONLN) cores; best of $repeat alternating runs; $warmup untimed warm-up steps each."
    echo
    echo "| scene | peer | particles | bonds | timed steps | rate | floe | peer | floe / peer | check (floe / peer) |"
    echo "| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |"
    printf '%s\n' "${rows[@]}"
    echo
    echo "Raw lines: raw.txt. Scenes: bending_d*.csv (read by bench/peers/yade_bending.py), box.data (read by bench/peers/lammps_box.in)."
} > "$out/peers.md"
echo
cat "$out/peers.md"
