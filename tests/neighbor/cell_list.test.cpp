// SPDX-License-Identifier: MIT
/// @file
/// The uniform cell list: a valid CSR binning, and a neighbourhood that holds every particle
/// closer than the cell edge (checked against brute force).
#include "../support/point_sets.hpp"

#include <floe/neighbor/cell_list.hpp>

#include <doctest/doctest.h>

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <stdexcept>
#include <vector>

TYPE_TO_STRING_AS("double 2D", floe_test::space<double, 2>);
TYPE_TO_STRING_AS("double 3D", floe_test::space<double, 3>);
TYPE_TO_STRING_AS("float 3D", floe_test::space<float, 3>);

namespace {

/// CSR invariants, and for every particle: for_each_near visits each particle at most once and
/// every particle closer than `range` (which must not exceed the edge).
template <class S, int D>
void check_cells(const floe::neighbor::cell_list<S, D>& cl, const floe_test::point_set<S, D>& p, double range) {
    const std::size_t n = p.size();
    REQUIRE(cl.edge() >= S(range));
    const auto start = cl.cell_start();
    const auto parts = cl.cell_particles();
    const auto cell_of = cl.cell_of();
    REQUIRE(start.size() == cl.cell_count() + 1);
    CHECK(start.front() == 0);
    CHECK(start.back() == n);
    CHECK(std::is_sorted(start.begin(), start.end()));
    REQUIRE(parts.size() == n);
    std::vector<int> seen(n, 0);
    for (std::size_t c = 0; c < cl.cell_count(); ++c)
        for (std::uint32_t s = start[c]; s < start[c + 1]; ++s) {
            ++seen[parts[s]];
            CHECK(cell_of[parts[s]] == c);
        }
    CHECK(std::all_of(seen.begin(), seen.end(), [](int v) { return v == 1; }));

    std::size_t missed = 0, duplicates = 0;
    std::vector<int> visits(n);
    for (std::size_t i = 0; i < n; ++i) {
        std::fill(visits.begin(), visits.end(), 0);
        cl.for_each_near(i, [&](std::uint32_t j) { ++visits[j]; });
        for (std::size_t j = 0; j < n; ++j) {
            double d2 = 0;
            for (int k = 0; k < D; ++k) d2 += std::pow(double(p.x[k][j]) - double(p.x[k][i]), 2);
            if (visits[j] > 1) ++duplicates;
            if (d2 < range * range && visits[j] == 0) ++missed;
        }
    }
    CHECK(missed == 0);
    CHECK(duplicates == 0);
}

} // namespace

TEST_SUITE("neighbor") {

TEST_CASE_TEMPLATE("cell_list: binning is complete and the neighbourhood holds every near particle", T,
                   floe_test::space<double, 2>, floe_test::space<double, 3>, floe_test::space<float, 3>) {
    using S = typename T::scalar;
    constexpr int D = T::dim;
    const auto p = floe_test::random_set<S, D>(1200, D == 2 ? 0.2 : 0.12, 1e-3, 10.0, 13);
    floe::neighbor::cell_list<S, D> cl;
    const double edge = 0.021; // 2 r_max + skin
    cl.build(p.spans(), p.size(), S(edge));
    check_cells(cl, p, edge);
    // the grid is the bounding box cut into cells of the requested edge: many cells
    CHECK(cl.edge() == S(edge));
    CHECK(cl.cell_count() > (D == 2 ? 50u : 100u));
}

TEST_CASE_TEMPLATE("cell_list: a particle far away grows the cells but loses no neighbour", T,
                   floe_test::space<double, 2>, floe_test::space<double, 3>) {
    using S = typename T::scalar;
    constexpr int D = T::dim;
    auto p = floe_test::random_set<S, D>(800, D == 2 ? 0.2 : 0.05, 1e-3, 10.0, 17);
    std::array<double, D> far{};
    far.fill(-1000.0);
    p.add(far, 1e-3);
    floe::neighbor::cell_list<S, D> cl;
    cl.build(p.spans(), p.size(), S(0.021));
    CHECK(cl.cell_count() <= floe::neighbor::cell_list<S, D>::max_cells_per_particle * p.size() + 27);
    CHECK(cl.edge() > S(0.021));
    check_cells(cl, p, 0.021);
}

TEST_CASE("cell_list: empty and single and coincident particles") {
    floe::neighbor::cell_list<double, 2> cl;
    cl.build({}, 0, 0.01);
    CHECK(cl.cell_start().back() == 0);
    floe_test::point_set<double, 2> one;
    one.add({1.0, 2.0}, 0.01);
    one.add({1.0, 2.0}, 0.01);
    cl.build(one.spans(), one.size(), 0.01);
    CHECK(cl.cell_count() == 1);
    check_cells(cl, one, 0.01);
}

TEST_CASE("cell_list: a non-finite coordinate is reported") {
    auto p = floe_test::random_set<double, 3>(10, 1.0, 0.01, 2.0, 1);
    p.x[1][4] = std::numeric_limits<double>::infinity();
    floe::neighbor::cell_list<double, 3> cl;
    CHECK_THROWS_WITH_AS(cl.build(p.spans(), p.size(), 0.05), doctest::Contains("non-finite position"),
                         std::runtime_error);
    p.x[1][4] = std::numeric_limits<double>::quiet_NaN();
    CHECK_THROWS_AS(cl.build(p.spans(), p.size(), 0.05), std::runtime_error);
}
}
