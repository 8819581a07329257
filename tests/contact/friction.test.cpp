// SPDX-License-Identifier: MIT
/// @file
/// Coulomb friction and the torques it makes: a particle launched with speed v0 and no spin
/// onto a large fixed particle (radius 100 r, the "floor") under gravity. While it slides the
/// friction force is mu F_n and decelerates it at mu g; spin builds up until it rolls, at
///   v = v0 (m r^2 / I) / (1 + m r^2 / I) = 2/3 v0 (disk), 5/7 v0 (sphere).
#include "../support/test_support.hpp"

#include <floe/floe.hpp>

#include <doctest/doctest.h>

#include <cmath>
#include <cstddef>

namespace {

using floe_test::rel_err;

/// Deceleration: the floor's curvature (the particle sweeps +-1e-3 rad about the top, so
/// gravity has a tangential part up to 0.3 % of mu g) and the centripetal relief of F_n (0.2 %).
constexpr double deceleration_tol = 0.02;
/// Rolling speed: the same curvature effects, and the tangential spring's ring-down at the
/// stick transition.
constexpr double rolling_tol = 0.03;
/// The cap is applied by scaling, then recomputed here from summed forces: round-off only.
constexpr double cap_tol = 1e-9;

constexpr double mu = 0.3;
constexpr double g = 9.81;
constexpr double r = 0.005;          // m
constexpr double floor_r = 100 * r;  // m
constexpr double v0 = 0.1;           // m/s
constexpr double k_n = 1e5;          // N/m: static overlap m g / k_n ~ 5e-7 m (disk)

} // namespace

TEST_SUITE("contact") {

TEST_CASE_TEMPLATE("friction: sliding obeys the Coulomb cap and ends in rolling", Dim, floe::disk2d<double>,
                   floe::sphere3d<double>) {
    using V = typename Dim::vector;
    floe::simulation<floe::model<Dim, floe::contact::hooke, floe::bond::no_bond>> sim(
        floe_test::make_dimension<Dim>(),
        floe::contact::hooke(floe::contact::hooke::parameters{.stiffness = k_n, .restitution = 0.3, .friction = mu}));
    sim.add_material(floe_test::ice<double>());
    sim.set_gravity(floe_test::axis_vector<Dim>(1, -g));

    const double m = floe_test::analytic_mass<Dim>(920.0, r);
    const double mr2_over_i = m * r * r / floe_test::analytic_inertia<Dim>(m, r);
    const double t_roll = v0 / (mu * g * (1.0 + mr2_over_i));
    const double v_roll = v0 * mr2_over_i / (1.0 + mr2_over_i);
    // start before the top so that the sliding path is centred on it
    const double slide = v0 * t_roll - 0.5 * mu * g * t_roll * t_roll;
    const double theta0 = -0.5 * slide / (floor_r + r);
    const V up = floe_test::axis_vector<Dim>(0, std::sin(theta0)) + floe_test::axis_vector<Dim>(1, std::cos(theta0));
    const V along = floe_test::axis_vector<Dim>(0, std::cos(theta0)) - floe_test::axis_vector<Dim>(1, std::sin(theta0));

    floe::particle_spec<Dim> floor;
    floor.radius = floor_r;
    floor.motion = floe::motion::fixed;
    sim.add_particle(floor);
    floe::particle_spec<Dim> ball;
    ball.radius = r;
    ball.position = (floor_r + r - m * g / k_n) * up; // at its static overlap
    ball.velocity = v0 * along;
    const auto id = sim.add_particle(ball);
    const std::size_t b = sim.particles().index_of(id);

    const double dt = 0.05 * sim.critical_time_step();
    sim.set_time_step(dt);
    const auto& ps = sim.particles();

    // tangential speed and spin rate of the ball's surface, along the local tangent
    auto normal_of = [&] { return V(ps.position(b).normalized()); };
    auto tangential_speed = [&] {
        const V n = normal_of();
        const V v = ps.velocity(b);
        return (v - v.dot(n) * n).norm();
    };
    auto slip = [&] { // speed of the contact point relative to the floor
        const V n = normal_of();
        const V v = ps.velocity(b) + Dim::cross(ps.angular_velocity(b), (-r) * n);
        return (v - v.dot(n) * n).norm();
    };

    double v_early = 0, t_early = 0, v_late = 0, t_late = 0, worst_excess = 0, closest_to_cap = 1;
    const auto steps = static_cast<std::size_t>(3.0 * t_roll / dt);
    for (std::size_t s = 0; s < steps; ++s) {
        sim.step();
        REQUIRE(sim.contact_count() == 1);
        // the contact force: total force less gravity, split along the line of centres
        const V fc = ps.force(b) - m * floe_test::axis_vector<Dim>(1, -g);
        const V n = normal_of();
        const double fn = fc.dot(n);
        const double ft = (fc - fn * n).norm();
        REQUIRE(fn > 0.0);
        worst_excess = std::max(worst_excess, ft / (mu * fn) - 1.0);
        const double t = sim.time();
        if (t < 0.9 * t_roll) closest_to_cap = std::min(closest_to_cap, 1.0 - ft / (mu * fn));
        if (t <= 0.2 * t_roll) { v_early = tangential_speed(); t_early = t; }
        if (t <= 0.8 * t_roll) { v_late = tangential_speed(); t_late = t; }
    }
    const double decel = (v_early - v_late) / (t_late - t_early);
    CHECK(worst_excess < cap_tol);
    // while sliding the force sits on the cap (it is not merely below it)
    CHECK(closest_to_cap < 1e-6);
    CHECK(rel_err(decel, mu * g) < deceleration_tol);
    // rolling: the contact point is at rest and the speed is the analytic one
    CHECK(rel_err(tangential_speed(), v_roll) < rolling_tol);
    CHECK(slip() < 0.01 * v_roll);
}
}
