#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
"""Writes docs/performance.md from what scripts/performance.sh measured.

Inputs (all under --data, build/performance by default):
  kernels.json, specimens.json, boxes.json   floe_bench --benchmark_format=json output
  rewrite.txt      lines "<label> <old|new> <round> key=value ..." from bench/step_driver.cpp
  full_runs/*.json three_point_bending --json output, one file per d
  limit.txt        lines "<5mm|2.5mm> <round> <bench/limits/bond_kernel_limit.cpp output>"
  fracture/        constant.json / adaptive.json (three_point_bending --d 0.0025 --threads 2 --json)
                   with <drive>.time ("wall_s=... exit=..."), or <drive>.refused (the error line)
  meta.env         KEY=VALUE lines: MACHINE, CORES, DATE, COMMIT, COMMAND, BASELINE, QUICK, ...
Optional: --peers FILE (build/peers/peers.md), included as it is; its floe / Yade ratios on the
bending beam also fill the targets table.
"""

import argparse
import json
import math
import os
import re
import statistics
import sys

# Targets: at least (rates, ratios) or at most (wall times).
TARGET_OVER_LIMIT = 1.0         # 2D bonded beam, Hertz, double, 1 thread: bond-steps/s over the yardstick's
TARGET_FLOAT_OVER_DOUBLE = 1.4  # same scene, float over double, bond-steps/s
TARGET_THREAD_SCALING = 1.8     # same scene, 2 threads over 1
TARGET_3D_BOND_STEPS = 4e7      # 3D bonded beam, Hertz, double, 1 thread, bond-steps/s
TARGET_OVER_YADE = 20.0         # floe over Yade on the bending beam, one thread each (scripts/peers.sh)
TARGET_FRACTURE_CONSTANT_S = 300.0  # d = 2.5 mm bending to fracture, 2 threads, constant drive: wall s, less than
TARGET_FRACTURE_ADAPTIVE_S = 60.0   # the same with --drive adaptive

# The earlier targets, kept in their own table for comparison.
EARLIER_2D_BOND_STEPS = 5e7      # 2D bending d = 2.5 mm, double, one thread, bond-steps/s
EARLIER_THREAD_SCALING = 1.7     # two threads over one, same case
EARLIER_3D_BOND_STEPS = 1e7      # 3D bonded, bond-steps/s
EARLIER_FLOAT_OVER_DOUBLE = 1.3  # bond kernel, bonds/s


def load_env(path):
    env = {}
    if os.path.exists(path):
        with open(path) as f:
            for line in f:
                line = line.rstrip("\n")
                if "=" in line:
                    k, v = line.split("=", 1)
                    env[k] = v
    return env


NAME = re.compile(r"^(?P<family>[a-z_0-9]+)(?:<(?P<targs>[^>]*)>)?(?P<rest>.*)$")


def parse_name(run_name):
    m = NAME.match(run_name)
    family, targs, rest = m.group("family"), m.group("targs"), m.group("rest")
    args = [a.strip() for a in targs.split(",")] if targs else []
    kv = {}
    for part in rest.split("/"):
        if ":" in part:
            k, v = part.split(":", 1)
            kv[k] = v
        elif part:
            kv.setdefault("_plain", []).append(part)
    return family, args, kv


def load_bench(paths):
    """run_name -> record with the median over repetitions (or the single run) and the error."""
    runs = {}
    for path in paths:
        if not os.path.exists(path):
            continue
        with open(path) as f:
            data = json.load(f)
        for b in data.get("benchmarks", []):
            rn = b.get("run_name", b["name"])
            rec = runs.setdefault(rn, {"iterations": [], "median": None, "error": None})
            if b.get("error_occurred"):
                rec["error"] = b.get("error_message", "error")
                continue
            if b.get("run_type") == "aggregate":
                if b.get("aggregate_name") == "median":
                    rec["median"] = b
            else:
                rec["iterations"].append(b)
    out = {}
    for rn, rec in runs.items():
        family, targs, kv = parse_name(rn)
        row = {"family": family, "targs": targs, "kv": kv, "error": rec["error"], "name": rn}
        src = rec["median"]
        if src is None and rec["iterations"]:
            its = rec["iterations"]
            src = {k: statistics.median([i[k] for i in its]) for k in its[0]
                   if isinstance(its[0][k], (int, float)) and not isinstance(its[0][k], bool)}
            src["time_unit"] = its[0].get("time_unit", "ns")
        row["data"] = src
        out[rn] = row
    return out


def fmt_rate(v):
    if v is None or (isinstance(v, float) and math.isnan(v)):
        return "n/a"
    for div, suffix in ((1e9, "G"), (1e6, "M"), (1e3, "k")):
        if abs(v) >= div:
            return f"{v / div:.3g} {suffix}"
    return f"{v:.3g}"


def fmt_ratio(v):
    return "n/a" if v is None else f"{v:.2f}"


def fmt_count(v):
    return "n/a" if v is None else f"{int(round(v))}"


def get(row, key):
    if row is None or row["data"] is None:
        return None
    return row["data"].get(key)


def time_us(row):
    if row is None or row["data"] is None:
        return None
    t = row["data"].get("real_time")
    unit = row["data"].get("time_unit", "ns")
    scale = {"ns": 1e-3, "us": 1.0, "ms": 1e3, "s": 1e6}[unit]
    return None if t is None else t * scale


def ratio(a, b):
    return None if a is None or b is None or b == 0 else a / b


def scalar_of(dim_alias):
    return "float" if dim_alias.endswith("_f") else "double"


def dim_of(dim_alias):
    return "2D" if dim_alias.startswith("disk") else "3D"


def table(header, rows):
    lines = ["| " + " | ".join(header) + " |", "| " + " | ".join("---" for _ in header) + " |"]
    lines += ["| " + " | ".join(str(c) for c in r) + " |" for r in rows]
    return "\n".join(lines)


def find(bench, family, targs, **kv):
    for row in bench.values():
        if row["family"] != family or row["targs"] != targs:
            continue
        if all(row["kv"].get(k) == str(v) for k, v in kv.items()):
            return row
    return None


def errors_note(bench):
    bad = [(r["name"], r["error"]) for r in bench.values() if r["error"]]
    if not bad:
        return ""
    lines = ["", "Benchmarks that reported an error (not in the tables):", ""]
    lines += [f"- `{n}`: {e}" for n, e in sorted(bad)]
    return "\n".join(lines) + "\n"


def kernel_section(bench):
    kernels = ("bond_kernel", "contact_loop", "verlet_build", "cell_list_build", "integrate")
    what = {"bond_kernel": "bonds", "contact_loop": "touching pairs", "verlet_build": "particles",
            "cell_list_build": "particles", "integrate": "particles"}
    rows = []
    for row in sorted(bench.values(), key=lambda r: (kernels.index(r["family"]) if r["family"] in kernels else 99,
                                                     r["name"])):
        if row["family"] not in kernels or row["error"] or row["data"] is None:
            continue
        args = ", ".join(row["targs"])
        size = "/".join(f"{k}={v}" for k, v in row["kv"].items() if k != "_plain") or \
            "/".join(row["kv"].get("_plain", []))
        rows.append([row["family"], args, size, what[row["family"]], fmt_rate(get(row, "items_per_second")),
                     f"{time_us(row):.1f}"])
    out = ["## Kernel microbenchmarks", "",
           "Items per second of one kernel alone (bench/contact.bench.cpp, neighbor.bench.cpp, scene.bench.cpp's "
           "`integrate`, specimen.bench.cpp's `bond_kernel` on the loaded bending beam; `d_um` is the particle "
           "diameter in micrometres).", ""]
    out.append(table(["kernel", "policies", "size", "items", "items/s", "us per call"], rows))
    # float over double of the bond kernel
    frows = []
    for dim in ("disk", "sphere"):
        for row in sorted(bench.values(), key=lambda r: r["name"]):
            if row["family"] != "bond_kernel" or row["targs"] != [dim + "_d"] or row["error"]:
                continue
            d = row["kv"].get("d_um")
            fl = find(bench, "bond_kernel", [dim + "_f"], d_um=d)
            r = ratio(get(fl, "items_per_second"), get(row, "items_per_second"))
            frows.append([dim_of(dim), f"{int(d) / 1000:g}", fmt_rate(get(row, "items_per_second")),
                          fmt_rate(get(fl, "items_per_second")), fmt_ratio(r)])
    out += ["", "Bond kernel, float over double (bonds per second, the same bonds in both: `bond_specimen`'s "
            "touching tolerance follows the scalar's round-off). A float pack holds twice the lanes of a double "
            "one, but the loops' gathers and scatters go lane by lane; see docs/performance-notes.md, \"Float "
            "against double\":", "",
            table(["dim", "d (mm)", "double bonds/s", "float bonds/s", "float / double"], frows), ""]
    return "\n".join(out)


def specimen_rows(bench):
    rows = []
    for fam in ("bending_step", "compression_step"):
        for row in bench.values():
            if row["family"] != fam or row["data"] is None and not row["error"]:
                continue
            contact = row["targs"][1] if len(row["targs"]) > 1 else "hertz"
            rows.append((fam, row["targs"][0], contact, int(row["kv"].get("d_um", 0)), int(row["kv"].get("nthreads", 1)),
                         row))
    return rows


def scene_section(bench):
    rows = specimen_rows(bench)
    keyed = {(f, dm, c, d, t): r for f, dm, c, d, t, r in rows}
    cases = sorted({(f, dm, c, d) for f, dm, c, d, t, r in rows},
                   key=lambda k: (k[0], k[2] != "hertz", dim_of(k[1]), scalar_of(k[1]) == "float", -k[3]))
    body = []
    for f, dm, c, d in cases:
        one, two = keyed.get((f, dm, c, d, 1)), keyed.get((f, dm, c, d, 2))
        ref = one if one is not None and one["data"] is not None else two
        if ref is None or ref["data"] is None:
            continue
        p1, b1 = get(one, "items_per_second"), get(one, "bond_steps_per_s")
        p2, b2 = get(two, "items_per_second"), get(two, "bond_steps_per_s")
        test = "bending" if f == "bending_step" else "compression"
        body.append([test, dim_of(dm), scalar_of(dm), c, f"{d / 1000:g}", fmt_count(get(ref, "particles")),
                     fmt_count(get(ref, "bonds")), fmt_rate(p1), fmt_rate(b1), fmt_rate(p2), fmt_rate(b2),
                     fmt_ratio(ratio(b2, b1)), fmt_count(get(ref, "broken"))])
    out = ["## Scene steps", "",
           "One `simulation::step` of the loaded specimen (bench/specimen.bench.cpp: `bending_step`, "
           "`compression_step`), real time. Particle-steps/s counts the tools too; bond-steps/s = bonds x steps/s. "
           "`broken`: bonds broken during set-up and warm-up (none: the loops do the same work as in the "
           "intact beam).", "",
           table(["test", "dim", "scalar", "contact", "d (mm)", "particles", "bonds", "1 thread particle-steps/s",
                  "1 thread bond-steps/s", "2 threads particle-steps/s", "2 threads bond-steps/s", "2 / 1 threads",
                  "broken"], body), ""]
    # float over double on the steps
    frows = []
    for f, dm, c, d in cases:
        if not dm.endswith("_d") or c != "hertz":
            continue
        fl = dm[:-2] + "_f"
        for t in (1, 2):
            a, b = keyed.get((f, dm, c, d, t)), keyed.get((f, fl, c, d, t))
            if a is None or b is None:
                continue
            frows.append(["bending" if f == "bending_step" else "compression", dim_of(dm), f"{d / 1000:g}", t,
                          fmt_ratio(ratio(get(b, "items_per_second"), get(a, "items_per_second"))),
                          fmt_ratio(ratio(get(b, "bond_steps_per_s"), get(a, "bond_steps_per_s")))])
    out += ["Float over double, whole steps:", "",
            table(["test", "dim", "d (mm)", "threads", "float / double particle-steps/s",
                   "float / double bond-steps/s"], frows), ""]
    return "\n".join(out), keyed


def variants_section(bench, keyed):
    out = ["## Model only what the scene needs", ""]
    rows = []
    for (f, dm, c, d, t), r in sorted(keyed.items(), key=lambda kv: (dim_of(kv[0][1]), -kv[0][3], kv[0][4])):
        if c != "no_contact":
            continue
        h = keyed.get((f, dm, "hertz", d, t))
        rows.append([dim_of(dm), f"{d / 1000:g}", t, fmt_rate(get(h, "items_per_second")),
                     fmt_rate(get(r, "items_per_second")),
                     fmt_ratio(ratio(get(r, "items_per_second"), get(h, "items_per_second")))])
    out += ["Bonded beam (double) with `no_contact` against Hertz, particle-steps/s:", "",
            table(["dim", "d (mm)", "threads", "hertz", "no_contact", "no_contact / hertz"], rows), ""]
    boxes = [r for r in bench.values() if r["family"] == "box_step" and r["data"] is not None]

    def box(dim, bond, integ, n, g):
        return find(bench, "box_step", [dim, bond, integ], n=n, gravity=g)

    sizes = sorted({(r["targs"][0], int(r["kv"]["n"])) for r in boxes}, key=lambda k: (k[0], k[1]))
    rows = []
    for dim, n in sizes:
        nb0, pb0 = box(dim, "no_bond", "verlet", n, 0), box(dim, "pbond", "verlet", n, 0)
        nb1, pb1 = box(dim, "no_bond", "verlet", n, 1), box(dim, "pbond", "verlet", n, 1)
        eu = box(dim, "no_bond", "euler", n, 0)
        rows.append([dim_of(dim), fmt_count(get(nb0, "particles")), fmt_rate(get(nb0, "items_per_second")),
                     fmt_ratio(ratio(get(pb0, "items_per_second"), get(nb0, "items_per_second"))),
                     fmt_ratio(ratio(get(nb1, "items_per_second"), get(nb0, "items_per_second"))),
                     fmt_ratio(ratio(get(pb1, "items_per_second"), get(pb0, "items_per_second"))),
                     fmt_ratio(ratio(get(eu, "items_per_second"), get(nb0, "items_per_second")))])
    out += ["Dense granular box (`box_step`, double, Hertz, walls): free particle-steps/s of the plain case "
            "(`no_bond`, velocity Verlet, no gravity) and the others relative to it. 1.00 means the policy costs "
            "nothing.", "",
            table(["dim", "particles", "no_bond, verlet, no gravity", "parallel_bond (no bonds) / no_bond",
                   "gravity / none (no_bond)", "gravity / none (parallel_bond)", "symplectic Euler / Verlet"], rows),
            ""]
    return "\n".join(out)


LIMIT_RATE = re.compile(r"([0-9.]+(?:e[+-]?[0-9]+)?) bond-steps/s")


def load_limit(path):
    """Yardstick rounds: size label ("5mm", "2.5mm") -> the best bond-steps/s and the number of rounds."""
    best = {}
    if not os.path.exists(path):
        return best
    for line in open(path):
        parts = line.split(None, 2)
        m = LIMIT_RATE.search(line)
        if len(parts) < 3 or m is None:
            continue
        rate, rounds = best.get(parts[0], (0.0, 0))
        best[parts[0]] = (max(rate, float(m.group(1))), rounds + 1)
    return best


def peers_bending_ratios(path):
    """d in mm -> floe / Yade on the bending beam, from the table of scripts/peers.sh."""
    out = {}
    if not os.path.exists(path):
        return out
    for line in open(path):
        cells = [c.strip() for c in line.strip().strip("|").split("|")]
        m = re.match(r"bending d = ([0-9.]+) mm$", cells[0]) if len(cells) >= 9 else None
        if m and "Yade" in cells[1]:
            try:
                out[float(m.group(1))] = float(cells[8])
            except ValueError:
                pass
    return out


def load_fracture(directory):
    """drive -> {"wall": s or None, "json": dict or None, "refused": error line or None, "exit": code}."""
    out = {}
    for drive in ("constant", "adaptive"):
        rec = {"wall": None, "json": None, "refused": None, "exit": None}
        base = os.path.join(directory, drive)
        if os.path.exists(base + ".refused"):
            rec["refused"] = open(base + ".refused").read().strip() or "refused"
        if os.path.exists(base + ".time"):
            kv = dict(p.split("=", 1) for p in open(base + ".time").read().split() if "=" in p)
            rec["wall"] = float(kv["wall_s"]) if "wall_s" in kv else None
            rec["exit"] = int(kv["exit"]) if "exit" in kv else None
        try:
            with open(base + ".json") as f:
                rec["json"] = json.loads(f.read().strip().splitlines()[-1])
        except (OSError, ValueError, IndexError):
            pass
        if rec["wall"] is not None or rec["refused"] is not None:
            out[drive] = rec
    return out


MISS_REASONS = {
    "yardstick": "**2D beam against the yardstick**: the yardstick is the bond loop alone. The beam also runs the "
                 "Hertz law on its touching pairs, which are about half its listed pairs (the bonded neighbours in "
                 "compression by a few nanometres): 41 % of the step in the profile, while the same beam without "
                 "contacts (the `no_contact` rows below) runs at about the yardstick's rate. Computing those pairs inside the bond "
                 "loop was tried in two forms and measured no faster (docs/performance-notes.md, \"Wider lanes\"): "
                 "what they cost is the law's chain of square roots and divisions, not the loop around it.",
    "float": "**Float over double**: a float pack holds twice the lanes, which halves the laws' arithmetic, but the "
             "step is bound by the work per item that goes lane by lane (the gathers of both particles' fields, the "
             "scatter of each force and torque, the history writes, the break test), the same count in float "
             "(docs/performance-notes.md, \"Float against double\").",
    "threads": "**Two threads over one**: a barrier costs about 10 us on this virtual machine with the passive wait "
               "policy (under 1 us on bare metal) and a step has two; the per-particle sum in the one-thread order, "
               "the price of results that do not depend on the thread count, is about 12 % of the two-thread step; "
               "and the machine's two cores are not equally fast (635 against 792 us a step pinned to each), which "
               "caps the speed-up near 1.8 before any overhead (docs/performance-notes.md, \"Two threads\").",
    "3d": "**3D beam**: a 3D bond carries three components of force, twisting and bending moment and the rotation "
          "of both ends, about three times the arithmetic and the state of a 2D bond; the d = 5 mm beam's 35 MB of "
          "bond state streams from memory every step, which wider lanes do not change "
          "(docs/performance-notes.md, \"Wider lanes\").",
    "yade": "**Against Yade**: the ratio is floe's rate over Yade's on the same beam; floe's side is limited by the "
            "rows above (the contact law on the touching bonded pairs). 20 times Yade's rate here would need the "
            "beam at about the bare bond loop's speed.",
    "constant": "**Fracture at the constant drive**: the run at the paper's settings takes about two million steps "
                "(dt = 3.9e-7 s, half the stable step of this beam); even at 85 M bond-steps/s on two threads that "
                "is ten minutes. The target assumed about 500,000 steps of 1e-6 s, above this beam's stable step "
                "(7.8e-7 s) (docs/performance-notes.md, \"Two threads\").",
    "adaptive": "**Fracture with the adaptive drive**: its defaults keep every break at the drive's slow speed and "
                "E_s and sigma_f within 1 % of the constant drive at every d; a shorter ramp "
                "(`--drive-ramp 0.0075 --drive-margin 1.05`) cuts the d = 2.5 mm run by a third but lets the beam "
                "break while the drive is still slowing down, so it is not the default (docs/model.md, \"Shortening "
                "the slow phase in bending\").",
}


def misses_section(missed):
    if not missed:
        return ""
    return "\n".join(["### Where a target is missed, and why", ""] +
                      [f"- {MISS_REASONS[k]}" for k in MISS_REASONS if k in missed] + [""])


def targets_section(keyed, limit, peers, fracture, fracture_asked, limit_cxx):
    rows = []
    missed = set()

    def mark(key, r, target, below=False):
        if r is not None and (r >= target if below else r < target):
            missed.add(key)
    sizes = ((2500, "2.5mm"), (5000, "5mm"))
    for d, label in sizes:
        one = get(keyed.get(("bending_step", "disk_d", "hertz", d, 1)), "bond_steps_per_s")
        lim = limit.get(label, (None, 0))[0]
        r = ratio(one, lim)
        mark("yardstick", r, TARGET_OVER_LIMIT)
        rows.append([f"2D bonded beam, Hertz, d = {d / 1000:g} mm, double, 1 thread: bond-steps/s over the "
                     f"yardstick's ({fmt_rate(one)} / {fmt_rate(lim)})", f">= {TARGET_OVER_LIMIT:g}", fmt_ratio(r),
                     fmt_ratio(ratio(r, TARGET_OVER_LIMIT))])
    def beam_rate(scalar, d, threads):
        return get(keyed.get(("bending_step", scalar, "hertz", d, threads)), "bond_steps_per_s")

    for key, what, num, den, target in (
            ("float", "mm: float over double, bond-steps/s", ("disk_f", 1), ("disk_d", 1), TARGET_FLOAT_OVER_DOUBLE),
            ("threads", "mm, double: 2 threads over 1", ("disk_d", 2), ("disk_d", 1), TARGET_THREAD_SCALING)):
        for d, _ in sizes:
            r = ratio(beam_rate(num[0], d, num[1]), beam_rate(den[0], d, den[1]))
            mark(key, r, target)
            rows.append([f"same, d = {d / 1000:g} {what}", f">= {target:g}", fmt_ratio(r),
                         fmt_ratio(ratio(r, target))])
    for d in sorted({k[3] for k in keyed if k[:3] == ("bending_step", "sphere_d", "hertz")}, reverse=True):
        v = get(keyed.get(("bending_step", "sphere_d", "hertz", d, 1)), "bond_steps_per_s")
        mark("3d", v, TARGET_3D_BOND_STEPS)
        rows.append([f"3D bonded beam, Hertz, d = {d / 1000:g} mm, double, 1 thread: bond-steps/s",
                     f">= {fmt_rate(TARGET_3D_BOND_STEPS)}", fmt_rate(v), fmt_ratio(ratio(v, TARGET_3D_BOND_STEPS))])
    if peers:
        for d in sorted(peers, reverse=True):
            mark("yade", peers[d], TARGET_OVER_YADE)
            rows.append([f"floe over Yade, bending beam d = {d:g} mm, 1 thread each: bond-steps/s",
                         f">= {TARGET_OVER_YADE:g}", f"{peers[d]:.1f}", fmt_ratio(ratio(peers[d], TARGET_OVER_YADE))])
    else:
        rows.append(["floe over Yade, bending beam, 1 thread each: bond-steps/s", f">= {TARGET_OVER_YADE:g}",
                     "not run (scripts/peers.sh, or --peers)", "n/a"])
    for drive, target in (("constant", TARGET_FRACTURE_CONSTANT_S), ("adaptive", TARGET_FRACTURE_ADAPTIVE_S)):
        what = f"2D bending to fracture, d = 2.5 mm, 2 threads, {drive} drive: wall seconds"
        rec = fracture.get(drive)
        if rec is None:
            rows.append([what, f"< {target:g}", "not run" + ("" if fracture_asked else " (--fracture)"), "n/a"])
        elif rec["refused"] is not None:
            rows.append([what, f"< {target:g}", f"not run: three_point_bending refused it ({rec['refused']})", "n/a"])
        else:
            j = rec["json"] or {}
            note = ""
            if rec["exit"] not in (0, None) or not j.get("failed", False):
                note = f" (exit {rec['exit']}{', ' + j['end'] if 'end' in j else ''}: no fracture)"
            mark(drive, rec["wall"], target, below=True)
            rows.append([what, f"< {target:g}", f"{rec['wall']:.1f}{note}", fmt_ratio(ratio(rec["wall"], target))])
    return "\n".join(["## Against the targets", "",
                      "Rates and ratios meet their target at 1.00 or more in the last column, wall times (`< T`) at "
                      "less than 1.00. The yardstick is bench/limits/bond_kernel_limit.cpp (2D parallel bonds alone, "
                      "laid out as well as possible, no contacts), built with "
                      f"`{limit_cxx or 'g++ -O3 -march=native'}` and run at the beam sizes of "
                      "d = 5 and 2.5 mm in rounds between the benchmarks, the best round of each. The wall times are "
                      "those of the whole `three_point_bending --d 0.0025 --threads 2 --json` process, set-up "
                      "included.", "",
                      table(["quantity", "target", "measured", "measured / target"], rows), "",
                      misses_section(missed)])


def earlier_targets_section(keyed, bench):
    rows = []
    one = keyed.get(("bending_step", "disk_d", "hertz", 2500, 1))
    two = keyed.get(("bending_step", "disk_d", "hertz", 2500, 2))
    b1, b2 = get(one, "bond_steps_per_s"), get(two, "bond_steps_per_s")
    rows.append(["2D bending, d = 2.5 mm, double, 1 thread: bond-steps/s", fmt_rate(EARLIER_2D_BOND_STEPS), fmt_rate(b1),
                 fmt_ratio(ratio(b1, EARLIER_2D_BOND_STEPS))])
    s = ratio(b2, b1)
    rows.append(["same, 2 threads over 1", f"{EARLIER_THREAD_SCALING:g}", fmt_ratio(s),
                 fmt_ratio(ratio(s, EARLIER_THREAD_SCALING))])
    rows.append(["same, 2 threads: bond-steps/s", fmt_rate(EARLIER_THREAD_SCALING * EARLIER_2D_BOND_STEPS), fmt_rate(b2),
                 fmt_ratio(ratio(b2, EARLIER_THREAD_SCALING * EARLIER_2D_BOND_STEPS))])
    for d in (10000, 5000):
        for t in (1, 2):
            r = keyed.get(("bending_step", "sphere_d", "hertz", d, t))
            if r is None:
                continue
            v = get(r, "bond_steps_per_s")
            rows.append([f"3D bending, d = {d / 1000:g} mm, double, {t} thread{'s' if t > 1 else ''}: bond-steps/s",
                         fmt_rate(EARLIER_3D_BOND_STEPS), fmt_rate(v), fmt_ratio(ratio(v, EARLIER_3D_BOND_STEPS))])
    for dim in ("disk", "sphere"):
        for row in sorted(bench.values(), key=lambda r: r["name"]):
            if row["family"] != "bond_kernel" or row["targs"] != [dim + "_d"]:
                continue
            d = row["kv"].get("d_um")
            fl = find(bench, "bond_kernel", [dim + "_f"], d_um=d)
            r = ratio(get(fl, "items_per_second"), get(row, "items_per_second"))
            rows.append([f"bond kernel {dim_of(dim)}, d = {int(d) / 1000:g} mm: float / double bonds/s",
                         f"{EARLIER_FLOAT_OVER_DOUBLE:g}", fmt_ratio(r), fmt_ratio(ratio(r, EARLIER_FLOAT_OVER_DOUBLE))])
    return "\n".join(["## Against the earlier targets", "",
                      "Measured over target: 1.00 or more meets it.", "",
                      table(["quantity", "target", "measured", "measured / target"], rows), ""])


def simd_of(data):
    """The SIMD level and lanes of double the example binaries report in their --json, or None."""
    for sub in ("full_runs", "fracture"):
        directory = os.path.join(data, sub)
        if not os.path.isdir(directory):
            continue
        for name in sorted(os.listdir(directory)):
            if not name.endswith(".json"):
                continue
            try:
                with open(os.path.join(directory, name)) as f:
                    j = json.loads(f.read().strip().splitlines()[-1])
            except (OSError, ValueError, IndexError):
                continue
            if "simd" in j:
                return j["simd"], j.get("simd_lanes_double")
    return None


def rewrite_section(path, env):
    if not os.path.exists(path):
        return ""
    runs = {}
    for line in open(path):
        parts = line.split()
        if len(parts) < 4:
            continue
        label, build, rnd = parts[0], parts[1], parts[2]
        kv = dict(p.split("=", 1) for p in parts[3:] if "=" in p)
        runs.setdefault(label, {}).setdefault(int(rnd), {})[build] = kv
    rows = []
    for label, rounds in runs.items():
        ratios, old, new = [], [], []
        info = None
        for rnd in sorted(rounds):
            o, n = rounds[rnd].get("old"), rounds[rnd].get("new")
            if o is None or n is None:
                continue
            # the fastest batch: on a shared machine the least disturbed one
            old.append(float(o["bonds"]) / (float(o["min_us"]) * 1e-6))
            new.append(float(n["bonds"]) / (float(n["min_us"]) * 1e-6))
            ratios.append(new[-1] / old[-1])
            info = n
        if not ratios:
            continue
        dim = "2D" if info["dim"] == "2" else "3D"
        rows.append([dim, f"{float(info['d']) * 1000:g}", info["particles"], info["bonds"], len(ratios),
                     fmt_rate(statistics.median(old)), fmt_rate(statistics.median(new)),
                     fmt_ratio(statistics.median(ratios)), ", ".join(f"{r:.2f}" for r in ratios)])
    base = env.get("BASELINE", "98091e6")
    return "\n".join([
        "## Speed-up of the single-thread rewrite, measured in the same run", "",
        f"bench/step_driver.cpp compiled twice with `{env.get('DRIVER_CXX', 'g++ -O3 -DNDEBUG -std=c++20')}`, once "
        f"against the headers of commit {base} (before the staged loops of ef3660f) and once against this tree, "
        "then run alternately (old, new, old, new, ...) on the double bending beam, one thread. Each run: "
        f"`{env.get('DRIVER_ARGS', '')}`; its rate is that of its fastest batch (the least disturbed on a shared "
        "machine; the driver prints the median batch too, in build/performance/rewrite.txt). The speed-up is new over "
        "old per round, and the median over the rounds.", "",
        table(["dim", "d (mm)", "particles", "bonds", "rounds", f"{base} bond-steps/s", "now bond-steps/s",
               "median speed-up", "per round"], rows), ""])


def full_runs_section(directory, env):
    if not os.path.isdir(directory):
        return ""
    rows = []
    recs = []
    for name in os.listdir(directory):
        if not name.endswith(".json"):
            continue
        try:
            with open(os.path.join(directory, name)) as f:
                recs.append(json.load(f))
        except (OSError, ValueError):
            continue
    for r in sorted(recs, key=lambda r: -r["d"]):
        steps, wall = r.get("steps", 0), r.get("wall_seconds", 0.0)
        rows.append([f"{r['d'] * 1000:g}", r.get("threads", 1), r.get("particles"), r.get("bonds"), steps, f"{r.get('dt', 0):.3g}",
                     f"{wall:.1f}", fmt_rate(steps / wall if wall else None),
                     fmt_rate(steps * r.get("bonds", 0) / wall if wall else None),
                     f"{r.get('sigma_f_over_sigma_b', float('nan')):.3f}"])
    threads = env.get("RUN_THREADS_NOTE", "")
    threads = f", `{threads}`" if threads else ""
    skipped = env.get("RUN_SKIPPED", "")
    out = ["## Wall time of a full default bending run", "",
           "`three_point_bending --d D --json --quiet` at the paper's defaults (2D, double, 2 mm/s, run until the "
           f"load drops){threads}; `wall_seconds` from its JSON.", "",
           table(["d (mm)", "threads", "particles", "bonds", "steps", "dt (s)", "wall (s)", "steps/s", "bond-steps/s",
                  "sigma_f / sigma_b"], rows), ""]
    if skipped:
        out += [f"Not run this time: d = {skipped} m.", ""]
    return "\n".join(out)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--data", default="build/performance")
    ap.add_argument("--out", default="docs/performance.md")
    ap.add_argument("--peers", default="build/peers/peers.md")
    a = ap.parse_args()
    env = load_env(os.path.join(a.data, "meta.env"))
    bench = load_bench([os.path.join(a.data, n) for n in ("kernels.json", "specimens.json", "boxes.json")])
    if not bench:
        sys.exit(f"no benchmark results under {a.data}")

    simd = simd_of(a.data)
    setting = env.get("FLOE_SIMD") or "?"
    if simd is None:
        simd_text = f"SIMD level: not reported by the example binaries (FLOE_SIMD={setting})."
    else:
        simd_text = (f"SIMD level: {simd[0]} ({simd[1]} doubles a lane pack; FLOE_SIMD={setting}), as "
                     "three_point_bending's `--json` reports it; floe_bench is built with the same flags.")
    head = ["# floe performance", "",
            f"Generated by `{env.get('COMMAND', 'scripts/performance.sh')}` on {env.get('DATE', '?')} at commit "
            f"{env.get('COMMIT', '?')}.", "",
            f"Machine: {env.get('MACHINE', '?')}, {env.get('CORES', '?')}. "
            f"Compiler: {env.get('COMPILER', '?')}. Google Benchmark {env.get('BENCHMARK', '?')}: "
            f"{env.get('REPETITIONS', '?')} repetition(s) of at least {env.get('MIN_TIME', '?')} s each, "
            "the median reported." + (" Quick run (`--quick`): fewer repetitions and shorter runs, so the numbers "
                                       "are rougher." if env.get("QUICK") == "1" else ""),
            "", simd_text, "", "Rates are per second of real time; M = 10^6, G = 10^9.", ""]
    scenes, keyed = scene_section(bench)
    targets = targets_section(keyed, load_limit(os.path.join(a.data, "limit.txt")), peers_bending_ratios(a.peers),
                              load_fracture(os.path.join(a.data, "fracture")), env.get("FRACTURE") == "1",
                              env.get("LIMIT_CXX", ""))
    parts = head + [targets, earlier_targets_section(keyed, bench), scenes, variants_section(bench, keyed),
                    kernel_section(bench),
                    rewrite_section(os.path.join(a.data, "rewrite.txt"), env),
                    full_runs_section(os.path.join(a.data, "full_runs"), env)]
    if os.path.exists(a.peers):
        with open(a.peers) as f:
            peers = f.read().strip()
        # one level below this page's sections
        peers = re.sub(r"^(#+) ", lambda m: "##" + m.group(1) + " ", peers, flags=re.M)
        parts += ["## Side by side with Yade and LAMMPS", "", peers, ""]
    parts.append(errors_note(bench))
    text = "\n".join(p for p in parts if p is not None)
    text = re.sub(r"\n{3,}", "\n\n", text).rstrip() + "\n"
    os.makedirs(os.path.dirname(a.out) or ".", exist_ok=True)
    with open(a.out, "w") as f:
        f.write(text)
    print(f"wrote {a.out}")


if __name__ == "__main__":
    main()
