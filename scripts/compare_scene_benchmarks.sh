#!/usr/bin/env bash
# Every scene benchmark (bending_step, compression_step, box_step) of two floe_bench builds,
# alternating old, new, old, new, and the new speed over the old per benchmark and round:
#
#   scripts/compare_scene_benchmarks.sh OLD_FLOE_BENCH NEW_FLOE_BENCH [ROUNDS]
#
# (docs/performance-notes.md, "Every scene benchmark against the start of the round": OLD built
# from a worktree of the earlier commit with its own release preset.)
set -euo pipefail
old=${1:?old floe_bench}; new=${2:?new floe_bench}; rounds=${3:-2}
work=$(mktemp -d)
export OMP_WAIT_POLICY=passive
filter='^(bending_step|compression_step|box_step)'
for r in $(seq "$rounds"); do
    "$old" --benchmark_filter="$filter" --benchmark_min_time=0.2 --benchmark_format=json >"$work/old_$r.json" 2>/dev/null
    "$new" --benchmark_filter="$filter" --benchmark_min_time=0.2 --benchmark_format=json >"$work/new_$r.json" 2>/dev/null
done
python3 - "$work" "$rounds" <<'PY'
import json, sys
work, rounds = sys.argv[1], int(sys.argv[2])
def load(f):
    return {b["name"]: b["real_time"] for b in json.load(open(f))["benchmarks"]}
rows = {}
for r in range(1, rounds + 1):
    o, n = load(f"{work}/old_{r}.json"), load(f"{work}/new_{r}.json")
    for k in o.keys() & n.keys():
        rows.setdefault(k, []).append(o[k] / n[k])
print("| benchmark | new / old speed, per round |")
print("| --- | --- |")
for k in sorted(rows):
    print(f"| `{k}` | {', '.join(f'{x:.2f}' for x in rows[k])} |")
best = {k: max(v) for k, v in rows.items()}
print(f"\n{len(rows)} benchmarks; best round below 0.97: {sum(b < 0.97 for b in best.values())}; "
      f"range of the best rounds {min(best.values()):.2f} to {max(best.values()):.2f}")
PY
rm -rf "$work"
