// SPDX-License-Identifier: MIT
/// @file
/// A head-on collision of two equal free particles, no gravity, no friction: the experiment
/// behind the restitution and contact-time tests of the contact laws.
#pragma once

#include "test_support.hpp"

#include <doctest/doctest.h>

#include <cstddef>

namespace floe_test {

struct collision_result {
    double restitution;       ///< separation speed after / approach speed before
    double duration;          ///< time with overlap > 0, s (start and end interpolated)
    double max_overlap;       ///< largest overlap seen, m
    double critical_step;     ///< sim.critical_time_step() just before the impact, s
    std::size_t contact_steps; ///< steps with contact_count() > 0
};

/// Two particles of radius r approach along x at relative speed v and collide; steps of `dt`
/// until the contact has ended (contact_count() back to 0 after having been > 0).
template <class Dim, class Law>
collision_result head_on(const Law& law, double r, double v, double dt) {
    using S = typename Dim::scalar;
    floe::simulation<floe::model<Dim, Law, floe::bond::no_bond>> sim(make_dimension<Dim>(), law);
    sim.add_material(ice<S>());
    // start 3.5 steps' travel apart, so the contact begins within a few steps and mid-step
    const double gap = 3.5 * v * dt;
    floe::particle_spec<Dim> p;
    p.radius = S(r);
    p.position = axis_vector<Dim>(0, -(r + 0.5 * gap));
    p.velocity = axis_vector<Dim>(0, 0.5 * v);
    sim.add_particle(p);
    p.position = axis_vector<Dim>(0, r + 0.5 * gap);
    p.velocity = axis_vector<Dim>(0, -0.5 * v);
    sim.add_particle(p);

    collision_result out{};
    out.critical_step = sim.critical_time_step();
    sim.set_time_step(dt);

    const auto& ps = sim.particles();
    auto overlap = [&] { return 2.0 * r - double(ps.position(1)[0] - ps.position(0)[0]); };
    double prev = overlap(), t_start = -1.0, t_end = -1.0;
    bool touched = false;
    // generous bound: the slowest, most damped collision here lasts a few thousand steps
    for (std::size_t n = 0; n < 200000; ++n) {
        sim.step();
        const double d = overlap(), t = sim.time();
        out.max_overlap = std::max(out.max_overlap, d);
        if (prev <= 0.0 && d > 0.0) t_start = t - dt * d / (d - prev);
        if (prev > 0.0 && d <= 0.0) t_end = t - dt * d / (d - prev);
        prev = d;
        if (sim.contact_count() > 0) {
            touched = true;
            ++out.contact_steps;
        } else if (touched) {
            break;
        }
    }
    REQUIRE(touched);
    REQUIRE(sim.contact_count() == 0);
    REQUIRE(t_end > t_start);
    REQUIRE(t_start >= 0.0);
    out.duration = t_end - t_start;
    out.restitution = double(ps.velocity(1)[0] - ps.velocity(0)[0]) / v;
    return out;
}

} // namespace floe_test
