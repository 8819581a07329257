// SPDX-License-Identifier: MIT
// measure/ice_sheet.hpp: the pieces of a bond graph against a hand count, and the dominant
// period of a record against the sine it was made of, and the ride-up mass against particles
// placed on a slope and a cone.
#include <floe/core/disk2d.hpp>
#include <floe/core/sphere3d.hpp>
#include <floe/measure/ice_sheet.hpp>

#include <doctest/doctest.h>

#include <cmath>
#include <cstdint>
#include <numbers>
#include <vector>

TEST_SUITE("measure") {

TEST_CASE("ice sheet: the pieces are the connected components of the intact bonds") {
    // 0-1-2-3 in a chain, 4-5 apart, 6 alone; the bond 1-2 broken splits the chain
    const std::vector<std::uint32_t> first{0, 1, 2, 4};
    const std::vector<std::uint32_t> second{1, 2, 3, 5};
    std::vector<std::uint8_t> alive{1, 1, 1, 1};
    auto p = floe::measure::find_pieces(7, first, second, alive);
    CHECK(p.count() == 3);
    CHECK(p.piece[0] == p.piece[3]);
    CHECK(p.size[p.piece[0]] == 4);
    CHECK(p.size[p.piece[4]] == 2);
    CHECK(p.size[p.piece[6]] == 1);
    alive[1] = 0;
    p = floe::measure::find_pieces(7, first, second, alive);
    CHECK(p.count() == 4);
    CHECK(p.piece[0] == p.piece[1]);
    CHECK(p.piece[1] != p.piece[2]);
    CHECK(p.size[p.piece[2]] == 2);
    CHECK(p.piece[0] == 0); // numbered in the order of their lowest particle
}

TEST_CASE("ice sheet: the dominant period of a record is that of its strongest sine") {
    const double dt = 0.01;
    std::vector<double> f;
    for (int k = 0; k < 1000; ++k) {
        const double t = k * dt;
        f.push_back(5.0 + 2.0 * std::sin(2.0 * std::numbers::pi * t / 1.25) + 0.5 * std::sin(2.0 * std::numbers::pi * t / 0.1));
    }
    CHECK(floe::measure::dominant_period(f, dt) == doctest::Approx(1.25).epsilon(1e-9)); // 8 periods in the record
    // between two of the spectrum's lines: the nearer, within period^2 / (n dt)
    std::vector<double> g;
    for (int k = 0; k < 1000; ++k) g.push_back(std::sin(2.0 * std::numbers::pi * k * dt / 0.8));
    CHECK(std::abs(floe::measure::dominant_period(g, dt) - 0.8) <= 0.8 * 0.8 / 10.0);
    CHECK(floe::measure::dominant_period(std::vector<double>(100, 3.0), dt) == 0.0);
    CHECK(floe::measure::dominant_period(std::vector<double>{1.0, 2.0}, dt) == 0.0);
    CHECK_THROWS_AS((void)floe::measure::dominant_period(f, -1.0), floe::invalid_argument);
}

TEST_CASE("ice sheet: the ride-up mass is that of the particles on the face above the water") {
    // a 30 degree slope through the origin: u along it, N its normal towards the ice
    const double a = 30.0 * std::numbers::pi / 180.0, r = 0.05;
    floe::particle_store<floe::disk2d<double>> p(floe::disk2d<double>{1.0});
    p.add_material({900.0, 1e9, 0.3});
    floe::field::rigid_wall slope;
    slope.normal = {-std::sin(a), std::cos(a), 0.0};
    const auto put = [&](double s, double off) { // s along the face, the centre off * r from it
        floe::particle_spec<floe::disk2d<double>> q;
        q.position = {s * std::cos(a) - off * r * std::sin(a), s * std::sin(a) + off * r * std::cos(a)};
        q.radius = r;
        p.add(q);
    };
    put(-1.0, 1.0); // under water: buoyant, not ridden up
    put(0.5, 1.0);  // on the face, above the water
    put(2.0, 1.0);  // higher up
    put(2.0, 3.0);  // the layer over it, within a band of 4 r
    put(3.0, 9.0);  // piled far off the face: not counted
    put(-0.2, 3.0); // above the water within the band, but over the face below the water line
    const double m = p.mass()[1];
    REQUIRE(p.x(1)[5] > 0.0);
    CHECK(floe::measure::ride_up_mass(p, slope, slope.point, 4 * r) == doctest::Approx(3 * m).epsilon(1e-12));
    CHECK(floe::measure::ride_up_mass(p, slope, slope.point, 2 * r) == doctest::Approx(2 * m).epsilon(1e-12));
    // the water line above the lower particle's centre
    CHECK(floe::measure::ride_up_mass(p, slope, slope.point, 2 * r, 0.5) == doctest::Approx(m).epsilon(1e-12));
    // the wall moved 1 m away from the ice: nothing on it
    CHECK(floe::measure::ride_up_mass(p, slope, {1.0, 0.0, 0.0}, 4 * r) == 0.0);
    // a vertical wall lifts nothing
    floe::field::rigid_wall wall;
    wall.normal = {-1.0, 0.0, 0.0};
    CHECK(floe::measure::ride_up_mass(p, wall, {10.0, 0.0, 0.0}, 100.0) == 0.0);
    CHECK_THROWS_AS((void)floe::measure::ride_up_mass(p, slope, slope.point, -1.0), floe::invalid_argument);

    // a sphere on an upward-breaking cone, radius 2 m at the waterline, 45 degrees
    floe::particle_store<floe::sphere3d<double>> q(floe::sphere3d<double>{});
    q.add_material({900.0, 1e9, 0.3});
    floe::field::rigid_wall cone;
    cone.shape = floe::field::wall_shape::cone;
    cone.radius = 2.0;
    cone.angle = std::numbers::pi / 4;
    const double c = std::sqrt(0.5);
    floe::particle_spec<floe::sphere3d<double>> s;
    s.position = {2.0 - c + r * c, 0.0, c + r * c}; // on the surface point (2 - c, 0, c), normal (c, 0, c)
    s.radius = r;
    q.add(s);
    s.position = {2.0 - c + r * c, 0.0, -c}; // under water beside it
    q.add(s);
    CHECK(floe::measure::ride_up_mass(q, cone, cone.point, 2 * r) == doctest::Approx(q.mass()[0]).epsilon(1e-12));
}

} // TEST_SUITE
