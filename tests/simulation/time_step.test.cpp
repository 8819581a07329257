// SPDX-License-Identifier: MIT
/// @file
/// The critical time step: exact for one particle pressed between two fixed ones, and tight
/// (just below it the run is stable, just above it the run blows up); the checks of
/// set_time_step and step().
#include "../support/test_support.hpp"

#include <floe/floe.hpp>

#include <doctest/doctest.h>

#include <cmath>
#include <cstddef>
#include <limits>
#include <string>

namespace {

using floe::contact::hooke;
using floe_test::rel_err;
using Dim = floe::disk2d<double>;
using sim_t = floe::simulation<floe::model<Dim, hooke, floe::bond::no_bond>>;

/// Gershgorin's bound is exact for this one-degree-of-freedom system: round-off only.
constexpr double critical_step_tol = 1e-9;
/// Velocity Verlet on a linear oscillator conserves the shadow energy
/// E~ = m v^2 / 2 + k_tot x^2 / 2 (1 - (omega dt / 2)^2) exactly: round-off only.
constexpr double shadow_energy_tol = 1e-9;

constexpr double k = 1e5, r = 0.005, delta0 = 1e-4; // N/m, m, m (overlap of each contact)

/// A free disk at x = x0 between fixed disks at -+(2 r - delta0): both contacts stay closed
/// while |x0| < delta0. Springs only: e = 1, no friction, no tangential spring.
struct pressed {
    sim_t sim{Dim(floe_test::thickness),
              hooke(hooke::parameters{.stiffness = k, .kt_ratio = 0.0, .restitution = 1.0, .friction = 0.0})};
    std::size_t free_index = 0;
    double mass = 0;

    explicit pressed(double x0) {
        sim.add_material(floe_test::ice<double>());
        free_index = sim.particles().index_of(floe_test::add_pressed_particle(sim, r, delta0, x0));
        mass = floe_test::analytic_mass<Dim>(920.0, r);
    }
    [[nodiscard]] double x() const { return sim.particles().position(free_index)[0]; }
    [[nodiscard]] double exact_critical() const { return 2.0 / std::sqrt(2.0 * k / mass); }
};

} // namespace

TEST_SUITE("simulation") {

TEST_CASE("time step: critical step of a pressed particle is 2 / sqrt(2 k / m)") {
    pressed s(0.5 * delta0);
    CHECK(rel_err(s.sim.critical_time_step(), s.exact_critical()) < critical_step_tol);
    // the estimate holds for any position while the contacts stay closed
    pressed centred(0.0);
    CHECK(rel_err(centred.sim.critical_time_step(), centred.exact_critical()) < critical_step_tol);
}

TEST_CASE("time step: below the critical step the oscillation stays bounded") {
    const double amplitude = 0.5 * delta0;
    pressed s(amplitude);
    const double dt = 0.9 * s.sim.critical_time_step();
    s.sim.set_time_step(dt);
    const double h = std::sqrt(2.0 * k / s.mass) * dt; // omega dt
    auto shadow_energy = [&] {
        // contact energy is k (delta0 + x)^2 / 2 + k (delta0 - x)^2 / 2 = k delta0^2 + k x^2
        const double potential = s.sim.contact_energy() - k * delta0 * delta0;
        return floe::measure::kinetic_energy(s.sim.particles()) + potential * (1.0 - 0.25 * h * h);
    };
    const double e0 = shadow_energy();
    double worst_x = 0, worst_e = 0;
    for (int n = 0; n < 10000; ++n) {
        s.sim.step();
        worst_x = std::max(worst_x, std::abs(s.x()));
        worst_e = std::max(worst_e, rel_err(shadow_energy(), e0));
    }
    // released from rest at x = A, the discrete solution is A cos(n theta): never beyond A
    CHECK(worst_x <= amplitude * (1 + 1e-9));
    CHECK(worst_x > 0.99 * amplitude);
    CHECK(worst_e < shadow_energy_tol);
}

TEST_CASE("time step: above the critical step it is refused and forced it blows up") {
    const double amplitude = 0.1 * delta0;
    pressed s(amplitude);
    const double limit = s.sim.critical_time_step();
    const double dt = 1.5 * limit;
    try {
        s.sim.set_time_step(dt);
        FAIL("set_time_step accepted a step above the stable limit");
    } catch (const floe::unstable_time_step& e) {
        CHECK(e.limit() == doctest::Approx(limit).epsilon(1e-12));
        CHECK(e.requested() == dt);
        CHECK(std::string(e.what()).find("stable limit") != std::string::npos);
    }
    CHECK(s.sim.time_step() == 0.0); // the refused step was not kept

    s.sim.set_time_step(dt, floe::time_step_check::force);
    CHECK(s.sim.time_step() == dt);
    bool blew_up = false;
    for (int n = 0; n < 200 && !blew_up; ++n) {
        s.sim.step();
        blew_up = !(std::abs(s.x()) < 10.0 * amplitude);
    }
    CHECK(blew_up);
}

TEST_CASE("time step: the estimate covers contacts that have not formed yet") {
    // Two free disks 10 diameters apart closing at 1 m/s: they will collide, and the step
    // must then be below 2 / sqrt(k / m*) = 2 / sqrt(2 k / m). The estimate has to say so
    // before the pair comes within the neighbour list's skin (DESIGN: from the stiffest
    // contact and the lightest particle), or an unstable step is accepted.
    sim_t sim(Dim(floe_test::thickness),
              hooke(hooke::parameters{.stiffness = k, .kt_ratio = 0.0, .restitution = 1.0, .friction = 0.0}));
    sim.add_material(floe_test::ice<double>());
    floe::particle_spec<Dim> p;
    p.radius = r;
    p.position = Dim::vector(-10 * r, 0);
    p.velocity = Dim::vector(0.5, 0);
    sim.add_particle(p);
    p.position = Dim::vector(10 * r, 0);
    p.velocity = Dim::vector(-0.5, 0);
    sim.add_particle(p);
    const double binary = 2.0 / std::sqrt(2.0 * k / floe_test::analytic_mass<Dim>(920.0, r));
    CHECK(sim.critical_time_step() <= binary * (1 + critical_step_tol));
    CHECK_THROWS_AS(sim.set_time_step(1.5 * binary), floe::unstable_time_step);
}

TEST_CASE("time step: set_time_step_fraction scales the critical step") {
    pressed s(0.0);
    const double dt = s.sim.set_time_step_fraction(0.25);
    CHECK(rel_err(dt, 0.25 * s.exact_critical()) < critical_step_tol);
    CHECK(s.sim.time_step() == dt);
    CHECK_THROWS_AS(s.sim.set_time_step_fraction(0.0), floe::invalid_argument);
    CHECK_THROWS_AS(s.sim.set_time_step_fraction(1.5), floe::invalid_argument);
    // nothing interacts: no step can be derived
    sim_t lone(Dim(floe_test::thickness));
    lone.add_material({});
    floe::particle_spec<Dim> p;
    p.radius = r;
    lone.add_particle(p);
    CHECK(lone.critical_time_step() == std::numeric_limits<double>::infinity());
    CHECK_THROWS_AS(lone.set_time_step_fraction(0.5), floe::invalid_argument);
}

TEST_CASE("time step: invalid steps and unready scenes throw") {
    pressed s(0.0);
    CHECK_THROWS_WITH_AS(s.sim.step(), doctest::Contains("time step"), floe::invalid_argument);
    const double nan = std::numeric_limits<double>::quiet_NaN();
    for (double bad : {nan, 0.0, -1.0, std::numeric_limits<double>::infinity()}) {
        CAPTURE(bad);
        CHECK_THROWS_WITH_AS(s.sim.set_time_step(bad), doctest::Contains("time step"), floe::invalid_argument);
        CHECK_THROWS_AS(s.sim.set_time_step(bad, floe::time_step_check::force), floe::invalid_argument);
    }

    sim_t empty(Dim(floe_test::thickness));
    empty.set_time_step(1e-6);
    CHECK_THROWS_WITH_AS(empty.step(), doctest::Contains("empty"), floe::invalid_argument);
}

TEST_CASE("time step: simulated time adds up across changes of the step") {
    pressed s(0.0);
    const double dt = 0.1 * s.exact_critical();
    s.sim.set_time_step(dt);
    s.sim.step(10);
    CHECK(s.sim.time() == doctest::Approx(10 * dt).epsilon(1e-12));
    s.sim.set_time_step(0.5 * dt);
    s.sim.step(10);
    CHECK(s.sim.step_count() == 20);
    CHECK(s.sim.time() == doctest::Approx(15 * dt).epsilon(1e-12));
}
}
