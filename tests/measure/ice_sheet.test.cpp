// SPDX-License-Identifier: MIT
// measure/ice_sheet.hpp: the pieces of a bond graph against a hand count, and the dominant
// period of a record against the sine it was made of.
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

} // TEST_SUITE
