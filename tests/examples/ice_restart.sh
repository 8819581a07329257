#!/usr/bin/env bash
# ice_structure resumed from the checkpoint a shorter run wrote at its end reports the same
# numbers (the JSON object, all but the wall time), load record and break log, byte for byte, as
# one run of the whole time: the checkpoint keeps the water, the walls with their load
# statistics (step_peak_Fx) and the example's own record and crack log. A --config file gives
# the run its options on the command line give. A checkpoint of another example, a file that
# is not a checkpoint, a changed option and a --restart inside a config file are refused with
# exit code 2 and one line.
#   ice_restart.sh ICE_STRUCTURE THREE_POINT_BENDING WORK_DIR
set -euo pipefail
ice="$1"
bending="$2"
work="$3"
. "$(dirname "${BASH_SOURCE[0]}")/work_dir.sh"
enter_work_dir "${work}"

numbers() { sed -E 's/"wall_seconds": [^,]*, //' "$1"; }

# a short sheet, 0.6 s: the slope meets it at 0.11 s, the first crack at 0.13 s
run=(--length 8 --quiet --json)
"${ice}" "${run[@]}" --max-time 0.6 --threads 1 --csv whole.csv --break-log whole_breaks.csv >whole.json
# half the time; the last checkpoint is that of the end (150 samples, not a multiple of 40)
"${ice}" "${run[@]}" --max-time 0.3 --threads 1 --checkpoint part.ckpt --every 40 >part.json
[[ -s part.ckpt ]] || fail "the first part wrote no checkpoint"
grep -q '"cracks": \[{' part.json || fail "no crack before the checkpoint: $(cat part.json)"
"${ice}" --restart part.ckpt --max-time 0.6 --threads 1 --quiet --json --csv resumed.csv \
    --break-log resumed_breaks.csv >resumed.json
[[ "$(numbers part.json)" != "$(numbers whole.json)" ]] || fail "the two parts gave the same numbers"
[[ "$(numbers resumed.json)" == "$(numbers whole.json)" ]] ||
    fail "the resumed run's numbers differ from the uninterrupted run's:"$'\n'"$(cat resumed.json)"$'\n'"$(cat whole.json)"
cmp whole.csv resumed.csv || fail "the resumed load record differs from the uninterrupted one"
cmp whole_breaks.csv resumed_breaks.csv || fail "the resumed break log differs from the uninterrupted one"
(($(wc -l <whole_breaks.csv) > 5)) || fail "too few breaks to compare"
echo "resumed at t = 0.3 s: the same numbers, load record and break log as one run to 0.6 s"

# the options of the first part from a file, the thread count from the command line
printf '{"length": 8, "max-time": 0.3, "quiet": true, "json": true}\n' >part.json.cfg
"${ice}" --config part.json.cfg --threads 1 >config.json
[[ "$(numbers config.json)" == "$(numbers part.json)" ]] || fail "the --config run differs: $(cat config.json)"
echo "--config: the same numbers as the options on the command line"

expect_refusal() { # message-substring, then the example's arguments
    local want="$1"
    shift
    local rc=0
    "${ice}" "$@" --quiet >/dev/null 2>err.txt || rc=$?
    [[ ${rc} == 2 ]] || fail "$* exited with ${rc}, not 2: $(cat err.txt)"
    [[ $(wc -l <err.txt) == 1 ]] || fail "$* printed more than one line: $(cat err.txt)"
    grep -q -- "${want}" err.txt || fail "$*: expected '${want}' in: $(cat err.txt)"
}
rc=0
"${bending}" --d 0.02 --speed 0.2 --max-time 0.0005 --every 1 --checkpoint bending.ckpt --quiet >/dev/null || rc=$?
[[ ${rc} == 4 && -s bending.ckpt ]] || fail "the bending run wrote no checkpoint (exit ${rc})"
expect_refusal "was written by three_point_bending, not by ice_structure" --restart bending.ckpt
expect_refusal "is not a floe checkpoint" --restart whole.csv
expect_refusal "a restart continues that run" --restart part.ckpt --angle 60
printf '{"restart": "part.ckpt"}\n' >restart.json.cfg
expect_refusal "restart belongs on the command line" --config restart.json.cfg
echo "refused: a bending checkpoint, a CSV file, a changed option, --restart in a config file"
