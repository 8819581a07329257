// SPDX-License-Identifier: MIT
// Particles that move between ranks (mpi/decomposition.hpp, `redistribute`): with the parts cut
// again as the particles move, on request and on an imbalance, the bending beam to fracture and
// a granular cloud that flows apart keep the bits of one process on every rank count, and every
// cut conserves the particles, their ids and the bonds, intact and broken. A checkpoint written
// on two ranks resumes on every rank count, and in one process, with the bits of a run that was
// never interrupted.
#include "beam_state.hpp"

#include <doctest/doctest.h>

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

using namespace floe_mpi_test;

namespace {

/// The particle count, the sum of the ids and of their squares over the owned particles of all
/// ranks, and each particle owned by exactly one rank.
struct census {
    std::uint64_t count, ids, squares;
};
census owned_census(const distributed& ds) {
    const auto& p = ds.local().particles();
    std::uint64_t ids = 0, squares = 0;
    for (const std::uint32_t i : ds.owned()) {
        ids += p.ids()[i];
        squares += std::uint64_t(p.ids()[i]) * p.ids()[i];
    }
    return {ds.comm().sum(ds.owned().size()), ds.comm().sum(ids), ds.comm().sum(squares)};
}
census serial_census(const sim_type& s) {
    std::uint64_t ids = 0, squares = 0;
    for (const auto id : s.particles().ids()) {
        ids += id;
        squares += std::uint64_t(id) * id;
    }
    return {s.particles().size(), ids, squares};
}

void check_conserved(const distributed& ds, const sim_type& whole) {
    const census a = owned_census(ds), b = serial_census(whole);
    CHECK(a.count == b.count);
    CHECK(a.ids == b.ids);
    CHECK(a.squares == b.squares);
    CHECK(ds.bond_count() == whole.bonds().size());
    CHECK(ds.intact_bond_count() == whole.bonds().intact());
}

} // namespace

TEST_CASE("mpi migration: the bending beam cut again as it moves has the bits of one process") {
    const floe::mpi::communicator comm;
    // d = 10 mm, 559 particles, 3000 steps, 28 breaks; the pin moves about 3 um a step, so a
    // margin of 2 mm is cut again every few hundred steps
    sim_type whole = beam(0.01);
    distributed ds(comm, beam(0.01), 0.002);
    for (int round = 0; round < 6; ++round) {
        whole.step(500);
        ds.step(500);
        if (round == 2) ds.rebalance(); // on request too
        CHECK(differing_bits(distributed_state(ds), serial_state(whole)) == 0);
        CHECK(differing_breaks(ds.breaks(), whole.breaks()) == 0);
        check_conserved(ds, whole);
    }
    MESSAGE("rank " << comm.rank() << " of " << comm.size() << ": " << ds.redistributions() << " cuts, "
                    << ds.redistribute_bytes() << " bytes sent in them; " << whole.breaks().size() << " breaks");
    CHECK(ds.redistributions() >= 5);
    CHECK(whole.breaks().size() > 10);
}

TEST_CASE("mpi migration: a granular cloud that packs and flows keeps the bits of one process, rebalanced on the way") {
    const floe::mpi::communicator comm;
    // 24 x 24 soft disks converging at up to 1 m/s: in the first 300 steps they pack by 2 cm, with
    // a thousand frictional contacts, and spring apart; the boxes are cut again every few steps
    sim_type whole = cloud(24);
    distributed ds(comm, cloud(24), 0.004);
    ds.set_rebalance(1.02, 50);
    std::size_t contacts = 0;
    for (int round = 0; round < 10; ++round) {
        whole.step(100);
        ds.step(100);
        CHECK(differing_bits(distributed_state(ds), serial_state(whole)) == 0);
        check_conserved(ds, whole);
        contacts = std::max(contacts, whole.contact_count());
    }
    MESSAGE("rank " << comm.rank() << " of " << comm.size() << ": " << ds.redistributions() << " cuts; up to "
                    << contacts << " contacts");
    CHECK(ds.redistributions() >= 3);
    CHECK(contacts > 500); // it packed: the springs moved with the particles
}

TEST_CASE("mpi shared bonds: every rank's copy of a bond across two parts is the same to the bit, and a tampered one is found") {
    const floe::mpi::communicator comm;
    distributed ds(comm, beam(0.01), 0.002);
    ds.set_bond_check(100);
    CHECK_NOTHROW(ds.step(1500)); // compared 15 times, across the cuts of the run
    // each rank changes one bond whose first particle it does not own (kept by its owner too)
    auto& bs = ds.local().bonds();
    bool tampered = false;
    for (std::size_t b = 0; b < bs.size() && !tampered; ++b)
        if (!ds.is_owned(bs.first()[b]) && bs.alive()[b] != 0) {
            bs.history(0)[b] = std::nextafter(bs.history(0)[b], 1.0);
            tampered = true;
        }
    CHECK(tampered == (comm.size() > 1));
    if (comm.any(tampered))
        CHECK_THROWS_WITH_AS(ds.check_shared_bonds(), doctest::Contains("copies of bond"), floe::mpi::error);
    else
        CHECK_NOTHROW(ds.check_shared_bonds());
}

TEST_CASE("mpi checkpoint: written on two ranks, resumed on every rank count and in one process") {
    const floe::mpi::communicator world;
    const std::filesystem::path path = "mpi_checkpoint_np" + std::to_string(world.size()) + ".bin";
    // the run that is never interrupted
    sim_type whole = beam(0.01);
    whole.step(1500);
    sim_type reference = whole;
    reference.step(1500);
    const auto want = serial_state(reference);
    // written by the first two ranks (one where there is only one), half-way
    {
        MPI_Comm two = MPI_COMM_NULL;
        REQUIRE(MPI_Comm_split(world.handle(), world.rank() < 2 ? 0 : MPI_UNDEFINED, world.rank(), &two) == MPI_SUCCESS);
        if (two != MPI_COMM_NULL) {
            const floe::mpi::communicator writers(two);
            distributed ds(writers, beam(0.01), 0.002);
            ds.step(1500);
            ds.save_checkpoint(path, {"written on " + std::to_string(writers.size()) + " ranks"});
            MPI_Comm_free(&two);
        }
        MPI_Barrier(world.handle());
    }
    SUBCASE("resumed on every rank of the run") {
        distributed ds = floe::mpi::load_distributed(world, path, beam(0.01), 0.002);
        CHECK(ds.local().step_count() == 1500);
        ds.step(1500);
        CHECK(differing_bits(distributed_state(ds), want) == 0);
        CHECK(differing_breaks(ds.breaks(), reference.breaks()) == 0);
        check_conserved(ds, reference);
    }
    SUBCASE("resumed in one process") {
        sim_type one = beam(0.01);
        floe::io::load_checkpoint(path, one);
        one.step(1500);
        CHECK(differing_bits(serial_state(one), want) == 0);
        CHECK(differing_breaks(one.breaks(), reference.breaks()) == 0);
        CHECK(one.bonds().intact() == reference.bonds().intact());
    }
    MPI_Barrier(world.handle());
    if (world.rank() == 0) std::filesystem::remove(path);
}

TEST_CASE("mpi checkpoint: a file that cannot be read or written stops every rank with the reason") {
    const floe::mpi::communicator comm;
    CHECK_THROWS_WITH_AS((void)floe::mpi::load_distributed(comm, "no_such_checkpoint.bin", beam(0.02), 0.002),
                         doctest::Contains("cannot read"), floe::io::checkpoint_error);
    distributed ds(comm, beam(0.02), 0.002);
    CHECK_THROWS_WITH_AS(ds.save_checkpoint("no_such_directory/checkpoint.bin", {}), doctest::Contains("cannot write"),
                         floe::io::checkpoint_error);
}

namespace {

using model3 = floe::model<floe::sphere3d<double>, floe::contact::hertz, floe::bond::parallel_bond>;
using sim3 = floe::simulation<model3>;

/// The paper's compression block in 3D at d = 20 mm between plates of particles, the top plate
/// at 2 m/s.
sim3 block3() {
    return floe_test::fast_specimen(
        sim3{floe::sphere3d<double>{}, floe::contact::hertz{{.restitution = 0.3, .friction = 0.015}},
             floe::bond::parallel_bond{{.youngs_modulus = 1e9, .tensile_strength = 1e6}}},
        floe::scene::test_kind::compression, 0.02);
}

} // namespace

TEST_CASE("mpi migration: the 3D compression block, cut again as it is pressed, has the bits of one process") {
    const floe::mpi::communicator comm;
    sim3 whole = block3();
    floe::mpi::distributed_simulation<model3> ds(comm, block3(), 0.001);
    const std::size_t n = whole.particles().size();
    for (int round = 0; round < 4; ++round) {
        whole.step(400);
        ds.step(400);
        CHECK(differing_bits(distributed_state(ds), serial_state(whole)) == 0);
        CHECK(differing_breaks(ds.breaks(), whole.breaks()) == 0);
        CHECK(ds.comm().sum(ds.owned().size()) == n);
        CHECK(ds.bond_count() == whole.bonds().size());
        CHECK(ds.intact_bond_count() == whole.bonds().intact());
    }
    MESSAGE("rank " << comm.rank() << " of " << comm.size() << ": " << n << " spheres, " << whole.bonds().size()
                    << " bonds, " << whole.breaks().size() << " broken; " << ds.redistributions() << " cuts");
    CHECK(ds.redistributions() >= 2);
}
