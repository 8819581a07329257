// SPDX-License-Identifier: MIT
/// @file
/// The energy ledger's tallies (sim/energy_ledger.hpp) on hand-made numbers: each thread's
/// tally folded into the balance and cleared, the driven work by the trapezoidal rule
/// h (P_{n-1} + P_n) / 2 across evaluations, a restart and the start it takes from the state,
/// and the stored and driven energies read off particles: m v^2 / 2 + I w^2 / 2 and -m g . x
/// of the free particles, the integrator's kinetic energy where it has its own, and the power
/// -F . v - T . w of the driven ones. The numbers are exact in binary, so comparisons are exact.
#include <floe/core/disk2d.hpp>
#include <floe/sim/energy_ledger.hpp>
#include <floe/store/particle_store.hpp>

#include <doctest/doctest.h>

namespace {

using dim = floe::disk2d<double>;
using ledger = floe::sim::energy_ledger<dim>;

/// A free particle at (1, 2) moving at (3, 0) spinning at 2 rad/s, and a driven one at (0, 4)
/// moving at (0, 0.5) with force (1, -2) and torque 3 on it.
floe::particle_store<dim> two_particles() {
    floe::particle_store<dim> p(dim{0.07});
    p.add_material({});
    floe::particle_spec<dim> s;
    s.radius = 0.01;
    s.position = {1.0, 2.0};
    s.velocity = {3.0, 0.0};
    s.angular_velocity[0] = 2.0;
    p.add(s);
    s.position = {0.0, 4.0};
    s.velocity = {0.0, 0.5};
    s.angular_velocity[0] = 1.0;
    s.motion = floe::motion::driven;
    p.add(s);
    p.f(0)[1] = 1.0;
    p.f(1)[1] = -2.0;
    p.torque(0)[1] = 3.0;
    return p;
}

/// An integrator with a kinetic energy of its own: 1 J more than m v^2 / 2.
struct offset_integrator {
    static double kinetic_energy_correction(const floe::particle_store<dim>&, double) { return 1.0; }
};
/// One without.
struct plain_integrator {};

} // namespace

TEST_SUITE("sim") {

TEST_CASE("sim energy ledger: the threads' tallies are folded in thread order and cleared") {
    ledger l;
    l.use_threads(2);
    l.start(5.0, 2.0);
    CHECK(l.started());
    l.part(0) = {.damping = 0.5, .friction = 0.25, .local = 0.125, .power_in = 1.0, .field = {}};
    l.part(1) = {.damping = 1.0, .friction = 0.0, .local = 0.0, .power_in = 3.0, .field = {}};
    l.account(0.5);
    const auto e = l.now([](floe::energy_balance&) {});
    CHECK(e.start == 5.0);
    CHECK(e.damping == 1.5);
    CHECK(e.friction == 0.25);
    CHECK(e.local_damping == 0.125);
    CHECK(e.work_in == 0.5 * 0.5 * (2.0 + 4.0)); // trapezoid from the power at the start
    CHECK(l.part(0).damping == 0.0);             // cleared
    CHECK(l.part(1).power_in == 0.0);
    // the next evaluation starts from this one's power, 4 W
    l.part(0).power_in = -4.0;
    l.account(0.25);
    CHECK(l.now([](floe::energy_balance&) {}).work_in == 1.5 + 0.5 * 0.25 * (4.0 - 4.0));
    l.add_breakage(2.0);
    CHECK(l.now([](floe::energy_balance&) {}).breakage == 2.0);
}

TEST_CASE("sim energy ledger: the tallies never shrink and a restart starts from the state") {
    ledger l;
    l.use_threads(3);
    l.use_threads(1);
    l.part(2).damping = 1.0; // still there: a checkpoint keeps every thread's tally
    CHECK_FALSE(l.started());
    // not started: the start is what the state stores now
    const auto stored = [](floe::energy_balance& e) { e.kinetic = 7.0; };
    CHECK(l.now(stored).start == 7.0);
    l.start(3.0, 0.0);
    CHECK(l.part(2).damping == 0.0);
    CHECK(l.now(stored).start == 3.0);
    l.restart();
    CHECK_FALSE(l.started());
    CHECK(l.now(stored).start == 7.0);
}

TEST_CASE("sim energy ledger: stored energies of the free particles and power of the driven ones") {
    const auto p = two_particles();
    const double m = p.mass()[0], inertia = p.inertia()[0];
    floe::energy_balance e;
    ledger::motion_energy<plain_integrator>(p, {0.0, -2.0}, true, 1e-3, e);
    CHECK(e.kinetic == doctest::Approx(0.5 * m * 9.0 + 0.5 * inertia * 4.0).epsilon(1e-15));
    CHECK(e.gravity_potential == doctest::Approx(m * 2.0 * 2.0).epsilon(1e-15)); // -m g . x, g = (0, -2)
    floe::energy_balance own;
    ledger::motion_energy<offset_integrator>(p, {0.0, -2.0}, true, 1e-3, own);
    CHECK(own.kinetic == e.kinetic + 1.0);
    ledger::motion_energy<offset_integrator>(p, {0.0, -2.0}, false, 1e-3, own); // no forces: m v^2 / 2
    CHECK(own.kinetic == e.kinetic);
    // the driven particle: -(1 * 0 + (-2) * 0.5) - 3 * 1
    CHECK(ledger::driven_power(p, 0, 2) == 1.0 - 3.0);
    CHECK(ledger::driven_power(p, 0, 1) == 0.0);
}

} // TEST_SUITE
