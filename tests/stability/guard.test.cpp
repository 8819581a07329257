// SPDX-License-Identifier: MIT
// The step's guard: a run above the stable time step (forced) stops with floe::simulation_error
// naming the step and a particle, before any NaN reaches the results; a non-finite state is
// caught at the next check; a stable run of the loaded beam never trips it; switched off, it
// lets the state go where it goes.
#include "../support/test_support.hpp"

#include <floe/floe.hpp>

#include <doctest/doctest.h>

#include <cmath>
#include <limits>
#include <string>

namespace {

using beam_model = floe::model<floe::disk2d<double>, floe::contact::hertz, floe::bond::parallel_bond>;

struct beam {
    floe::simulation<beam_model> sim{floe::disk2d<double>{0.07},
                                     floe::contact::hertz{{.restitution = 0.3, .friction = 0.015}},
                                     floe::bond::parallel_bond{{.youngs_modulus = 1e9, .tensile_strength = 1e6}}};
    explicit beam(double dt_fraction) {
        floe::scene::specimen_spec spec;
        spec.d = 0.02;
        spec.speed = 0.02;
        spec.material = sim.add_material({920.0, 1e9, 0.3});
        spec.tool_material = spec.material;
        const auto sp = floe::scene::build_specimen(sim, spec);
        floe::scene::bond_specimen(sim, sp);
        sim.set_time_step(dt_fraction * sim.critical_time_step(), floe::time_step_check::force);
    }
};

bool all_finite(const floe::simulation<beam_model>& sim) {
    for (int k = 0; k < 2; ++k)
        for (std::size_t i = 0; i < sim.particles().size(); ++i)
            if (!std::isfinite(sim.particles().x(k)[i]) || !std::isfinite(sim.particles().v(k)[i])) return false;
    return true;
}

} // namespace

TEST_SUITE("stability") {
    TEST_CASE("guard: a forced step at 10x the stable limit stops with the step and a particle") {
        beam b(10.0);
        REQUIRE(b.sim.guard() == 100);
        bool tripped = false;
        try {
            b.sim.step(100000);
        } catch (const floe::simulation_error& e) {
            tripped = true;
            const std::string what = e.what();
            MESSAGE(what);
            CHECK(e.step() % 100 == 0);
            CHECK(e.step() == b.sim.step_count());
            CHECK(e.step() < 100000);
            CHECK(what.find("step " + std::to_string(e.step())) != std::string::npos);
            CHECK(what.find("particle " + std::to_string(e.particle())) != std::string::npos);
            CHECK(what.find("time step") != std::string::npos);
            CHECK(b.sim.particles().index_of(e.particle()) < b.sim.particles().size());
        }
        CHECK(tripped);
    }

    TEST_CASE("guard: a non-finite velocity is caught at the next check") {
        beam b(0.5);
        b.sim.step(50);
        const std::size_t i = b.sim.particles().size() / 2;
        b.sim.particles().v(1)[i] = std::numeric_limits<double>::quiet_NaN();
        try {
            b.sim.step(100);
            FAIL("the guard did not trip");
        } catch (const floe::simulation_error& e) {
            // caught by the neighbour update of the next step or by the check after step 100
            CHECK(e.step() >= 50);
            CHECK(e.step() <= 100);
            CHECK(e.particle() == b.sim.particles().ids()[i]);
            CHECK(std::string(e.what()).find("non-finite") != std::string::npos);
        }
    }

    TEST_CASE("guard: a stable run of the loaded beam does not trip it") {
        beam b(0.9);
        CHECK_NOTHROW(b.sim.step(20000));
        CHECK(all_finite(b.sim));
    }

    TEST_CASE("guard: switched off nothing is checked") {
        beam b(10.0);
        b.sim.set_guard(0);
        CHECK_NOTHROW(b.sim.step(3000));
        CHECK_THROWS_AS(b.sim.check(), floe::simulation_error); // what the guard is there to catch
    }

    TEST_CASE("guard: a check every step trips at the first bad step") {
        beam every(10.0), sparse(10.0);
        every.sim.set_guard(1);
        std::uint64_t first = 0, later = 0;
        try {
            every.sim.step(100000);
        } catch (const floe::simulation_error& e) {
            first = e.step();
        }
        try {
            sparse.sim.step(100000);
        } catch (const floe::simulation_error& e) {
            later = e.step();
        }
        REQUIRE(first > 0);
        CHECK(later >= first);
        CHECK(later < first + 100);
    }
}
