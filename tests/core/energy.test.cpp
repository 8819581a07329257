// SPDX-License-Identifier: MIT
/// @file
/// The energy ledger's arithmetic (core/energy.hpp) on hand-made numbers: what is stored, what
/// was dissipated, the residual of start + work_in = stored + dissipated and its relative size
/// against each of the three scales it may take, so that a term left out of a sum, a sign, or
/// the wrong scale shows. The numbers are exact in binary, so every comparison is exact.
#include <floe/core/energy.hpp>

#include <doctest/doctest.h>

namespace {

/// A ledger with every term set, none of them equal, so each sum shows which terms it took.
floe::energy_balance ledger() {
    floe::energy_balance e;
    e.kinetic = 3.0;
    e.bond_strain = 4.0;
    e.contact_elastic = 0.5;
    e.gravity_potential = -1.0;
    e.work_in = 10.0;
    e.damping = 1.5;
    e.friction = 0.25;
    e.breakage = 2.0;
    e.local_damping = 0.125;
    e.start = 2.0;
    return e;
}

} // namespace

TEST_SUITE("core") {

TEST_CASE("energy_balance: stored and dissipated are the sums of their terms") {
    const auto e = ledger();
    CHECK(e.stored() == 6.5);       // 3 + 4 + 0.5 - 1
    CHECK(e.dissipated() == 3.875); // 1.5 + 0.25 + 2 + 0.125
    CHECK(floe::energy_balance{}.stored() == 0.0);
    CHECK(floe::energy_balance{}.dissipated() == 0.0);
}

TEST_CASE("energy_balance: the residual is start plus work less stored less dissipated") {
    auto e = ledger();
    CHECK(e.residual() == 1.625); // 2 + 10 - 6.5 - 3.875
    // over the largest of work 10, start 2 and stored + dissipated 10.375
    CHECK(e.relative_residual() == 1.625 / 10.375);
    // a ledger that closes
    e.breakage += 1.625;
    CHECK(e.residual() == 0.0);
    CHECK(e.relative_residual() == 0.0);
    // more out than went in: the residual is negative, its relative size is not
    e.breakage += 2.0;
    CHECK(e.residual() == -2.0);
    CHECK(e.relative_residual() > 0.0);
}

TEST_CASE("energy_balance: the relative residual takes the largest of work and start and stored plus dissipated") {
    floe::energy_balance e;
    // the starting energy dominates (a ringing beam nothing drives)
    e.start = 8.0;
    e.kinetic = 6.0;
    CHECK(e.residual() == 2.0);
    CHECK(e.relative_residual() == 0.25);
    // the work dominates (a driven test)
    e.work_in = 32.0;
    e.damping = 30.0;
    CHECK(e.residual() == 4.0);
    CHECK(e.relative_residual() == 4.0 / 36.0); // stored + dissipated = 36 > 32
    // a negative stored energy counts by its size: gravity below the origin
    floe::energy_balance g;
    g.gravity_potential = -16.0;
    g.start = -15.0;
    CHECK(g.residual() == 1.0);
    CHECK(g.relative_residual() == 1.0 / 16.0);
    // nothing moved: zero, not 0 / 0
    CHECK(floe::energy_balance{}.relative_residual() == 0.0);
}

} // TEST_SUITE
