#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# Measures floe's speed and writes docs/performance.md (tables made by
# scripts/performance_report.py from the raw results in build/performance/).
#
#   scripts/performance.sh [--quick] [--peers] [--fracture] [--build-dir DIR] [--baseline REV]
#
# 1. builds floe_bench and three_point_bending with the release preset (FLOE_SIMD=auto: the
#    machine's own SIMD level), and the yardstick bench/limits/bond_kernel_limit.cpp as its top
#    comment says (g++ -O3 -march=native);
# 2. with --peers, runs scripts/peers.sh --out build/peers first;
# 3. runs the kernel, specimen and granular-box benchmarks of floe_bench as JSON
#    (3 repetitions, medians) into build/performance/{kernels,specimens,boxes}.json, with
#    rounds of the yardstick at the d = 5 and 2.5 mm beam sizes before, between and after them
#    (build/performance/limit.txt; the report takes the best round of each size);
# 4. compiles bench/step_driver.cpp against the headers of REV (default 98091e6, before
#    the rewrite ef3660f) and against this tree, both with the build's SIMD flags (from its
#    compile_commands.json), runs them alternately and records the rates in
#    build/performance/rewrite.txt;
# 5. runs the full default bending test at d = 20, 10, 5, 2.5 mm
#    (build/performance/full_runs/*.json);
# 6. with --fracture, times the d = 2.5 mm bending test to fracture on two threads,
#    `three_point_bending --d 0.0025 --threads 2 --json`, with the constant drive and with
#    `--drive adaptive` (build/performance/fracture/; a refused option is reported "not run");
# 7. writes docs/performance.md, with build/peers/peers.md when it exists.
#
# --quick: one repetition, shorter benchmark runs, fewer driver and yardstick rounds and no
# d = 2.5 mm full run (minutes instead of about half an hour on two cores; --fracture adds its
# two runs all the same). --build-dir DIR: build there instead of build/release (configured
# from the release preset all the same). RUN_DS="0.02 0.01" picks the full runs' sizes (m).
set -euo pipefail

root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
cd "$root"

quick=0
peers=0
fracture=0
build_dir=""
baseline=98091e6
usage() { sed -n '3,30p' "$0" | sed 's/^# \{0,1\}//'; }
while [[ $# -gt 0 ]]; do
    case "$1" in
        --quick) quick=1 ;;
        --peers) peers=1 ;;
        --fracture) fracture=1 ;;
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
[[ $fracture == 1 ]] && command_line+=" --fracture"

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
cxx=${CXX:-g++}
limit_cxx="$cxx -O3 -march=native"
log "yardstick: $limit_cxx bench/limits/bond_kernel_limit.cpp"
# shellcheck disable=SC2086
$limit_cxx -o "$out/bond_kernel_limit" bench/limits/bond_kernel_limit.cpp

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
# The yardstick at the beam sizes its top comment gives (NX ROWS; STEPS so that a run takes
# about a second): one round before, between and after the benchmarks, so that the machine's
# state when floe ran is in the best of them.
limit_round=0
run_limit() {
    limit_round=$((limit_round + 1))
    for size in "5mm 140 16 8000" "2.5mm 280 32 2000"; do
        read -r label nx rows steps <<<"$size"
        line=$("$out/bond_kernel_limit" "$nx" "$rows" "$steps")
        echo "$label $limit_round $line" | tee -a "$out/limit.txt" >&2
    done
}
run_limit
run_bench kernels '^(bond_kernel|contact_loop|verlet_build|cell_list_build|integrate)<'
[[ $quick == 1 ]] || run_limit
run_bench specimens '^(bending_step|compression_step)<'
run_limit
run_bench boxes '^box_step<'
[[ $quick == 1 ]] || run_limit

# --- 4. the rewrite against its baseline -----------------------------------------------
log "step driver: $baseline against this tree"
base_dir=$out/baseline
mkdir -p "$base_dir"
git archive "$baseline" include | tar -x -C "$base_dir"
eigen_flags=$(pkg-config --cflags eigen3 2>/dev/null || echo -I/usr/include/eigen3)
# the SIMD level's flags of the build (FLOE_SIMD; -ffp-contract=off and the like), taken from a
# floe_bench source's compile command, so that both drivers are built at the level floe_bench is
simd_flags=$(python3 - "$build_dir/compile_commands.json" <<'PY'
import json, shlex, sys
try:
    commands = json.load(open(sys.argv[1]))
except OSError:
    sys.exit(0)
for entry in commands:
    if "/bench/" in entry["file"]:
        words = shlex.split(entry.get("command", "")) or entry.get("arguments", [])
        print(" ".join(w for w in words if w.startswith("-m") or w in
                       ("-ffp-contract=off", "-fno-tree-slp-vectorize")))
        break
PY
)
driver_flags="-O3 -DNDEBUG -std=c++20 $simd_flags"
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
if [[ -n ${RUN_DS+x} ]]; then
    skipped=$(for d in 0.02 0.01 0.005 0.0025; do [[ " $RUN_DS " == *" $d "* ]] || printf '%s ' "$d"; done)
    skipped=${skipped% }
    run_ds=$RUN_DS
fi
for d in $run_ds; do
    log "three_point_bending --d $d $THREADS_OPT"
    # shellcheck disable=SC2086
    "$bending_bin" --d "$d" --json --quiet $THREADS_OPT >"$out/full_runs/bending_d$d.json"
done

# --- 6. bending to fracture, d = 2.5 mm, two threads -------------------------------------
# Wall seconds of the whole process (set-up included), constant drive and --drive adaptive; an
# option the example refuses (exit code 2) leaves its .refused file with the error line.
if [[ $fracture == 1 ]]; then
    mkdir -p "$out/fracture"
    for drive in constant adaptive; do
        args=(--d 0.0025 --threads 2 --json)
        [[ $drive == adaptive ]] && args+=(--drive adaptive)
        log "three_point_bending ${args[*]}"
        start=$(date +%s.%N)
        status=0
        "$bending_bin" "${args[@]}" >"$out/fracture/$drive.json" 2>"$out/fracture/$drive.log" || status=$?
        end=$(date +%s.%N)
        if [[ $status == 2 ]]; then
            grep -m1 '^error' "$out/fracture/$drive.log" >"$out/fracture/$drive.refused" || echo "exit code 2" >"$out/fracture/$drive.refused"
            rm -f "$out/fracture/$drive.json"
        else
            awk -v a="$start" -v b="$end" -v s="$status" 'BEGIN { printf "wall_s=%.3f exit=%d\n", b - a, s }' \
                >"$out/fracture/$drive.time"
        fi
    done
fi

# --- 7. report ---------------------------------------------------------------------------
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
    echo "LIMIT_CXX=$limit_cxx"
    echo "FLOE_SIMD=$(sed -n 's/^FLOE_SIMD:STRING=//p' "$build_dir/CMakeCache.txt")"
    echo "FRACTURE=$fracture"
} >"$out/meta.env"
python3 scripts/performance_report.py --data "$out" --out docs/performance.md --peers build/peers/peers.md
