// SPDX-License-Identifier: MIT
/// @file
/// The bonds' state (sim/bond_state.hpp): a bond keeps first < second whatever order it is
/// given in and starts from the law's history along its axis, one particle twice or two that
/// coincide are refused, a break record names the pair by stable id at the point of contact
/// c = (r_j x_i + r_i x_j) / (r_i + r_j), and the strain energy counts the intact bonds only.
#include "../support/bond_fields.hpp"

#include <floe/bond/parallel_bond.hpp>
#include <floe/core/disk2d.hpp>
#include <floe/core/error.hpp>
#include <floe/sim/bond_state.hpp>
#include <floe/store/particle_store.hpp>

#include <doctest/doctest.h>

#include <algorithm>
#include <utility>

namespace {

using dim = floe::disk2d<double>;
using state = floe::sim::bond_state<dim, floe::bond::parallel_bond>;

/// Particles of radius 1, 3 and 1 at x = 0, 4 and 4 + 4 (touching in a row), and one on top of
/// the first.
floe::particle_store<dim> row() {
    floe::particle_store<dim> p(dim{0.07});
    p.add_material({920.0, 1e9, 0.3});
    floe::particle_spec<dim> s;
    for (const auto& [x, r] : {std::pair{0.0, 1.0}, {4.0, 3.0}, {8.0, 1.0}, {0.0, 1.0}}) {
        s.position = {x, 0.0};
        s.radius = r;
        p.add(s);
    }
    return p;
}

const floe::bond::parallel_bond law{{.youngs_modulus = 1e9, .tensile_strength = 1e6}};

} // namespace

TEST_SUITE("sim") {

TEST_CASE("sim bond state: a bond is stored first < second with the law's initial history") {
    const auto p = row();
    state bonds;
    CHECK(bonds.add(p, law, 1, 0) == 0);
    CHECK(bonds.add(p, law, 1, 2) == 1);
    CHECK(bonds.store.first()[0] == 0);
    CHECK(bonds.store.second()[0] == 1);
    const double n[2] = {1.0, 0.0};
    const auto h = state::initial_history(law, n);
    const auto stored = bonds.store.history_of(0);
    CHECK(std::equal(h.begin(), h.end(), stored.begin()));
    CHECK_THROWS_WITH_AS(bonds.add(p, law, 2, 2), "a bond needs two different particles (id 2)", floe::invalid_argument);
    CHECK_THROWS_WITH_AS(bonds.add(p, law, 0, 3), "bonded particles must not coincide", floe::invalid_argument);
    CHECK(bonds.store.size() == 2);
}

TEST_CASE("sim bond state: a break is recorded at the point of contact") {
    const auto p = row();
    state bonds;
    bonds.add(p, law, 0, 1);
    const auto rec = bonds.record(p, 0, floe::bond::break_mode::tension, 2e6, 1e5, 42, 0.5);
    CHECK(rec.first == 0);
    CHECK(rec.second == 1);
    CHECK(rec.step == 42);
    CHECK(rec.time == 0.5);
    CHECK(rec.mode == floe::bond::break_mode::tension);
    CHECK(rec.sigma == 2e6);
    CHECK(rec.tau == 1e5);
    CHECK(rec.position[0] == 1.0); // (3 * 0 + 1 * 4) / 4: the first particle's surface
    CHECK(rec.position[1] == 0.0);
    CHECK(rec.position[2] == 0.0);
}

TEST_CASE("sim bond state: the strain energy counts the intact bonds") {
    const auto p = row();
    state bonds;
    bonds.add(p, law, 0, 1);
    bonds.add(p, law, 1, 2);
    CHECK(bonds.energy(law) == 0.0); // unloaded
    auto normal = floe_test::bond_history(bonds.store, floe_test::bond_field::normal);
    normal[0] = 1e3;
    normal[1] = 2e3;
    const double e0 = bonds.energy(law, 0), e1 = bonds.energy(law, 1);
    CHECK(e0 > 0.0);
    CHECK(e1 > e0);
    CHECK(bonds.energy(law) == e0 + e1);
    bonds.store.break_bond(1);
    CHECK(bonds.energy(law) == e0);
}

} // TEST_SUITE
