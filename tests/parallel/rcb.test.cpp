// SPDX-License-Identifier: MIT
/// @file
/// Recursive coordinate bisection (parallel/rcb.hpp): the cut search, the balance of the
/// weights, boxes that tile the domain with every point in one, a result that does not depend
/// on the points' order, lattice rows kept whole, and the refusals.
#include "../support/weighted_points.hpp"

#include <floe/parallel/rcb.hpp>
#include <floe/scene/lattice.hpp>

#include <doctest/doctest.h>

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <numeric>
#include <random>
#include <span>
#include <vector>

namespace {

template <int D>
using points = floe_test::weighted_points<D>;


/// n points uniform in [0, 1) x [0, 2) (x [0, 0.5)), weights 1 or in [1, max_w].
template <int D>
points<D> random_points(std::size_t n, unsigned seed, std::uint64_t max_w = 1) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    std::uniform_int_distribution<std::uint64_t> wd(1, max_w);
    points<D> p;
    const double side[3] = {1.0, 2.0, 0.5};
    for (std::size_t k = 0; k < n; ++k) {
        for (std::size_t c = 0; c < std::size_t(D); ++c) p.x[c].push_back(side[c] * u(rng));
        p.w.push_back(wd(rng));
    }
    return p;
}

template <int D>
double volume(const floe::parallel::box<D>& b) {
    double v = 1.0;
    for (std::size_t c = 0; c < std::size_t(D); ++c) v *= b.hi[c] - b.lo[c];
    return v;
}

template <int D>
double overlap(const floe::parallel::box<D>& a, const floe::parallel::box<D>& b) {
    double v = 1.0;
    for (std::size_t c = 0; c < std::size_t(D); ++c) v *= std::max(0.0, std::min(a.hi[c], b.hi[c]) - std::max(a.lo[c], b.lo[c]));
    return v;
}

/// The boxes tile the bounding box (volumes add up, no two overlap), every point lies in the
/// box of its part and in no other, and the part weights add up.
template <int D>
void check_tiling(const points<D>& p, const floe::parallel::partition<D>& part, int parts) {
    REQUIRE(part.boxes.size() == std::size_t(parts));
    const auto domain = floe::parallel::bounding_box<D>(p.coords());
    double sum = 0.0;
    for (std::size_t q = 0; q < part.boxes.size(); ++q) {
        sum += volume(part.boxes[q]);
        for (std::size_t r = q + 1; r < part.boxes.size(); ++r) CHECK(overlap(part.boxes[q], part.boxes[r]) == 0.0);
    }
    CHECK(sum == doctest::Approx(volume(domain)).epsilon(1e-12));
    std::vector<std::uint64_t> weight(std::size_t(parts), 0);
    for (std::size_t k = 0; k < p.size(); ++k) {
        REQUIRE(part.part[k] >= 0);
        int inside = 0;
        for (const auto& b : part.boxes) inside += b.contains(p.at(k));
        CHECK(inside == 1);
        CHECK(part.boxes[std::size_t(part.part[k])].contains(p.at(k)));
        weight[std::size_t(part.part[k])] += p.w[k];
    }
    CHECK(weight == part.weight);
}

/// The number of bisection levels of `parts` parts, ceil(log2 parts).
int levels(int parts) { return parts <= 1 ? 0 : std::bit_width(unsigned(parts - 1)); }

} // namespace

TEST_SUITE("parallel") {
    TEST_CASE("rcb: doubles keep their order as keys and the cut is the smallest coordinate that reaches the target") {
        std::vector<double> v = {-1e300, -2.5, -std::numeric_limits<double>::denorm_min(), -0.0, 0.0,
                                 std::numeric_limits<double>::denorm_min(), 1e-300, 0.2, 0.3, 1.0, 1e300};
        for (std::size_t k = 0; k + 1 < v.size(); ++k) {
            const auto a = floe::parallel::rcb_detail::order_key(v[k]), b = floe::parallel::rcb_detail::order_key(v[k + 1]);
            if (v[k] == v[k + 1]) CHECK(a == b); // -0 and +0
            else CHECK(a < b);
            CHECK(floe::parallel::rcb_detail::from_order_key(a) == v[k]);
        }
        // three points: the weight below c reaches 2 just above the second
        const std::array<double, 3> pts = {0.1, 0.2, 0.3};
        const auto below = [&](double c) {
            return std::uint64_t(std::count_if(pts.begin(), pts.end(), [c](double x) { return x < c; }));
        };
        CHECK(floe::parallel::rcb_cut(0.0, 1.0, 2, below) == std::nextafter(0.2, 1.0));
        CHECK(floe::parallel::rcb_cut(0.0, 1.0, 0, below) == 0.0);
        CHECK(floe::parallel::rcb_cut(0.0, 1.0, 4, below) == 1.0); // never reached: the upper end
    }

    TEST_CASE("rcb: random points with unit and varied weights in 1 to 7 parts are tiled and balanced within the rounding of each level") {
        for (const std::uint64_t max_w : {std::uint64_t(1), std::uint64_t(5)}) {
            const auto p2 = random_points<2>(1000, 3, max_w);
            const auto p3 = random_points<3>(1000, 4, max_w);
            const std::uint64_t total2 = std::accumulate(p2.w.begin(), p2.w.end(), std::uint64_t(0));
            const std::uint64_t total3 = std::accumulate(p3.w.begin(), p3.w.end(), std::uint64_t(0));
            for (int parts = 1; parts <= 7; ++parts) {
                INFO("parts " << parts << ", weights up to " << max_w);
                const auto a = floe::parallel::rcb_partition<2>(p2.coords(), p2.w, parts);
                const auto b = floe::parallel::rcb_partition<3>(p3.coords(), p3.w, parts);
                check_tiling(p2, a, parts);
                check_tiling(p3, b, parts);
                // each cut is off its target by less than one point's weight, and each level's
                // target by less than one unit: the parts stay within (max_w + 1) per level
                const double slack = double(levels(parts)) * double(max_w + 1);
                for (int q = 0; q < parts; ++q) {
                    CHECK(std::abs(double(a.weight[std::size_t(q)]) - double(total2) / parts) <= slack);
                    CHECK(std::abs(double(b.weight[std::size_t(q)]) - double(total3) / parts) <= slack);
                }
            }
        }
    }

    TEST_CASE("rcb: the partition does not depend on the points' order") {
        const auto p = random_points<3>(500, 7, 3);
        std::vector<std::size_t> perm(p.size());
        std::iota(perm.begin(), perm.end(), std::size_t(0));
        std::shuffle(perm.begin(), perm.end(), std::mt19937(11));
        points<3> q;
        for (const std::size_t k : perm) {
            for (std::size_t c = 0; c < 3; ++c) q.x[c].push_back(p.x[c][k]);
            q.w.push_back(p.w[k]);
        }
        for (int parts : {2, 3, 5}) {
            const auto a = floe::parallel::rcb_partition<3>(p.coords(), p.w, parts);
            const auto b = floe::parallel::rcb_partition<3>(q.coords(), q.w, parts);
            CHECK(a.boxes == b.boxes);
            CHECK(a.weight == b.weight);
            for (std::size_t m = 0; m < perm.size(); ++m) CHECK(b.part[m] == a.part[perm[m]]);
        }
    }

    TEST_CASE("rcb: a hexagonal lattice is cut between its columns and never through them") {
        // 40 columns x 9 rows, d = 1: the beam's longest side is cut first, across the columns
        const auto sites = floe::scene::hex_sites(9, 40, 1, 1.0);
        points<2> p;
        for (const auto& s : sites) {
            p.x[0].push_back(s.x);
            p.x[1].push_back(s.y);
            p.w.push_back(1);
        }
        for (int parts : {2, 4, 6}) {
            const auto part = floe::parallel::rcb_partition<2>(p.coords(), p.w, parts);
            check_tiling(p, part, parts);
            const auto domain = floe::parallel::bounding_box<2>(p.coords());
            for (const auto& b : part.boxes) { // every cut across x: each box spans the beam's depth
                CHECK(b.lo[1] == domain.lo[1]);
                CHECK(b.hi[1] == domain.hi[1]);
            }
            // sites of one column (the same x) share a part where the cuts run across x only
            for (std::size_t k = 0; k < p.size(); ++k)
                for (std::size_t m = k + 1; m < p.size(); ++m)
                    if (p.x[0][k] == p.x[0][m]) CHECK(part.part[k] == part.part[m]);
            // a cut between columns is off its target by at most one column (9 sites, or 5 of a
            // shifted half column)
            for (int q = 0; q < parts; ++q)
                CHECK(std::abs(double(part.weight[std::size_t(q)]) - double(p.size()) / parts) <=
                      double(levels(parts)) * 9.0);
        }
    }

    TEST_CASE("rcb: more parts than distinct positions leave parts empty and the weights show it") {
        points<2> p;
        for (int k = 0; k < 3; ++k) {
            p.x[0].push_back(double(k));
            p.x[1].push_back(0.0);
            p.w.push_back(1);
        }
        const auto part = floe::parallel::rcb_partition<2>(p.coords(), p.w, 5);
        check_tiling(p, part, 5);
        CHECK(std::count(part.weight.begin(), part.weight.end(), std::uint64_t(0)) == 2);
    }

    TEST_CASE("rcb: refused inputs name their cause") {
        points<2> p = random_points<2>(10, 1);
        CHECK_THROWS_WITH_AS((void)floe::parallel::rcb_partition<2>(p.coords(), p.w, 0),
                             doctest::Contains("at least one part"), floe::invalid_argument);
        std::vector<std::uint64_t> short_w(p.w.begin(), p.w.end() - 1);
        CHECK_THROWS_WITH_AS((void)floe::parallel::rcb_partition<2>(p.coords(), short_w, 2),
                             doctest::Contains("one weight per point"), floe::invalid_argument);
        auto zero_w = p.w;
        zero_w[3] = 0;
        CHECK_THROWS_WITH_AS((void)floe::parallel::rcb_partition<2>(p.coords(), zero_w, 2),
                             doctest::Contains("weight is zero"), floe::invalid_argument);
        p.x[1][4] = std::numeric_limits<double>::quiet_NaN();
        CHECK_THROWS_WITH_AS((void)floe::parallel::rcb_partition<2>(p.coords(), p.w, 2),
                             doctest::Contains("not finite"), floe::invalid_argument);
        points<2> none;
        CHECK_THROWS_WITH_AS((void)floe::parallel::rcb_partition<2>(none.coords(), none.w, 2),
                             doctest::Contains("no points"), floe::invalid_argument);
    }
}
