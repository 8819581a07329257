# SPDX-License-Identifier: MIT
"""Yade's side of the bending comparison (scripts/peers.sh): the paper's three-point-bending
beam of floe's examples, built from the very particles floe builds, stepped a fixed number of
times with Yade's cohesive-frictional law, timed, and printed as one machine-readable line.

    yade -j1 -n -x bench/peers/yade_bending.py --scene FILE.csv [--steps 2000] [--warmup 100]

FILE.csv is written by `floe_twin --scene bending --export FILE.csv` (bench/peers/floe_twin.cpp):
"# key=value" header lines (d, thickness, dt, speed, the bond and contact parameters) and one row
per particle (kind = beam, pin or support; x, y, z; radius; the mass and moment of inertia floe
gives the disk; velocity). Both codes so run the identical particle set and time step.

Model (Yade 2023.02a):
  CohFrictMat, Ip2_CohFrictMat_CohFrictMat_CohFrictPhys(setCohesionNow=True,
  setCohesionOnNewContacts=False), Law2_ScGeom6D_CohFrictPhys_CohesionMoment(
  useIncrementalForm=True, always_use_moment_law=True), NewtonIntegrator(damping=0), spheres in
  the z = 0 plane with blockedDOFs 'zXY' (no out-of-plane motion), pin driven down at `speed`,
  supports fixed. Bonds = cohesive interactions after the first step.

Mapping of floe's parallel bond (docs/model.md; disks of thickness h, equal radii R, lambda_R = 1)
onto Yade's cohesive contact. floe: R_b = R, l_b = 2R, S_b = 2 R h, I_z = (2/3) h R^3,
  normal stiffness   K_n = E_b S_b / l_b        = E_b h
  shear stiffness    K_s = K_n / lambda_ns
  bending stiffness  K_r = E_b I_z / l_b        = E_b h R^2 / 3
  tensile strength   F_n,max = sigma_b S_b      = 2 sigma_b R h   (pure tension)
  shear strength     F_s,max = tau_b S_b        = 2 tau_b R h
Yade (documentation of Ip2_FrictMat_FrictMat_FrictPhys and Ip2_CohFrictMat_CohFrictMat_CohFrictPhys):
  k_n = E1 D1 E2 D2 / (E1 D1 + E2 D2)  (D the diameters; = E R for equal spheres),
  k_s the same with E_i poisson_i (FrictMat's `poisson` is the ratio k_s / k_n, not Poisson's
  ratio), k_r = alphaKr k_s R1 R2, adhesions a_n = normalCohesion min(R1, R2)^2 and
  a_s = shearCohesion min(R1, R2)^2. Hence, for the beam material:
  young = E_b h / R,  poisson = 1 / lambda_ns,  alphaKr = lambda_ns / 3,
  normalCohesion = 2 sigma_b h / R,  shearCohesion = 2 tau_b h / R.
Masses and moments of inertia are set per body to floe's disk values (m = rho h pi R^2,
I = m R^2 / 2), not Yade's sphere values, so the dynamics match.

Differences that remain:
  * Breakage. floe breaks a bond when F_n/S_b + |M| R_b/I > sigma_b (beam theory on the outer
    fibre); Yade 2023.02a breaks on the tensile force alone (-F_n > a_n) or on the shear force,
    and has no bending-moment strength. In the short timed runs no bond breaks in either code.
  * Contacts. floe's pin and supports touch the beam through Hertz-Mindlin contacts
    (E = 1 GPa, nu = 0.3) with restitution damping (e = 0.3); Yade's contact is linear and
    undamped. The tool material is chosen so that Yade's k_n equals the secant stiffness
    (4/3) E* sqrt(R* delta) of floe's Hertz contact at delta_ref (--tool-overlap; default half
    the pin travel over the run) and k_s / k_n = 2 (1 - nu) / (2 - nu) as Mindlin's. The pin
    force in both codes is printed so that the two beams can be checked to carry a load of the
    same order.
  * Compression of bonded pairs: floe adds a (soft, nearly unloaded) Hertz contact beside the
    bond; in Yade the cohesive interaction is the only one. Yade has no damping anywhere
    (NewtonIntegrator damping = 0, the cohesive law is elastic).
  * Yade computes the six degrees of freedom of each sphere and the blocked ones are then
    zeroed; floe's 2D disks have three.
"""
import argparse
import math
import sys
import time

from yade import O
from yade.wrapper import (Bo1_Sphere_Aabb, CohFrictMat, CohFrictPhys, ForceResetter,
                          Ig2_Sphere_Sphere_ScGeom6D, InsertionSortCollider, InteractionLoop,
                          Ip2_CohFrictMat_CohFrictMat_CohFrictPhys,
                          Law2_ScGeom6D_CohFrictPhys_CohesionMoment, NewtonIntegrator)
from yade.utils import sphere
from yade.minieigenHP import Vector3


def read_scene(path):
    meta, rows = {}, []
    with open(path) as f:
        header = None
        for line in f:
            line = line.strip()
            if not line:
                continue
            if line.startswith('#'):
                if '=' in line:
                    k, v = line[1:].strip().split('=', 1)
                    meta[k.strip()] = float(v)
                continue
            if header is None:
                header = line.split(',')
                continue
            vals = line.split(',')
            row = {'kind': vals[0]}
            row.update({k: float(v) for k, v in zip(header[1:], vals[1:])})
            rows.append(row)
    return meta, rows


def main(argv):
    ap = argparse.ArgumentParser(description=__doc__.split('\n')[0])
    ap.add_argument('--scene', required=True, help='CSV written by floe_twin --export')
    ap.add_argument('--steps', type=int, default=2000, help='timed steps')
    ap.add_argument('--warmup', type=int, default=100, help='untimed steps first (at least 1)')
    ap.add_argument('--tool-overlap', type=float, default=0.0,
                    help='overlap at which the linear tool contact matches floe\'s Hertz secant '
                         'stiffness, m (0: half the pin travel over the run)')
    a = ap.parse_args(argv)
    warmup = max(1, a.warmup)
    meta, rows = read_scene(a.scene)

    h = meta['thickness']
    dt = meta['dt']
    speed = meta['speed']
    e_b = meta['youngs_modulus_bond']
    lam_ns = meta['stiffness_ratio']
    lam_r = meta['radius_factor']
    sigma_b = meta['tensile_strength']
    tau_b = meta['shear_strength']
    mu = meta['friction']
    e_c, nu_c = meta['youngs_modulus'], meta['poisson']

    beam = [r for r in rows if r['kind'] == 'beam']
    radius = beam[0]['radius']
    if any(abs(r['radius'] - radius) > 1e-12 * radius for r in beam):
        sys.exit('error: the mapping assumes beam particles of one radius')
    phi = math.atan(mu)

    # beam: floe's bond mapped onto Yade's cohesive contact (see the header)
    beam_mat = O.materials.append(CohFrictMat(
        young=e_b * h * lam_r / radius, poisson=1.0 / lam_ns, density=920.0, frictionAngle=phi,
        isCohesive=True, momentRotationLaw=True, fragile=True,
        alphaKr=lam_ns * lam_r ** 2 / 3.0, alphaKtw=0.0,
        normalCohesion=2.0 * sigma_b * h * lam_r / radius,
        shearCohesion=2.0 * tau_b * h * lam_r / radius, label='beam'))

    # tools: linear stand-in for floe's Hertz-Mindlin contact
    tool = [r for r in rows if r['kind'] != 'beam']
    r_t = tool[0]['radius']
    r_eff = r_t * radius / (r_t + radius)
    e_star = e_c / (2.0 * (1.0 - nu_c ** 2))
    travel = speed * dt * (warmup + a.steps)
    delta_ref = a.tool_overlap if a.tool_overlap > 0 else 0.5 * travel
    kn_tool = 4.0 / 3.0 * e_star * math.sqrt(r_eff * delta_ref)
    ks_tool = 2.0 * (1.0 - nu_c) / (2.0 - nu_c) * kn_tool
    # solve Yade's harmonic mean k = 2 A B / (A + B), A = E_t R_t (x poisson_t), B the beam's
    kb_n = e_b * h * lam_r  # = young_beam * radius
    kb_s = kb_n / lam_ns
    if not (kn_tool < 2 * kb_n and ks_tool < 2 * kb_s):
        sys.exit('error: tool contact stiffer than the beam mapping allows')
    a_n = kn_tool * kb_n / (2 * kb_n - kn_tool)
    a_s = ks_tool * kb_s / (2 * kb_s - ks_tool)
    tool_mat = O.materials.append(CohFrictMat(
        young=a_n / r_t, poisson=a_s / a_n, density=920.0, frictionAngle=phi,
        isCohesive=False, momentRotationLaw=False, label='tool'))

    pin, supports = None, []
    for r in rows:
        is_beam = r['kind'] == 'beam'
        b = sphere((r['x'], r['y'], 0.0), r['radius'], material=beam_mat if is_beam else tool_mat,
                   fixed=not is_beam)
        b.state.blockedDOFs = 'zXY' if is_beam else 'xyzXYZ'
        b.state.mass = r['mass']
        b.state.inertia = Vector3(r['inertia'], r['inertia'], r['inertia'])
        b.state.vel = Vector3(r['vx'], r['vy'], 0.0)
        bid = O.bodies.append(b)
        if r['kind'] == 'pin':
            pin = bid
        elif r['kind'] == 'support':
            supports.append(bid)

    d = 2 * radius
    detect = 1.001  # touching lattice neighbours are found at the first step despite round-off
    bo1 = Bo1_Sphere_Aabb(aabbEnlargeFactor=detect)
    ig2 = Ig2_Sphere_Sphere_ScGeom6D(interactionDetectionFactor=detect)
    O.engines = [
        ForceResetter(),
        InsertionSortCollider([bo1], verletDist=0.05 * d),  # floe: skin 0.1 d, rebuild at skin / 2
        InteractionLoop(
            [ig2],
            [Ip2_CohFrictMat_CohFrictMat_CohFrictPhys(setCohesionNow=True,
                                                      setCohesionOnNewContacts=False)],
            [Law2_ScGeom6D_CohFrictPhys_CohesionMoment(useIncrementalForm=True,
                                                       always_use_moment_law=True)]),
        NewtonIntegrator(damping=0.0, gravity=(0, 0, 0)),
    ]
    O.dt = dt

    O.step()
    bo1.aabbEnlargeFactor = -1.0
    ig2.interactionDetectionFactor = 1.0

    def cohesive():
        return sum(1 for i in O.interactions
                   if i.isReal and isinstance(i.phys, CohFrictPhys) and not i.phys.cohesionBroken)

    bonds = cohesive()
    if warmup > 1:
        O.run(warmup - 1, True)
    t0 = time.perf_counter()
    O.run(a.steps, True)
    seconds = time.perf_counter() - t0
    left = cohesive()
    pin_force = O.forces.f(pin)[1]
    support_force = sum(O.forces.f(s)[1] for s in supports)
    print('yade scene=bending d=%g particles=%d bonds=%d broken=%d threads=%d dt=%.6g warmup=%d '
          'steps=%d seconds=%.6g bond_steps_per_s=%.6g sim_time=%.6g pin_force=%.6g support_force=%.6g tool_kn=%.6g'
          % (d, len(O.bodies), bonds, bonds - left, O.numThreads, dt, warmup, a.steps, seconds,
             bonds * a.steps / seconds, O.time, pin_force, support_force, kn_tool))
    sys.stdout.flush()


main(sys.argv[1:])
