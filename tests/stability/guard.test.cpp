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
    explicit beam(double dt_fraction, double speed = 0.02,
                  floe::time_step_check check = floe::time_step_check::force) {
        floe::scene::specimen_spec spec;
        spec.d = 0.02;
        spec.speed = speed;
        spec.material = sim.add_material({920.0, 1e9, 0.3});
        spec.tool_material = spec.material;
        const auto sp = floe::scene::build_specimen(sim, spec);
        floe::scene::bond_specimen(sim, sp);
        sim.set_time_step(dt_fraction * sim.critical_time_step(), check);
    }
};

/// The pin speed that moves it `radii` of its radius (10 mm) per step of half the stable step.
double pin_speed(double radii) {
    beam probe(0.5, 0.02);
    return radii * 0.01 / probe.sim.time_step();
}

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

    TEST_CASE("guard: a drive too fast for the step is refused by set_time_step with the speed it allows") {
        const double fast = pin_speed(0.6); // the guard stops a run at half a radius per step
        try {
            beam b(0.5, fast, floe::time_step_check::enforce);
            FAIL("a pin moving 0.6 of its radius per step was accepted");
        } catch (const floe::invalid_argument& e) {
            const std::string what = e.what();
            MESSAGE(what);
            CHECK(what.find("driven particle") != std::string::npos);
            CHECK(what.find("0.6 of its radius") != std::string::npos);
            CHECK(what.find("at most") != std::string::npos);
        }
        CHECK_NOTHROW(beam(0.5, pin_speed(0.4), floe::time_step_check::enforce));
    }

    TEST_CASE("guard: forced past the check a too fast drive trips the guard naming the drive and not the step") {
        beam b(0.5, pin_speed(0.6));
        b.sim.set_guard(1); // the first step: before the beam particles the pin hits can fly off
        try {
            b.sim.step(1000);
            FAIL("the guard did not trip");
        } catch (const floe::simulation_error& e) {
            const std::string what = e.what();
            MESSAGE(what);
            CHECK(what.find("driven at") != std::string::npos);
            CHECK(what.find("stable limit") == std::string::npos);
        }
    }

    TEST_CASE("guard: forced above the stable limit the message says the step was not checked") {
        beam b(10.0);
        try {
            b.sim.step(100000);
            FAIL("the guard did not trip");
        } catch (const floe::simulation_error& e) {
            CHECK(std::string(e.what()).find("without the stability check") != std::string::npos);
        }
    }
}
