# Shared by the examples' MPI test scripts (sourced): what of a JSON line must match one
# process's byte for byte (`numbers`: all but the wall time and the energy ledger) and the
# ledger's terms, which over the ranks are summed in another order (`same_ledger`: each within
# 1e-6 of the larger, as printed with 9 digits; docs/parallel.md).
#   . "$(dirname "${BASH_SOURCE[0]}")/mpi_numbers.sh"

numbers() { sed -E 's/"wall_seconds": [^,]*, //; s/"energy": \{[^}]*\}, ?//' "$1"; }
# the energy object's numbers, one per line
ledger() { sed -E 's/.*"energy": \{([^}]*)\}.*/\1/' "$1" | tr ',' '\n' | sed -E 's/.*: //'; }
same_ledger() { # file, file
    grep -q '"energy": {' "$1" && grep -q '"energy": {' "$2" || return 1
    paste <(ledger "$1") <(ledger "$2") | awk '
        { a = $1 + 0; b = $2 + 0; d = a - b; if (d < 0) d = -d; m = a < 0 ? -a : a; n = b < 0 ? -b : b;
          if (n > m) m = n; if (d > 1e-6 * m) bad = 1 }
        END { exit bad }'
}

# The scripts' start, from their arguments MPIEXEC PROGRAM WORK_DIR [MPIEXEC_FLAGS...] --
# [OPTIONS OF THE RUN]: sets `mpiexec`, `example`, `flags` and `run` (with --quiet --json), and
# enters a fresh WORK_DIR; `ranks N ARGS...` then runs the example on N ranks.
start_mpi_script() {
    mpiexec="$1"
    example="$2"
    local work="$3"
    shift 3
    split_flags "$@"
    run+=(--quiet --json)
    enter_work_dir "${work}"
}
ranks() { local n="$1"; shift; "${mpiexec}" "${flags[@]}" -n "${n}" "${example}" "$@"; }

# The launcher's flags up to "--" into the array `flags`, the run's options after it into `run`.
split_flags() {
    flags=()
    run=()
    while (($#)) && [[ "$1" != "--" ]]; do
        flags+=("$1")
        shift
    done
    (($#)) && shift
    run=("$@")
}

# Bad input under mpirun: one error line (rank 0's) and exit code 2. `ranks N ARGS...` must run
# the example on N ranks.
expect_one_error_on_ranks() {
    local rc=0
    ranks 2 --d -1 >/dev/null 2>err.txt || rc=$?
    [[ ${rc} == 2 ]] || fail "a bad option on 2 ranks exited with ${rc}, not 2: $(cat err.txt)"
    [[ $(grep -c '^error:' err.txt) == 1 ]] || fail "a bad option on 2 ranks printed not one error line: $(cat err.txt)"
    echo "a bad option on 2 ranks: one error line, exit code 2"
}
