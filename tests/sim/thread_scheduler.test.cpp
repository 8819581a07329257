// SPDX-License-Identifier: MIT
/// @file
/// The thread scheduler's arithmetic (sim/thread_scheduler.hpp) without threads: the shares
/// cover [0, n) in contiguous pieces that differ by at most one item; the contact split starts
/// even, starts even again when the list changes its length, waits until every thread has
/// measured some contacts, and otherwise moves each bound half way to where the threads finish
/// together, T = (P + sum r_t b_t) / sum r_t with thread t taking r_t (T - b_t) pairs, so that
/// repeated steps converge on it, never leaving a thread less than a quarter of an even share
/// (a thread descheduled for a step must not lose its pairs for good); the neighbour list's
/// displacement check, made share by share, agrees with the check of the whole; and a count
/// above one is refused without OpenMP.
#include <floe/core/disk2d.hpp>
#include <floe/core/error.hpp>
#include <floe/neighbor/verlet_list.hpp>
#include <floe/sim/thread_scheduler.hpp>

#include <doctest/doctest.h>

#include <array>
#include <cmath>
#include <cstddef>
#include <limits>
#include <span>
#include <vector>

TEST_SUITE("sim") {

TEST_CASE("sim thread scheduler: the shares cover the items contiguously and evenly") {
    for (const std::size_t n : {0u, 1u, 7u, 100u, 1001u})
        for (int nt = 1; nt <= 5; ++nt) {
            std::size_t at = 0;
            for (int t = 0; t < nt; ++t) {
                const auto [lo, hi] = floe::sim::share(n, t, nt);
                CHECK(lo == at);
                CHECK(hi >= lo);
                CHECK(hi - lo <= n / std::size_t(nt) + 1);
                CHECK(hi - lo >= n / std::size_t(nt));
                at = hi;
            }
            CHECK(at == n);
        }
}

TEST_CASE("sim thread scheduler: the contact split starts even and waits for measurements") {
    floe::sim::contact_split split;
    split.begin(3);
    split.balance(900, 3);
    CHECK(split.bounds() == std::vector<std::size_t>{0, 300, 600, 900});
    // thread 2 has measured nothing yet: the split stays
    split.record(0, 300.0, 1.0, 0.0);
    split.record(1, 300.0, 1.0, 0.0);
    split.balance(900, 3);
    CHECK(split.bounds() == std::vector<std::size_t>{0, 300, 600, 900});
    // the list changed its length: even again
    split.balance(1200, 3);
    CHECK(split.bounds() == std::vector<std::size_t>{0, 400, 800, 1200});
    split.clear();
    CHECK(split.bounds().empty());
}

TEST_CASE("sim thread scheduler: the split moves half way to equal finishing times") {
    floe::sim::contact_split split;
    split.begin(2);
    split.balance(1000, 2); // 500 and 500
    // thread 0 runs 500 pairs/s, thread 1 250 pairs/s, no bonds: all finish at
    // T = 1000 / 750 s when thread 0 has 500 T = 666.7 pairs; half way from 500: 583.3
    split.record(0, 500.0, 1.0, 0.0);
    split.record(1, 500.0, 2.0, 0.0);
    split.balance(1000, 2);
    CHECK(split[1] == 583);
    // with bonds taking thread 0 0.4 s: T = (1000 + 500 * 0.4) / 750 = 1.6 s, thread 0 wants
    // 500 (1.6 - 0.4) = 600 pairs; from 583 half way: 591.5
    split.record(0, 583.0, 583.0 / 500.0, 0.4);
    split.record(1, 417.0, 417.0 / 250.0, 0.0);
    split.balance(1000, 2);
    CHECK(split[1] == 591);
    // the same rates step after step: the split converges on 600
    for (int s = 0; s < 30; ++s) {
        split.record(0, double(split[1]), double(split[1]) / 500.0, 0.4);
        split.record(1, double(1000 - split[1]), double(1000 - split[1]) / 250.0, 0.0);
        split.balance(1000, 2);
    }
    CHECK(split[1] >= 599);
    CHECK(split[1] <= 600);
    CHECK(split[2] == 1000);
}

TEST_CASE("sim thread scheduler: a thread that measured a tiny rate keeps a quarter of an even share") {
    floe::sim::contact_split split;
    split.begin(2);
    split.balance(1000, 2);
    // thread 1 was descheduled: 500 pairs in 100 s; half way to its wish (almost nothing)
    // would leave it 250, and the floor is 1000 / 2 / 4 = 125
    for (int s = 0; s < 5; ++s) {
        split.record(0, double(split[1]), double(split[1]) / 500.0, 0.0);
        split.record(1, double(1000 - split[1]), 100.0, 0.0);
        split.balance(1000, 2);
    }
    CHECK(split[1] == 875);
    // back to its normal rate: it measures again and gets its pairs back
    for (int s = 0; s < 30; ++s) {
        split.record(0, double(split[1]), double(split[1]) / 500.0, 0.0);
        split.record(1, double(1000 - split[1]), double(1000 - split[1]) / 500.0, 0.0);
        split.balance(1000, 2);
    }
    CHECK(split[1] >= 499);
    CHECK(split[1] <= 501);
    // three threads: the floors hold for each bound
    floe::sim::contact_split three;
    three.begin(3);
    three.balance(1200, 3);
    for (int s = 0; s < 5; ++s) {
        three.record(0, double(three[1]), 1e-3, 0.0);
        three.record(1, double(three[2] - three[1]), 50.0, 0.0);
        three.record(2, double(1200 - three[2]), 50.0, 0.0);
        three.balance(1200, 3);
    }
    CHECK(three[2] - three[1] >= 100);
    CHECK(1200 - three[2] >= 100);
    CHECK(three[1] <= 1000);
}

TEST_CASE("sim thread scheduler: the displacement check made share by share agrees with the whole") {
    constexpr std::size_t n = 1000;
    std::vector<double> x(n), y(n), r(n, 1e-3);
    for (std::size_t i = 0; i < n; ++i) {
        x[i] = 2.1e-3 * double(i % 40);
        y[i] = 2.1e-3 * double(i / 40);
    }
    floe::neighbor::verlet_list<double, 2> nl(4e-4);
    const std::array<std::span<const double>, 2> at{std::span<const double>(x), std::span<const double>(y)};
    // never built: every share says so
    for (int t = 0; t < 3; ++t) {
        const auto [lo, hi] = floe::sim::share(n, t, 3);
        CHECK(nl.needs_rebuild(at, n, lo, hi));
    }
    nl.build(at, r);
    const auto shares_say = [&] {
        bool any = false;
        for (int t = 0; t < 3; ++t) {
            const auto [lo, hi] = floe::sim::share(n, t, 3);
            any = any || nl.needs_rebuild(at, n, lo, hi);
        }
        return any;
    };
    CHECK_FALSE(shares_say());
    CHECK_FALSE(nl.needs_rebuild(at, n));
    // a move of just under skin/2 anywhere: no share asks; just over it in the last share's
    // last particle, or a NaN in the middle one: that share asks, as the whole check does
    x[999] += 1.99e-4;
    CHECK_FALSE(shares_say());
    x[999] += 2e-6;
    CHECK(shares_say() == nl.needs_rebuild(at, n));
    CHECK(nl.needs_rebuild(at, n, 667, 1000));
    CHECK_FALSE(nl.needs_rebuild(at, n, 0, 667));
    x[999] -= 2e-6;
    y[500] = std::numeric_limits<double>::quiet_NaN();
    CHECK(nl.needs_rebuild(at, n, 333, 667));
    CHECK(shares_say() == nl.needs_rebuild(at, n));
    // another particle count: every share asks
    CHECK(nl.needs_rebuild(at, n - 1, 0, 10));
}

TEST_CASE("sim thread scheduler: more than one thread needs OpenMP") {
    floe::sim::thread_scheduler<floe::disk2d<double>> s;
    CHECK_NOTHROW(s.set_threads(1));
    if constexpr (floe::sim::openmp_enabled) {
        CHECK_NOTHROW(s.set_threads(4));
        CHECK(floe::sim::available_threads() >= 1);
    } else {
        CHECK_THROWS_WITH_AS(s.set_threads(2), doctest::Contains("needs OpenMP"), floe::invalid_argument);
        CHECK(floe::sim::available_threads() == 1);
    }
    CHECK(floe::sim::thread_scheduler<floe::disk2d<double>>::auto_work_per_thread == 6000);
}

} // TEST_SUITE
