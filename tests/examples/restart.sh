#!/usr/bin/env bash
# A specimen example stopped by a signal and resumed from its checkpoint writes the same load
# curve and break log, byte for byte, as the run that was never stopped; a checkpoint that is
# truncated, corrupt, or of another scene is refused with exit code 2 and one line.
#   restart.sh EXAMPLE WORK_DIR SIGNAL [OPTIONS OF THE RUN]
# $RESUME_OPTIONS (words) go to the resumed run besides --restart: the options a checkpoint does
# not keep, such as a time limit that ends the run.
set -euo pipefail
example="$1"
work="$2"
signal="${3:-INT}"
shift 3
. "$(dirname "${BASH_SOURCE[0]}")/work_dir.sh"
enter_work_dir "${work}"
# default: d = 10 mm at 20 mm/s, ~40 k steps, a few seconds; bonds break after the stop
run=("$@")
((${#run[@]})) || run=(--d 0.01 --speed 0.02)
run+=(--quiet)


"${example}" "${run[@]}" --threads 1 --csv whole.csv --break-log whole_breaks.csv >whole.txt

# stopped by the signal once the first periodic checkpoint is there, on two threads
"${example}" "${run[@]}" --threads 2 --csv part.csv --break-log part_breaks.csv --checkpoint run.ckpt --every 20 \
    >part.txt 2>part.err &
pid=$!
for _ in $(seq 1 600); do
    [[ -f run.ckpt ]] && break
    sleep 0.05
done
[[ -f run.ckpt ]] || fail "no checkpoint appeared"
kill "-${signal}" "${pid}"
rc=0
wait "${pid}" || rc=$?
[[ ${rc} == 130 ]] || fail "the stopped run exited with ${rc}, not 130: $(cat part.err)"
grep -q "resume with --restart run.ckpt" part.err || fail "no resume hint: $(cat part.err)"
[[ -s part.csv ]] || fail "the stopped run wrote no curve"
stopped_rows=$(wc -l <part.csv)
whole_rows=$(wc -l <whole.csv)
((stopped_rows < whole_rows)) || fail "the run was not stopped before its end (${stopped_rows} rows)"
[[ ! -f run.ckpt.tmp ]] || fail "a temporary checkpoint was left behind"

# resumed on one thread: the whole curve and break log, bit for bit
read -r -a resume <<<"${RESUME_OPTIONS:-}"
"${example}" --restart run.ckpt "${resume[@]}" --threads 1 --quiet --csv part.csv --break-log part_breaks.csv >resumed.txt
cmp whole.csv part.csv || fail "the resumed curve differs from the uninterrupted one"
cmp whole_breaks.csv part_breaks.csv || fail "the resumed break log differs from the uninterrupted one"
(($(wc -l <whole_breaks.csv) > 5)) || fail "too few breaks to compare"
echo "stopped after $((stopped_rows - 1)) of $((whole_rows - 1)) samples; resumed: curve and break log identical"

expect_refusal() { # message-substring, then the example's arguments
    local want="$1"
    shift
    local rc=0
    "${example}" "$@" --quiet >/dev/null 2>err.txt || rc=$?
    [[ ${rc} == 2 ]] || fail "$* exited with ${rc}, not 2: $(cat err.txt)"
    [[ $(wc -l <err.txt) == 1 ]] || fail "$* printed more than one line: $(cat err.txt)"
    grep -q -- "${want}" err.txt || fail "$*: expected '${want}' in: $(cat err.txt)"
}
size=$(stat -c %s run.ckpt)
head -c $((size - 1000)) run.ckpt >cut.ckpt
expect_refusal "is truncated" --restart cut.ckpt
cp run.ckpt flipped.ckpt
printf '\x55' | dd of=flipped.ckpt bs=1 seek=$((size / 2)) conv=notrunc status=none
expect_refusal "do not match the hash" --restart flipped.ckpt
cp run.ckpt version.ckpt
printf '\x63' | dd of=version.ckpt bs=1 seek=8 conv=notrunc status=none
expect_refusal "format version 99" --restart version.ckpt
expect_refusal "cannot read" --restart missing.ckpt
expect_refusal "a restart continues that run" --restart run.ckpt --d 0.02
echo "refused: truncated, flipped bytes, another version, missing file, changed options"
