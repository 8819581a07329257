// SPDX-License-Identifier: MIT
// One specimen test from a flat set of parameters: builds the scene, picks the time step, runs
// it to failure and returns what was measured. Shared by the two test examples, the paper
// validation sweeps and the calibration.
#pragma once

#include "scene_size.hpp"
#include "snapshots.hpp"

#include <floe/floe.hpp>
#include <floe/io/break_log.hpp>
#include <floe/io/checkpoint.hpp>
#include <floe/io/vtk.hpp>
#include <floe/measure/particle_stress.hpp>
#include <floe/measure/specimen_test.hpp>
#include <floe/scene/specimen.hpp>

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <csignal>
#include <ctime>
#include <optional>
#include <cstddef>
#include <string>
#include <vector>

namespace run {

/// Everything a specimen test needs, SI units, defaults from the paper's Table 1.
struct params {
    floe::scene::test_kind kind = floe::scene::test_kind::bending;
    int dim = 2;
    floe::scene::stacking packing = floe::scene::stacking::hcp; ///< 3D
    double d = 0.01;
    double e_b = 1e9, sigma_b = 1e6, tau_b = 0.0, lambda_ns = 2.0, lambda_r = 1.0;
    double e_particle = 0.0; ///< 0: = e_b
    double e_tool = 0.0;     ///< 0: = particle modulus
    double nu = 0.3, mu = 0.015, rho = 920.0, restitution = 0.3;
    std::string dt_rule = "paper"; ///< "paper", "auto" or "given"
    double dt = 2e-6;              ///< with "given"
    double dt_factor = 0.5;
    bool force_dt = false;
    double speed = 0.002;
    bool contact_bonded = true;
    double length = 0.0, height = 0.0, thickness = 0.0; ///< 0: the paper's for the test kind
    double span = 0.5, tool_radius = 0.01;
    floe::measure::test_options test;
    unsigned threads = 1; ///< for the step; 0: every thread OpenMP offers
    double local_damping = 0.0; ///< Cundall's alpha, 0: off
    bool force_size = false;    ///< build a scene even when it looks too big for this machine (scene_size.hpp)

    /// The paper's specimen dimensions for the test kind where not set.
    void fill_geometry() {
        const bool bend = kind == floe::scene::test_kind::bending;
        if (length == 0.0) length = bend ? 0.7 : 0.25;
        if (height == 0.0) height = bend ? 0.07 : 0.1;
        if (thickness == 0.0) thickness = bend ? 0.07 : 0.1;
    }

    /// The specimen's geometry and loading (materials are the simulation's to assign).
    [[nodiscard]] floe::scene::specimen_spec spec() const {
        floe::scene::specimen_spec s;
        s.kind = kind;
        s.d = d;
        s.length = length;
        s.height = height;
        s.thickness = thickness;
        s.span = span;
        s.tool_radius = tool_radius;
        s.speed = speed;
        s.packing = packing;
        return s;
    }

    /// A stress the specimen will not reach, for the automatic tool travel limit
    /// (measure/specimen_test.hpp): about three times the strength floe finds at the paper's
    /// defaults, sigma_f = 1.38 sigma_b and sigma_c = 4.6 sigma_b (docs/validation.md), over the
    /// larger of the two bond strengths.
    [[nodiscard]] double strength_bound() const {
        const double bond = std::max(sigma_b, tau_b > 0.0 ? tau_b : sigma_b);
        return (kind == floe::scene::test_kind::bending ? strength_bound_bending : strength_bound_compression) * bond;
    }
    static constexpr double strength_bound_bending = 4.0;
    static constexpr double strength_bound_compression = 15.0;
};

/// What a run writes besides its results, and where it starts from. Intervals count load-curve
/// samples (`params::test.sample_interval` of simulated time each).
struct outputs {
    std::string checkpoint;             ///< checkpoint file ("": none, except on a stop request)
    std::size_t checkpoint_every = 0;   ///< samples between checkpoints (0: only on a stop request)
    std::string interrupted_checkpoint = "interrupted.ckpt"; ///< where a stop request writes without `checkpoint`
    std::string restart;                ///< checkpoint to resume from ("": a new run)
    std::string note;                   ///< kept in each checkpoint (the options of the run)
    std::string vtk_dir;                ///< ParaView series (io/vtk.hpp) into this directory ("": none)
    std::size_t vtk_every = 100;        ///< samples between VTK frames
    std::string png_dir;                ///< crack snapshots around failure and the load curve ("": none)
    /// Set (by a signal handler) to ask the run to stop after its current sample, write a
    /// checkpoint and return with `interrupted`.
    const volatile std::sig_atomic_t* stop = nullptr;
};

/// What one run measured.
struct report {
    params in;
    floe::scene::specimen specimen;
    std::size_t bonds = 0, all_particles = 0;
    double dt = 0.0, dt_critical = 0.0;
    std::string dt_rule;
    std::uint64_t steps = 0;
    double simulated = 0.0, wall = 0.0;
    double cpu = 0.0; ///< s of this process's CPU time over the run (one thread: the wall time less other work's)
    floe::measure::test_outcome outcome;
    floe::measure::test_result other; ///< E_s from the other deformation measure
    std::size_t broken = 0;
    floe::io::break_counts modes; ///< of `broken`: how many in tension, how many in shear
    unsigned threads = 1;
    floe::energy_balance energy; ///< at the end of the run
    std::vector<floe::bond::break_record> breaks; ///< every broken bond, in order
    bool resumed = false;         ///< started from `outputs::restart`
    std::string checkpoint_written; ///< the last checkpoint written ("": none)

    [[nodiscard]] double e_s_gauge() const {
        return in.test.modulus_from == floe::measure::deformation::gauge ? outcome.result.modulus : other.modulus;
    }
    [[nodiscard]] double e_s_tool() const {
        return in.test.modulus_from == floe::measure::deformation::tool ? outcome.result.modulus : other.modulus;
    }
};

/// The run with the dimension's scalar and the integrator `Integ` chosen at compile time (the
/// examples use double and velocity Verlet; `trade_study` the others too). The energy ledger
/// is on: its cost is within the noise of a run (docs/performance-notes.md).
template <class Integ = floe::integrate::velocity_verlet, class Dim, class Progress>
report run_with(params in, Dim dim, Progress&& progress, const outputs& out = {}) {
    using model = floe::model<Dim, floe::contact::hertz, floe::bond::parallel_bond, Integ, floe::track_energy>;
    using S = typename Dim::scalar;
    in.fill_geometry();
    const double e_particle = in.e_particle > 0 ? in.e_particle : in.e_b;
    const double e_tool = in.e_tool > 0 ? in.e_tool : e_particle;
    floe::contact::hertz contact{{.restitution = in.restitution, .friction = in.mu}};
    floe::bond::parallel_bond bond{{.youngs_modulus = in.e_b,
                                    .stiffness_ratio = in.lambda_ns,
                                    .radius_factor = in.lambda_r,
                                    .tensile_strength = in.sigma_b,
                                    .shear_strength = in.tau_b}};
    floe::simulation<model> sim{dim, contact, bond};
    floe::scene::specimen_spec spec = in.spec();
    spec.material = sim.add_material({S(in.rho), S(e_particle), S(in.nu)});
    spec.tool_material = sim.add_material({S(in.rho), S(e_tool), S(in.nu)});

    report r;
    r.specimen = floe::scene::build_specimen(sim, spec);
    r.bonds = floe::scene::bond_specimen(sim, r.specimen);
    r.all_particles = sim.particles().size();
    sim.set_contact_between_bonded(in.contact_bonded);
    const bool bend = in.kind == floe::scene::test_kind::bending;
    if (!(in.test.strength_bound > 0.0)) in.test.strength_bound = in.strength_bound();
    r.in = in;

    // DESIGN section 5: the paper's 2e-6 s is above the stable limit at small d
    r.dt_critical = sim.critical_time_step();
    if (in.dt_factor > 1.0 || !(in.dt_factor > 0.0)) throw floe::invalid_argument("dt factor must lie in (0, 1]");
    if (in.dt_rule == "paper") {
        r.dt = std::min(2e-6, in.dt_factor * r.dt_critical);
        r.dt_rule = r.dt < 2e-6 ? "stable" : "paper";
    } else if (in.dt_rule == "auto") {
        r.dt = in.dt_factor * r.dt_critical;
        r.dt_rule = "auto";
    } else {
        r.dt = in.dt;
        r.dt_rule = "given";
    }
    // the drive moves the tool at most half a radius a step (the step's guard stops a run there)
    const double tool_r = bend ? in.tool_radius : in.d / 2;
    if (in.speed * r.dt > 0.5 * tool_r)
        throw floe::invalid_argument(fmt::format(
            "--speed {:g} m/s moves the {} {:.3g} of its radius per time step of {:.3g} s, faster than the step "
            "resolves (half a radius): --speed {:.3g} at most",
            in.speed, bend ? "pin" : "top plate", in.speed * r.dt / tool_r, r.dt, 0.5 * tool_r / r.dt));
    sim.set_time_step(r.dt, in.force_dt ? floe::time_step_check::force : floe::time_step_check::enforce);
    sim.set_threads(in.threads);
    r.threads = sim.threads();
    sim.set_local_damping(in.local_damping);

    floe::measure::test_state state;
    if (!out.restart.empty()) {
        floe::io::load_checkpoint(out.restart, sim, state); // keeps the thread count set above
        r.resumed = true;
    }
    const std::string scene_title =
        fmt::format("{}{}, d = {:g} mm, {:g} mm/s", bend ? "three-point bending" : "uniaxial compression",
                    in.dim == 3 ? " (3D)" : "", 1e3 * in.d, 1e3 * in.speed);
    std::optional<floe::io::vtk_series> vtk;
    if (!out.vtk_dir.empty()) {
        vtk.emplace(out.vtk_dir, bend ? "bending" : "compression");
        if (r.resumed) vtk->resume(sim.time()); // continues the series the first part wrote
        else vtk->write(sim);
    }
    snap::moments moments;
    if (r.resumed) // the moments already passed (their pictures were taken before the stop)
        for (const auto& c : state.curve) (void)moments.after_sample(c.time, c.load, c.broken);
    const auto snapshot = [&](const std::string& tag) {
        const auto& c = state.curve.back();
        const auto stress = floe::measure::particle_stress(sim);
        snap::write_snapshot(sim, stress, r.specimen, out.png_dir, tag,
                             fmt::format("{}: {}, t = {:.4f} s, P = {:.0f} N, {} broken bonds", scene_title, tag,
                                         c.time - state.t0, c.load, c.broken));
    };
    std::size_t samples = 0;
    const auto save = [&](const std::string& path) {
        floe::io::save_checkpoint(path, floe::io::checkpoint_note{out.note}, sim, state);
        r.checkpoint_written = path;
    };
    const auto after_sample = [&](const auto&, const floe::measure::test_state&) {
        ++samples;
        if (!out.png_dir.empty()) {
            const auto& c = state.curve.back();
            for (const auto& tag : moments.after_sample(c.time, c.load, c.broken)) snapshot(tag);
        }
        if (vtk && samples % out.vtk_every == 0) vtk->write(sim);
        if (out.stop != nullptr && *out.stop != 0) {
            save(out.checkpoint.empty() ? out.interrupted_checkpoint : out.checkpoint);
            return false;
        }
        if (!out.checkpoint.empty() && out.checkpoint_every > 0 && samples % out.checkpoint_every == 0)
            save(out.checkpoint);
        return true;
    };
    const auto start = std::chrono::steady_clock::now();
    const std::clock_t cpu_start = std::clock();
    r.outcome = floe::measure::run_specimen_test(
        sim, r.specimen, in.test, state, [&](double t, double load) { progress(t, load, sim.breaks().size()); },
        after_sample);
    r.wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    r.cpu = double(std::clock() - cpu_start) / CLOCKS_PER_SEC;
    if (!r.outcome.interrupted) {
        if (vtk && samples % out.vtk_every != 0) vtk->write(sim); // the last state
        if (!out.png_dir.empty() && !state.curve.empty()) {
            if (!r.outcome.failed) snapshot("end"); // stopped at the time limit or by the guard
            else if (const auto tag = moments.finished()) snapshot(*tag);
            snap::write_load_curve(state.curve, out.png_dir, moments.marks(), scene_title);
        }
    }
    r.steps = sim.step_count();
    r.simulated = sim.time();
    r.broken = sim.breaks().size();
    r.breaks = sim.breaks();
    r.modes = floe::io::break_counts(r.breaks);
    r.energy = sim.energy();
    const auto other_measure = in.test.modulus_from == floe::measure::deformation::gauge
                                   ? floe::measure::deformation::tool
                                   : floe::measure::deformation::gauge;
    r.other = floe::measure::analyse(r.specimen, r.outcome.curve, other_measure, r.outcome.gauge_length);
    return r;
}

/// Runs `in` in 2D (disks of the specimen's thickness) or 3D (HCP spheres).
template <class Progress>
report run_specimen(params in, Progress&& progress, const outputs& out = {}) {
    in.fill_geometry();
    if (!in.force_size)
        require_fits(estimate_size(in.spec(), in.dim), machine_memory(),
                     fmt::format("--d {:g} with a {:g} x {:g} x {:g} m specimen{}", in.d, in.length, in.height,
                                 in.thickness, in.dim == 3 ? " in 3D" : ""));
    if (in.dim == 2) return run_with(in, floe::disk2d<double>{in.thickness}, progress, out);
    if (in.dim == 3) return run_with(in, floe::sphere3d<double>{}, progress, out);
    throw floe::invalid_argument("dimension must be 2 or 3, got " + std::to_string(in.dim));
}

inline report run_specimen(const params& in) {
    return run_specimen(in, [](double, double, std::size_t) {});
}

} // namespace run
