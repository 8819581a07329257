// SPDX-License-Identifier: MIT
/// @file
/// The integrators: energy conservation of an elastic granular box, the order of accuracy as
/// dt halves, and exact conservation of linear and angular momentum.
#include "../support/test_support.hpp"

#include <floe/floe.hpp>

#include <doctest/doctest.h>

#include <cmath>
#include <cstddef>
#include <numbers>

namespace {

using floe_test::rel_err;
using floe::contact::hertz;
using floe::contact::hooke;
using floe::integrate::symplectic_euler;
using floe::integrate::velocity_verlet;

/// Velocity Verlet is symplectic: no secular drift, only the O((omega dt)^2) wobble of the
/// energy stored in closed contacts, (omega dt)^2 / 4 = 1e-4 of it at omega dt = 0.02 for the
/// lightest pair (1e-5 of the total seen).
constexpr double energy_drift_tol = 1e-4;
/// Error ratio at dt and dt/2: 2^order, up to the next-order term (h = omega dt <= 0.035).
constexpr double first_order_ratio_tol = 0.2;
constexpr double second_order_ratio_lo = 3.2, second_order_ratio_hi = 4.8;
/// Pairwise equal and opposite forces, torques about the contact point: momenta are conserved
/// to round-off, relative to the sum of the magnitudes.
constexpr double momentum_tol = 1e-12;

/// One free disk pressed between two fixed ones on the x axis (overlap delta0 on each side,
/// so neither contact opens): a harmonic oscillator with omega^2 = 2 k / m. Released at
/// x = A, v = 0; returns |x(T) - A cos(omega T)| / A after `steps` steps to T.
template <class Integ>
double oscillator_error(std::size_t steps) {
    using Dim = floe::disk2d<double>;
    constexpr double k = 1e5, r = 0.005, delta0 = 1e-4, amplitude = 0.3 * delta0;
    floe::simulation<floe::model<Dim, hooke, floe::bond::no_bond, Integ>> sim(
        Dim(floe_test::thickness),
        hooke(hooke::parameters{.stiffness = k, .kt_ratio = 0.0, .restitution = 1.0, .friction = 0.0}));
    sim.add_material(floe_test::ice<double>());
    const auto id = floe_test::add_pressed_particle(sim, r, delta0, amplitude);
    const double omega = std::sqrt(2 * k / floe_test::analytic_mass<Dim>(920.0, r));
    // 2 1/4 periods: there sin(omega T) = 1, so both a phase and an amplitude error show
    const double t_end = (4.5 * std::numbers::pi) / omega;
    sim.set_time_step(t_end / double(steps));
    sim.step(steps);
    REQUIRE(sim.contact_count() == 2);
    CHECK(sim.time() == doctest::Approx(t_end).epsilon(1e-12));
    const double x = sim.particles().position(sim.particles().index_of(id))[0];
    return std::abs(x - amplitude * std::cos(omega * t_end)) / amplitude;
}

} // namespace

TEST_SUITE("integrate") {

TEST_CASE("velocity_verlet: energy of an elastic granular box does not drift") {
    using Dim = floe::disk2d<double>;
    floe::simulation<floe::model<Dim, hooke, floe::bond::no_bond, velocity_verlet>> sim(
        Dim(floe_test::thickness), hooke(hooke::parameters{.stiffness = 1e5, .restitution = 1.0, .friction = 0.0}));
    sim.add_material(floe_test::ice<double>());
    floe::scene::granular_box_spec spec;
    spec.per_side = 12;
    spec.size_ratio = 0.6;
    spec.speed = 0.5;
    spec.walls = true;
    const std::size_t free = floe::scene::add_granular_box(sim, spec);
    REQUIRE(sim.particles().size() > free); // walls are there
    // 1 % of the stable step of the lightest pair, 2 / sqrt(2 k / m_min). (At the start few pairs
    // are listed, so critical_time_step() sees only some of the contacts to come.)
    const double m_min = floe_test::analytic_mass<Dim>(920.0, spec.size_ratio * spec.radius);
    sim.set_time_step(0.01 * 2.0 / std::sqrt(2.0 * 1e5 / m_min));

    auto energy = [&] { return floe::measure::kinetic_energy(sim.particles()) + sim.contact_energy(); };
    const double e0 = energy();
    double worst = 0.0;
    std::size_t contacts_seen = 0;
    for (int block = 0; block < 100; ++block) {
        sim.step(1000);
        worst = std::max(worst, rel_err(energy(), e0));
        contacts_seen = std::max(contacts_seen, sim.contact_count());
    }
    CHECK(sim.step_count() == 100000);
    CHECK(worst < energy_drift_tol);
    // the particles did collide (with each other and with the walls) many times
    CHECK(sim.neighbors().builds() > 10);
    CHECK(contacts_seen > free / 10);
}

TEST_CASE("integrators: order of accuracy as dt halves") {
    const double se1 = oscillator_error<symplectic_euler>(400), se2 = oscillator_error<symplectic_euler>(800);
    const double vv1 = oscillator_error<velocity_verlet>(400), vv2 = oscillator_error<velocity_verlet>(800);
    CAPTURE(se1);
    CAPTURE(se2);
    CAPTURE(vv1);
    CAPTURE(vv2);
    CHECK(rel_err(se1 / se2, 2.0) < first_order_ratio_tol);
    CHECK(vv1 / vv2 > second_order_ratio_lo);
    CHECK(vv1 / vv2 < second_order_ratio_hi);
    CHECK(vv1 < 0.1 * se1); // and the second-order method is the more accurate one
}
}

// --- momentum conservation over both laws and both dimensions ------------------------------
namespace {
template <class Dim, class Law>
struct box_case {
    using dimension = Dim;
    using law = Law;
};
using hooke2d = box_case<floe::disk2d<double>, hooke>;
using hooke3d = box_case<floe::sphere3d<double>, hooke>;
using hertz2d = box_case<floe::disk2d<double>, hertz>;
using hertz3d = box_case<floe::sphere3d<double>, hertz>;
} // namespace
TYPE_TO_STRING_AS("hooke 2D", hooke2d);
TYPE_TO_STRING_AS("hooke 3D", hooke3d);
TYPE_TO_STRING_AS("hertz 2D", hertz2d);
TYPE_TO_STRING_AS("hertz 3D", hertz3d);

TEST_SUITE("integrate") {
TEST_CASE_TEMPLATE("integrators: linear and angular momentum are conserved to round-off", T, hooke2d, hooke3d,
                   hertz2d, hertz3d) {
    using Dim = typename T::dimension;
    using Law = typename T::law;
    typename Law::parameters lp;
    lp.restitution = 0.5;
    lp.friction = 0.3;
    floe::simulation<floe::model<Dim, Law, floe::bond::no_bond>> sim(floe_test::make_dimension<Dim>(), Law(lp));
    sim.add_material(floe_test::ice<double>());
    floe::scene::granular_box_spec spec;
    spec.per_side = Dim::dim == 2 ? 12 : 5;
    spec.size_ratio = 0.5;
    spec.gap = 0.02;
    spec.speed = 1.0;
    spec.walls = false; // no fixed particles: nothing outside the system exerts a force
    floe::scene::add_granular_box(sim, spec);
    sim.set_time_step_fraction(0.2);

    const auto& ps = sim.particles();
    double p_scale = 0, l_scale = 0;
    for (std::size_t i = 0; i < ps.size(); ++i) {
        p_scale += double(ps.mass()[i]) * ps.velocity(i).norm();
        l_scale += double(ps.mass()[i]) * ps.velocity(i).norm() * ps.position(i).norm();
    }
    const auto p0 = floe::measure::linear_momentum(ps);
    const auto l0 = floe::measure::angular_momentum(ps);
    const double e0 = floe::measure::kinetic_energy(ps);
    double worst_p = 0, worst_l = 0;
    std::size_t contact_steps = 0; // sum over steps of the touching pairs
    for (int n = 1; n <= 2000; ++n) {
        sim.step();
        contact_steps += sim.contact_count();
        if (n % 100) continue;
        worst_p = std::max(worst_p, (floe::measure::linear_momentum(ps) - p0).norm() / p_scale);
        worst_l = std::max(worst_l, (floe::measure::angular_momentum(ps) - l0).norm() / l_scale);
    }
    CHECK(worst_p < momentum_tol);
    CHECK(worst_l < momentum_tol);
    // and the test had something to conserve: collisions dissipated energy, friction spun
    // the particles up
    CHECK(contact_steps > 10 * ps.size());
    CHECK(floe::measure::kinetic_energy(ps) < 0.9 * e0);
    double spin = 0;
    for (std::size_t i = 0; i < ps.size(); ++i) spin += double(ps.inertia()[i]) * ps.angular_velocity(i).norm();
    CHECK(spin > 1e-3 * l_scale);
}
}
