#!/usr/bin/env bash
# An example built with floe::mpi prints under mpirun -np 2 and -np 3 the JSON object of one
# process: every number but the wall time byte for byte, the energy ledger's terms to 1e-6
# (mpi_numbers.sh); only rank 0 prints; a bad option gives one error line and exit code 2.
#   json_mpi.sh MPIEXEC EXAMPLE WORK_DIR [MPIEXEC_FLAGS...] -- [OPTIONS OF THE RUN]
set -euo pipefail
. "$(dirname "${BASH_SOURCE[0]}")/work_dir.sh"
. "$(dirname "${BASH_SOURCE[0]}")/mpi_numbers.sh"
start_mpi_script "$@"

"${example}" "${run[@]}" --threads 1 >one.json
for n in 2 3; do
    ranks "${n}" "${run[@]}" >"np${n}.json"
    [[ $(wc -l <"np${n}.json") == 1 ]] || fail "${n} ranks printed more than one line: $(cat "np${n}.json")"
    [[ "$(numbers "np${n}.json")" == "$(numbers one.json)" ]] ||
        fail "${n} ranks' numbers differ from one process's:"$'\n'"$(cat "np${n}.json")"$'\n'"$(cat one.json)"
    same_ledger "np${n}.json" one.json ||
        fail "${n} ranks' energy ledger differs from one process's:"$'\n'"$(cat "np${n}.json")"$'\n'"$(cat one.json)"
    echo "${n} ranks: the numbers of one process"
done

expect_one_error_on_ranks
