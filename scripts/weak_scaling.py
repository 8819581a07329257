#!/usr/bin/env python3
"""The weak-scaling model of docs/parallel.md, "Weak scaling on paper": the time of one step of a
3D bonded ice sheet cut into columns through its thickness, one per rank, from the compute rate
and the halo volume measured on this machine (bench/mpi_step.cpp, bench/step_driver.cpp) and
stated network figures. Prints the page's two tables (markdown).

    scripts/weak_scaling.py [--per-particle-ns 224] [--latency-us 2] [--bandwidth-gbs 1]
"""
import argparse
import math


def step_time(n, ranks, a):
    """Seconds a step on the slowest rank (an interior column when ranks >= 9), and its parts."""
    layers = a.layers
    rho = math.sqrt(2.0)                       # particles per d^3 (the specimens' close packing)
    side = math.sqrt(n / (rho * layers))       # the column's side, in diameters
    w = a.reach_d                              # ghost reach, in diameters
    # columns on a sqrt(P) x sqrt(P) grid; the slowest rank has a neighbour on every side it can
    g = int(math.isqrt(ranks)) if ranks > 1 else 1
    sides = 0 if ranks == 1 else (1 if ranks == 2 else (2 if g < 3 else 4))
    neighbours = 0 if ranks == 1 else (1 if ranks == 2 else (3 if g < 3 else 8))
    ghosts = rho * layers * (sides * side * w + (neighbours - sides) * w * w) if ranks > 1 else 0.0
    compute = (n + ghosts) * a.per_particle_ns * 1e-9
    halo_bytes = ghosts * 13 * 8                # x, v, spin, orientation: 13 doubles a ghost
    halo = neighbours * a.latency_us * 1e-6 + halo_bytes / (a.bandwidth_gbs * 1e9)
    reduce = (math.ceil(math.log2(ranks)) if ranks > 1 else 0) * a.reduce_stage_us * 1e-6
    cut = a.cut_steps / a.steps_between_cuts * compute if ranks > 1 else 0.0
    return compute + halo + reduce + cut, ghosts, halo_bytes, compute, halo, reduce, cut


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--per-particle-ns", type=float, default=224.0,
                   help="compute per particle-step, ns (3D beam, d = 5 mm, one rank: 8.5 ms / 37,995)")
    p.add_argument("--per-rank", type=float, default=1e5, help="owned particles a rank")
    p.add_argument("--layers", type=float, default=7.0, help="sheet thickness in diameters (h/d)")
    p.add_argument("--reach-d", type=float, default=3.2,
                   help="ghost reach in diameters: 2 r + skin (1.1 d) + the longest bond's slack + margin (2 d)")
    p.add_argument("--latency-us", type=float, default=2.0, help="per message, us")
    p.add_argument("--bandwidth-gbs", type=float, default=1.0, help="per rank, GB/s (a node's link shared by its ranks)")
    p.add_argument("--reduce-stage-us", type=float, default=3.0, help="one stage of an MPI_Allreduce tree, us")
    p.add_argument("--cut-steps", type=float, default=85.0, help="a cut, in steps (measured: 80-90)")
    p.add_argument("--steps-between-cuts", type=float, default=3000.0,
                   help="steps between cuts (a quarter of a 2 d margin at 0.5 m/s, dt = 1.1e-5 s, is 3200)")
    a = p.parse_args()

    t1 = step_time(a.per_rank, 1, a)[0]
    print("| ranks | particles | ghosts a rank | halo a step a rank | compute | halo | reduction | cuts | step | efficiency |")
    print("| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |")
    for ranks in (1, 2, 4, 16, 64, 256, 1024):
        t, g, hb, c, h, r, cut = step_time(a.per_rank, ranks, a)
        print(f"| {ranks} | {a.per_rank * ranks:.3g} | {g:,.0f} | {hb / 1e6:.2f} MB | {c * 1e3:.1f} ms | "
              f"{h * 1e3:.2f} ms | {r * 1e6:.0f} us | {cut * 1e3:.2f} ms | {t * 1e3:.1f} ms | {t1 / t:.2f} |")
    print()
    # the sheet against a cone: 4.4 L_c square (L_c = 7 m for 0.5 m of ice), at two lattice sizes
    print("| h/d | d (m) | particles | dt (s) | steps for 20 s | core-hours | ranks at 1e5 a rank | wall at that count |")
    print("| --- | --- | --- | --- | --- | --- | --- | --- |")
    for hd in (7.0, 28.0):
        d = 0.5 / hd
        particles = math.sqrt(2.0) * 31.0 * 31.0 * 0.5 / d ** 3
        dt = 0.5 * 7.8e-7 * d / 0.0025          # half the stable step, which scales with d (paper's E)
        steps = 20.0 / dt
        core_s = particles * steps * a.per_particle_ns * 1e-9
        ranks = max(1, round(particles / a.per_rank))
        t, *_ = step_time(particles / ranks, ranks, a)
        wall = t * steps
        print(f"| {hd:g} | {d:.4f} | {particles:.3g} | {dt:.2g} | {steps:.3g} | {core_s / 3600:,.0f} | {ranks} | "
              f"{wall / 3600:.1f} h |")


if __name__ == "__main__":
    main()
