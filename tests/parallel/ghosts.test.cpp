// SPDX-License-Identifier: MIT
/// @file
/// Ghosts of a partition (parallel/ghosts.hpp): the ghost sets against a brute-force set (every
/// point of another part whose nearest point of the box is within the reach), on random points
/// and on a bonded lattice cut into strips as narrow as the reach; every bonded or touching pair
/// across two parts finds its far particle among the ghosts, at corners too; the reach and the
/// check of a bond that outgrows it.
#include "../support/weighted_points.hpp"

#include <floe/parallel/ghosts.hpp>
#include <floe/scene/lattice.hpp>

#include <doctest/doctest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <random>
#include <span>
#include <vector>

namespace {

template <int D>
using points = floe_test::weighted_points<D>;


/// The ghosts of each part by brute force: the point of the box nearest to x (each coordinate
/// clamped into [lo, hi]) within the reach.
template <int D>
std::vector<std::vector<std::uint32_t>> brute_ghosts(const points<D>& p, const floe::parallel::partition<D>& part,
                                                     double reach) {
    std::vector<std::vector<std::uint32_t>> out(part.boxes.size());
    for (std::size_t q = 0; q < part.boxes.size(); ++q)
        for (std::size_t k = 0; k < p.size(); ++k) {
            if (part.part[k] == int(q)) continue;
            double d2 = 0.0;
            for (std::size_t c = 0; c < std::size_t(D); ++c) {
                const double near = std::clamp(p.x[c][k], part.boxes[q].lo[c], part.boxes[q].hi[c]);
                d2 += (p.x[c][k] - near) * (p.x[c][k] - near);
            }
            if (std::sqrt(d2) <= reach) out[q].push_back(std::uint32_t(k));
        }
    return out;
}

template <int D>
bool has(const std::vector<std::uint32_t>& set, std::size_t k) {
    return std::binary_search(set.begin(), set.end(), std::uint32_t(k));
}

/// Every pair closer than `range` across two parts: each end is a ghost of the other's part.
template <int D>
void check_pairs_covered(const points<D>& p, const floe::parallel::partition<D>& part,
                         const std::vector<std::vector<std::uint32_t>>& ghosts, double range) {
    std::size_t across = 0;
    for (std::size_t a = 0; a < p.size(); ++a)
        for (std::size_t b = a + 1; b < p.size(); ++b) {
            if (part.part[a] == part.part[b] || p.dist(a, b) > range) continue;
            ++across;
            CHECK(has<D>(ghosts[std::size_t(part.part[a])], b));
            CHECK(has<D>(ghosts[std::size_t(part.part[b])], a));
        }
    CHECK(across > 0);
}

} // namespace

TEST_SUITE("parallel") {
    TEST_CASE("ghosts: random points in 2D and 3D in 2 to 7 parts have the brute-force ghost sets") {
        std::mt19937 rng(5);
        std::uniform_real_distribution<double> u(0.0, 1.0);
        points<2> p2;
        points<3> p3;
        for (int k = 0; k < 800; ++k) {
            for (std::size_t c = 0; c < 2; ++c) p2.x[c].push_back(u(rng));
            for (std::size_t c = 0; c < 3; ++c) p3.x[c].push_back(u(rng));
            p2.w.push_back(1);
            p3.w.push_back(1);
        }
        for (int parts = 2; parts <= 7; ++parts)
            for (const double reach : {0.0, 0.06, 0.15}) {
                INFO("parts " << parts << ", reach " << reach);
                const auto a = floe::parallel::rcb_partition<2>(p2.coords(), p2.w, parts);
                const auto b = floe::parallel::rcb_partition<3>(p3.coords(), p3.w, parts);
                const auto ga = floe::parallel::ghost_sets<2>(p2.coords(), a, reach);
                const auto gb = floe::parallel::ghost_sets<3>(p3.coords(), b, reach);
                CHECK(ga == brute_ghosts(p2, a, reach));
                CHECK(gb == brute_ghosts(p3, b, reach));
                if (reach > 0.0) {
                    check_pairs_covered(p2, a, ga, reach);
                    check_pairs_covered(p3, b, gb, reach);
                }
            }
    }

    TEST_CASE("ghosts: the parts near a part's points hold every part that keeps one of them, and are fewer than all") {
        std::mt19937 rng(11);
        std::uniform_real_distribution<double> u(0.0, 1.0);
        points<2> p;
        for (int k = 0; k < 2000; ++k) {
            for (std::size_t c = 0; c < 2; ++c) p.x[c].push_back(u(rng));
            p.w.push_back(1);
        }
        const double reach = 0.05;
        const auto part = floe::parallel::rcb_partition<2>(p.coords(), p.w, 16);
        const auto ghosts = floe::parallel::ghost_sets<2>(p.coords(), part, reach);
        std::size_t fewer = 0;
        for (int q = 0; q < 16; ++q) {
            points<2> mine; // the points of part q
            for (std::size_t k = 0; k < p.size(); ++k)
                if (part.part[k] == q)
                    for (std::size_t c = 0; c < 2; ++c) mine.x[c].push_back(p.x[c][k]);
            const auto near = floe::parallel::parts_near<2>(part.boxes, mine.coords(), reach);
            CHECK(std::find(near.begin(), near.end(), q) != near.end());
            for (int r = 0; r < 16; ++r) { // a part that keeps a point of q as a ghost is near q's points
                bool keeps = false;
                for (const std::uint32_t k : ghosts[std::size_t(r)]) keeps = keeps || part.part[k] == q;
                if (keeps) CHECK(std::find(near.begin(), near.end(), r) != near.end());
            }
            fewer += near.size() < 16;
        }
        CHECK(fewer == 16); // on a 4 x 4 grid of boxes no part is near all the others
        points<2> none;
        CHECK(floe::parallel::parts_near<2>(part.boxes, none.coords(), reach).empty());
    }

    TEST_CASE("ghosts: a bonded lattice in strips as narrow as the reach and at its corners") {
        const double d = 1.0;
        // 2D: a beam of two rows, 48 and 47 sites, in 48 strips about d wide, narrower than the
        // reach, 1.2 d (2 r + a skin of 0.2 d)
        const double reach = floe::parallel::ghost_reach(0.5 * d, 0.2 * d, 1.0001 * d);
        CHECK(reach == doctest::Approx(1.2 * d));
        const auto sites = floe::scene::hex_sites(2, 48, 1, d);
        points<2> p;
        for (const auto& s : sites) {
            p.x[0].push_back(s.x);
            p.x[1].push_back(s.y);
            p.w.push_back(1);
        }
        const auto strips = floe::parallel::rcb_partition<2>(p.coords(), p.w, 48);
        const auto g = floe::parallel::ghost_sets<2>(p.coords(), strips, reach);
        CHECK(g == brute_ghosts(p, strips, reach));
        check_pairs_covered(p, strips, g, 1.0001 * d); // the bonds (nearest neighbours)
        check_pairs_covered(p, strips, g, reach);      // the listed contacts
        // strips across the whole beam, some narrower than the reach: their ghosts come from two
        // strips away
        const auto domain = floe::parallel::bounding_box<2>(p.coords());
        std::size_t narrow = 0, far = 0;
        for (std::size_t q = 0; q < strips.boxes.size(); ++q) {
            CHECK(strips.boxes[q].lo[1] == domain.lo[1]);
            CHECK(strips.boxes[q].hi[1] == domain.hi[1]);
            narrow += strips.boxes[q].hi[0] - strips.boxes[q].lo[0] < reach;
            for (const std::uint32_t k : g[q]) far += std::abs(strips.part[k] - int(q)) >= 2;
        }
        CHECK(narrow > 10);
        CHECK(far > 10);

        // 3D: an fcc block in 8 parts meeting at a corner; a site at the corner is a ghost of the
        // other 7
        const auto block = floe::scene::hex_sites(8, 8, 8, d);
        points<3> b;
        for (const auto& s : block) {
            b.x[0].push_back(s.x);
            b.x[1].push_back(s.y);
            b.x[2].push_back(s.z);
            b.w.push_back(1);
        }
        const auto octants = floe::parallel::rcb_partition<3>(b.coords(), b.w, 8);
        const auto gb = floe::parallel::ghost_sets<3>(b.coords(), octants, reach);
        CHECK(gb == brute_ghosts(b, octants, reach));
        check_pairs_covered(b, octants, gb, 1.0001 * d);
        std::size_t most = 0;
        for (std::size_t k = 0; k < b.size(); ++k) {
            std::size_t in = 0;
            for (const auto& set : gb) in += has<3>(set, k);
            most = std::max(most, in);
        }
        CHECK(most == 7);
    }

    TEST_CASE("ghosts: a bond longer than the reach is refused by name and so are bad reaches") {
        points<2> p;
        for (double x : {0.0, 1.0, 3.5}) {
            p.x[0].push_back(x);
            p.x[1].push_back(0.0);
            p.w.push_back(1);
        }
        const std::vector<std::uint32_t> a = {0, 1}, c = {1, 2};
        const std::vector<std::uint8_t> alive = {1, 1}, first_only = {1, 0};
        CHECK_NOTHROW(floe::parallel::check_bond_reach<2>(p.coords(), a, c, first_only, 1.2));
        CHECK_THROWS_WITH_AS(floe::parallel::check_bond_reach<2>(p.coords(), a, c, alive, 1.2),
                             doctest::Contains("bond 1 is 2.5 m long, longer than the ghost reach 1.2 m"),
                             floe::invalid_argument);
        CHECK_THROWS_AS((void)floe::parallel::ghost_reach(-1.0, 0.1, 0.0), floe::invalid_argument);
        const auto part = floe::parallel::rcb_partition<2>(p.coords(), p.w, 2);
        CHECK_THROWS_AS((void)floe::parallel::ghost_sets<2>(p.coords(), part, std::nan("")), floe::invalid_argument);
    }
}
