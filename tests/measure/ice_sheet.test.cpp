// SPDX-License-Identifier: MIT
// measure/ice_sheet.hpp: the pieces of a bond graph against a hand count, and the dominant
// period of a record against the sine it was made of, and the ride-up length against particles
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

TEST_CASE("ice sheet: the ride-up length is the highest touching contact along the face above the water") {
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
    put(-1.0, 1.0); // under water
    put(0.5, 0.99); // touching, above
    put(2.0, 1.0);  // touching, higher: the answer
    put(3.0, 2.0);  // above the face without touching it
    CHECK(floe::measure::ride_up_length(p, slope, slope.point) == doctest::Approx(2.0).epsilon(1e-12));
    // the water line higher up: 2 - h / sin(a) along the face
    CHECK(floe::measure::ride_up_length(p, slope, slope.point, 0.25) == doctest::Approx(2.0 - 0.25 / std::sin(a)).epsilon(1e-12));
    // the wall moved 1 m away from the ice: nothing touches
    CHECK(floe::measure::ride_up_length(p, slope, {1.0, 0.0, 0.0}) == 0.0);
    // a vertical wall lifts nothing
    floe::field::rigid_wall wall;
    wall.normal = {-1.0, 0.0, 0.0};
    CHECK(floe::measure::ride_up_length(p, wall, {0.0, 0.0, 0.0}) == 0.0);

    // a sphere on an upward-breaking cone, radius 2 m at the waterline, 45 degrees: its contact
    // point 1 m up the meridian
    floe::particle_store<floe::sphere3d<double>> q(floe::sphere3d<double>{});
    q.add_material({900.0, 1e9, 0.3});
    floe::field::rigid_wall cone;
    cone.shape = floe::field::wall_shape::cone;
    cone.radius = 2.0;
    cone.angle = std::numbers::pi / 4;
    const double c = std::sqrt(0.5);
    floe::particle_spec<floe::sphere3d<double>> s;
    // the contact point at (2 - c, 0, c) on the surface, normal (c, 0, c)
    s.position = {2.0 - c + r * c, 0.0, c + r * c};
    s.radius = r;
    q.add(s);
    CHECK(floe::measure::ride_up_length(q, cone, cone.point) == doctest::Approx(1.0).epsilon(1e-12));
}

} // TEST_SUITE
