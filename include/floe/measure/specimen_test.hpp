// SPDX-License-Identifier: MIT
/// @file
/// Runs a specimen test (bending or compression) to failure and measures it: the driver the
/// examples, the validation tests and the calibration use, written once.
///
/// Every `sample_interval` seconds of simulated time the load on the driven tool, the tool's
/// displacement and the specimen gauge are recorded. The load is the force of the specimen on
/// the tool along the loading direction: on the pin or the top plate's particles, or with
/// platens the top platen's wall load (`tool_load`); the displacement is the tool's speed times
/// the time since the start. The run stops when the load has fallen
/// below `stop_fraction` of its maximum after bonds started to break (the specimen failed), or
/// at a limit: `max_time` of simulated time, or the tool travel limit.
///
/// The travel limit (`travel_limit`) lets a run go on until the specimen fails, whatever E_b,
/// sigma_b and d are, and still ends a run that cannot fail. It is the smaller of
///  - the travel at which the load would reach `strength_bound` (a stress, Pa: an upper bound of
///    the strength the caller expects) at the compliance measured so far, U(P_max) / P_max, the
///    tool's travel per newton at the largest load yet (which includes the indentation under the
///    tools); contacts stiffen as they are pressed, so this overestimates the travel needed,
///    and a specimen that softens before it breaks keeps the compliance of its stiffest state;
///  - a travel at which the test has lost its meaning: the beam height h (bending), 20 % of
///    the specimen's height (compression).
/// Until the load is positive only the second applies.
#pragma once

#include <floe/core/error.hpp>
#include <floe/measure/gauge.hpp>
#include <floe/measure/load_curve.hpp>
#include <floe/measure/quasi_static_drive.hpp>
#include <floe/scene/specimen.hpp>

#include <cmath>
#include <cstddef>
#include <limits>
#include <optional>
#include <string>
#include <vector>

namespace floe::measure {

struct test_options {
    double sample_interval = 1e-4; ///< s of simulated time between curve samples
    double stop_fraction = 0.5;    ///< stop once P < this * P_max after the first break
    /// s of simulated time at most (infinity: the travel limit alone ends a run that does not fail)
    double max_time = std::numeric_limits<double>::infinity();
    /// m of tool travel at most; 0: the automatic limit of `travel_limit`
    double max_travel = 0.0;
    /// Pa: a stress the specimen is not expected to exceed, for the automatic travel limit
    /// (0: only its geometric part)
    double strength_bound = 0.0;
    deformation modulus_from = deformation::gauge;
    /// How the tool moves: at the spec's speed (constant, the default), or the adaptive servo
    drive_options drive{};
};

/// Steps between two speed updates of the adaptive drive: a tenth of a sample, at least one.
[[nodiscard]] inline std::size_t drive_steps(std::size_t sample_steps) noexcept {
    return std::max<std::size_t>(1, sample_steps / 10);
}

/// Why a test run ended.
enum class test_end {
    failed,      ///< the load fell below `stop_fraction` of P_max after bonds broke
    time_limit,  ///< `max_time` of simulated time passed first
    travel_limit, ///< the tool travelled its limit first (`travel_limit`)
    guard,       ///< the step's guard tripped (`error` says why)
    interrupted, ///< the caller's `after_sample` asked to stop
};

struct test_outcome {
    std::vector<curve_point> curve;
    test_result result;
    double gauge_length = 0.0;
    bool failed = false;        ///< the stop criterion was met (`end == test_end::failed`)
    bool interrupted = false;   ///< the caller's `after_sample` asked to stop
    test_end end = test_end::time_limit;
    double travel_limit = 0.0;  ///< m: the tool travel limit in force at the end
    double first_break = -1.0;  ///< time of the first broken bond, s (-1: none)
    std::string error;          ///< why the run stopped early (the step's guard tripped); empty if it did not
    /// The drive: its state at the end (the adaptive drive's top speed reached, when it came
    /// back to the base speed for good; the constant drive's base speed only)
    drive_state drive{};
    double speed_at_first_break = 0.0; ///< m/s: the tool's speed at the sample of the first break (0: none)
};

/// The travel at which a test has lost its meaning, m: the beam height (bending), 20 % of the
/// specimen's height (compression).
[[nodiscard]] inline double travel_cap(const scene::specimen& s) noexcept {
    return s.spec.kind == scene::test_kind::bending ? s.h : 0.2 * s.gauge;
}

/// The tool travel limit in force once the largest load so far is `peak_load`, reached at the
/// travel `peak_travel` (see the file's comment), m.
[[nodiscard]] inline double travel_limit(const scene::specimen& s, const test_options& opt, double peak_load,
                                         double peak_travel) {
    if (opt.max_travel > 0.0) return opt.max_travel;
    const double cap = travel_cap(s);
    if (!(opt.strength_bound > 0.0) || !(peak_load > 0.0)) return cap;
    // the load at strength_bound, from sigma(P) linear in P (load_curve.hpp)
    const double p_bound = opt.strength_bound / stress(s, 1.0);
    return std::min(cap, peak_travel * p_bound / peak_load);
}

/// The force of the specimen on the driven tool along y, N: the sum over the pin's or top
/// plate's particles, or the top platen's load (field::walls) with `plate_kind::platens`.
template <class Sim>
[[nodiscard]] double tool_load(const Sim& sim, const scene::specimen& s) {
    if (s.spec.plates == scene::plate_kind::platens) {
        if constexpr (scene::has_platen_field<Sim>)
            return sim.template field<field::walls<typename Sim::contact_law>>().load(s.top_platen).force[1];
        else
            throw invalid_argument("a specimen with platens needs a model that lists floe::field::walls");
    }
    return group_force(sim.particles(), s.loaded, 1);
}

/// The reaction of the fixed tool along y, N, positive when it pushes the specimen towards the
/// driven one: the supports' or bottom plate's particles, or the bottom platen's load. In
/// quasi-static loading it balances `tool_load` (bending: the supports carry the pin's load).
template <class Sim>
[[nodiscard]] double fixed_reaction(const Sim& sim, const scene::specimen& s) {
    if (s.spec.plates == scene::plate_kind::platens) {
        if constexpr (scene::has_platen_field<Sim>)
            return -sim.template field<field::walls<typename Sim::contact_law>>().load(s.bottom_platen).force[1];
        else
            throw invalid_argument("a specimen with platens needs a model that lists floe::field::walls");
    }
    return -group_force(sim.particles(), s.fixed, 1);
}

/// What a test run has measured so far: all a resumed run needs besides the simulation (a
/// checkpoint holds both, io/checkpoint.hpp).
struct test_state {
    std::vector<curve_point> curve;
    double t0 = 0.0;             ///< simulated time at the start of the test, s
    double p_max = 0.0;          ///< largest load so far, N
    double gauge_initial = 0.0;  ///< the gauge's reading at the start (`specimen_gauge::initial`)
    bool started = false;        ///< false: the next run starts the test at the current state
    drive_state drive{};         ///< the adaptive drive's speed law and the tool's travel
    double speed_at_first_break = 0.0; ///< m/s (0: no break yet)

    template <class Archive>
    void serialize(Archive& ar) {
        ar(curve)(t0)(p_max)(gauge_initial)(started)(drive)(speed_at_first_break);
    }
};

/// Runs `sim` (already built with `spec` and its time step set) and returns the curve and its
/// analysis. `progress(time, load)` is called after every sample. When the step's guard trips
/// (`floe::simulation_error`), the run stops there and `error` says why; the curve and its
/// analysis cover what was run.
///
/// The form with `state` continues a test where `state` left it (a fresh `test_state` starts
/// one), and calls `after_sample(sim, state)` after each sample; when that returns false the
/// run stops with `interrupted` set, and `state` holds what a later call resumes from.
template <class Sim, class Progress, class AfterSample>
test_outcome run_specimen_test(Sim& sim, const scene::specimen& spec, const test_options& opt, test_state& state,
                               Progress&& progress, AfterSample&& after_sample) {
    floe::detail::require_positive("sample interval", opt.sample_interval);
    floe::detail::require_in_range("stop fraction", opt.stop_fraction, 0.0, 1.0);
    if (!(opt.max_time > 0.0)) // +infinity allowed
        throw invalid_argument("max time must be positive, got " + floe::detail::format_value(opt.max_time));
    floe::detail::require_non_negative("max travel", opt.max_travel);
    floe::detail::require_non_negative("strength bound", opt.strength_bound);
    opt.drive.validate();
    const bool adaptive = opt.drive.mode == drive_mode::adaptive;
    if (!(spec.spec.speed > 0.0) && !std::isfinite(opt.max_time))
        throw invalid_argument("the tool does not move (speed 0): a test without a time limit would never end");
    test_outcome out;
    const auto& p = sim.particles();
    if (!state.started) {
        state = {};
        state.t0 = sim.time();
        state.gauge_initial = specimen_gauge(p, spec).initial();
        state.started = true;
    }
    const specimen_gauge gauge(spec, state.gauge_initial);
    out.gauge_length = gauge.length();
    const double dt = sim.time_step();
    const auto every = static_cast<std::size_t>(std::max(1.0, std::round(opt.sample_interval / dt)));
    const double t0 = state.t0;
    const double speed = spec.spec.speed;
    if (adaptive && !(speed > 0.0)) throw invalid_argument("the adaptive drive needs a positive tool speed");
    if (!adaptive && state.drive.base == 0.0)
        state.drive.base = state.drive.from = state.drive.to = state.drive.top_reached = speed;
    // the adaptive drive's servo; the constant drive's tool moves at `speed` from t0 on
    std::optional<quasi_static_drive> servo;
    if (adaptive) {
        servo.emplace(opt.drive, state.drive, speed);
        set_tool_speed(sim, spec, servo->speed(sim.time() - t0)); // a resumed run: the speed it stopped at
    }
    const std::size_t chunk = drive_steps(every);
    const auto stopped = [&] {
        return !state.curve.empty() && state.curve.back().broken > 0 &&
               state.curve.back().load < opt.stop_fraction * state.p_max;
    };
    out.failed = stopped(); // a resumed run that had already failed
    out.end = out.failed ? test_end::failed : test_end::time_limit;
    const auto travelled = [&] { return state.curve.empty() ? 0.0 : state.curve.back().deflection; };
    double peak_load = 0.0, peak_travel = 0.0; // of the samples so far (a resumed run has some)
    const auto track_peak = [&](const curve_point& c) {
        if (c.load > peak_load) {
            peak_load = c.load;
            peak_travel = c.deflection;
        }
        out.travel_limit = travel_limit(spec, opt, peak_load, peak_travel);
    };
    out.travel_limit = travel_limit(spec, opt, 0.0, 0.0);
    for (const auto& c : state.curve) track_peak(c);
    while (!out.failed) {
        if (sim.time() - t0 >= opt.max_time) {
            out.end = test_end::time_limit;
            break;
        }
        if (travelled() >= out.travel_limit) {
            out.end = test_end::travel_limit;
            break;
        }
        try {
            if (servo) {
                for (std::size_t done = 0; done < every;) {
                    const std::size_t n = std::min(chunk, every - done);
                    const double v = servo->speed(sim.time() - t0);
                    set_tool_speed(sim, spec, v);
                    sim.step(n);
                    servo->advance(v, double(n) * dt);
                    done += n;
                }
            } else {
                sim.step(every);
            }
            if (sim.guard() != 0) sim.check(); // at every sample too: a short run must not slip through
        } catch (const simulation_error& e) { // keep the curve so far; the caller reports it
            out.error = e.what();
            out.end = test_end::guard;
            break;
        }
        const double load = tool_load(sim, spec);
        const std::size_t broken = sim.breaks().size();
        const double u = servo ? servo->travelled() : speed * (sim.time() - t0);
        if (broken > 0 && state.speed_at_first_break == 0.0)
            state.speed_at_first_break = servo ? servo->speed(sim.time() - t0) : speed;
        if (servo) servo->observe(sim.time() - t0, max_bond_utilisation(sim), broken);
        else state.drive.travelled = u;
        state.curve.push_back({sim.time(), u, gauge.reading(p), load, broken});
        state.p_max = std::max(state.p_max, load);
        progress(sim.time() - t0, load);
        out.failed = stopped();
        if (out.failed) out.end = test_end::failed;
        track_peak(state.curve.back());
        if (!after_sample(sim, static_cast<const test_state&>(state))) {
            out.interrupted = !out.failed;
            if (out.interrupted) out.end = test_end::interrupted;
            break;
        }
    }
    out.curve = state.curve;
    out.drive = state.drive;
    out.speed_at_first_break = state.speed_at_first_break;
    if (!sim.breaks().empty()) out.first_break = sim.breaks().front().time - t0;
    out.result = analyse(spec, out.curve, opt.modulus_from, out.gauge_length);
    return out;
}

/// A whole test from the current state, with progress reports only.
template <class Sim, class Progress>
test_outcome run_specimen_test(Sim& sim, const scene::specimen& spec, const test_options& opt, Progress&& progress) {
    test_state state;
    return run_specimen_test(sim, spec, opt, state, progress, [](const Sim&, const test_state&) { return true; });
}

} // namespace floe::measure
