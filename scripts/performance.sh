#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# Measures floe's speed and writes docs/performance.md (tables made by
# scripts/performance_report.py from the raw results in build/performance/).
#
#   scripts/performance.sh [--quick] [--peers] [--build-dir DIR] [--baseline REV]
#
# 1. builds floe_bench and three_point_bending with the release preset;
# 2. with --peers, runs scripts/peers.sh --out build/peers first;
# 3. runs the kernel, specimen and granular-box benchmarks of floe_bench as JSON
#    (3 repetitions, medians) into build/performance/{kernels,specimens,boxes}.json;
# 4. compiles bench/step_driver.cpp against the headers of REV (default 98091e6, before
#    the rewrite ef3660f) and against this tree, runs them alternately and records the
#    rates in build/performance/rewrite.txt;
# 5. runs the full default bending test at d = 20, 10, 5, 2.5 mm
#    (build/performance/full_runs/*.json);
# 6. writes docs/performance.md, with build/peers/peers.md when it exists.
#
# --quick: one repetition, shorter benchmark runs, fewer driver rounds and no d = 2.5 mm
# full run (minutes instead of about half an hour on two cores). --build-dir DIR: build
# there instead of build/release (configured from the release preset all the same).
set -euo pipefail

root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
cd "$root"

quick=0
peers=0
build_dir=""
baseline=98091e6
usage() { sed -n '3,21p' "$0" | sed 's/^# \{0,1\}//'; }
while [[ $# -gt 0 ]]; do
    case "$1" in
        --quick) quick=1 ;;
        --peers) peers=1 ;;
        --build-dir) build_dir=${2:?--build-dir needs a directory}; shift ;;
        --baseline) baseline=${2:?--baseline needs a revision}; shift ;;
        -h | --help) usage; exit 0 ;;
        *) echo "performance.sh: unknown option $1" >&2; usage >&2; exit 2 ;;
    esac
    shift
done
command_line="scripts/performance.sh"
[[ $quick == 1 ]] && command_line+=" --quick"
[[ $peers == 1 ]] && command_line+=" --peers"

if ! command -v python3 >/dev/null; then
    if [[ $(id -u) == 0 ]]; then apt-get install -y python3; else sudo apt-get install -y python3; fi
fi

out=build/performance
rm -rf "$out"
mkdir -p "$out/full_runs"
log() { printf '\n== %s\n' "$*" >&2; }

# --- 1. build ---------------------------------------------------------------------------
log "building floe_bench and three_point_bending (release preset)"
if [[ -z $build_dir ]]; then
    cmake --preset release
    cmake --build --preset release --target floe_bench three_point_bending
    build_dir=build/release
else
    cmake --preset release -B "$build_dir"
    cmake --build "$build_dir" --target floe_bench three_point_bending
fi
bench_bin=$build_dir/bench/floe_bench
bending_bin=$build_dir/examples/three_point_bending

# --- 2. peers ---------------------------------------------------------------------------
if [[ $peers == 1 ]]; then
    log "scripts/peers.sh --out build/peers"
    scripts/peers.sh --out build/peers ${build_dir:+--build-dir "$build_dir"}
fi

# --- 3. benchmarks ----------------------------------------------------------------------
if [[ $quick == 1 ]]; then
    repetitions=1
    min_time=0.05
else
    repetitions=3
    min_time=0.5
fi
run_bench() { # name filter
    log "floe_bench $1 ($2)"
    "$bench_bin" --benchmark_filter="$2" --benchmark_format=json \
        --benchmark_repetitions="$repetitions" --benchmark_report_aggregates_only=true \
        --benchmark_min_time="$min_time" >"$out/$1.json"
}
run_bench kernels '^(bond_kernel|contact_loop|verlet_build|cell_list_build|integrate)<'
run_bench specimens '^(bending_step|compression_step)<'
run_bench boxes '^box_step<'

# --- 4. the rewrite against its baseline -----------------------------------------------
log "step driver: $baseline against this tree"
base_dir=$out/baseline
mkdir -p "$base_dir"
git archive "$baseline" include | tar -x -C "$base_dir"
eigen_flags=$(pkg-config --cflags eigen3 2>/dev/null || echo -I/usr/include/eigen3)
cxx=${CXX:-g++}
driver_flags="-O3 -DNDEBUG -std=c++20"
# word splitting of the flags is intended
# shellcheck disable=SC2086
{
    "$cxx" $driver_flags -I"$base_dir/include" $eigen_flags bench/step_driver.cpp -o "$out/step_driver_old" -lfmt &
    "$cxx" $driver_flags -I"$root/include" $eigen_flags bench/step_driver.cpp -o "$out/step_driver_new" -lfmt
    wait $!
}
if [[ $quick == 1 ]]; then
    rounds=2
    driver_args="--warm 100 --batches 10 --steps 20"
else
    rounds=3
    driver_args="--warm 200 --batches 20 --steps 50"
fi
for case in "2d_5mm 2 0.005" "2d_2.5mm 2 0.0025" "3d_10mm 3 0.01"; do
    read -r label dim d <<<"$case"
    for ((r = 1; r <= rounds; ++r)); do
        for build in old new; do
            # shellcheck disable=SC2086
            line=$("$out/step_driver_$build" --dim "$dim" --d "$d" $driver_args)
            echo "$label $build $r $line" | tee -a "$out/rewrite.txt" >&2
        done
    done
done

# --- 5. full default bending runs --------------------------------------------------------
# Threads for the full runs: --threads $THREADS (default 0: automatic) when three_point_bending
# offers the option; set THREADS_OPT to override (THREADS_OPT= passes nothing).
threads=${THREADS:-0} # 0: automatic (every CPU for a large scene)
if [[ -z ${THREADS_OPT+x} ]]; then
    if "$bending_bin" --help 2>&1 | grep -q -- '--threads'; then
        THREADS_OPT="--threads $threads"
    else
        THREADS_OPT=""
    fi
fi
run_ds="0.02 0.01 0.005 0.0025"
skipped=""
if [[ $quick == 1 ]]; then
    run_ds="0.02 0.01 0.005"
    skipped="0.0025"
fi
for d in $run_ds; do
    log "three_point_bending --d $d $THREADS_OPT"
    # shellcheck disable=SC2086
    "$bending_bin" --d "$d" --json --quiet $THREADS_OPT >"$out/full_runs/bending_d$d.json"
done

# --- 6. report ---------------------------------------------------------------------------
model=$(lscpu | sed -n 's/^Model name:[[:space:]]*//p' | head -n1)
cpus=$(nproc)
cores=$(lscpu | sed -n 's/^Core(s) per socket:[[:space:]]*//p' | head -n1)
sockets=$(lscpu | sed -n 's/^Socket(s):[[:space:]]*//p' | head -n1)
commit=$(git rev-parse --short HEAD)
[[ -z $(git status --porcelain -- include bench examples scripts) ]] || commit+=" (with uncommitted changes)"
{
    echo "MACHINE=${model:-unknown CPU}"
    echo "CORES=$cpus logical CPUs (${sockets:-?} socket(s) x ${cores:-?} core(s))"
    echo "DATE=$(date -u +'%Y-%m-%d %H:%M UTC')"
    echo "COMMIT=$commit"
    echo "COMMAND=$command_line"
    echo "BASELINE=$baseline"
    echo "QUICK=$quick"
    echo "REPETITIONS=$repetitions"
    echo "MIN_TIME=$min_time"
    echo "COMPILER=$("$cxx" --version | head -n1)"
    echo "BENCHMARK=$(dpkg-query -W -f='${Version}' libbenchmark-dev 2>/dev/null || echo unknown)"
    echo "DRIVER_CXX=$cxx $driver_flags"
    echo "DRIVER_ARGS=$driver_args"
    echo "RUN_THREADS_NOTE=$THREADS_OPT"
    echo "RUN_SKIPPED=$skipped"
} >"$out/meta.env"
python3 scripts/performance_report.py --data "$out" --out docs/performance.md --peers build/peers/peers.md
