#!/usr/bin/env bash
# ice_structure over MPI ranks (mpirun -np N, examples/ice_structure.cpp with floe::mpi) reports
# the numbers of one process (the JSON object, all but the wall time), with its load record and
# break log byte for byte, on 2 and 3 ranks; a checkpoint written on 2 ranks resumes on 3 ranks
# and in one process with the numbers of the run that was never interrupted; only rank 0 prints.
#   ice_mpi.sh MPIEXEC ICE_STRUCTURE WORK_DIR [MPIEXEC_FLAGS...]
set -euo pipefail
mpiexec="$1"
ice="$2"
work="$3"
shift 3
flags=("$@")
. "$(dirname "${BASH_SOURCE[0]}")/work_dir.sh"
. "$(dirname "${BASH_SOURCE[0]}")/mpi_numbers.sh"
enter_work_dir "${work}"

numbers() { sed -E 's/"wall_seconds": [^,]*, //' "$1"; }
ranks() { local n="$1"; shift; "${mpiexec}" "${flags[@]}" -n "${n}" "${ice}" "$@"; }

# a short sheet, 0.6 s: the slope meets it at 0.11 s and breaks it from 0.13 s on
run=(--length 8 --quiet --json)
"${ice}" "${run[@]}" --max-time 0.6 --threads 1 --csv one.csv --break-log one_breaks.csv >one.json
(($(wc -l <one_breaks.csv) > 5)) || fail "too few breaks to compare: $(cat one.json)"
for n in 2 3; do
    ranks "${n}" "${run[@]}" --max-time 0.6 --csv "np${n}.csv" --break-log "np${n}_breaks.csv" >"np${n}.json"
    [[ $(wc -l <"np${n}.json") == 1 ]] || fail "${n} ranks printed more than one line: $(cat "np${n}.json")"
    [[ "$(numbers "np${n}.json")" == "$(numbers one.json)" ]] ||
        fail "${n} ranks' numbers differ from one process's:"$'\n'"$(cat "np${n}.json")"$'\n'"$(cat one.json)"
    cmp one.csv "np${n}.csv" || fail "${n} ranks' load record differs from one process's"
    cmp one_breaks.csv "np${n}_breaks.csv" || fail "${n} ranks' break log differs from one process's"
    echo "${n} ranks: the numbers, load record and break log of one process"
done

ranks 2 "${run[@]}" --max-time 0.3 --checkpoint part.ckpt >part.json
[[ -s part.ckpt ]] || fail "2 ranks wrote no checkpoint"
ranks 3 --restart part.ckpt --max-time 0.6 --quiet --json --csv resumed3.csv >resumed3.json
"${ice}" --restart part.ckpt --max-time 0.6 --threads 1 --quiet --json >resumed1.json
[[ "$(numbers resumed3.json)" == "$(numbers one.json)" ]] ||
    fail "written on 2 ranks, resumed on 3: the numbers differ:"$'\n'"$(cat resumed3.json)"$'\n'"$(cat one.json)"
[[ "$(numbers resumed1.json)" == "$(numbers one.json)" ]] ||
    fail "written on 2 ranks, resumed in one process: the numbers differ:"$'\n'"$(cat resumed1.json)"
cmp one.csv resumed3.csv || fail "written on 2 ranks, resumed on 3: the load record differs"
echo "a checkpoint written on 2 ranks resumes on 3 ranks and in one process with the numbers of one run"

expect_one_error_on_ranks
