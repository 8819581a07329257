// SPDX-License-Identifier: MIT
// Models with fields (field/walls.hpp, field/water.hpp) over the ranks (mpi/decomposition.hpp):
// level ice in water pushed by a sloping structure until it breaks, a bonded block pressed
// between platens until it shatters, a granular column collapsing in a box of walls, and in 3D a
// sheet of level ice broken by an upward-breaking cone, each cut again as it moves, keep the bits
// of one process on every rank count: the state of every particle, the break log, the bond
// counts, and every wall's load (force, moment, contacts) and statistics on every rank. A
// checkpoint of the ice written on the ranks half-way resumes on every rank count, and in one
// process, with the bits of the run that was never interrupted.
#include "field_scenes.hpp"

#include <doctest/doctest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

using namespace floe_mpi_test;

namespace {

template <class Model>
using dsim = floe::mpi::distributed_simulation<Model>;

/// The particle count, the sum of the ids and of their squares over the owned particles of all
/// ranks (each particle owned by exactly one rank), and the bond counts, against one process.
template <class Model>
void check_conserved(const dsim<Model>& ds, const floe::simulation<Model>& whole) {
    const auto& p = ds.local().particles();
    std::uint64_t ids = 0, squares = 0, want_ids = 0, want_squares = 0;
    for (const std::uint32_t i : ds.owned()) {
        ids += p.ids()[i];
        squares += std::uint64_t(p.ids()[i]) * p.ids()[i];
    }
    for (const auto id : whole.particles().ids()) {
        want_ids += id;
        want_squares += std::uint64_t(id) * id;
    }
    CHECK(ds.comm().sum(ds.owned().size()) == whole.particles().size());
    CHECK(ds.comm().sum(ids) == want_ids);
    CHECK(ds.comm().sum(squares) == want_squares);
    CHECK(ds.bond_count() == whole.bonds().size());
    CHECK(ds.intact_bond_count() == whole.bonds().intact());
}

/// Every wall's load and statistics on this rank against one process's, bit for bit; the
/// differences of all ranks summed, so that rank 0 reports a difference on any.
template <class Model>
void check_walls(const dsim<Model>& ds, const floe::simulation<Model>& whole) {
    const std::size_t here = differing_wall_bits(ds.local().template field<walls>(), whole.template field<walls>());
    CHECK(here == 0);
    CHECK(ds.comm().sum(here) == 0);
}

/// All of the above after a round of steps.
template <class Model>
void check_round(const dsim<Model>& ds, const floe::simulation<Model>& whole) {
    CHECK(differing_bits(distributed_state(ds), serial_state(whole)) == 0);
    CHECK(differing_breaks(ds.breaks(), whole.breaks()) == 0);
    check_conserved(ds, whole);
    check_walls(ds, whole);
}

} // namespace

TEST_CASE("mpi fields: level ice in water, pushed by a sloping structure until it breaks, has the bits of one process") {
    const floe::mpi::communicator comm;
    // 238 disks, 588 bonds; the face at 2 m/s (5 um a step) meets the ice after some 1300 steps
    // and breaks it between steps 2000 and 3000; with a margin of 1 mm the parts are cut again
    // every hundred steps or so while the ice moves
    ice_sim whole = ice_sheet();
    dsim<ice_model> ds(comm, ice_sheet(), 0.001);
    std::size_t face_contacts = 0, back_contacts = 0;
    for (int round = 0; round < 6; ++round) {
        whole.step(500);
        ds.step(500);
        check_round(ds, whole);
        const auto& w = whole.field<walls>();
        face_contacts = std::max(face_contacts, w.load(0).contacts);
        back_contacts = std::max(back_contacts, w.load(1).contacts);
    }
    const auto& face = whole.field<walls>().statistics(0);
    MESSAGE("rank " << comm.rank() << " of " << comm.size() << ": " << ds.redistributions() << " cuts; up to "
                    << face_contacts << " contacts with the face, " << back_contacts << " with the back wall; peak face load "
                    << face.peak[0] << " N; " << whole.breaks().size() << " breaks");
    CHECK(ds.redistributions() >= 2);
    CHECK(face_contacts > 0);
    CHECK(back_contacts > 0);
    CHECK(face.peak[0] > 1e3); // the ice pushed the face
    CHECK(whole.breaks().size() > 10);
}

TEST_CASE("mpi fields: 3D level ice in water, broken by an upward-breaking cone, has the bits of one process") {
    const floe::mpi::communicator comm;
    // 266 spheres, 1081 bonds; the cone at 2 m/s (6.6 um a step) meets the nearest sphere after
    // some 670 steps and breaks bonds from step 780, meets the sheet again and breaks more, 123
    // bonds by step 6000, bearing on up to 3 spheres at once near the end; the sheet is wider
    // than long, so the first cut runs along it near the cone's axis and the cone's contacts lie
    // on both sides of it; with a margin of 5 mm the parts are cut again every few hundred steps
    ice3_sim whole = ice_cone();
    dsim<ice3_model> ds(comm, ice_cone(), 0.005);
    std::size_t cone_contacts = 0;
    std::array<double, 3> moment{}; // the largest |M| about each axis at the ends of the rounds
    for (int round = 0; round < 24; ++round) {
        whole.step(250);
        ds.step(250);
        check_round(ds, whole);
        const auto& load = whole.field<walls>().load(0);
        cone_contacts = std::max(cone_contacts, load.contacts);
        for (std::size_t k = 0; k < 3; ++k) moment[k] = std::max(moment[k], std::abs(load.moment[k]));
    }
    const auto& cone = whole.field<walls>().statistics(0);
    MESSAGE("rank " << comm.rank() << " of " << comm.size() << ": " << ds.redistributions() << " cuts; up to "
                    << cone_contacts << " contacts with the cone; peak cone load " << cone.peak[0] << " N along, "
                    << -cone.lowest[2] << " N down; |M| up to " << moment[0] << ", " << moment[1] << ", " << moment[2]
                    << " N m; " << whole.breaks().size() << " breaks of " << whole.bonds().size());
    CHECK(ds.redistributions() >= 2);
    CHECK(cone_contacts > 0);
    CHECK(cone.peak[0] > 1e3);    // the ice pushed the cone back
    CHECK(cone.lowest[2] < -1e3); // and down: the cone lifts the ice
    CHECK(moment[0] > 0.0);       // a moment about each horizontal axis
    CHECK(moment[1] > 0.0);
    CHECK(whole.breaks().size() > 10);
}

TEST_CASE("mpi fields: a bonded block pressed between platens until it shatters has the bits of one process") {
    const floe::mpi::communicator comm;
    // 273 disks, 753 bonds, some 20 touching each platen; the top platen at 2 m/s loads the
    // block to some 100 kN by step 1100, when it shatters, and presses the pieces on; the parts
    // are cut across the platens, so that each platen's contacts lie on several ranks
    press_sim whole = press();
    dsim<press_model> ds(comm, press(), 0.001);
    std::size_t contacts = 0;
    for (int round = 0; round < 12; ++round) {
        whole.step(200);
        ds.step(200);
        check_round(ds, whole);
        const auto& w = whole.field<walls>();
        contacts = std::max(contacts, std::min(w.load(0).contacts, w.load(1).contacts));
    }
    const auto& w = whole.field<walls>();
    MESSAGE("rank " << comm.rank() << " of " << comm.size() << ": " << ds.redistributions() << " cuts; up to " << contacts
                    << " contacts with each platen; peak top platen load " << w.statistics(1).peak[1] << " N; "
                    << whole.breaks().size() << " breaks of " << whole.bonds().size());
    CHECK(ds.redistributions() >= 2);
    CHECK(contacts >= 15);
    CHECK(w.statistics(1).peak[1] > 5e4);   // the block pushed the top platen up
    CHECK(w.statistics(0).lowest[1] < -5e4); // and the bottom one down
    CHECK(whole.breaks().size() > 500);
}

TEST_CASE("mpi fields: a granular column collapsing in a box of walls keeps the bits of one process, rebalanced on the way") {
    const floe::mpi::communicator comm;
    // 8 x 30 loose disks: the column settles, falls, runs along the floor and reaches the right
    // wall after some 3500 steps; with a margin of 4 mm the parts are cut again every few dozen
    // steps as it flows
    box_sim whole = dam_break();
    dsim<box_model> ds(comm, dam_break(), 0.004);
    ds.set_rebalance(1.02, 50);
    std::size_t floor = 0, right = 0, contacts = 0;
    for (int round = 0; round < 10; ++round) {
        whole.step(500);
        ds.step(500);
        check_round(ds, whole);
        const auto& w = whole.field<walls>();
        floor = std::max(floor, w.load(0).contacts);
        right = std::max(right, w.load(2).contacts);
        contacts = std::max(contacts, whole.contact_count());
    }
    MESSAGE("rank " << comm.rank() << " of " << comm.size() << ": " << ds.redistributions() << " cuts; up to " << floor
                    << " disks on the floor, " << right << " on the right wall, " << contacts << " contacts");
    CHECK(ds.redistributions() >= 2);
    CHECK(floor > 10);
    CHECK(whole.field<walls>().statistics(2).peak[0] > 0.0); // it flowed across the box
    CHECK(contacts > 100);
}

TEST_CASE("mpi fields checkpoint: the ice against the structure, written on the ranks half-way, resumes with the bits and the wall loads") {
    const floe::mpi::communicator world;
    const std::filesystem::path path = "mpi_fields_checkpoint_np" + std::to_string(world.size()) + ".bin";
    // the run that is never interrupted: the face touches the ice before the checkpoint and
    // breaks it after
    ice_sim whole = ice_sheet();
    whole.step(1500);
    REQUIRE(whole.field<walls>().load(0).contacts > 0);
    const std::size_t breaks_then = whole.breaks().size();
    ice_sim reference = whole;
    reference.step(1500);
    REQUIRE(reference.breaks().size() > breaks_then);
    const auto want = serial_state(reference);
    {
        dsim<ice_model> ds(world, ice_sheet(), 0.001);
        ds.step(1500);
        ds.save_checkpoint(path, {"written on " + std::to_string(world.size()) + " ranks"});
    }
    MPI_Barrier(world.handle());
    SUBCASE("resumed on every rank of the run") {
        dsim<ice_model> ds = floe::mpi::load_distributed(world, path, ice_sheet(), 0.001);
        CHECK(ds.local().step_count() == 1500);
        ds.step(1500);
        CHECK(differing_bits(distributed_state(ds), want) == 0);
        CHECK(differing_breaks(ds.breaks(), reference.breaks()) == 0);
        check_conserved(ds, reference);
        check_walls(ds, reference);
    }
    SUBCASE("resumed in one process") {
        ice_sim one = ice_sheet();
        floe::io::load_checkpoint(path, one);
        one.step(1500);
        CHECK(differing_bits(serial_state(one), want) == 0);
        CHECK(differing_breaks(one.breaks(), reference.breaks()) == 0);
        CHECK(one.bonds().intact() == reference.bonds().intact());
        CHECK(differing_wall_bits(one.field<walls>(), reference.field<walls>()) == 0);
    }
    MPI_Barrier(world.handle());
    if (world.rank() == 0) std::filesystem::remove(path);
}
