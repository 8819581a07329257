// SPDX-License-Identifier: MIT
/// @file
/// The half Verlet list against an O(N^2) search, its rebuild criterion, and the slot mapping
/// that carries per-pair history over a rebuild.
#include "../support/point_sets.hpp"

#include <floe/neighbor/verlet_list.hpp>

#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <map>
#include <utility>
#include <vector>

TYPE_TO_STRING_AS("double 2D", floe_test::space<double, 2>);
TYPE_TO_STRING_AS("double 3D", floe_test::space<double, 3>);
TYPE_TO_STRING_AS("float 2D", floe_test::space<float, 2>);
TYPE_TO_STRING_AS("float 3D", floe_test::space<float, 3>);

namespace {

using floe_test::brute_force_pairs;
using floe_test::listed_pairs;
using floe_test::point_set;

/// Builds the list of `p` with `skin` and checks it against brute force, pair for pair.
template <class S, int D>
floe::neighbor::verlet_list<S, D> check_against_brute_force(const point_set<S, D>& p, S skin) {
    floe::neighbor::verlet_list<S, D> nl{skin};
    nl.build(p.spans(), p.r);
    const auto listed = listed_pairs(nl);
    const auto expected = brute_force_pairs(p, skin);
    CHECK(listed.size() == expected.size());
    CHECK(listed == expected); // listed_pairs is in row order and partners are sorted
    CHECK(nl.offsets().size() == p.size() + 1);
    CHECK(nl.pair_count() == expected.size());
    return nl;
}

/// Moves particle i by `length` along a random direction.
template <class S, int D>
void displace(point_set<S, D>& p, std::size_t i, double length, floe::scene::splitmix64& rng) {
    std::array<double, D> dir;
    double n2 = 0;
    do {
        n2 = 0;
        for (int k = 0; k < D; ++k) {
            dir[k] = 2.0 * rng.uniform() - 1.0;
            n2 += dir[k] * dir[k];
        }
    } while (n2 < 1e-4 || n2 > 1.0);
    for (int k = 0; k < D; ++k) p.x[k][i] = S(double(p.x[k][i]) + length * dir[k] / std::sqrt(n2));
}

} // namespace

TEST_SUITE("neighbor") {

TEST_CASE_TEMPLATE("verlet_list: random polydisperse sets match brute force", T, floe_test::space<double, 2>,
                   floe_test::space<double, 3>, floe_test::space<float, 2>, floe_test::space<float, 3>) {
    using S = typename T::scalar;
    constexpr int D = T::dim;
    // radius ratio 1:10, packing such that each particle has a handful of candidates
    const double r_min = 1e-3, box = D == 2 ? 0.25 : 0.06;
    for (std::size_t n : {1u, 2u, 50u, 3000u}) {
        CAPTURE(n);
        const auto p = floe_test::random_set<S, D>(n, box, r_min, 10.0, 7 + n);
        const auto nl = check_against_brute_force(p, S(0.2 * r_min));
        if (n == 3000) CHECK(nl.pair_count() > n); // the set is dense enough to test something
    }
    // no skin at all
    const auto p = floe_test::random_set<S, D>(500, box / 3, r_min, 10.0, 99);
    check_against_brute_force(p, S(0));
}

TEST_CASE_TEMPLATE("verlet_list: touching lattice matches brute force", T, floe_test::space<double, 2>,
                   floe_test::space<double, 3>) {
    using S = typename T::scalar;
    constexpr int D = T::dim;
    const std::size_t per_row = 40, rows = 30, layers = 4;
    const auto p = floe_test::hex_lattice<S, D>(per_row, rows, layers, 0.005);
    // the skin (1 mm) is far below the gap to the second neighbours (d (sqrt 3 - 1) in plane,
    // d (sqrt 2 - 1) across layers), so exactly the touching pairs are listed: per layer
    // rows (per_row - 1) along the rows and 2 per_row - 1 between each two rows, plus one
    // pair per site between layers
    const auto nl = check_against_brute_force(p, S(0.001));
    const std::size_t in_plane = rows * (per_row - 1) + (rows - 1) * (2 * per_row - 1);
    CHECK(nl.pair_count() == (D == 2 ? in_plane : layers * in_plane + (layers - 1) * per_row * rows));
}

TEST_CASE_TEMPLATE("verlet_list: particles far outside the others are still found", T,
                   floe_test::space<double, 2>, floe_test::space<double, 3>, floe_test::space<float, 3>) {
    using S = typename T::scalar;
    constexpr int D = T::dim;
    auto p = floe_test::random_set<S, D>(2000, D == 2 ? 0.2 : 0.05, 1e-3, 10.0, 3);
    // a touching pair 1 km away, a lone particle 1 km the other way, one 10 km off on another axis
    std::array<double, D> far{};
    far[0] = 1000.0;
    p.add(far, 2e-3);
    far[0] = 1000.0 + 3.5e-3;
    p.add(far, 2e-3);
    far[0] = -1000.0;
    p.add(far, 1e-3);
    far[0] = 0.0;
    far[D - 1] = 1e4;
    p.add(far, 5e-3);
    const auto nl = check_against_brute_force(p, S(2e-4));
    const auto listed = listed_pairs(nl);
    CHECK(std::find(listed.begin(), listed.end(), std::make_pair(std::uint32_t(2000), std::uint32_t(2001))) !=
          listed.end());
    // memory stays bounded: at most 4 cells per particle (plus the 27 of a tiny set)
    CHECK(nl.cells().cell_count() <= 4 * p.size() + 27);
}

TEST_CASE_TEMPLATE("verlet_list: rebuild only after a move of more than half the skin", T,
                   floe_test::space<double, 2>, floe_test::space<double, 3>) {
    using S = typename T::scalar;
    constexpr int D = T::dim;
    const double r_min = 1e-3, skin = 0.3 * r_min;
    auto p = floe_test::random_set<S, D>(1500, D == 2 ? 0.12 : 0.04, r_min, 10.0, 11);
    floe::neighbor::verlet_list<S, D> nl{S(skin)};
    CHECK(nl.needs_rebuild(p.spans(), p.size())); // never built
    CHECK(nl.update(p.spans(), p.r));
    CHECK(nl.builds() == 1);
    const auto before = listed_pairs(nl);
    const auto at_build = p;

    // every particle moves by just under skin/2, in random directions
    floe::scene::splitmix64 rng(5);
    for (std::size_t i = 0; i < p.size(); ++i) displace(p, i, 0.499 * skin, rng);
    CHECK_FALSE(nl.needs_rebuild(p.spans(), p.size()));
    CHECK_FALSE(nl.update(p.spans(), p.r));
    CHECK(nl.builds() == 1);
    // ... and that is safe: every pair that touches now is in the old list
    const auto touching = brute_force_pairs(p, S(0));
    for (const auto& pr : touching)
        CHECK(std::binary_search(before.begin(), before.end(), pr));

    // one particle a little more than skin/2 from where it was at the build triggers it
    p.x[0][700] = S(double(at_build.x[0][700]) + 0.502 * skin);
    for (int k = 1; k < D; ++k) p.x[k][700] = at_build.x[k][700];
    CHECK(nl.needs_rebuild(p.spans(), p.size()));
    CHECK(nl.update(p.spans(), p.r));
    CHECK(nl.builds() == 2);
    CHECK(listed_pairs(nl) == brute_force_pairs(p, S(skin)));

    // a changed particle count, an explicit invalidation, and a NaN all force a rebuild
    CHECK(nl.needs_rebuild(p.spans(), p.size() - 1));
    nl.invalidate();
    CHECK(nl.needs_rebuild(p.spans(), p.size()));
    nl.build(p.spans(), p.r);
    p.x[0][3] = std::numeric_limits<S>::quiet_NaN();
    CHECK(nl.needs_rebuild(p.spans(), p.size()));
}

TEST_CASE_TEMPLATE("verlet_list: previous_slot maps the pairs present in both lists", T,
                   floe_test::space<double, 2>, floe_test::space<double, 3>) {
    using S = typename T::scalar;
    constexpr int D = T::dim;
    const double r_min = 1e-3;
    auto p = floe_test::random_set<S, D>(1000, D == 2 ? 0.1 : 0.035, r_min, 10.0, 21);
    floe::neighbor::verlet_list<S, D> nl{S(0.2 * r_min)};
    nl.build(p.spans(), p.r);
    CHECK(std::all_of(nl.previous_slot().begin(), nl.previous_slot().end(),
                      [](std::uint32_t s) { return s == floe::neighbor::verlet_list<S, D>::npos; }));

    auto check_mapping = [&](const std::map<std::pair<std::uint32_t, std::uint32_t>, std::uint32_t>& old_slots) {
        const auto now = listed_pairs(nl);
        const auto prev = nl.previous_slot();
        REQUIRE(prev.size() == now.size());
        std::size_t kept = 0, fresh = 0;
        for (std::size_t k = 0; k < now.size(); ++k) {
            const auto it = old_slots.find(now[k]);
            if (it == old_slots.end()) {
                CHECK(prev[k] == floe::neighbor::verlet_list<S, D>::npos);
                ++fresh;
            } else {
                CHECK(prev[k] == it->second);
                ++kept;
            }
        }
        return std::make_pair(kept, fresh);
    };
    auto slots_of = [&] {
        std::map<std::pair<std::uint32_t, std::uint32_t>, std::uint32_t> m;
        const auto l = listed_pairs(nl);
        for (std::size_t k = 0; k < l.size(); ++k) m[l[k]] = std::uint32_t(k);
        return m;
    };

    // shuffle a tenth of the particles by a few radii: some pairs go, some come, most stay
    auto old_slots = slots_of();
    floe::scene::splitmix64 rng(8);
    for (std::size_t i = 0; i < p.size(); i += 10) displace(p, i, 5 * r_min, rng);
    nl.build(p.spans(), p.r);
    auto [kept, fresh] = check_mapping(old_slots);
    CHECK(kept > 0);
    CHECK(fresh > 0);
    CHECK(kept + fresh == nl.pair_count());

    // particles added (in contact with old ones): their pairs are new, the others map
    old_slots = slots_of();
    const std::size_t n_old = p.size();
    for (std::size_t i = 0; i < 20; ++i) {
        std::array<double, D> q;
        for (int k = 0; k < D; ++k) q[k] = double(p.x[k][i * 7]) + 1e-3;
        p.add(q, r_min);
    }
    nl.build(p.spans(), p.r);
    std::tie(kept, fresh) = check_mapping(old_slots);
    CHECK(kept == old_slots.size()); // nothing moved, so every old pair is still listed
    CHECK(fresh >= 20);
    const auto now = listed_pairs(nl);
    for (std::size_t k = 0; k < now.size(); ++k)
        if (now[k].second >= n_old) CHECK(nl.previous_slot()[k] == floe::neighbor::verlet_list<S, D>::npos);
}

TEST_CASE_TEMPLATE("verlet_list: an invalidated list still maps its pairs on rebuild", T,
                   floe_test::space<double, 2>, floe_test::space<double, 3>) {
    // invalidate() forces a rebuild (particles moved or added by hand, simulation::refresh);
    // the pairs of the old list are still the same index pairs, so their history must carry
    // over exactly as after a rebuild triggered by motion.
    using S = typename T::scalar;
    constexpr int D = T::dim;
    const auto p = floe_test::random_set<S, D>(500, D == 2 ? 0.07 : 0.025, 1e-3, 10.0, 4);
    floe::neighbor::verlet_list<S, D> nl{S(2e-4)};
    nl.build(p.spans(), p.r);
    REQUIRE(nl.pair_count() > 0);
    nl.invalidate();
    CHECK(nl.update(p.spans(), p.r));
    const auto prev = nl.previous_slot();
    REQUIRE(prev.size() == nl.pair_count());
    std::size_t mapped = 0;
    for (std::size_t k = 0; k < prev.size(); ++k) mapped += prev[k] == k;
    CHECK(mapped == nl.pair_count());
}

TEST_CASE("verlet_list: skin is checked") {
    floe::neighbor::verlet_list<double, 2> nl;
    CHECK_THROWS_WITH_AS(nl.set_skin(-1.0), doctest::Contains("skin"), floe::invalid_argument);
    CHECK_THROWS_AS(nl.set_skin(std::numeric_limits<double>::quiet_NaN()), floe::invalid_argument);
    CHECK_THROWS_AS((floe::neighbor::verlet_list<float, 3>(-0.1f)), floe::invalid_argument);
}
}
