#!/usr/bin/env bash
# Regenerates docs/trade-offs.md: builds the trade_study tool (tools/trade_study/) and the test
# suite (Release), runs the stability-at-the-extremes tests (ctest label `stability`) for their
# measured values, then the trade study, which appends them as the page's last section, after the
# level-ice scene's section (docs/trade-offs/ice_structure.md, from scripts/ice_trade_study.py).
#
#   scripts/trade_study.sh [--quick] [--build-dir DIR] [other trade_study options]
#
# --quick leaves out d = 2.5 mm (about an hour less on one core); see `trade_study --help`.
set -euo pipefail

cd "$(dirname "${BASH_SOURCE[0]}")/.."

build=build/release
args=()
while (($#)); do
    case "$1" in
    --build-dir)
        build="$2"
        shift 2
        ;;
    *)
        args+=("$1")
        shift
        ;;
    esac
done

cmake --preset release -B "${build}" >/dev/null
cmake --build "${build}" --target floe_tests floe_tool_trade_study

# the stability tests, with their MESSAGE lines: one table row per measured value
section="$(mktemp)"
trap 'rm -f "${section}"' EXIT
log="$("${build}/tests/floe_tests" -ts=stability -s 2>&1)" || {
    echo "error: the stability tests failed; see: ${build}/tests/floe_tests -ts=stability" >&2
    exit 1
}
{
    echo "## Stability at the extremes"
    echo
    echo "Measured by the tests of \`ctest -L stability\` (tests/stability/), which assert each value"
    echo "against the tolerance in the test; the rows are their messages, as this script found them"
    echo "when it regenerated the page. docs/model.md (\"Integration and time step\") explains the"
    echo "time-step bound and the resolution check."
    echo
    echo "| test | measured |"
    echo "| --- | --- |"
    printf '%s\n' "${log}" | awk '
        /^TEST CASE:/ { sub(/^TEST CASE: +/, ""); test = $0; gsub(/\|/, "\\|", test); next }
        /: MESSAGE: / { sub(/^.*: MESSAGE: /, ""); gsub(/\|/, "\\|", $0); print "| " test " | " $0 " |" }'
} >"${section}"

ice=()
[[ -f docs/trade-offs/ice_structure.md ]] && ice=(--append docs/trade-offs/ice_structure.md)
"${build}/tools/trade_study" "${ice[@]+"${ice[@]}"}" --append "${section}" "${args[@]+"${args[@]}"}"
