// SPDX-License-Identifier: MIT
/// @file
/// `sim::guard`: the state check a run makes every so many steps.
///
/// A particle that moves more than half its radius, or turns more than half a radian, in one
/// step is beyond what any stable run does: the contact law sees overlaps it was never meant
/// for and the next steps blow up. The guard looks for that (|v| dt > r / 2, |w| dt > 1/2) and
/// for non-finite positions, velocities and spins, and throws `floe::simulation_error` naming
/// the step, the time, the particle's stable id and the likeliest cause this run can see: a
/// drive too fast for the step, a step set without the stability check, or (the step checked)
/// the scene itself. One pass over the velocities per check: well under 1 % of a step when it
/// runs every 100 steps.
#pragma once

#include <floe/core/error.hpp>
#include <floe/core/motion.hpp>
#include <floe/sim/time_step.hpp>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string>

namespace floe::sim {

/// How often the state is checked, and the check (see the file comment).
class guard {
public:
    /// Every `n` steps (0: never).
    void set_every(std::size_t n) noexcept { every_ = n; }
    [[nodiscard]] std::size_t every() const noexcept { return every_; }

    /// Of the `n` steps a run still has to make after step `steps`, how many come before the
    /// next check (`n` when the guard is off).
    [[nodiscard]] std::size_t steps_before_check(std::uint64_t steps, std::size_t n) const noexcept {
        if (every_ == 0) return n;
        const std::uint64_t to_check = every_ - steps % every_;
        return std::size_t(std::min<std::uint64_t>(to_check, n));
    }
    /// Whether step `steps` ends with a check.
    [[nodiscard]] bool due(std::uint64_t steps) const noexcept { return every_ != 0 && steps % every_ == 0; }

    /// Throws `floe::simulation_error` for the first particle of `p` with a non-finite state
    /// or one that moves more than half its radius (turns more than half a radian) per step of
    /// dt at its current velocity; `check` is how dt was set, `step` and `time` name the moment.
    template <class Store>
    static void check(const Store& p, double dt, time_step_check check, std::uint64_t step, double time) {
        const auto r = p.radius();
        for (std::size_t i = 0; i < p.size(); ++i) {
            double v2 = 0.0, w2 = 0.0;
            bool finite = true;
            for (int k = 0; k < Store::dim; ++k) {
                const double x = p.x(k)[i], v = p.v(k)[i];
                finite = finite && std::isfinite(x) && std::isfinite(v);
                v2 += v * v;
            }
            for (int k = 0; k < Store::rot_dim; ++k) {
                const double w = p.omega(k)[i];
                finite = finite && std::isfinite(w);
                w2 += w * w;
            }
            const double half = 0.5 * double(r[i]);
            if (finite && v2 * dt * dt <= half * half && w2 * dt * dt <= 0.25) continue;
            const std::string what = !finite ? "has a non-finite position, velocity or spin"
                                     : v2 * dt * dt > half * half
                                         ? "moved " + detail::format_value(std::sqrt(v2) * dt / double(r[i])) +
                                               " of its radius in one step"
                                         : "turned " + detail::format_value(std::sqrt(w2) * dt) + " rad in one step";
            // the cause this run can see: a drive too fast for the step, a step that was not
            // checked against the stable limit, or (the step checked) the scene itself
            const std::string cause =
                p.motions()[i] == motion::driven
                    ? "; it is driven at " + detail::format_value(std::sqrt(v2)) +
                          " m/s, too fast for the time step " + detail::format_value(dt) + " s (a slower drive)"
                : check == time_step_check::force
                    ? "; the time step " + detail::format_value(dt) +
                          " s was set without the stability check and is likely above the stable limit"
                    : "; the time step " + detail::format_value(dt) +
                          " s passed the stability check, so look at the scene: particles that started with a "
                          "large overlap, or an impact faster than the step resolves";
            throw simulation_error("step " + std::to_string(step) + " (t = " + detail::format_value(time) +
                                       " s): particle " + std::to_string(p.ids()[i]) + " " + what + cause,
                                   step, p.ids()[i]);
        }
    }

    /// For checkpoints (io/checkpoint.hpp).
    template <class Archive>
    void serialize(Archive& ar) {
        ar(every_);
    }

private:
    std::size_t every_ = 100;
};

} // namespace floe::sim
