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
    double first_break = -1.0;  ///< time of the first broken bond, s (-1: none)
    std::string error;          ///< why the run stopped early (the step's guard tripped); empty if it did not
};

/// Runs `sim` (already built with `spec` and its time step set) and returns the curve and its
/// analysis. `progress(time, load)` is called after every sample. When the step's guard trips
/// (`floe::simulation_error`), the run stops there and `error` says why; the curve and its
/// analysis cover what was run.
template <class Sim, class Progress>
test_outcome run_specimen_test(Sim& sim, const scene::specimen& spec, const test_options& opt, Progress&& progress) {
    floe::detail::require_positive("sample interval", opt.sample_interval);
    floe::detail::require_in_range("stop fraction", opt.stop_fraction, 0.0, 1.0);
    floe::detail::require_positive("max time", opt.max_time);
    test_outcome out;
    const auto& p = sim.particles();
    const specimen_gauge gauge(p, spec);
    out.gauge_length = gauge.length();
    const double dt = sim.time_step();
    const auto every = static_cast<std::size_t>(std::max(1.0, std::round(opt.sample_interval / dt)));
    const double t0 = sim.time();
    double p_max = 0.0;
    const double speed = spec.spec.speed;
    while (sim.time() - t0 < opt.max_time) {
        try {
            sim.step(every);
            if (sim.guard() != 0) sim.check(); // at every sample too: a short run must not slip through
        } catch (const simulation_error& e) { // keep the curve so far; the caller reports it
            out.error = e.what();
            break;
        }
        const double load = group_force(p, spec.loaded, 1);
        const std::size_t broken = sim.breaks().size();
        out.curve.push_back({sim.time(), speed * (sim.time() - t0), gauge.reading(p), load, broken});
        p_max = std::max(p_max, load);
        progress(sim.time() - t0, load);
        if (broken > 0 && load < opt.stop_fraction * p_max) {
            out.failed = true;
            break;
        }
    }
    if (!sim.breaks().empty()) out.first_break = sim.breaks().front().time - t0;
    out.result = analyse(spec, out.curve, opt.modulus_from, out.gauge_length);
    return out;
}

} // namespace floe::measure
