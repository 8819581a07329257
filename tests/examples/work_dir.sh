# Shared by the example test scripts (sourced): a fresh work directory to run in, and how a
# check fails (one FAIL line on stderr, exit 1).
#   . "$(dirname "${BASH_SOURCE[0]}")/work_dir.sh"; enter_work_dir DIR

enter_work_dir() {
    rm -rf "$1"
    mkdir -p "$1"
    cd "$1"
}

fail() {
    echo "FAIL: $*" >&2
    exit 1
}
