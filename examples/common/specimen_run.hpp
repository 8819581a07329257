// SPDX-License-Identifier: MIT
// The parts of a specimen test that are not its physics, shared by the two test examples (which
// spell the physics out in their main), and `run_specimen`, one whole test from a flat set of
// parameters, for the programs that run many (the calibration, the paper validation and trade
// study tools, the strength sweep test). The steps are the examples' own: the model, the
// paper's specimen (floe::scene::paper_specimen), its bonds, the time step
// (floe::scene::paper_time_step), floe::measure::run_specimen_test and the analysis.
#pragma once

#include "scene_size.hpp"
#include "specimen_snapshots.hpp"

#include <floe/field/walls.hpp>
#include <floe/floe.hpp>
#include <floe/io/break_log.hpp>
#include <floe/io/checkpoint.hpp>
#include <floe/io/vtk.hpp>
#include <floe/measure/particle_stress.hpp>
#include <floe/measure/specimen_test.hpp>
#include <floe/scene/specimen.hpp>
#ifdef FLOE_EXAMPLE_MPI
#include <floe/mpi/specimen.hpp>
#endif

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <csignal>
#include <ctime>
#include <cstddef>
#include <functional>
#include <optional>
#include <stdexcept>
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
    double e_tool = 0.0;     ///< 0: = particle modulus (pin, supports, plate particles); steel's with platens
    double nu = 0.3, mu = 0.015, rho = 920.0, restitution = 0.3;
    /// Compression: particle plates (the paper's, the default) or flat rigid platens.
    floe::scene::plate_kind plates = floe::scene::plate_kind::particles;
    /// Friction between the specimen and the platens: the paper's contact friction by default.
    double platen_mu = 0.015;
    /// The platens' material: structural steel, E = 200 GPa, nu = 0.3 (its density is not used).
    static constexpr double steel_modulus = 200e9, steel_poisson = 0.3, steel_density = 7850.0;
    std::string dt_rule = "paper"; ///< "paper" (floe::scene::paper_time_step), "auto" or "given"
    double dt = floe::scene::paper_dt; ///< with "given"
    double dt_factor = 0.5;            ///< of the stable step, for "paper" and "auto"
    bool force_dt = false;
    double speed = floe::scene::paper_specimen(kind, d).speed; ///< the paper's 2 mm/s
    bool contact_bonded = true;
    /// The specimen's sizes as in floe::scene::specimen_spec (x, y, z), the span and the tool
    /// radius; 0: the paper's for the test kind.
    double width = 0.0, height = 0.0, thickness = 0.0, span = 0.0, tool_radius = 0.0;
    floe::measure::test_options test;
    unsigned threads = 1; ///< for the step; 0: every thread OpenMP offers
    double local_damping = 0.0; ///< Cundall's alpha, 0: off
    bool force_size = false;    ///< build a scene even when it looks too big for this machine (scene_size.hpp)

    /// Sets in `spec` (the paper's, from floe::scene::paper_specimen) what these parameters
    /// change: the sizes, span and tool radius that are set, the speed, the 3D packing.
    void apply_to(floe::scene::specimen_spec& spec) const {
        if (width != 0.0) spec.width = width;
        if (height != 0.0) spec.height = height;
        if (thickness != 0.0) spec.thickness = thickness;
        if (span != 0.0) spec.span = span;
        if (tool_radius != 0.0) spec.tool_radius = tool_radius;
        spec.speed = speed;
        spec.packing = packing;
        if (kind == floe::scene::test_kind::compression) spec.plates = plates;
    }

    /// The paper's specimen dimensions for the test kind where not set.
    void fill_geometry() {
        const auto s = spec();
        width = s.width;
        height = s.height;
        thickness = s.thickness;
        span = s.span;
        tool_radius = s.tool_radius;
    }

    /// The specimen's geometry and loading (materials are the simulation's to assign).
    [[nodiscard]] floe::scene::specimen_spec spec() const {
        auto s = floe::scene::paper_specimen(kind, d);
        apply_to(s);
        return s;
    }

    /// Young's modulus of the specimen particles (contacts), Pa.
    [[nodiscard]] double particle_modulus() const { return e_particle > 0 ? e_particle : e_b; }
    /// Whether the compression test's plates are platens.
    [[nodiscard]] bool platens() const {
        return kind == floe::scene::test_kind::compression && plates == floe::scene::plate_kind::platens;
    }
    /// Young's modulus of the pin and supports or the plates, Pa: the particles' for particle
    /// plates (the paper's tools are of the ice), steel's for platens, unless `e_tool` is set.
    [[nodiscard]] double tool_modulus() const {
        return e_tool > 0 ? e_tool : platens() ? steel_modulus : particle_modulus();
    }
    /// The tools' material (E, nu; density: the ice's, or steel's for platens).
    template <class S>
    [[nodiscard]] floe::material<S> tool_material() const {
        return {S(platens() ? steel_density : rho), S(tool_modulus()), S(platens() ? steel_poisson : nu)};
    }
    /// The contact law between the specimen and the platens: the specimen's restitution, the
    /// platen friction.
    [[nodiscard]] floe::contact::hertz platen_law() const {
        return floe::contact::hertz{{.restitution = restitution, .friction = platen_mu}};
    }

    /// The deformation measure E_s is not taken from (the report gives E_s by both).
    [[nodiscard]] floe::measure::deformation other_measure() const {
        return test.modulus_from == floe::measure::deformation::gauge ? floe::measure::deformation::tool
                                                                      : floe::measure::deformation::gauge;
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

    /// Whether the tool moves by the adaptive drive (measure/quasi_static_drive.hpp).
    [[nodiscard]] bool adaptive() const noexcept { return test.drive.mode == floe::measure::drive_mode::adaptive; }
    /// The fastest the tool moves, m/s: `speed`, times the adaptive drive's top factor.
    [[nodiscard]] double top_speed() const noexcept { return adaptive() ? test.drive.max_factor * speed : speed; }

    /// The test's options with the automatic travel limit's strength bound filled in.
    [[nodiscard]] floe::measure::test_options test_options() const {
        floe::measure::test_options t = test;
        if (!(t.strength_bound > 0.0)) t.strength_bound = strength_bound();
        return t;
    }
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
    /// Whether this process writes the files (over MPI ranks, rank 0 alone does).
    bool writes = true;
};

/// What one run measured.
struct report {
    params in;
    floe::scene::specimen specimen;
    std::size_t bonds = 0, all_particles = 0;
    double dt = 0.0, dt_critical = 0.0;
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
    /// How `dt` was chosen: "paper" (the paper's 2e-6 s), "stable" (the paper's rule, capped by
    /// the stable step), "auto" (a fraction of the stable step) or "given".
    [[nodiscard]] std::string time_step_rule() const {
        if (in.dt_rule == "paper") return dt < floe::scene::paper_dt ? "stable" : "paper";
        return in.dt_rule;
    }

    /// What the run left in `sim`: particles, threads, steps, simulated time, the broken bonds
    /// and the energy ledger.
    template <class Sim>
    void record(Sim& sim) {
        all_particles = sim.particles().size();
        threads = sim.threads();
        steps = sim.step_count();
        simulated = sim.time();
        broken = sim.breaks().size();
        breaks = sim.breaks();
        modes = floe::io::break_counts(breaks);
        energy = sim.energy();
    }
};

/// The time step of `in.dt_rule` at the stable step `critical`: the paper's rule
/// (floe::scene::paper_time_step), `dt_factor` of the stable step, or the given one.
[[nodiscard]] inline double time_step(const params& in, double critical) {
    if (in.dt_rule == "paper") return floe::scene::paper_time_step(critical, in.dt_factor);
    if (in.dt_factor > 1.0 || !(in.dt_factor > 0.0)) throw floe::invalid_argument("dt factor must lie in (0, 1]");
    return in.dt_rule == "auto" ? in.dt_factor * critical : in.dt;
}

/// Throws floe::invalid_argument, naming --speed, when the drive moves the tool more than half
/// a radius per time step `dt` (the step's guard would stop the run there).
inline void check_drive(const params& in, double dt) {
    const bool bend = in.kind == floe::scene::test_kind::bending;
    const double tool_r = bend ? in.spec().tool_radius : in.d / 2;
    const double top = in.top_speed();
    if (top * dt > 0.5 * tool_r)
        throw floe::invalid_argument(fmt::format(
            "--speed {:g} m/s{} moves the {} {:.3g} of its radius per time step of {:.3g} s, faster than the step "
            "resolves (half a radius): {} {:.3g} at most",
            in.speed, in.adaptive() ? fmt::format(" at --drive-max-factor {:g}", in.test.drive.max_factor) : "",
            bend ? "pin" : "top plate", top * dt / tool_r, dt, in.adaptive() ? "a top speed of" : "--speed",
            0.5 * tool_r / dt));
}

/// Throws std::invalid_argument with the counts when the scene of `in` would not fit this
/// machine's memory (scene_size.hpp), unless `in.force_size`.
inline void check_size(const params& in) {
    if (in.force_size) return;
    const auto spec = in.spec();
    const bool bend = in.kind == floe::scene::test_kind::bending;
    // in the order of the examples' --length and --height
    require_fits(estimate_size(spec, in.dim), machine_memory(),
                 fmt::format("--d {:g} with a {:g} x {:g} x {:g} m specimen{}", in.d, bend ? spec.width : spec.height,
                             bend ? spec.height : spec.width, spec.thickness, in.dim == 3 ? " in 3D" : ""));
}

/// Wall-clock and CPU time since construction, s.
class stopwatch {
public:
    [[nodiscard]] double wall() const {
        return std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_).count();
    }
    [[nodiscard]] double cpu() const { return double(std::clock() - cpu_) / CLOCKS_PER_SEC; }

private:
    std::chrono::steady_clock::time_point wall_ = std::chrono::steady_clock::now();
    std::clock_t cpu_ = std::clock();
};

/// The outputs of one run of `sim` (`outputs`): built once the scene and its time step are set,
/// it resumes a `--restart` checkpoint into `sim` and `state()`, opens the ParaView series, and,
/// passed to floe::measure::run_specimen_test as its `after_sample`, writes frames, checkpoints
/// and crack snapshots, and stops the run on a stop request. `finish` writes what a run that
/// ended writes last.
template <class Sim>
class recorder {
public:
    recorder(Sim& sim, const floe::scene::specimen& specimen, const params& in, const outputs& out)
        : sim_(sim), specimen_(specimen), out_(out) {
        if (!out.restart.empty()) {
            floe::io::load_checkpoint(out.restart, sim, state_); // keeps the thread count set before
            resumed_ = true;
        }
        const bool bend = in.kind == floe::scene::test_kind::bending;
        title_ = fmt::format("{}{}, d = {:g} mm, {:g} mm/s{}", bend ? "three-point bending" : "uniaxial compression",
                             in.dim == 3 ? " (3D)" : "", 1e3 * in.d, 1e3 * in.speed,
                             in.adaptive() ? fmt::format(" (adaptive drive, up to {:g} x)", in.test.drive.max_factor)
                                           : std::string());
        if (!out.vtk_dir.empty() && out.writes) {
            vtk_.emplace(out.vtk_dir, bend ? "bending" : "compression");
            if (resumed_) vtk_->resume(sim.time()); // continues the series the first part wrote
            else vtk_->write(sim);
        }
        if (resumed_) // the moments already passed (their pictures were taken before the stop)
            for (const auto& c : state_.curve) (void)moments_.after_sample(c.time, c.load, c.broken);
    }

    /// The test's state: a fresh one, or the resumed checkpoint's.
    [[nodiscard]] floe::measure::test_state& state() noexcept { return state_; }

    /// After each sample: false asks the run to stop (a stop request, the checkpoint written).
    bool operator()(const Sim&, const floe::measure::test_state&) { return after_sample(stop_requested()); }
    /// Whether a stop has been requested of this process.
    [[nodiscard]] bool stop_requested() const noexcept { return out_.stop != nullptr && *out_.stop != 0; }
    /// After each sample, `stop` saying whether to stop (over MPI ranks: whether any rank was
    /// asked to). The same decisions on every rank, whichever writes.
    bool after_sample(bool stop) {
        ++samples_;
        if (!out_.png_dir.empty()) {
            const auto& c = state_.curve.back();
            for (const auto& tag : moments_.after_sample(c.time, c.load, c.broken)) snapshot(tag);
        }
        if (!out_.vtk_dir.empty() && samples_ % out_.vtk_every == 0) frame();
        if (stop) {
            save(out_.checkpoint.empty() ? out_.interrupted_checkpoint : out_.checkpoint);
            return false;
        }
        if (!out_.checkpoint.empty() && out_.checkpoint_every > 0 && samples_ % out_.checkpoint_every == 0)
            save(out_.checkpoint);
        return true;
    }

    /// The last VTK frame and pictures of a run that ended (not of one stopped on request), and
    /// in `r` whether it was resumed and the last checkpoint written.
    void finish(report& r) {
        if (!r.outcome.interrupted) {
            if (!out_.vtk_dir.empty() && samples_ % out_.vtk_every != 0) frame(); // the last state
            if (!out_.png_dir.empty() && !state_.curve.empty()) {
                if (!r.outcome.failed) snapshot("end"); // stopped at the time limit or by the guard
                else if (const auto tag = moments_.finished()) snapshot(*tag);
                write_whole([&] { snap::write_load_curve(state_.curve, out_.png_dir, moments_.marks(), title_); });
            }
        }
        r.resumed = resumed_;
        r.checkpoint_written = checkpoint_written_;
    }

    /// Over MPI ranks (collective calls, made on every rank alike): `gather` brings the whole
    /// scene into `sim` before a frame, snapshot or checkpoint is taken of it, and `any(b)`
    /// says whether b holds on any rank, so that a file rank 0 cannot write stops every rank.
    /// Empty functions: one process.
    void over_ranks(std::function<void()> gather, std::function<bool(bool)> any) {
        whole_ = std::move(gather);
        any_ = std::move(any);
    }

private:
    /// The whole scene in `sim`, then `write()` where this process writes; a write that throws
    /// throws on every rank.
    template <class Write>
    void write_whole(Write&& write) {
        if (whole_) whole_();
        std::string what;
        try {
            if (out_.writes) write();
        } catch (const std::exception& e) {
            what = e.what();
            if (!any_) throw;
        }
        if (any_ && any_(!what.empty()))
            throw std::runtime_error(what.empty() ? std::string("rank 0 could not write its output") : what);
    }
    void frame() {
        write_whole([&] {
            if (vtk_) vtk_->write(sim_);
        });
    }
    void snapshot(const std::string& tag) {
        write_whole([&] {
            const auto& c = state_.curve.back();
            const auto stress = floe::measure::particle_stress(sim_);
            snap::write_snapshot(sim_, stress, specimen_, out_.png_dir, tag,
                                 fmt::format("{}: {}, t = {:.4f} s, P = {:.0f} N, {} broken bonds", title_, tag,
                                             c.time - state_.t0, c.load, c.broken));
        });
    }
    void save(const std::string& path) {
        write_whole([&] { floe::io::save_checkpoint(path, floe::io::checkpoint_note{out_.note}, sim_, state_); });
        checkpoint_written_ = path;
    }

    Sim& sim_;
    const floe::scene::specimen& specimen_;
    const outputs& out_;
    floe::measure::test_state state_;
    bool resumed_ = false;
    std::string title_;
    std::optional<floe::io::vtk_series> vtk_;
    snap::moments moments_;
    std::size_t samples_ = 0;
    std::string checkpoint_written_;
    std::function<void()> whole_;
    std::function<bool(bool)> any_;
};

/// floe::measure::run_specimen_test of `sim` (its scene built, its time step set) from the
/// recorder's state, with its outputs after each sample; `progress(time, load, broken bonds)`.
/// Launched as several MPI ranks (built with floe::mpi: FLOE_EXAMPLE_MPI), the test runs over
/// them (floe::mpi::distributed_specimen, a margin of a particle radius): each rank steps its part
/// and every rank takes the same decisions from the same numbers, which are one process's bit
/// for bit but the energy ledger's (summed in another order); the scene is gathered whole for
/// each frame, snapshot and checkpoint, and into `sim` on every rank at the end.
template <class Sim, class Progress>
floe::measure::test_outcome run_test(Sim& sim, const floe::scene::specimen& s, const floe::measure::test_options& opt,
                                     recorder<Sim>& rec, Progress&& progress) {
#ifdef FLOE_EXAMPLE_MPI
    int started = 0; // MPI runs only where a launcher started the process (cli::launch)
    if (MPI_Initialized(&started) == MPI_SUCCESS && started != 0 && floe::mpi::communicator{}.size() > 1) {
        const floe::mpi::communicator world;
        floe::mpi::distributed_specimen<typename Sim::model_type> d(world, sim, s, double(sim.particles().max_radius()));
        const auto any = [world](bool b) { return world.any(b); };
        rec.over_ranks([&] { sim = d.distributed().gather_whole_everywhere(); }, any);
        const auto outcome = floe::measure::run_specimen_test(
            d, s, opt, rec.state(), [&](double t, double load) { progress(t, load, d.breaks().size()); },
            [&](const auto&, const floe::measure::test_state&) { return rec.after_sample(world.any(rec.stop_requested())); });
        sim = d.distributed().gather_whole_everywhere();
        rec.over_ranks({}, any); // `sim` is whole from here on; the writes stay collective
        return outcome;
    }
#endif
    return floe::measure::run_specimen_test(
        sim, s, opt, rec.state(), [&](double t, double load) { progress(t, load, sim.breaks().size()); }, rec);
}

/// One whole test with the dimension's scalar and the integrator `Integ` chosen at compile time
/// (the examples use double and velocity Verlet; `trade_study` the others too), the steps of the
/// examples' main. The energy ledger is on: its cost is within the noise of a run
/// (docs/performance-notes.md). `progress(time, load, broken bonds)` after every sample.
template <class Integ = floe::integrate::velocity_verlet, class Dim, class Progress>
report run_with(params in, Dim dim, Progress&& progress, const outputs& out = {}) {
    using walls = floe::field::walls<floe::contact::hertz>; // the platens; empty with particle plates
    using model = floe::model<Dim, floe::contact::hertz, floe::bond::parallel_bond, Integ, walls, floe::track_energy>;
    using S = typename Dim::scalar;
    in.fill_geometry();
    in.test = in.test_options();
    const floe::contact::hertz contact{{.restitution = in.restitution, .friction = in.mu}};
    const floe::bond::parallel_bond bond{{.youngs_modulus = in.e_b,
                                          .stiffness_ratio = in.lambda_ns,
                                          .radius_factor = in.lambda_r,
                                          .tensile_strength = in.sigma_b,
                                          .shear_strength = in.tau_b}};
    floe::simulation<model> sim{dim, contact, bond};
    sim.template field<walls>().set_law(in.platen_law());

    auto spec = floe::scene::paper_specimen(in.kind, in.d);
    in.apply_to(spec);
    spec.material = sim.add_material({S(in.rho), S(in.particle_modulus()), S(in.nu)});
    spec.tool_material = sim.add_material(in.tool_material<S>());
    report r;
    r.in = in;
    r.specimen = floe::scene::build_specimen(sim, spec);
    r.bonds = floe::scene::bond_specimen(sim, r.specimen);
    sim.set_contact_between_bonded(in.contact_bonded);

    r.dt_critical = sim.critical_time_step();
    r.dt = time_step(in, r.dt_critical);
    check_drive(in, r.dt);
    sim.set_time_step(r.dt, in.force_dt ? floe::time_step_check::force : floe::time_step_check::enforce);
    sim.set_threads(in.threads);
    sim.set_local_damping(in.local_damping);

    recorder rec(sim, r.specimen, in, out);
    const stopwatch clock;
    r.outcome = run_test(sim, r.specimen, in.test, rec, progress);
    r.wall = clock.wall();
    r.cpu = clock.cpu();
    rec.finish(r);

    r.other = floe::measure::analyse(r.specimen, r.outcome.curve, in.other_measure(), r.outcome.gauge_length);
    r.record(sim);
    return r;
}

/// Runs `in` in 2D (disks of the specimen's thickness) or 3D (HCP spheres).
template <class Progress>
report run_specimen(params in, Progress&& progress, const outputs& out = {}) {
    in.fill_geometry();
    check_size(in);
    if (in.dim == 2) return run_with(in, floe::disk2d<double>{in.thickness}, progress, out);
    if (in.dim == 3) return run_with(in, floe::sphere3d<double>{}, progress, out);
    throw floe::invalid_argument("dimension must be 2 or 3, got " + std::to_string(in.dim));
}

inline report run_specimen(const params& in) {
    return run_specimen(in, [](double, double, std::size_t) {});
}

} // namespace run
