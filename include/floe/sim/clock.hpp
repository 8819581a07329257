// SPDX-License-Identifier: MIT
/// @file
/// `sim::clock`: the simulation's time step, step count and time.
///
/// The time at the end of step n is t_0 + (n - n_0) dt, where (t_0, n_0) is the time and step
/// of the last change of dt: counted, not summed, so the clock does not gather round-off step
/// by step, and a run of N steps ends at the same time in any number of `step` calls. Time is
/// kept in double whatever the model's scalar, so float builds do not lose the clock.
#pragma once

#include <cstdint>

namespace floe::sim {

/// Time step, step count and time (see the file comment).
struct clock {
    double dt = 0.0;          ///< time step, s (0: not set)
    double time = 0.0;        ///< at the end of step `steps`, s
    double offset = 0.0;      ///< t_0: the time at the last change of dt, s
    std::uint64_t steps = 0;  ///< steps taken
    std::uint64_t base = 0;   ///< n_0: the step at the last change of dt

    /// Time at the end of step n under the current dt, s.
    [[nodiscard]] double at(std::uint64_t n) const noexcept { return offset + double(n - base) * dt; }
    /// The clock at the end of step n.
    void set_step(std::uint64_t n) noexcept {
        steps = n;
        time = at(n);
    }
    /// Sets the time step; the time counts on from now.
    void set_dt(double step) noexcept {
        offset = time;
        base = steps;
        dt = step;
    }

    /// For checkpoints (io/checkpoint.hpp), in this order.
    template <class Archive>
    void serialize(Archive& ar) {
        ar(dt)(time)(offset)(steps)(base);
    }
};

} // namespace floe::sim
