// SPDX-License-Identifier: MIT
// The distributed step (mpi/decomposition.hpp) gives the bits of one process: the paper's 2D
// bending beam at d = 10 mm, loaded fast so that it breaks, stepped whole on every rank and cut into one part
// per rank, has the same positions, velocities, spins, forces and torques of every particle and
// the same break log after every round of steps, on any rank count. Refusals (a stepped scene,
// more ranks than the scene can be cut into, a particle that outruns the margin) reach every rank.
#include <floe/floe.hpp>
#include <floe/mpi/decomposition.hpp>

#include <doctest/doctest.h>

#include <cstddef>
#include <cstring>
#include <vector>

namespace {

using model = floe::model<floe::disk2d<double>, floe::contact::hertz, floe::bond::parallel_bond>;
using sim_type = floe::simulation<model>;

sim_type beam(double d) {
    sim_type sim{floe::disk2d<double>{0.07}, floe::contact::hertz{{.restitution = 0.3, .friction = 0.015}},
                 floe::bond::parallel_bond{{.youngs_modulus = 1e9, .tensile_strength = 1e6}}};
    floe::scene::specimen_spec spec;
    spec.d = d;
    spec.speed = 2.0; // fast, so bonds break within a short run
    spec.material = sim.add_material({920.0, 1e9, 0.3});
    spec.tool_material = spec.material;
    const auto sp = floe::scene::build_specimen(sim, spec);
    floe::scene::bond_specimen(sim, sp);
    sim.set_time_step(0.5 * sim.critical_time_step());
    return sim;
}

/// Position, velocity, force, spin and torque of every particle, by stable id.
constexpr int state_width = 8;
std::vector<double> serial_state(const sim_type& s) {
    const auto& p = s.particles();
    std::vector<double> out(p.size() * state_width);
    for (std::size_t i = 0; i < p.size(); ++i) {
        double* o = out.data() + std::size_t(p.ids()[i]) * state_width;
        for (int c = 0; c < 2; ++c) {
            o[c] = p.x(c)[i];
            o[2 + c] = p.v(c)[i];
            o[4 + c] = p.f(c)[i];
        }
        o[6] = p.omega(0)[i];
        o[7] = p.torque(0)[i];
    }
    return out;
}
std::vector<double> distributed_state(const floe::mpi::distributed_simulation<model>& ds) {
    const auto& p = ds.local().particles();
    return ds.gather_by_id<state_width>([&](std::size_t i, auto& o) {
        for (int c = 0; c < 2; ++c) {
            o[std::size_t(c)] = p.x(c)[i];
            o[std::size_t(2 + c)] = p.v(c)[i];
            o[std::size_t(4 + c)] = p.f(c)[i];
        }
        o[6] = p.omega(0)[i];
        o[7] = p.torque(0)[i];
    });
}

std::size_t differing_bits(const std::vector<double>& a, const std::vector<double>& b) {
    if (a.size() != b.size()) return a.size() + b.size();
    std::size_t n = 0;
    for (std::size_t k = 0; k < a.size(); ++k) n += std::memcmp(&a[k], &b[k], sizeof(double)) != 0;
    return n;
}

} // namespace

TEST_CASE("mpi decomposition: the 2D bending beam to fracture has the bits of one process on every rank count") {
    const floe::mpi::communicator comm;
    // d = 10 mm, 559 particles; 3000 steps break 28 bonds and move no particle more than 12 mm
    sim_type whole = beam(0.01);
    floe::mpi::distributed_simulation<model> ds(comm, beam(0.01), 0.04);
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
    sim_type stepped = beam(0.02);
    stepped.step(1);
    CHECK_THROWS_WITH_AS(floe::mpi::distributed_simulation<model>(comm, std::move(stepped), 0.1),
                         doctest::Contains("before its first step"), floe::invalid_argument);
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
    // a margin the loading outruns: every rank stops with the same error
    floe::mpi::distributed_simulation<model> tight(comm, beam(0.02), 1e-6);
    CHECK_THROWS_WITH_AS(tight.step(3000), doctest::Contains("more than half its margin"), floe::invalid_argument);
}
