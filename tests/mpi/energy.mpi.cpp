// SPDX-License-Identifier: MIT
// The energy ledger over the ranks (mpi/decomposition.hpp, `energy`; sim/energy_ledger.hpp):
// each rank counts the terms its owned particles answer for, and the ranks' balances summed give
// the whole scene's of one process, term by term, up to the order of the sums (a relative
// 1e-10 of the energy through the ledger). The state stays the bits of one process. The scenes
// exercise every term: the bending beam with local damping breaks bonds (breakage, dashpots,
// slip, the pin's work) and is cut again every round, so each pair's memory of its last forces
// moves between the ranks; the ice floats in water (drag, buoyancy) and is pushed by a moving
// wall (the wall's work, its contacts' springs and dissipation); the block is pressed between
// platens. The whole scene gathered from the ranks carries the ledger on in one process, and a
// ledger that ran in one process carries on over the ranks.
#include "field_scenes.hpp"

#include <doctest/doctest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <string>

using namespace floe_mpi_test;

namespace {

using beam_model = floe::model<floe::disk2d<double>, floe::contact::hertz, floe::bond::parallel_bond,
                               floe::integrate::velocity_verlet, floe::track_energy>;
using beam_sim = floe::simulation<beam_model>;
using ice_ledger_model = floe::model<floe::disk2d<double>, floe::contact::hertz, floe::bond::parallel_bond,
                                     floe::integrate::velocity_verlet, floe::field::water, walls, floe::track_energy>;
using ice_ledger_sim = floe::simulation<ice_ledger_model>;
using press_ledger_model = floe::model<floe::disk2d<double>, floe::contact::hertz, floe::bond::parallel_bond,
                                       floe::integrate::velocity_verlet, walls, floe::track_energy>;
using press_ledger_sim = floe::simulation<press_ledger_model>;

template <class Model>
using dsim = floe::mpi::distributed_simulation<Model>;

/// The bending beam at d = 10 mm, the pin at 2 m/s, with local damping 0.05.
beam_sim ledger_beam() {
    auto sim = floe_test::fast_specimen(
        beam_sim{floe::disk2d<double>{0.07}, floe::contact::hertz{{.restitution = 0.3, .friction = 0.015}},
                 floe::bond::parallel_bond{{.youngs_modulus = 1e9, .tensile_strength = 1e6}}},
        floe::scene::test_kind::bending, 0.01);
    sim.set_local_damping(0.05);
    return sim;
}

struct named_term {
    const char* name;
    double floe::energy_balance::*term;
};
constexpr std::array<named_term, 12> terms{{{"kinetic", &floe::energy_balance::kinetic},
                                            {"bond_strain", &floe::energy_balance::bond_strain},
                                            {"contact_elastic", &floe::energy_balance::contact_elastic},
                                            {"gravity_potential", &floe::energy_balance::gravity_potential},
                                            {"work_in", &floe::energy_balance::work_in},
                                            {"damping", &floe::energy_balance::damping},
                                            {"friction", &floe::energy_balance::friction},
                                            {"breakage", &floe::energy_balance::breakage},
                                            {"local_damping", &floe::energy_balance::local_damping},
                                            {"field_stored", &floe::energy_balance::field_stored},
                                            {"field_dissipated", &floe::energy_balance::field_dissipated},
                                            {"start", &floe::energy_balance::start}}};

/// Terms of `a` that differ from `b`'s by more than 1e-10 of the energy through the ledger.
std::size_t differing_terms(const floe::energy_balance& a, const floe::energy_balance& b) {
    double scale = 0.0;
    for (const auto& t : terms) scale = std::max({scale, std::abs(b.*t.term), std::abs(a.*t.term)});
    std::size_t differ = 0;
    for (const auto& t : terms)
        if (!(std::abs(a.*t.term - b.*t.term) <= 1e-10 * scale)) {
            ++differ;
            MESSAGE(std::string(t.name) << ": " << a.*t.term << " against " << b.*t.term << " J");
        }
    return differ;
}

/// `rounds` rounds of `steps` steps in one process and over the ranks (cut again after each
/// round where `recut`): after each, the same state bits and the same ledger, on every rank.
/// Returns the last balance of one process.
template <class Model>
floe::energy_balance same_ledger(dsim<Model>& ds, floe::simulation<Model>& whole, int rounds, std::size_t steps,
                                 bool recut) {
    for (int round = 0; round < rounds; ++round) {
        INFO("round " << round << ", rank " << ds.comm().rank() << " of " << ds.comm().size());
        whole.step(steps);
        ds.step(steps);
        CHECK(differing_bits(distributed_state(ds), serial_state(whole)) == 0);
        const floe::energy_balance here = ds.energy();
        CHECK(differing_terms(here, whole.energy()) == 0);
        CHECK(ds.comm().sum(differing_terms(here, whole.energy())) == 0); // on every rank
        if (recut) ds.rebalance();
    }
    return whole.energy();
}

} // namespace

TEST_CASE("mpi energy: the bending beam to fracture, cut again every round, has the ledger of one process") {
    const floe::mpi::communicator comm;
    beam_sim whole = ledger_beam();
    dsim<beam_model> ds(comm, ledger_beam(), 0.005);
    const auto e = same_ledger(ds, whole, 6, 500, true);
    MESSAGE("rank " << comm.rank() << " of " << comm.size() << ": work in " << e.work_in << " J, breakage "
                    << e.breakage << " J, damping " << e.damping << " J, friction " << e.friction << " J, local damping "
                    << e.local_damping << " J; " << whole.breaks().size() << " breaks; residual "
                    << e.relative_residual());
    CHECK(whole.breaks().size() > 10); // every term is at work
    CHECK(e.work_in > 0.0);
    CHECK(e.breakage > 0.0);
    CHECK(e.damping > 0.0);
    CHECK(e.friction > 0.0);
    CHECK(e.local_damping > 0.0);
    CHECK(ds.redistributions() >= 6);
}

TEST_CASE("mpi energy: level ice in water against a moving wall has the ledger of one process") {
    const floe::mpi::communicator comm;
    ice_ledger_sim whole = ice_sheet<ice_ledger_sim>();
    dsim<ice_ledger_model> ds(comm, ice_sheet<ice_ledger_sim>(), 0.001);
    const auto e = same_ledger(ds, whole, 6, 500, false);
    MESSAGE("rank " << comm.rank() << " of " << comm.size() << ": " << ds.redistributions() << " cuts; work in "
                    << e.work_in << " J, field stored " << e.field_stored << " J, field dissipated "
                    << e.field_dissipated << " J, breakage " << e.breakage << " J");
    CHECK(ds.redistributions() >= 2);
    CHECK(e.work_in > 0.0);           // the face pushed
    CHECK(e.field_dissipated > 0.0);  // drag and the wall contacts
    CHECK(e.field_stored != 0.0);     // buoyancy
    CHECK(e.breakage > 0.0);
}

TEST_CASE("mpi energy: a block pressed between platens has the ledger of one process") {
    const floe::mpi::communicator comm;
    press_ledger_sim whole = press<press_ledger_sim>();
    dsim<press_ledger_model> ds(comm, press<press_ledger_sim>(), 0.001);
    const auto e = same_ledger(ds, whole, 6, 250, false);
    CHECK(e.work_in > 0.0);
    CHECK(e.field_dissipated > 0.0);
    CHECK(e.breakage > 0.0);
}

TEST_CASE("mpi energy: the ledger moves with the scene between one process and the ranks") {
    const floe::mpi::communicator comm;
    // one process runs the first part; the ranks carry its ledger on
    beam_sim whole = ledger_beam();
    whole.step(800);
    REQUIRE(whole.energy().work_in > 0.0);
    dsim<beam_model> ds(comm, whole, 0.005);
    CHECK(differing_terms(ds.energy(), whole.energy()) == 0);
    (void)same_ledger(ds, whole, 2, 400, true);
    // the scene gathered from the ranks carries the ranks' ledger on in one process
    beam_sim gathered = ds.gather_whole_everywhere();
    CHECK(differing_terms(gathered.energy(), whole.energy()) == 0);
    whole.step(400);
    gathered.step(400);
    CHECK(differing_bits(serial_state(gathered), serial_state(whole)) == 0);
    CHECK(differing_terms(gathered.energy(), whole.energy()) == 0);
    CHECK(whole.breaks().size() > 0);
}

TEST_CASE("mpi energy: counted rows of the wrong size are refused") {
    beam_sim sim = ledger_beam();
    CHECK_THROWS_AS(sim.set_counted_rows(std::vector<std::uint8_t>(3, 1)), floe::invalid_argument);
    CHECK_NOTHROW(sim.set_counted_rows({}));
}
