// SPDX-License-Identifier: MIT
// Threads change nothing but the wall time: a scene stepped on 2 and 3 threads ends in the same
// bits as on one thread (positions, velocities, spins, forces, bond histories, the break log),
// for the bending beam loaded to fracture (2D and 3D), a granular box under gravity that
// flows and rebuilds its neighbour list, and a beam with the energy ledger stepped in calls of
// uneven length while it breaks bonds and rebuilds its list (the threaded step's steps with
// and without one thread's work between its barriers, mixed). A non-finite position is
// reported by the threaded step as by the one-thread step. Without OpenMP, asking for more
// than one thread is an error, and the cases that compare thread counts are reported skipped.
#include "../support/test_support.hpp"

#include <floe/floe.hpp>

#include <doctest/doctest.h>

#include <cmath>
#include <cstddef>
#include <limits>
#include <vector>

namespace {

/// Everything that evolves, flattened.
template <class Sim>
std::vector<double> state_of(const Sim& sim) {
    std::vector<double> out;
    const auto& p = sim.particles();
    for (int k = 0; k < Sim::dim; ++k) {
        for (auto x : p.x(k)) out.push_back(double(x));
        for (auto v : p.v(k)) out.push_back(double(v));
        for (auto f : p.f(k)) out.push_back(double(f));
    }
    for (int k = 0; k < Sim::dimension::rot_dim; ++k) {
        for (auto w : p.omega(k)) out.push_back(double(w));
        for (auto t : p.torque(k)) out.push_back(double(t));
    }
    if constexpr (Sim::has_bonds) {
        for (auto f : floe_test::bond_history(sim.bonds(), floe_test::bond_field::normal)) out.push_back(double(f));
        for (int k = 0; k < floe::bond::shear_dim<Sim::dim>; ++k)
            for (auto f : floe_test::bond_history(sim.bonds(), floe_test::bond_field::shear, k)) out.push_back(double(f));
    }
    return out;
}

template <class Sim>
void check_same(const Sim& a, const Sim& b) {
    const auto sa = state_of(a), sb = state_of(b);
    REQUIRE(sa.size() == sb.size());
    std::size_t differ = 0;
    for (std::size_t i = 0; i < sa.size(); ++i) differ += sa[i] != sb[i];
    CHECK(differ == 0);
    CHECK(a.contact_count() == b.contact_count());
    REQUIRE(a.breaks().size() == b.breaks().size());
    for (std::size_t i = 0; i < a.breaks().size(); ++i) {
        CHECK(a.breaks()[i].step == b.breaks()[i].step);
        CHECK(a.breaks()[i].first == b.breaks()[i].first);
        CHECK(a.breaks()[i].second == b.breaks()[i].second);
        CHECK(a.breaks()[i].sigma == b.breaks()[i].sigma);
    }
}

template <class Dim, class Energy = floe::no_energy_tracking>
struct beam {
    using model = floe::model<Dim, floe::contact::hertz, floe::bond::parallel_bond, floe::integrate::velocity_verlet,
                              Energy>;
    floe::simulation<model> sim;
    explicit beam(Dim dim, double d, unsigned threads)
        : sim{dim, floe::contact::hertz{{.restitution = 0.3, .friction = 0.015}},
              floe::bond::parallel_bond{{.youngs_modulus = 1e9, .tensile_strength = 1e6}}} {
        floe::scene::specimen_spec spec;
        spec.d = d;
        spec.speed = 2.0; // fast, so bonds break within a short run
        spec.material = sim.add_material({920.0, 1e9, 0.3});
        spec.tool_material = spec.material;
        const auto sp = floe::scene::build_specimen(sim, spec);
        floe::scene::bond_specimen(sim, sp);
        sim.set_time_step(0.5 * sim.critical_time_step());
        sim.set_threads(threads);
    }
};

} // namespace

TEST_CASE("threads: more than one thread is granted with OpenMP and refused without it") {
    beam<floe::disk2d<double>> one(floe::disk2d<double>{0.07}, 0.02, 1);
    CHECK(one.sim.threads() == 1);
    if constexpr (decltype(one.sim)::openmp_enabled) {
        one.sim.set_threads(2);
        CHECK(one.sim.threads() == 2);
    } else {
        CHECK_THROWS_WITH_AS(one.sim.set_threads(2), doctest::Contains("OpenMP"), floe::invalid_argument);
        CHECK(one.sim.threads() == 1);
    }
    one.sim.set_threads(1); // one thread needs nothing
    CHECK(one.sim.threads() == 1);
}

TEST_CASE("threads: 1, 2 and 3 threads give the same bits on the 2D beam to fracture") {
    FLOE_TEST_SKIP_UNLESS(floe_test::has_openmp, "needs OpenMP (without it every run is on one thread)");
    beam<floe::disk2d<double>> one(floe::disk2d<double>{0.07}, 0.02, 1), two(floe::disk2d<double>{0.07}, 0.02, 2),
        three(floe::disk2d<double>{0.07}, 0.02, 3);
    REQUIRE(two.sim.threads() == 2);
    for (int round = 0; round < 6; ++round) { // check along the way, not only at the end
        one.sim.step(1500);
        two.sim.step(1500);
        three.sim.step(1500);
        check_same(one.sim, two.sim);
        check_same(one.sim, three.sim);
    }
    MESSAGE("bonds broken: " << one.sim.breaks().size());
    CHECK(one.sim.breaks().size() > 10);
}

TEST_CASE("threads: 2 threads give the same bits on the 3D beam") {
    FLOE_TEST_SKIP_UNLESS(floe_test::has_openmp, "needs OpenMP (without it every run is on one thread)");
    beam<floe::sphere3d<double>> one(floe::sphere3d<double>{}, 0.02, 1), two(floe::sphere3d<double>{}, 0.02, 2);
    one.sim.step(3000);
    two.sim.step(3000);
    check_same(one.sim, two.sim);
    MESSAGE("3D bonds broken: " << one.sim.breaks().size());
}

TEST_CASE("threads: 2 threads give the same bits on a flowing granular box under gravity") {
    using model = floe::model<floe::disk2d<double>, floe::contact::hertz, floe::bond::no_bond>;
    using sim_type = floe::simulation<model>;
    FLOE_TEST_SKIP_UNLESS(floe_test::has_openmp, "needs OpenMP (without it every run is on one thread)");
    const auto make = [](unsigned threads) {
        sim_type sim{floe::disk2d<double>{0.01}};
        sim.add_material({});
        floe::scene::granular_box_spec box;
        box.per_side = 16;
        box.speed = 2.0;
        floe::scene::add_granular_box(sim, box);
        sim.set_gravity({0.0, -9.81});
        sim.set_time_step(0.2 * sim.critical_time_step());
        sim.set_threads(threads);
        return sim;
    };
    sim_type one = make(1), two = make(2);
    const auto builds = one.neighbors().builds();
    one.step(4000);
    two.step(4000);
    check_same(one, two);
    CHECK(one.neighbors().builds() > builds + 2); // the threaded path went through rebuilds
    CHECK(one.contact_count() > 0);
}

TEST_CASE("threads: set_threads(0) uses every thread on a large scene and one on a small one") {
    using dim = floe::disk2d<double>;
    beam<dim> small(dim{0.07}, 0.02, 0), large(dim{0.07}, 0.0025, 0);
    const unsigned avail = decltype(small.sim)::available_threads();
    CHECK(small.sim.threads() == 1);
    CHECK(large.sim.threads() == avail);
    small.sim.step(10);
    large.sim.step(10);
    CHECK(small.sim.threads() == 1);
    CHECK(large.sim.threads() == avail);
    large.sim.set_threads(1);
    CHECK(large.sim.threads() == 1);
}

TEST_CASE("threads: 1, 2 and 3 threads give the same bits in calls of uneven length through breaks and rebuilds") {
    FLOE_TEST_SKIP_UNLESS(floe_test::has_openmp, "needs OpenMP (without it every run is on one thread)");
    using dim = floe::disk2d<double>;
    using run = beam<dim, floe::track_energy>;
    run one(dim{0.07}, 0.02, 1), two(dim{0.07}, 0.02, 2), three(dim{0.07}, 0.02, 3);
    const auto builds = one.sim.neighbors().builds();
    // one step, a few, many: each call starts with one thread's work (the first step), the
    // rest have it only where the list is rebuilt or breaks are committed
    const std::size_t calls[] = {1, 7, 1, 250, 3, 1200, 2, 1, 900, 13, 1500, 1, 2100};
    std::size_t breaks_seen = 0;
    for (const std::size_t n : calls) {
        one.sim.step(n);
        two.sim.step(n);
        three.sim.step(n);
        check_same(one.sim, two.sim);
        check_same(one.sim, three.sim);
        CHECK(one.sim.step_count() == two.sim.step_count());
        CHECK(one.sim.time() == three.sim.time());
        CHECK(one.sim.neighbors().builds() == two.sim.neighbors().builds());
        breaks_seen = one.sim.breaks().size();
    }
    MESSAGE("bonds broken: " << breaks_seen << ", list builds: " << one.sim.neighbors().builds() - builds);
    CHECK(breaks_seen > 10);
    CHECK(one.sim.neighbors().builds() > builds + 2);
    // the ledger's tallies are summed per thread, so they agree to round-off only
    const auto a = one.sim.energy(), b = two.sim.energy(), c = three.sim.energy();
    CHECK(a.kinetic == b.kinetic);
    CHECK(a.bond_strain == c.bond_strain);
    CHECK(b.breakage == doctest::Approx(a.breakage).epsilon(1e-12));
    CHECK(c.damping == doctest::Approx(a.damping).epsilon(1e-9));
    CHECK(c.work_in == doctest::Approx(a.work_in).epsilon(1e-12));
}

TEST_CASE("threads: a non-finite position is reported at the same step on one and two threads") {
    FLOE_TEST_SKIP_UNLESS(floe_test::has_openmp, "needs OpenMP (without it every run is on one thread)");
    using dim = floe::disk2d<double>;
    beam<dim> one(dim{0.07}, 0.02, 1), two(dim{0.07}, 0.02, 2);
    one.sim.step(40);
    two.sim.step(40);
    for (auto* b : {&one, &two}) b->sim.particles().v(0)[17] = std::numeric_limits<double>::quiet_NaN();
    CHECK_THROWS_AS(one.sim.step(30), floe::simulation_error);
    CHECK_THROWS_AS(two.sim.step(30), floe::simulation_error);
    CHECK(one.sim.step_count() == two.sim.step_count());
}
