// SPDX-License-Identifier: MIT
// The energy ledger (model policy floe::track_energy, core/energy.hpp): each tallied term against
// a case where it is known (a damped collision loses (1 - e^2) of its kinetic energy to the
// dashpot; a driven particle's work on a bond goes into strain and motion; local damping takes
// what an oscillator loses), the whole balance through a beam's fracture and in a granular box
// falling under gravity with friction, and the ledger's neutrality: it changes no bit of the
// motion, and does not depend on the thread count beyond summation order.
#include "../support/test_support.hpp"

#include <floe/floe.hpp>

#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <cstddef>

namespace {

using floe_test::rel_err;
using Dim = floe::disk2d<double>;

template <class Energy>
using beam_model = floe::model<Dim, floe::contact::hertz, floe::bond::parallel_bond, floe::integrate::velocity_verlet,
                               Energy>;

/// The paper's bending beam at d = 20 mm, pin at `speed`.
template <class Energy>
struct beam {
    floe::simulation<beam_model<Energy>> sim{Dim{0.07}, floe::contact::hertz{{.restitution = 0.3, .friction = 0.015}},
                                             floe::bond::parallel_bond{{.youngs_modulus = 1e9, .tensile_strength = 1e6}}};
    floe::scene::specimen sp;
    explicit beam(double speed) {
        floe::scene::specimen_spec spec;
        spec.d = 0.02;
        spec.speed = speed;
        spec.material = sim.add_material({920.0, 1e9, 0.3});
        spec.tool_material = spec.material;
        sp = floe::scene::build_specimen(sim, spec);
        floe::scene::bond_specimen(sim, sp);
        sim.set_time_step(0.5 * sim.critical_time_step());
    }
};

/// Two free particles of radius r bonded (no contacts), one of them given velocity v along x.
template <class Energy, class Sim = floe::simulation<floe::model<Dim, floe::contact::no_contact, floe::bond::parallel_bond,
                                                                 floe::integrate::velocity_verlet, Energy>>>
Sim bonded_pair(double r, double v, floe::motion first = floe::motion::free) {
    Sim sim{Dim{0.07}, {}, floe::bond::parallel_bond{{.youngs_modulus = 1e9, .tensile_strength = 1e12}}};
    sim.add_material({920.0, 1e9, 0.3});
    floe::particle_spec<Dim> p;
    p.radius = r;
    p.motion = first;
    p.position = {0.0, 0.0};
    p.velocity = {first == floe::motion::driven ? -v : 0.0, 0.0};
    const auto a = sim.add_particle(p);
    p.motion = floe::motion::free;
    p.position = {2.0 * r, 0.0};
    p.velocity = {first == floe::motion::driven ? 0.0 : v, 0.0};
    const auto b = sim.add_particle(p);
    sim.add_bond(a, b);
    sim.set_time_step(0.05 * sim.critical_time_step());
    return sim;
}

} // namespace

TEST_SUITE("simulation") {

TEST_CASE("energy: the ledger leaves every bit of the motion and the break log as it is") {
    beam<floe::track_energy> on(0.2);
    beam<floe::no_energy_tracking> off(0.2);
    while (on.sim.breaks().size() < 5 && on.sim.time() < 0.2) {
        on.sim.step(500);
        off.sim.step(500);
    }
    REQUIRE(on.sim.breaks().size() >= 5);
    REQUIRE(on.sim.breaks().size() == off.sim.breaks().size());
    const auto& a = on.sim.particles();
    const auto& b = off.sim.particles();
    bool same = true;
    for (int k = 0; k < 2; ++k)
        for (std::size_t i = 0; i < a.size(); ++i) same = same && a.x(k)[i] == b.x(k)[i] && a.v(k)[i] == b.v(k)[i];
    CHECK(same);
    for (std::size_t n = 0; n < on.sim.breaks().size(); ++n) CHECK(on.sim.breaks()[n].step == off.sim.breaks()[n].step);
}

namespace {
struct collision_ledger {
    double restitution, before, after;
    floe::energy_balance energy;
};
/// Two equal particles meet head-on at 1 m/s (Hertz, no friction); steps of `fraction` of the
/// critical step until the contact has ended.
collision_ledger collide(double e, double fraction) {
    using model = floe::model<Dim, floe::contact::hertz, floe::bond::no_bond, floe::integrate::velocity_verlet,
                              floe::track_energy>;
    floe::simulation<model> sim{Dim{0.07}, floe::contact::hertz{{.restitution = e, .friction = 0.0}}};
    sim.add_material({920.0, 1e9, 0.3});
    const double r = 0.005, v = 1.0;
    floe::particle_spec<Dim> p;
    p.radius = r;
    p.position = {-r - 1e-6, 0.0};
    p.velocity = {0.5 * v, 0.0};
    sim.add_particle(p);
    p.position = {r + 1e-6, 0.0};
    p.velocity = {-0.5 * v, 0.0};
    sim.add_particle(p);
    sim.set_time_step(fraction * sim.critical_time_step());
    collision_ledger out{};
    out.before = sim.energy().kinetic;
    bool touched = false;
    for (int n = 0; n < 200000 && !(touched && sim.contact_count() == 0); ++n) {
        sim.step();
        touched = touched || sim.contact_count() > 0;
    }
    REQUIRE(touched);
    out.energy = sim.energy();
    out.after = out.energy.kinetic;
    out.restitution = std::abs(double(sim.particles().v(0)[0]) - double(sim.particles().v(0)[1])) / v;
    return out;
}
} // namespace

TEST_CASE("energy: a head-on Hertz collision loses (1 - e^2) of its kinetic energy to the dashpot") {
    for (double e : {0.3, 0.7}) {
        CAPTURE(e);
        const auto coarse = collide(e, 0.04), fine = collide(e, 0.02);
        const double err_coarse = rel_err(coarse.energy.damping, coarse.before - coarse.after);
        const double err_fine = rel_err(fine.energy.damping, fine.before - fine.after);
        MESSAGE("restitution " << fine.restitution << ", dashpot " << fine.energy.damping << " J of " << fine.before
                               << " J; dashpot against the loss off by " << err_coarse << " at dt_crit / 25, "
                               << err_fine << " at dt_crit / 50");
        CHECK(rel_err(fine.restitution, e) < 0.01);
        // what the pair lost is what the ledger says the dashpot took, better with a finer step
        // (the tally is second order inside the contact; its first and last steps make the error
        // fall about twofold here)
        CHECK(err_fine < 2e-3);
        CHECK(err_fine < 0.7 * err_coarse);
        CHECK(rel_err(fine.energy.damping, fine.before * (1.0 - e * e)) < 0.02);
        CHECK(fine.energy.friction == 0.0);
        CHECK(fine.energy.work_in == 0.0);
    }
}

TEST_CASE("energy: a driven particle's work on a bond goes into its strain and the motion") {
    auto sim = bonded_pair<floe::track_energy>(0.005, 0.01, floe::motion::driven);
    // pulled at 1 cm/s: the free particle follows, oscillating on the bond
    double worst = 0.0;
    for (int n = 0; n < 200; ++n) {
        sim.step(100);
        const auto en = sim.energy();
        worst = std::max(worst, std::abs(en.residual()) / en.work_in);
    }
    const auto en = sim.energy();
    MESSAGE("work " << en.work_in << " J, strain " << en.bond_strain << " J, kinetic " << en.kinetic
                    << " J, worst residual " << worst << " of the work");
    CHECK(en.work_in > 0.0);
    CHECK(en.bond_strain > 0.0);
    CHECK(en.dissipated() == 0.0);
    CHECK(worst < 1e-3);
}

TEST_CASE("energy: local damping takes what a free oscillator loses") {
    auto sim = bonded_pair<floe::track_energy>(0.005, 0.01);
    sim.set_local_damping(0.1);
    const double start = sim.energy().stored();
    sim.step(20000);
    const auto en = sim.energy();
    MESSAGE("stored " << start << " J -> " << en.stored() << " J, local damping " << en.local_damping << " J");
    CHECK(en.stored() < 0.5 * start); // it damps
    CHECK(en.local_damping > 0.0);
    CHECK(rel_err(en.local_damping, start - en.stored()) < 0.01);
    CHECK(en.relative_residual() < 0.01);
    // switched off, it takes nothing and the oscillator keeps its energy
    auto free = bonded_pair<floe::track_energy>(0.005, 0.01);
    free.step(20000);
    CHECK(free.energy().local_damping == 0.0);
    CHECK(rel_err(free.energy().stored(), start) < 1e-3);
}

TEST_CASE("energy: the beam's balance closes to 1 % through fracture") {
    beam<floe::track_energy> b(0.02);
    while (b.sim.breaks().size() < 15 && b.sim.time() < 0.5) b.sim.step(1000);
    REQUIRE(b.sim.breaks().size() >= 15);
    b.sim.step(20000); // the halves fly apart, hit the supports, ring
    const auto en = b.sim.energy();
    MESSAGE("work " << en.work_in << " J: kinetic " << en.kinetic << ", bonds " << en.bond_strain << ", contacts "
                    << en.contact_elastic << ", damping " << en.damping << ", friction " << en.friction
                    << ", broken bonds " << en.breakage << "; residual " << en.relative_residual());
    CHECK(en.work_in > 0.0);
    CHECK(en.breakage > 0.0);
    CHECK(en.damping > 0.0);
    CHECK(en.friction >= 0.0);
    CHECK(en.relative_residual() < 0.01);
}

TEST_CASE("energy: a granular box falling under gravity balances potential, friction and damping") {
    using model = floe::model<Dim, floe::contact::hertz, floe::bond::no_bond, floe::integrate::velocity_verlet,
                              floe::track_energy>;
    floe::simulation<model> sim{Dim{0.01}, floe::contact::hertz{{.restitution = 0.5, .friction = 0.5}}};
    sim.add_material({920.0, 1e9, 0.3});
    floe::scene::granular_box_spec box;
    box.per_side = 10;
    box.speed = 0.5;
    floe::scene::add_granular_box(sim, box);
    sim.set_gravity({0.0, -9.81});
    sim.set_time_step(0.2 * sim.critical_time_step());
    sim.step(30000);
    const auto en = sim.energy();
    MESSAGE("start " << en.start << " J: kinetic " << en.kinetic << ", potential " << en.gravity_potential
                     << ", contacts " << en.contact_elastic << ", damping " << en.damping << ", friction "
                     << en.friction << "; residual " << en.relative_residual());
    CHECK(en.damping > 0.0);
    CHECK(en.friction > 0.0);
    CHECK(en.work_in == 0.0); // the walls are fixed
    CHECK(en.relative_residual() < 0.01);
}

TEST_CASE("energy: the ledger agrees on one and two threads") {
    FLOE_TEST_SKIP_UNLESS(floe_test::has_openmp, "needs OpenMP (without it every run is on one thread)");
    beam<floe::track_energy> one(0.2), two(0.2);
    two.sim.set_threads(2);
    while (one.sim.breaks().size() < 5 && one.sim.time() < 0.2) {
        one.sim.step(500);
        two.sim.step(500);
    }
    REQUIRE(one.sim.breaks().size() >= 5);
    const auto a = one.sim.energy(), b = two.sim.energy();
    // the state is the same bits; the tallies differ only in the order of their sums
    CHECK(a.kinetic == b.kinetic);
    CHECK(a.bond_strain == b.bond_strain);
    CHECK(rel_err(b.work_in, a.work_in) < 1e-12);
    CHECK(rel_err(b.damping, a.damping) < 1e-9);
    CHECK(rel_err(b.breakage, a.breakage) < 1e-12);
}

} // TEST_SUITE
