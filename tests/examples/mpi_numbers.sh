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
