// SPDX-License-Identifier: MIT
// bond_specimen in float and in double: the touching tolerance must stay above the round-off of
// float positions, or pairs far from the origin fall out of the lattice.
#include "../support/test_support.hpp"

#include <floe/floe.hpp>
#include <floe/scene/specimen.hpp>

#include <doctest/doctest.h>

#include <cmath>
#include <cstddef>
#include <vector>

namespace {

/// Bonds of `rows` hexagonal rows, even rows `n` long, odd rows n - 1: n - 1 (n - 2) along each
/// even (odd) row, and two per particle of the shorter row in each gap between rows.
std::size_t hex_bonds_2d(std::size_t rows, std::size_t n) {
    const std::size_t even = (rows + 1) / 2, odd = rows / 2;
    return even * (n - 1) + odd * (n - 2) + (rows - 1) * 2 * (n - 1);
}

/// Pairs of lattice sites exactly d apart (to lattice round-off), counted by brute force.
std::size_t touching_pairs(const std::vector<floe::scene::site>& s, double d) {
    std::size_t n = 0;
    for (std::size_t i = 0; i < s.size(); ++i)
        for (std::size_t j = i + 1; j < s.size(); ++j) {
            const double dx = s[i].x - s[j].x, dy = s[i].y - s[j].y, dz = s[i].z - s[j].z;
            if (std::abs(std::sqrt(dx * dx + dy * dy + dz * dz) - d) < 1e-9 * d) ++n;
        }
    return n;
}

using floe_test::specimen_of;

/// Builds and bonds the specimen with scalar S; returns the bond count and the specimen.
template <class S, int D>
std::pair<std::size_t, floe::scene::specimen> bonded(const floe::scene::specimen_spec& spec) {
    using dim = std::conditional_t<D == 2, floe::disk2d<S>, floe::sphere3d<S>>;
    using model = floe::model<dim, floe::contact::hertz, floe::bond::parallel_bond>;
    auto sim = [&] {
        if constexpr (D == 2) return floe::simulation<model>{dim{S(spec.thickness)}};
        else return floe::simulation<model>{dim{}};
    }();
    sim.add_material({});
    const auto sp = floe::scene::build_specimen(sim, spec);
    const std::size_t n = floe::scene::bond_specimen(sim, sp);
    CHECK(sim.bonds().size() == n);
    return {n, sp};
}

} // namespace

TEST_SUITE("scene") {
    TEST_CASE("bond_specimen: float and double bond the same lattice pairs") {
        using floe::scene::test_kind;
        for (auto kind : {test_kind::bending, test_kind::compression})
            for (double d : {0.01, 0.0025}) {
                CAPTURE(int(kind));
                CAPTURE(d);
                const auto spec = specimen_of(kind, d);
                const auto [nd, sp] = bonded<double, 2>(spec);
                const auto [nf, spf] = bonded<float, 2>(spec);
                CHECK(nf == nd);
                CHECK(nd == hex_bonds_2d(sp.rows, sp.per_row));
            }
        // the counts the geometry tests know: the 2D beam (8 rows of 70) 1514 at 10 mm and
        // (32 rows of 280) 26210 at 2.5 mm; the block at 10 mm, 29 rows of 10: 15 * 9 + 14 * 8 + 28 * 18
        CHECK(hex_bonds_2d(8, 70) == 4 * 69 + 4 * 68 + 7 * 2 * 69);
        CHECK(hex_bonds_2d(8, 70) == 1514);
        CHECK(hex_bonds_2d(32, 280) == 26210);
        CHECK(hex_bonds_2d(29, 10) == 751);
    }

    TEST_CASE("bond_specimen: float and double bond the same 3D close packing") {
        using floe::scene::test_kind;
        for (auto st : {floe::scene::stacking::hcp, floe::scene::stacking::fcc})
            for (auto kind : {test_kind::bending, test_kind::compression}) {
                CAPTURE(int(kind));
                CAPTURE(int(st));
                auto spec = specimen_of(kind, 0.01);
                spec.packing = st;
                const auto [nd, sp] = bonded<double, 3>(spec);
                const auto [nf, spf] = bonded<float, 3>(spec);
                CHECK(nf == nd);
                CHECK(sp.per_row == static_cast<std::size_t>(std::floor(spec.width / spec.d + 1e-9)));
                const auto sites = floe::scene::hex_sites(sp.rows, sp.per_row, sp.layers, spec.d, 0, 0, 0, st);
                CHECK(nd == touching_pairs(sites, spec.d));
            }
    }

    TEST_CASE("bond_specimen: the round-off tolerance is far below the lattice's next-nearest gap") {
        // a 0.7 m beam of 2.5 mm particles: float needs 3e-4, double stays below the 1e-6 default
        CHECK(floe::detail::roundoff_tolerance<float>(0.7, 0.0025) < 1e-3);
        CHECK(floe::detail::roundoff_tolerance<float>(0.7, 0.0025) > 1e-5);
        CHECK(floe::detail::roundoff_tolerance<double>(0.7, 0.0025) < 1e-9);
    }
}

namespace {
/// simulation::bond_touching over the whole beam (tools included), scalar S.
template <class S>
std::size_t touching_bonds(double d) {
    using model = floe::model<floe::disk2d<S>, floe::contact::hertz, floe::bond::parallel_bond>;
    floe::simulation<model> sim{floe::disk2d<S>{S(0.07)}};
    sim.add_material({});
    floe::scene::specimen_spec spec;
    spec.d = d;
    floe::scene::build_specimen(sim, spec);
    return floe::scene::bond_touching(sim);
}
} // namespace

TEST_CASE("specimen bonds: bond_touching finds the same pairs in float and double") {
    for (const double d : {0.01, 0.0025}) {
        const std::size_t dbl = touching_bonds<double>(d), flt = touching_bonds<float>(d);
        CAPTURE(d);
        CHECK(flt == dbl);
        // the specimen's lattice bonds plus the few tool contacts (each tool touches the beam)
        const std::size_t lattice = bonded<double, 2>(specimen_of(floe::scene::test_kind::bending, d)).first;
        CHECK(dbl > lattice);
        CHECK(dbl <= lattice + 10);
    }
}
