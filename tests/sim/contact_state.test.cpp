// SPDX-License-Identifier: MIT
/// @file
/// The contacts' state (sim/contact_state.hpp): a pair's R* = r_i r_j / (r_i + r_j), m* and
/// the moduli of its two materials, the default skin of 0.2 mean radii, a history that moves
/// with its pair to the pair's new slot when the list is rebuilt (zero for a new pair), and the
/// slots of bonded pairs switched off, and on again when the bond breaks.
#include <floe/bond/parallel_bond.hpp>
#include <floe/contact/hooke.hpp>
#include <floe/core/disk2d.hpp>
#include <floe/core/material.hpp>
#include <floe/sim/bond_state.hpp>
#include <floe/sim/contact_state.hpp>
#include <floe/store/particle_store.hpp>

#include <doctest/doctest.h>

#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>

namespace {

using dim = floe::disk2d<double>;
using state = floe::sim::contact_state<dim, floe::contact::hooke>;

/// Particle 0 (radius 1 cm, material 0) at the origin, 1 (radius 3 cm, material 1) far away,
/// 2 (radius 1 cm, material 0) touching 0 from the right.
floe::particle_store<dim> scene() {
    floe::particle_store<dim> p(dim{0.07});
    p.add_material({920.0, 1e9, 0.3});
    p.add_material({7800.0, 2e11, 0.25});
    floe::particle_spec<dim> s;
    s.radius = 0.01;
    p.add(s);
    s.position = {1.0, 0.0};
    s.radius = 0.03;
    s.material = 1;
    p.add(s);
    s.position = {0.0199, 0.0};
    s.radius = 0.01;
    s.material = 0;
    p.add(s);
    return p;
}

} // namespace

TEST_SUITE("sim") {

TEST_CASE("sim contact state: a pair's radius mass and moduli") {
    const auto p = scene();
    state c;
    c.set_materials(p.materials());
    REQUIRE(c.moduli.size() == 4);
    const auto pr = c.props(p, 0, 1);
    CHECK(pr.r_eff == doctest::Approx(0.01 * 0.03 / 0.04).epsilon(1e-15));
    const double m0 = p.mass()[0], m1 = p.mass()[1];
    CHECK(pr.m_eff == doctest::Approx(m0 * m1 / (m0 + m1)).epsilon(1e-12));
    const auto mod = floe::combine(p.materials()[0], p.materials()[1]);
    CHECK(pr.e_eff == mod.e_eff);
    CHECK(pr.g_eff == mod.g_eff);
    CHECK(c.fits(2)); // no list yet: no pairs, no history
    CHECK_FALSE(c.fits(3));
}

TEST_CASE("sim contact state: the skin defaults to a fifth of the mean radius") {
    const auto p = scene();
    state c;
    c.set_materials(p.materials());
    CHECK(c.update(p)); // built
    CHECK(c.skin_set);
    CHECK(c.skin == doctest::Approx(0.2 * (0.05 / 3.0)).epsilon(1e-15));
    CHECK_FALSE(c.update(p)); // nothing moved
    state given;
    given.set_skin(0.5);
    CHECK(given.update(p));
    CHECK(given.skin == 0.5);
}

TEST_CASE("sim contact state: a history moves with its pair when the list is rebuilt") {
    auto p = scene();
    state c;
    c.set_materials(p.materials());
    c.update(p);
    REQUIRE(c.list.pair_count() == 1); // (0, 2)
    c.history[0][0] = 1e-4;
    c.history[1][0] = -2e-4;
    // particle 1 moves next to particle 0: the pair (0, 1) takes slot 0, (0, 2) slot 1
    p.x(0)[1] = -0.0399;
    c.list.invalidate();
    REQUIRE(c.update(p));
    REQUIRE(c.list.pair_count() == 2);
    CHECK(c.history_at(0) == std::array<double, 2>{0.0, 0.0});
    CHECK(c.history_at(1) == std::array<double, 2>{1e-4, -2e-4});
    CHECK(c.tangential(1)[1] == -2e-4);
    CHECK(c.fits(2));
    int touching = 0;
    c.for_each_touching(p, [&](std::size_t i, std::size_t j, std::uint32_t k, double delta, const auto&,
                               const dim::vector& n) {
        ++touching;
        CHECK(k == (j == 1 ? 0u : 1u));
        CHECK(i == 0);
        CHECK(delta == doctest::Approx(1e-4).epsilon(1e-9)); // both pressed by 0.1 mm
        CHECK(std::abs(n[0]) == doctest::Approx(1.0));
    });
    CHECK(touching == 2);
}

TEST_CASE("sim contact state: the slots of bonded pairs are off until the bond breaks") {
    const auto p = scene();
    const floe::bond::parallel_bond law{{.youngs_modulus = 1e9, .tensile_strength = 1e6}};
    floe::sim::bond_state<dim, floe::bond::parallel_bond> bonds;
    bonds.add(p, law, 0, 2);
    bonds.add(p, law, 0, 1); // not listed: no slot
    state c;
    c.set_materials(p.materials());
    c.update(p);
    c.map_bond_slots(bonds.store);
    CHECK(c.skip.empty()); // bonded pairs feel the contact law by default
    CHECK(bonds.store.slot()[0] == 0);
    CHECK(bonds.store.slot()[1] == bonds.store.npos);
    c.between_bonded = false;
    c.map_bond_slots(bonds.store);
    REQUIRE(c.skip.size() == 1);
    CHECK(c.skip[0] == 1);
    c.bond_broke(bonds.store.slot()[0], bonds.store.npos);
    CHECK(c.skip[0] == 0);
    c.bond_broke(bonds.store.slot()[1], bonds.store.npos); // not listed: nothing to switch
}

} // TEST_SUITE
