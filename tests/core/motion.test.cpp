// SPDX-License-Identifier: MIT
/// @file
/// Motion states (core/motion.hpp) as the step honours them: a fixed particle stays where it is
/// with zero velocity, a driven one moves at its prescribed velocity whatever pushes on it, and
/// both still collect the contact forces of the free particle they squeeze (the load a probe
/// reads on a pin or a support), which balance the force on it; a free particle in the driven
/// one's place is pushed off. The values of the states are written to VTK files and
/// checkpoints (io/), so they are pinned here.
#include <floe/floe.hpp>

#include <doctest/doctest.h>

#include <cmath>
#include <cstdint>
#include <type_traits>

namespace {

static_assert(std::is_same_v<std::underlying_type_t<floe::motion>, std::uint8_t>); // one byte of hot state
static_assert(static_cast<int>(floe::motion::free) == 0);
static_assert(static_cast<int>(floe::motion::fixed) == 1);
static_assert(static_cast<int>(floe::motion::driven) == 2);

using Dim = floe::disk2d<double>;
using model = floe::model<Dim, floe::contact::hertz, floe::bond::no_bond>;

/// A free disk at the origin between a fixed disk on its left and a disk of motion `right` on
/// its right, each overlapping it by `overlap` on the x axis; the right one moves towards it at
/// `speed`. (Two disks that are both fixed or driven never touch: the neighbour list leaves
/// such pairs out, since no force can move them.)
struct row {
    floe::simulation<model> sim{Dim{0.07}};
    floe::particle_id left, middle, right;
    double x0;
    row(floe::motion right_motion, double overlap, double speed) {
        sim.add_material({920.0, 1e9, 0.3});
        const double r = 0.005;
        floe::particle_spec<Dim> p;
        p.radius = r;
        x0 = 2.0 * r - overlap;
        p.motion = floe::motion::fixed;
        p.position = {-x0, 0.0};
        left = sim.add_particle(p);
        p.motion = floe::motion::free;
        p.position = {0.0, 0.0};
        middle = sim.add_particle(p);
        p.motion = right_motion;
        p.position = {x0, 0.0};
        p.velocity = {-speed, 0.0};
        right = sim.add_particle(p);
        sim.set_time_step(0.1 * sim.critical_time_step());
    }
    [[nodiscard]] std::size_t at(floe::particle_id id) const { return sim.particles().index_of(id); }
    [[nodiscard]] double x(floe::particle_id id, int k = 0) const { return double(sim.particles().x(k)[at(id)]); }
    [[nodiscard]] double v(floe::particle_id id, int k = 0) const { return double(sim.particles().v(k)[at(id)]); }
    [[nodiscard]] double f(floe::particle_id id, int k = 0) const { return double(sim.particles().f(k)[at(id)]); }
};

/// Positions after n steps of dt differ from x0 + n v dt by the rounding of n additions.
constexpr double travel_tol = 1e-12;
/// Pair forces are added with opposite signs from the same numbers: round-off of a sum of two.
constexpr double force_balance_tol = 1e-12;

} // namespace

TEST_SUITE("core") {

TEST_CASE("motion: a fixed particle holds still and a driven one keeps its velocity while both collect the force") {
    const double speed = 0.01;
    row s(floe::motion::driven, 1e-6, speed);
    const int steps = 500;
    s.sim.step(steps);
    const double t = steps * s.sim.time_step();
    CHECK(s.x(s.left) == -s.x0);
    CHECK(s.x(s.left, 1) == 0.0);
    CHECK(s.v(s.left) == 0.0);
    CHECK(s.v(s.right) == -speed); // not slowed by the contact
    CHECK(s.v(s.right, 1) == 0.0);
    CHECK(std::abs(s.x(s.right) - (s.x0 - speed * t)) < travel_tol);
    // the free disk is squeezed: each outer disk is pushed outwards
    CHECK(s.f(s.left) < 0.0);
    CHECK(s.f(s.right) > 0.0);
    // every contact force has its reaction: the three forces sum to zero
    const double total = s.f(s.left) + s.f(s.middle) + s.f(s.right);
    CHECK(std::abs(total) < force_balance_tol * s.f(s.right));
}

TEST_CASE("motion: a free particle squeezed against a fixed one is pushed off while the fixed one stays") {
    row s(floe::motion::free, 1e-6, 0.0);
    s.sim.step(2000);
    CHECK(s.x(s.left) == -s.x0);
    CHECK(s.v(s.left) == 0.0);
    CHECK(s.v(s.right) > 0.0); // pushed away to the right
    CHECK(s.x(s.right) > s.x0);
}

} // TEST_SUITE
