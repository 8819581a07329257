// SPDX-License-Identifier: MIT
/// @file
/// Hertz-Mindlin contact: coefficients, the damping factor, and a head-on collision that must
/// return the requested restitution at every impact speed and the analytic contact time.
#include "../support/collision.hpp"
#include "../support/test_support.hpp"

#include <floe/floe.hpp>

#include <doctest/doctest.h>

#include <cmath>
#include <limits>
#include <numbers>

namespace {

using floe::contact::hertz;
using floe_test::rel_err;
constexpr double pi = std::numbers::pi;

/// The damped Hertz equation returns e to 1e-6 when solved exactly; the rest is the
/// integrator's error, first order in dt (the dashpot sees the half-step velocity):
/// 0.63 % at e = 0.1 and dt = t_c / 400 (1.3 % at t_c / 200).
constexpr double restitution_tol = 0.02;
/// Johnson's 2.87 is 2.868 rounded (0.07 %), plus the integration error.
constexpr double duration_tol = 0.02;
/// The peak overlap of an undamped collision, resolved by ~200 steps (error 2e-5 seen).
constexpr double overlap_tol = 0.01;
/// Closed-form expressions in double: only round-off.
constexpr double formula_tol = 1e-12;

constexpr double radius = 0.005; // m

/// Johnson (1985): t_c = 2.87 (m*^2 / (R* E*^2 v))^(1/5), v the approach speed.
template <class Dim>
double hertz_contact_time(double v) {
    const double m_eff = 0.5 * floe_test::analytic_mass<Dim>(920.0, radius);
    const double e_eff = floe::combine(floe_test::ice<double>(), floe_test::ice<double>()).e_eff;
    const double r_eff = 0.5 * radius;
    return 2.87 * std::pow(m_eff * m_eff / (r_eff * e_eff * e_eff * v), 0.2);
}

double zeta_of(double e) {
    const double l = std::log(e);
    return -l / std::sqrt(pi * pi + l * l);
}

} // namespace

TEST_SUITE("contact") {

TEST_CASE_TEMPLATE("hertz: head-on collision returns the requested restitution at every speed", Dim,
                   floe::disk2d<double>, floe::sphere3d<double>) {
    for (double v : {0.01, 0.1, 1.0, 10.0}) {
        const double dt = hertz_contact_time<Dim>(v) / 400.0; // of the undamped (shortest) contact
        for (double e : {0.1, 0.3, 0.9}) {
            CAPTURE(v);
            CAPTURE(e);
            // impact_velocity = v: the time-step estimate sees the stiffness this impact reaches
            const hertz law(hertz::parameters{.restitution = e, .friction = 0.0, .impact_velocity = v});
            const auto r = floe_test::head_on<Dim>(law, radius, v, dt);
            CHECK(r.critical_step > dt);
            CHECK(rel_err(r.restitution, e) < restitution_tol);
        }
    }
}

TEST_CASE_TEMPLATE("hertz: elastic contact time and peak overlap are Johnson's", Dim, floe::disk2d<double>,
                   floe::sphere3d<double>) {
    const double m_eff = 0.5 * floe_test::analytic_mass<Dim>(920.0, radius);
    const auto mod = floe::combine(floe_test::ice<double>(), floe_test::ice<double>());
    const double r_eff = 0.5 * radius;
    for (double v : {0.01, 0.1, 1.0, 10.0}) {
        CAPTURE(v);
        const double t_c = hertz_contact_time<Dim>(v);
        const hertz law(hertz::parameters{.restitution = 1.0, .friction = 0.0, .impact_velocity = v});
        const auto r = floe_test::head_on<Dim>(law, radius, v, t_c / 200.0);
        CHECK(rel_err(r.duration, t_c) < duration_tol);
        CHECK(rel_err(r.restitution, 1.0) < restitution_tol);
        // delta_max = (15 m* v^2 / (16 E* sqrt(R*)))^(2/5), the overlap reference_stiffness uses
        const double peak = std::pow(15.0 * m_eff * v * v / (16.0 * mod.e_eff * std::sqrt(r_eff)), 0.4);
        CHECK(rel_err(r.max_overlap, peak) < overlap_tol);
    }
}

TEST_CASE("hertz: coefficients are Hertz-Mindlin with Tsuji damping") {
    const auto mod = floe::combine(floe_test::ice<double>(), floe_test::ice<double>());
    const floe::contact::pair_props<double> p{0.0025, 2.5e-3, mod.e_eff, mod.g_eff};
    const double e = 0.3, delta = 2e-6;
    const hertz law(hertz::parameters{.restitution = e, .friction = 0.4, .impact_velocity = 2.0});
    const auto c = law.coefficients(delta, p);
    const double a = std::sqrt(p.r_eff * delta);
    const double c_h = 2.0 * std::sqrt(5.0 / 6.0) * zeta_of(e);
    CHECK(rel_err(c.f_elastic, 4.0 / 3.0 * p.e_eff * std::sqrt(p.r_eff) * std::pow(delta, 1.5)) < formula_tol);
    CHECK(rel_err(c.gamma_n, c_h * std::sqrt(2.0 * p.e_eff * a * p.m_eff)) < formula_tol);
    CHECK(rel_err(c.k_t, 8.0 * p.g_eff * a) < formula_tol);
    CHECK(rel_err(c.gamma_t, c_h * std::sqrt(8.0 * p.g_eff * a * p.m_eff)) < formula_tol);
    CHECK(law.friction<double>() == 0.4);

    // S_n = 2 E* a is the tangent of the elastic force, and the elastic force the gradient of
    // the stored energy: central differences, relative error O(h^2) = 1e-8
    const double h = 1e-4 * delta;
    const double df = (law.coefficients(delta + h, p).f_elastic - law.coefficients(delta - h, p).f_elastic) / (2 * h);
    CHECK(rel_err(df, 2.0 * p.e_eff * a) < 1e-6);
    const double de = (law.normal_energy(delta + h, p) - law.normal_energy(delta - h, p)) / (2 * h);
    CHECK(rel_err(de, c.f_elastic) < 1e-6);

    // reference stiffness: S_n and S_t at the peak overlap of an impact at 2 m/s, or at the
    // current overlap when that is larger
    const double dmax = std::pow(15.0 * p.m_eff * 4.0 / (16.0 * p.e_eff * std::sqrt(p.r_eff)), 0.4);
    const auto at_rest = law.reference_stiffness(p, 0.0);
    CHECK(rel_err(at_rest.normal, 2.0 * p.e_eff * std::sqrt(p.r_eff * dmax)) < formula_tol);
    CHECK(rel_err(at_rest.tangential, 8.0 * p.g_eff * std::sqrt(p.r_eff * dmax)) < formula_tol);
    const auto deep = law.reference_stiffness(p, 100.0 * dmax);
    CHECK(rel_err(deep.normal, 2.0 * p.e_eff * std::sqrt(p.r_eff * 100.0 * dmax)) < formula_tol);
    CHECK(rel_err(deep.tangential, 8.0 * p.g_eff * std::sqrt(p.r_eff * 100.0 * dmax)) < formula_tol);

    const auto c1 = hertz(hertz::parameters{.restitution = 1.0}).coefficients(delta, p);
    CHECK(c1.gamma_n == 0.0);
    CHECK(c1.gamma_t == 0.0);
}

TEST_CASE("hertz: damping factor and damping ratio") {
    using floe::contact::hertz_damping_factor;
    CHECK(hertz_damping_factor(1.0) == 0.0);
    // e = exp(-pi): zeta = 1/sqrt(2), so c_h = 2 sqrt(5/6) / sqrt(2) = sqrt(5/3)
    CHECK(rel_err(hertz_damping_factor(std::exp(-pi)), std::sqrt(5.0 / 3.0)) < formula_tol);
    for (double e : {0.1, 0.3, 0.9}) {
        CAPTURE(e);
        CHECK(rel_err(hertz_damping_factor(e), 2.0 * std::sqrt(5.0 / 6.0) * zeta_of(e)) < formula_tol);
        // ratio of the linearised contact: gamma / (2 sqrt(S m*)) = c_h / 2
        const hertz law(hertz::parameters{.restitution = e});
        CHECK(rel_err(law.damping_ratio(), std::sqrt(5.0 / 6.0) * zeta_of(e)) < formula_tol);
    }
}

TEST_CASE("material: pair moduli combine as in Hertz theory") {
    // identical materials: E* = E / (2 (1 - nu^2)), G* = E / (4 (2 - nu)(1 + nu))
    const auto same = floe::combine(floe_test::ice<double>(), floe_test::ice<double>());
    CHECK(rel_err(same.e_eff, 1e9 / (2.0 * (1.0 - 0.09))) < formula_tol);
    CHECK(rel_err(same.g_eff, 1e9 / (4.0 * 1.7 * 1.3)) < formula_tol);
    // ice on a ten times stiffer material with nu = 0: 1/E* = 0.91/1e9 + 1/1e10
    const floe::material<double> stiff{7800.0, 1e10, 0.0};
    const auto mixed = floe::combine(floe_test::ice<double>(), stiff);
    CHECK(rel_err(mixed.e_eff, 1.0 / (0.91e-9 + 1e-10)) < formula_tol);
    CHECK(rel_err(mixed.g_eff, 1.0 / (2.0 * 1.7 * 1.3 / 1e9 + 4.0 / 1e10)) < formula_tol);
    const auto swapped = floe::combine(stiff, floe_test::ice<double>());
    CHECK(swapped.e_eff == mixed.e_eff);
}

TEST_CASE("hertz: parameters are checked where they enter") {
    using P = hertz::parameters;
    const double nan = std::numeric_limits<double>::quiet_NaN();
    CHECK_THROWS_WITH_AS(hertz(P{.restitution = 0.0}), doctest::Contains("restitution"), floe::invalid_argument);
    CHECK_THROWS_WITH_AS(hertz(P{.restitution = 1.5}), doctest::Contains("restitution"), floe::invalid_argument);
    CHECK_THROWS_WITH_AS(hertz(P{.restitution = nan}), doctest::Contains("restitution"), floe::invalid_argument);
    CHECK_THROWS_WITH_AS(hertz(P{.friction = -0.1}), doctest::Contains("friction"), floe::invalid_argument);
    CHECK_THROWS_WITH_AS(hertz(P{.impact_velocity = 0.0}), doctest::Contains("impact_velocity"),
                         floe::invalid_argument);
    CHECK_THROWS_WITH_AS(hertz(P{.impact_velocity = -1.0}), doctest::Contains("impact_velocity"),
                         floe::invalid_argument);
    CHECK_NOTHROW(hertz(P{.restitution = 1.0, .friction = 0.0}));
}
}
