#!/usr/bin/env bash
# A specimen example (three_point_bending, uniaxial_compression, built with floe::mpi) under
# mpirun -np N reports the numbers of one process on 2 and 3 ranks: the JSON object all but the
# wall time and the energy ledger byte for byte, the ledger's terms to 1e-6 (its sums run in
# another order over the ranks: docs/parallel.md), with the load curve and break log byte for
# byte. A checkpoint written on 2 ranks resumes on 3 ranks and in one process with those
# numbers; only rank 0 prints; a bad option gives one error line and exit code 2.
#   specimen_mpi.sh MPIEXEC EXAMPLE WORK_DIR [MPIEXEC_FLAGS...] -- [OPTIONS OF THE RUN]
set -euo pipefail
. "$(dirname "${BASH_SOURCE[0]}")/work_dir.sh"
. "$(dirname "${BASH_SOURCE[0]}")/mpi_numbers.sh"
start_mpi_script "$@"

compare() { # what, json, csv (or "")
    [[ $(wc -l <"$2") == 1 ]] || fail "$1 printed more than one line: $(cat "$2")"
    [[ "$(numbers "$2")" == "$(numbers one.json)" ]] ||
        fail "$1: the numbers differ from one process's:"$'\n'"$(cat "$2")"$'\n'"$(cat one.json)"
    same_ledger "$2" one.json || fail "$1: the energy ledger differs from one process's:"$'\n'"$(cat "$2")"$'\n'"$(cat one.json)"
    [[ -z "$3" ]] || cmp one.csv "$3" || fail "$1: the load curve differs from one process's"
}

"${example}" "${run[@]}" --threads 1 --csv one.csv --break-log one_breaks.csv >one.json
(($(wc -l <one_breaks.csv) > 5)) || fail "too few breaks to compare: $(cat one.json)"
grep -q '"failed": true' one.json || fail "the specimen did not fail: $(cat one.json)"
for n in 2 3; do
    ranks "${n}" "${run[@]}" --csv "np${n}.csv" --break-log "np${n}_breaks.csv" >"np${n}.json"
    compare "${n} ranks" "np${n}.json" "np${n}.csv"
    cmp one_breaks.csv "np${n}_breaks.csv" || fail "${n} ranks' break log differs from one process's"
    echo "${n} ranks: the numbers, load curve and break log of one process"
done

# a checkpoint every 10 samples; the last one before the end resumes
ranks 2 "${run[@]}" --checkpoint part.ckpt --every 10 >part.json
[[ -s part.ckpt ]] || fail "2 ranks wrote no checkpoint"
ranks 3 --restart part.ckpt --quiet --json --csv resumed3.csv >resumed3.json
"${example}" --restart part.ckpt --threads 1 --quiet --json --csv resumed1.csv >resumed1.json
compare "written on 2 ranks, resumed on 3" resumed3.json resumed3.csv
compare "written on 2 ranks, resumed in one process" resumed1.json resumed1.csv
echo "a checkpoint written on 2 ranks resumes on 3 ranks and in one process with the numbers of one run"

expect_one_error_on_ranks
