// SPDX-License-Identifier: MIT
/// @file
/// Runs a specimen test (bending or compression) to failure and measures it: the driver the
/// examples, the validation tests and the calibration use, written once.
///
/// Every `sample_interval` seconds of simulated time the load on the driven tool, the tool's
/// displacement and the specimen gauge are recorded. The run stops when the load has fallen
/// below `stop_fraction` of its maximum after bonds started to break (the specimen failed), or
/// at `max_time`.
#pragma once

#include <floe/core/error.hpp>
#include <floe/measure/gauge.hpp>
#include <floe/measure/load_curve.hpp>
#include <floe/scene/specimen.hpp>

#include <cmath>
#include <cstddef>
#include <string>
#include <vector>

namespace floe::measure {

struct test_options {
    double sample_interval = 1e-4; ///< s of simulated time between curve samples
    double stop_fraction = 0.5;    ///< stop once P < this * P_max after the first break
    double max_time = 5.0;         ///< s of simulated time at most
    deformation modulus_from = deformation::gauge;
};

struct test_outcome {
    std::vector<curve_point> curve;
    test_result result;
    double gauge_length = 0.0;
    bool failed = false;        ///< the stop criterion was met (not max_time)
    bool interrupted = false;   ///< the caller's `after_sample` asked to stop
    double first_break = -1.0;  ///< time of the first broken bond, s (-1: none)
    std::string error;          ///< why the run stopped early (the step's guard tripped); empty if it did not
};

/// What a test run has measured so far: all a resumed run needs besides the simulation (a
/// checkpoint holds both, io/checkpoint.hpp).
struct test_state {
    std::vector<curve_point> curve;
    double t0 = 0.0;             ///< simulated time at the start of the test, s
    double p_max = 0.0;          ///< largest load so far, N
    double gauge_initial = 0.0;  ///< the gauge's reading at the start (`specimen_gauge::initial`)
    bool started = false;        ///< false: the next run starts the test at the current state

    template <class Archive>
    void serialize(Archive& ar) {
        ar(curve)(t0)(p_max)(gauge_initial)(started);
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
    floe::detail::require_positive("max time", opt.max_time);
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
    const auto stopped = [&] {
        return !state.curve.empty() && state.curve.back().broken > 0 &&
               state.curve.back().load < opt.stop_fraction * state.p_max;
    };
    out.failed = stopped(); // a resumed run that had already failed
    while (!out.failed && sim.time() - t0 < opt.max_time) {
        try {
            sim.step(every);
            if (sim.guard() != 0) sim.check(); // at every sample too: a short run must not slip through
        } catch (const simulation_error& e) { // keep the curve so far; the caller reports it
            out.error = e.what();
            break;
        }
        const double load = group_force(p, spec.loaded, 1);
        const std::size_t broken = sim.breaks().size();
        state.curve.push_back({sim.time(), speed * (sim.time() - t0), gauge.reading(p), load, broken});
        state.p_max = std::max(state.p_max, load);
        progress(sim.time() - t0, load);
        out.failed = stopped();
        if (!after_sample(sim, static_cast<const test_state&>(state))) {
            out.interrupted = !out.failed;
            break;
        }
    }
    out.curve = state.curve;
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
