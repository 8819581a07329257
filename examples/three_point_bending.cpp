// SPDX-License-Identifier: MIT
/// @file
/// Three-point bending of a bonded ice beam (the ice-beam paper, section 3.1, Fig. 2a): a
/// 700 x 70 mm beam of hexagonally packed disks on supports 500 mm apart, a pin at mid-span
/// moving down at 2 mm/s until the beam breaks. Prints P_max, the flexural strength
/// sigma_f = 3 P_max l / (2 b h^2) and the simulated Young's modulus E_s; `--json` prints them
/// as one JSON object, `--csv FILE` writes the load curve. All options and their defaults
/// (paper Table 1): three_point_bending --help
///
/// `bend` below is the whole test: the model, the scene, the time step, the run and the
/// measurement. The command line, the outputs a run can write besides its result (checkpoints,
/// ParaView, pictures) and the printout are in common/ (specimen_cli.hpp, specimen_run.hpp).
#include "common/specimen_cli.hpp"

#include <floe/floe.hpp>
#include <floe/measure/load_curve.hpp>
#include <floe/measure/specimen_test.hpp>
#include <floe/scene/specimen.hpp>

namespace {

/// The test in 2D (`Dim` = floe::disk2d, disks as thick as the beam) or in 3D (floe::sphere3d,
/// close-packed spheres filling the thickness), with the options `in`.
template <class Dim>
run::report bend(const run::params& in, Dim dim, const run::outputs& out, cli::progress_bar& progress) {
    using S = typename Dim::scalar;

    // 1. The model, chosen at compile time: Hertz-Mindlin contacts, parallel bonds that break,
    //    velocity Verlet, and the energy ledger (the work of the pin against what is stored and
    //    dissipated). The laws take the paper's Table 1 parameters.
    using model = floe::model<Dim, floe::contact::hertz, floe::bond::parallel_bond,
                              floe::integrate::velocity_verlet, floe::track_energy>;
    const floe::contact::hertz contact{{.restitution = in.restitution, .friction = in.mu}};
    const floe::bond::parallel_bond bond{{.youngs_modulus = in.e_b,
                                          .stiffness_ratio = in.lambda_ns,
                                          .radius_factor = in.lambda_r,
                                          .tensile_strength = in.sigma_b,
                                          .shear_strength = in.tau_b}};
    floe::simulation<model> sim{dim, contact, bond};

    // 2. The scene: the paper's beam at diameter d, with the sizes, span and speed the options
    //    change; ice for the beam, pin and supports of the same ice unless --tool-E stiffens
    //    them. Every touching pair of beam particles is bonded; contacts act beside the bonds.
    floe::scene::specimen_spec spec = floe::scene::paper_specimen(floe::scene::test_kind::bending, in.d);
    in.apply_to(spec);
    spec.material = sim.add_material({S(in.rho), S(in.particle_modulus()), S(in.nu)});
    spec.tool_material = sim.add_material({S(in.rho), S(in.tool_modulus()), S(in.nu)});
    run::report r;
    r.in = in;
    r.specimen = floe::scene::build_specimen(sim, spec);
    r.bonds = floe::scene::bond_specimen(sim, r.specimen);
    sim.set_contact_between_bonded(in.contact_bonded);

    // 3. The time step: the paper's 2e-6 s, or half the stable step where that is smaller
    //    (--dt paper, the default); --dt auto takes the fraction of the stable step, --dt VALUE
    //    the value. A step above the stable limit is refused unless --force-dt.
    r.dt_critical = sim.critical_time_step();
    r.dt = in.dt_rule == "paper" ? floe::scene::paper_time_step(r.dt_critical, in.dt_factor)
           : in.dt_rule == "auto" ? in.dt_factor * r.dt_critical
                                  : in.dt;
    run::check_drive(in, r.dt); // the pin moves at most half its radius a step
    sim.set_time_step(r.dt, in.force_dt ? floe::time_step_check::force : floe::time_step_check::enforce);
    sim.set_threads(in.threads);
    sim.set_local_damping(in.local_damping);

    // 4. The run: the pin moves down, the load on it is sampled, until the load has fallen to
    //    half its peak after bonds broke, or at the travel limit (measure/specimen_test.hpp).
    //    The recorder resumes a --restart checkpoint and writes checkpoints, ParaView frames
    //    and crack snapshots as the run goes. run::run_test is floe::measure::run_specimen_test
    //    in one process; under `mpirun -np N` it runs the test over the ranks
    //    (floe::mpi::distributed_specimen) with the numbers of one process.
    run::recorder recorder(sim, r.specimen, in, out);
    const run::stopwatch clock;
    r.outcome = run::run_test(sim, r.specimen, in.test, recorder, progress);
    r.wall = clock.wall();
    r.cpu = clock.cpu();
    recorder.finish(r);

    // 5. The measurement: run_specimen_test analysed the curve (P_max, sigma_f, E_s between
    //    20 % and 60 % of P_max, from the deformation --modulus-from names; measure/load_curve.hpp);
    //    E_s from the other deformation too, and what the run left: steps, broken bonds, energy.
    r.other = floe::measure::analyse(r.specimen, r.outcome.curve, in.other_measure(), r.outcome.gauge_length);
    r.record(sim);
    return r;
}

} // namespace

int main(int argc, char** argv) {
    return cli::specimen_main(argc, argv, floe::scene::test_kind::bending,
                              [](const run::params& in, const run::outputs& out, cli::progress_bar& progress) {
                                  if (in.dim == 3) return bend(in, floe::sphere3d<double>{}, out, progress);
                                  return bend(in, floe::disk2d<double>{in.thickness}, out, progress);
                              });
}
