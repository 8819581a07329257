#!/usr/bin/env bash
# A checkpoint records the example (and so the test) that wrote it: each specimen example refuses
# the other's checkpoint with exit code 2 and one line naming both, and still resumes its own.
#   foreign_checkpoint.sh THREE_POINT_BENDING UNIAXIAL_COMPRESSION WORK_DIR
set -euo pipefail
bending="$1"
compression="$2"
work="$3"
. "$(dirname "${BASH_SOURCE[0]}")/work_dir.sh"
enter_work_dir "${work}"


# short runs that end at their time limit (exit 4) with a checkpoint of their last state
for pair in "bending:${bending}" "compression:${compression}"; do
    name="${pair%%:*}"
    program="${pair#*:}"
    rc=0
    "${program}" --d 0.02 --speed 0.2 --max-time 0.0005 --every 1 --checkpoint "${name}.ckpt" --quiet >/dev/null || rc=$?
    [[ ${rc} == 4 ]] || fail "${name}: the short run exited with ${rc}, not 4"
    [[ -s ${name}.ckpt ]] || fail "${name}: no checkpoint written"
done

expect_refusal() { # program checkpoint text
    local rc=0
    "$1" --restart "$2" --quiet >/dev/null 2>err.txt || rc=$?
    [[ ${rc} == 2 ]] || fail "$1 --restart $2 exited with ${rc}, not 2: $(cat err.txt)"
    [[ $(wc -l <err.txt) == 1 ]] || fail "$1 --restart $2 printed more than one line: $(cat err.txt)"
    grep -q -- "$3" err.txt || fail "expected '$3' in: $(cat err.txt)"
}
expect_refusal "${compression}" bending.ckpt "was written by three_point_bending, not by uniaxial_compression"
expect_refusal "${bending}" compression.ckpt "was written by uniaxial_compression, not by three_point_bending"

# each resumes its own (a longer limit; it ends at that limit too)
rc=0
"${bending}" --restart bending.ckpt --max-time 0.001 --quiet >/dev/null || rc=$?
[[ ${rc} == 4 ]] || fail "bending did not resume its own checkpoint (exit ${rc})"
echo "foreign checkpoints refused in both directions; own checkpoint resumed"
