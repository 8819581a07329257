// SPDX-License-Identifier: MIT
/// @file
/// The clock (sim/clock.hpp): the time at the end of step n is counted from the last change of
/// the time step, t_0 + (n - n_0) dt, never summed step by step, so a long run ends at the time
/// its step count says, and a change of dt continues from the time reached.
#include <floe/sim/clock.hpp>

#include <doctest/doctest.h>

#include <cstdint>

TEST_SUITE("sim") {

TEST_CASE("sim clock: the time is counted and not summed") {
    floe::sim::clock c;
    CHECK(c.time == 0.0);
    CHECK(c.steps == 0);
    c.set_dt(0.1);
    double summed = 0.0;
    constexpr std::uint64_t n = 1'000'000;
    for (std::uint64_t s = 1; s <= n; ++s) {
        c.set_step(s);
        summed += 0.1;
    }
    CHECK(c.steps == n);
    CHECK(c.time == double(n) * 0.1); // exactly what the count gives
    CHECK(summed != c.time);          // what a sum would have drifted to
}

TEST_CASE("sim clock: a new time step continues from the time reached") {
    floe::sim::clock c;
    c.set_dt(0.25);
    c.set_step(4); // t = 1
    CHECK(c.time == 1.0);
    c.set_dt(0.5);
    CHECK(c.time == 1.0);
    CHECK(c.at(4) == 1.0);
    CHECK(c.at(6) == 2.0);
    c.set_step(7);
    CHECK(c.time == 2.5);
    CHECK(c.dt == 0.5);
    CHECK(c.base == 4);
    CHECK(c.offset == 1.0);
}

} // TEST_SUITE
