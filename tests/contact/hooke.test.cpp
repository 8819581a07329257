// SPDX-License-Identifier: MIT
/// @file
/// Hooke (linear spring-dashpot) contact: coefficients, damping from restitution, and a head-on
/// collision that must return the requested restitution and the analytic contact time.
#include "../support/collision.hpp"
#include "../support/test_support.hpp"

#include <floe/floe.hpp>

#include <doctest/doctest.h>

#include <cmath>
#include <limits>
#include <numbers>

namespace {

using floe::contact::hooke;
using floe_test::rel_err;
constexpr double pi = std::numbers::pi;

/// The linear spring-dashpot returns e exactly; what is left is the integrator's error, first
/// order in dt because the dashpot sees the half-step velocity: 0.5 % at e = 0.1, dt = t_c/400.
constexpr double restitution_tol = 0.01;
/// Contact start and end are interpolated between steps; the rest is O(dt^2).
constexpr double duration_tol = 0.01;
/// The coefficients are closed-form expressions in double: only round-off.
constexpr double formula_tol = 1e-12;

constexpr double radius = 0.005;   // m
constexpr double stiffness = 1e7;  // N/m: overlap below 4 % of r at 10 m/s

/// zeta(e) = -ln e / sqrt(pi^2 + ln^2 e), written out independently of the library.
double zeta_of(double e) {
    const double l = std::log(e);
    return -l / std::sqrt(pi * pi + l * l);
}

} // namespace

TEST_SUITE("contact") {

TEST_CASE_TEMPLATE("hooke: head-on collision returns the requested restitution and contact time", Dim,
                   floe::disk2d<double>, floe::sphere3d<double>) {
    const double m_eff = 0.5 * floe_test::analytic_mass<Dim>(920.0, radius);
    for (double e : {0.1, 0.3, 0.9}) {
        const hooke law(hooke::parameters{.stiffness = stiffness, .restitution = e, .friction = 0.0});
        const double gamma = 2.0 * zeta_of(e) * std::sqrt(stiffness * m_eff);
        const double t_c = pi / std::sqrt(stiffness / m_eff - std::pow(gamma / (2.0 * m_eff), 2));
        const double dt = t_c / 400.0; // see restitution_tol: t_c / 200 gives 0.99 % at e = 0.1
        for (double v : {0.01, 0.1, 1.0, 10.0}) {
            CAPTURE(e);
            CAPTURE(v);
            const auto r = floe_test::head_on<Dim>(law, radius, v, dt);
            CHECK(r.critical_step > dt);
            CHECK(rel_err(r.restitution, e) < restitution_tol);
            CHECK(rel_err(r.duration, t_c) < duration_tol);
            // sanity of the set-up: the contact was resolved by ~400 steps
            CHECK(r.contact_steps >= 390);
        }
    }
}

TEST_CASE("hooke: coefficients are the linear spring-dashpot") {
    const floe::contact::pair_props<double> p{0.0025, 2.5e-3, 5e8, 2e8};
    const double e = 0.5, delta = 1e-5, kt_ratio = 2.0 / 7.0;
    const hooke law(hooke::parameters{.stiffness = 3e6, .kt_ratio = kt_ratio, .restitution = e, .friction = 0.2});
    const auto c = law.coefficients(delta, p);
    const double z = zeta_of(e);
    CHECK(rel_err(c.f_elastic, 3e6 * delta) < formula_tol);
    CHECK(rel_err(c.gamma_n, 2.0 * z * std::sqrt(3e6 * p.m_eff)) < formula_tol);
    CHECK(rel_err(c.k_t, kt_ratio * 3e6) < formula_tol);
    CHECK(rel_err(c.gamma_t, 2.0 * z * std::sqrt(kt_ratio * 3e6 * p.m_eff)) < formula_tol);
    CHECK(law.friction<double>() == 0.2);
    CHECK(law.damping_ratio() == doctest::Approx(z).epsilon(formula_tol));
    CHECK(rel_err(law.normal_energy(delta, p), 0.5 * 3e6 * delta * delta) < formula_tol);
    // the time-step estimate sees both springs, constant for Hooke
    const auto bound = law.reference_stiffness(p, 0.0);
    CHECK(rel_err(bound.normal, 3e6) < formula_tol);
    CHECK(rel_err(bound.tangential, kt_ratio * 3e6) < formula_tol);
    CHECK(rel_err(law.reference_stiffness(p, 1e-3).normal, 3e6) < formula_tol);
    // e = 1: no damping at all
    const auto c1 = hooke(hooke::parameters{.stiffness = 3e6, .restitution = 1.0}).coefficients(delta, p);
    CHECK(c1.gamma_n == 0.0);
    CHECK(c1.gamma_t == 0.0);
}

TEST_CASE("hooke: stiffness from the materials matches the Hertz peak overlap at V") {
    // LIGGGHTS' k_n(V) is the Hooke spring whose undamped head-on collision at V reaches the
    // same largest overlap as Hertz: V sqrt(m*/k_n) = (15 m* V^2 / (16 E* sqrt(R*)))^(2/5).
    const auto mod = floe::combine(floe_test::ice<double>(), floe_test::ice<double>());
    const floe::contact::pair_props<double> p{0.0025, 2.5e-3, mod.e_eff, mod.g_eff};
    for (double v : {0.01, 1.0, 30.0}) {
        CAPTURE(v);
        const hooke law(hooke::parameters{.stiffness = 0.0, .characteristic_velocity = v});
        const double kn = law.normal_stiffness(p);
        const double hertz_peak =
            std::pow(15.0 * p.m_eff * v * v / (16.0 * p.e_eff * std::sqrt(p.r_eff)), 0.4);
        CHECK(rel_err(v * std::sqrt(p.m_eff / kn), hertz_peak) < 1e-12);
        CHECK(rel_err(law.coefficients(1e-6, p).f_elastic, kn * 1e-6) < formula_tol);
    }
    // a given stiffness wins over the materials
    CHECK(hooke(hooke::parameters{.stiffness = 42.0}).normal_stiffness(p) == 42.0);
}

TEST_CASE("restitution: damping ratio of the linear spring-dashpot") {
    using floe::contact::linear_damping_ratio;
    CHECK(linear_damping_ratio(1.0) == 0.0);
    // e = exp(-pi) is the textbook case zeta = 1/sqrt(2)
    CHECK(rel_err(linear_damping_ratio(std::exp(-pi)), 1.0 / std::sqrt(2.0)) < formula_tol);
    // inverse relation of the damped oscillator: e = exp(-pi zeta / sqrt(1 - zeta^2))
    for (double e : {1e-6, 0.01, 0.1, 0.3, 0.5, 0.9, 0.999}) {
        CAPTURE(e);
        const double z = linear_damping_ratio(e);
        CHECK(z > 0.0);
        CHECK(z < 1.0);
        CHECK(rel_err(std::exp(-pi * z / std::sqrt(1.0 - z * z)), e) < 1e-10);
    }
}

TEST_CASE("hooke: parameters are checked where they enter") {
    using P = hooke::parameters;
    const double nan = std::numeric_limits<double>::quiet_NaN();
    CHECK_THROWS_WITH_AS(hooke(P{.restitution = 0.0}), doctest::Contains("restitution"), floe::invalid_argument);
    CHECK_THROWS_WITH_AS(hooke(P{.restitution = 1.5}), doctest::Contains("restitution"), floe::invalid_argument);
    CHECK_THROWS_WITH_AS(hooke(P{.restitution = nan}), doctest::Contains("restitution"), floe::invalid_argument);
    CHECK_THROWS_WITH_AS(hooke(P{.friction = -0.1}), doctest::Contains("friction"), floe::invalid_argument);
    CHECK_THROWS_WITH_AS(hooke(P{.friction = nan}), doctest::Contains("friction"), floe::invalid_argument);
    CHECK_THROWS_WITH_AS(hooke(P{.stiffness = -1.0}), doctest::Contains("stiffness"), floe::invalid_argument);
    CHECK_THROWS_WITH_AS(hooke(P{.kt_ratio = -0.5}), doctest::Contains("kt_ratio"), floe::invalid_argument);
    CHECK_THROWS_WITH_AS(hooke(P{.characteristic_velocity = 0.0}), doctest::Contains("characteristic_velocity"),
                         floe::invalid_argument);
    CHECK_NOTHROW(hooke(P{.restitution = 1.0, .friction = 0.0}));
}
}
