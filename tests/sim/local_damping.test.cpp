// SPDX-License-Identifier: MIT
/// @file
/// Local damping and gravity (sim/local_damping.hpp, sim/gravity.hpp) on hand-made forces:
/// F_c - alpha |F_c| sign(v_c) on each component of a free particle, nothing where it stands
/// still or is not free, the power alpha |F_c| |v_c| it takes out; m g added to the free
/// particles only, and a zero g that is off.
#include <floe/core/disk2d.hpp>
#include <floe/core/error.hpp>
#include <floe/sim/gravity.hpp>
#include <floe/sim/local_damping.hpp>
#include <floe/store/particle_store.hpp>

#include <doctest/doctest.h>

#include <limits>

namespace {

using dim = floe::disk2d<double>;

/// A free particle moving at (2, 0) spinning at -1 rad/s under force (8, -4) and torque 2, and a
/// fixed one under force (8, 8).
floe::particle_store<dim> loaded() {
    floe::particle_store<dim> p(dim{0.07});
    p.add_material({});
    floe::particle_spec<dim> s;
    s.radius = 0.01;
    s.velocity = {2.0, 0.0};
    s.angular_velocity[0] = -1.0;
    p.add(s);
    s.position = {1.0, 0.0};
    s.motion = floe::motion::fixed;
    p.add(s);
    p.f(0)[0] = 8.0;
    p.f(1)[0] = -4.0;
    p.torque(0)[0] = 2.0;
    p.f(0)[1] = 8.0;
    p.f(1)[1] = 8.0;
    return p;
}

} // namespace

TEST_SUITE("sim") {

TEST_CASE("sim local damping: each component is cut against the motion") {
    auto p = loaded();
    floe::sim::local_damping d;
    CHECK_FALSE(d.on());
    CHECK_THROWS_AS(d.set(1.0), floe::invalid_argument);
    CHECK_THROWS_AS(d.set(-0.1), floe::invalid_argument);
    d.set(0.25);
    CHECK(d.on());
    const double lost = d.apply<true>(p, 0, p.size());
    CHECK(p.f(0)[0] == 8.0 - 0.25 * 8.0); // against v_x > 0
    CHECK(p.f(1)[0] == -4.0);            // v_y = 0: untouched
    CHECK(p.torque(0)[0] == 2.0 + 0.25 * 2.0); // against w < 0
    CHECK(p.f(0)[1] == 8.0);             // fixed: untouched
    CHECK(lost == 0.25 * 8.0 * 2.0 + 0.25 * 2.0 * 1.0);
    auto q = loaded();
    CHECK(d.apply<false>(q, 0, q.size()) == 0.0); // the ledger off: nothing tallied
    CHECK(q.f(0)[0] == p.f(0)[0]);
}

TEST_CASE("sim gravity: m g on the free particles and nothing when zero") {
    auto p = loaded();
    floe::sim::gravity<dim> g;
    CHECK_FALSE(g.on());
    CHECK(g.data() == nullptr);
    g.apply(p);
    CHECK(p.f(1)[0] == -4.0);
    CHECK_THROWS_AS(g.set({0.0, std::numeric_limits<double>::infinity()}), floe::invalid_argument);
    g.set({0.0, -9.81});
    REQUIRE(g.on());
    CHECK(g.data()[1] == -9.81);
    g.apply(p);
    CHECK(p.f(1)[0] == -4.0 + p.mass()[0] * -9.81);
    CHECK(p.f(1)[1] == 8.0); // fixed
    g.set({0.0, 0.0});
    CHECK_FALSE(g.on());
}

} // TEST_SUITE
