// SPDX-License-Identifier: MIT
// The distributed step (mpi/decomposition.hpp) gives the bits of one process: the paper's 2D
// bending beam at d = 10 mm, loaded fast so that it breaks, stepped whole on every rank and cut into one part
// per rank, has the same positions, velocities, spins, forces and torques of every particle and
// the same break log after every round of steps, on any rank count. Refusals (a scene out of stable-id order,
// more ranks than the scene can be cut into, a particle that outruns the margin) reach every rank.
#include "beam_state.hpp"

#include <doctest/doctest.h>

#include <cstddef>
#include <vector>

using floe_mpi_test::beam;
using floe_mpi_test::differing_bits;
using floe_mpi_test::distributed_state;
using floe_mpi_test::model;
using floe_mpi_test::serial_state;
using floe_mpi_test::sim_type;

TEST_CASE("mpi decomposition: the 2D bending beam to fracture has the bits of one process on every rank count") {
    const floe::mpi::communicator comm;
    // d = 10 mm, 559 particles; 3000 steps break 28 bonds and move no particle more than 12 mm
    sim_type whole = beam(0.01);
    floe::mpi::distributed_simulation<model> ds(comm, beam(0.01), 0.04);
    ds.set_migration(false); // the static cut: the margin covers the run
    const std::size_t n = whole.particles().size();
    INFO("rank " << comm.rank() << " of " << comm.size() << ": " << ds.owned().size() << " owned, " << ds.ghost_count()
                 << " ghosts of " << n);
    CHECK(comm.sum(ds.owned().size()) == n);
    if (comm.size() > 1) CHECK(ds.local().particles().size() < n); // a part, not the whole
    for (int round = 0; round < 6; ++round) {
        whole.step(500);
        ds.step(500);
        CHECK(differing_bits(distributed_state(ds), serial_state(whole)) == 0);
        const auto b = ds.breaks();
        REQUIRE(b.size() == whole.breaks().size());
        for (std::size_t k = 0; k < b.size(); ++k) {
            CHECK(b[k].step == whole.breaks()[k].step);
            CHECK(b[k].first == whole.breaks()[k].first);
            CHECK(b[k].second == whole.breaks()[k].second);
            CHECK(b[k].sigma == whole.breaks()[k].sigma);
        }
    }
    MESSAGE("rank " << comm.rank() << " of " << comm.size() << ": " << ds.owned().size() << " owned, " << ds.ghost_count() << " ghosts of " << n << "; bonds broken: " << whole.breaks().size());
    CHECK(whole.breaks().size() > 10);
}

TEST_CASE("mpi decomposition: refusals reach every rank") {
    const floe::mpi::communicator comm;
    sim_type sorted = beam(0.02);
    sorted.sort_particles();
    CHECK_THROWS_WITH_AS(floe::mpi::distributed_simulation<model>(comm, std::move(sorted), 0.1),
                         doctest::Contains("increasing stable id"), floe::invalid_argument);
    CHECK_THROWS_WITH_AS(floe::mpi::distributed_simulation<model>(comm, beam(0.02), -1.0),
                         doctest::Contains("margin"), floe::invalid_argument);
    if (comm.size() > 1) { // two particles cannot be cut into more than two parts
        sim_type pair{floe::disk2d<double>{0.07}, floe::contact::hertz{}, floe::bond::parallel_bond{}};
        pair.add_material({920.0, 1e9, 0.3});
        pair.add_particle({.position = {0.0, 0.0}, .radius = 0.01});
        if (comm.size() > 2) {
            pair.add_particle({.position = {0.02, 0.0}, .radius = 0.01});
            CHECK_THROWS_WITH_AS(floe::mpi::distributed_simulation<model>(comm, std::move(pair), 0.0),
                                 doctest::Contains("more than this scene of 2 particles can be cut into"),
                                 floe::invalid_argument);
        } else {
            CHECK_THROWS_WITH_AS(floe::mpi::distributed_simulation<model>(comm, std::move(pair), 0.0),
                                 doctest::Contains("more than this scene of 1 particles can be cut into"),
                                 floe::invalid_argument);
        }
    }
    // a margin the loading outruns: every rank stops with the same error, without cuts and with
    // them (the pin moves more than half of 1e-6 m in one step)
    floe::mpi::distributed_simulation<model> tight(comm, beam(0.02), 1e-6);
    tight.set_migration(false);
    CHECK_THROWS_WITH_AS(tight.step(3000), doctest::Contains("are not cut again"), floe::invalid_argument);
    floe::mpi::distributed_simulation<model> tiny(comm, beam(0.02), 1e-6);
    CHECK_THROWS_WITH_AS(tiny.step(3000), doctest::Contains("within one step"), floe::invalid_argument);
}
