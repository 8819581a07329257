// SPDX-License-Identifier: MIT
/// @file
/// The guard (sim/guard.hpp) on hand-made particles: how a run of n steps is cut so that a
/// check falls on every multiple of the interval, and what the check reports for a non-finite
/// state, a particle that moves more than half its radius or turns more than half a radian in
/// one step, with the cause it names for a driven particle, a forced step and a checked one.
#include <floe/core/disk2d.hpp>
#include <floe/core/error.hpp>
#include <floe/sim/guard.hpp>
#include <floe/store/particle_store.hpp>

#include <doctest/doctest.h>

#include <cmath>
#include <limits>

namespace {

using dim = floe::disk2d<double>;

/// Two particles of radius 1 cm at rest, the second one `m`.
floe::particle_store<dim> pair_of(floe::motion m = floe::motion::free) {
    floe::particle_store<dim> p(dim{0.07});
    p.add_material({});
    floe::particle_spec<dim> s;
    s.radius = 0.01;
    p.add(s);
    s.position = {0.05, 0.0};
    s.motion = m;
    p.add(s);
    return p;
}

/// The guard's message for `p` at time step dt, or "" when it passes.
std::string message(const floe::particle_store<dim>& p, double dt,
                    floe::time_step_check check = floe::time_step_check::enforce) {
    try {
        floe::sim::guard::check(p, dt, check, 300, 0.03);
    } catch (const floe::simulation_error& e) {
        CHECK(e.step() == 300);
        CHECK(e.particle() == 1);
        return e.what();
    }
    return "";
}

} // namespace

TEST_SUITE("sim") {

TEST_CASE("sim guard: a run is cut so that every multiple of the interval is checked") {
    floe::sim::guard g;
    CHECK(g.every() == 100);
    CHECK(g.steps_before_check(0, 1000) == 100);
    CHECK(g.steps_before_check(250, 1000) == 50);
    CHECK(g.steps_before_check(250, 20) == 20);
    CHECK(g.steps_before_check(300, 1000) == 100);
    CHECK(g.due(300));
    CHECK_FALSE(g.due(301));
    g.set_every(0); // off: one piece, never due
    CHECK(g.steps_before_check(250, 1000) == 1000);
    CHECK_FALSE(g.due(0));
    CHECK_FALSE(g.due(300));
}

TEST_CASE("sim guard: a state within the limits passes") {
    auto p = pair_of();
    p.v(0)[1] = 0.49 * 0.01 / 1e-3; // 0.49 of the radius a step
    p.omega(0)[1] = 0.49 / 1e-3;    // 0.49 rad a step
    CHECK(message(p, 1e-3).empty());
}

TEST_CASE("sim guard: it names the particle the step and what it did") {
    auto p = pair_of();
    p.v(0)[1] = 2.0 * 0.01 / 1e-3;
    const auto moved = message(p, 1e-3);
    CHECK(moved.find("step 300 (t = 0.03 s): particle 1 moved 2 of its radius in one step") == 0);
    CHECK(moved.find("passed the stability check, so look at the scene") != std::string::npos);

    p.v(0)[1] = 0.0;
    p.omega(0)[1] = 0.8 / 1e-3;
    CHECK(message(p, 1e-3).find("particle 1 turned 0.8 rad in one step") != std::string::npos);

    p.omega(0)[1] = 0.0;
    p.x(1)[1] = std::numeric_limits<double>::quiet_NaN();
    CHECK(message(p, 1e-3).find("particle 1 has a non-finite position, velocity or spin") != std::string::npos);
}

TEST_CASE("sim guard: the cause is a fast drive or a forced step where the run shows one") {
    auto driven = pair_of(floe::motion::driven);
    driven.v(0)[1] = 10.0;
    CHECK(message(driven, 1e-3).find("it is driven at 10 m/s, too fast for the time step 0.001 s") != std::string::npos);

    auto free = pair_of();
    free.v(0)[1] = 10.0;
    CHECK(message(free, 1e-3, floe::time_step_check::force)
              .find("was set without the stability check and is likely above the stable limit") != std::string::npos);
}

} // TEST_SUITE
