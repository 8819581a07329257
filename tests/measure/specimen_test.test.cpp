// SPDX-License-Identifier: MIT
// How a specimen test ends (measure/specimen_test.hpp): the tool travel limit from an explicit
// value, from the geometric cap, and from the strength bound at the compliance measured; a run
// that reaches a limit before the specimen fails says which, and is not taken for a failure.
#include "../support/test_support.hpp"

#include <floe/floe.hpp>
#include <floe/measure/specimen_test.hpp>

#include <doctest/doctest.h>

#include <cmath>
#include <limits>

namespace {

using floe::measure::test_end;
using floe::scene::test_kind;

using model = floe::model<floe::disk2d<double>, floe::contact::hertz, floe::bond::parallel_bond>;

/// The paper's beam at d = 20 mm loaded at 0.02 m/s: fails in a few thousand steps.
struct beam {
    floe::simulation<model> sim{floe::disk2d<double>{0.07},
                                floe::contact::hertz{{.restitution = 0.3, .friction = 0.015}},
                                floe::bond::parallel_bond{{.youngs_modulus = 1e9, .tensile_strength = 1e6}}};
    floe::scene::specimen sp;
    beam() {
        auto spec = floe_test::specimen_of(test_kind::bending, 0.02);
        spec.speed = 0.02;
        spec.material = sim.add_material(floe_test::ice<double>());
        spec.tool_material = spec.material;
        sp = floe::scene::build_specimen(sim, spec);
        floe::scene::bond_specimen(sim, sp);
        sim.set_time_step(0.5 * sim.critical_time_step());
    }
};

floe::scene::specimen block_of(test_kind kind) {
    floe::scene::specimen s;
    s.spec.kind = kind;
    s.spec.span = 0.5;
    s.h = 0.07;
    s.b = 0.07;
    s.gauge = kind == test_kind::bending ? 0.5 : 0.25;
    return s;
}

} // namespace

TEST_SUITE("measure") {
    TEST_CASE("specimen test: the travel limit is the explicit one or the cap or the bound at the measured compliance") {
        const auto bend = block_of(test_kind::bending), comp = block_of(test_kind::compression);
        floe::measure::test_options opt;
        // no bound: the travel at which the test loses its meaning
        CHECK(floe::measure::travel_limit(bend, opt, 100.0, 1e-3) == bend.h);
        CHECK(floe::measure::travel_limit(comp, opt, 100.0, 1e-3) == doctest::Approx(0.2 * 0.25));
        // a bound: where the load would reach it at U(P_max) / P_max
        opt.strength_bound = 4e6;
        const double p_bound = 4e6 * 2.0 * 0.07 * 0.07 * 0.07 / (3.0 * 0.5); // sigma = 3 P l / (2 b h^2)
        CHECK(floe::measure::travel_limit(bend, opt, 100.0, 1e-3) == doctest::Approx(1e-3 * p_bound / 100.0));
        CHECK(floe::measure::travel_limit(comp, opt, 1000.0, 1e-3) == doctest::Approx(1e-3 * 4e6 * 0.07 * 0.07 / 1000.0));
        // never past the cap; before any load, the cap alone
        CHECK(floe::measure::travel_limit(bend, opt, 1e-6, 1e-3) == bend.h);
        CHECK(floe::measure::travel_limit(bend, opt, 0.0, 0.0) == bend.h);
        // an explicit limit wins
        opt.max_travel = 2e-3;
        CHECK(floe::measure::travel_limit(bend, opt, 100.0, 1e-3) == 2e-3);
    }

    TEST_CASE("specimen test: a bound below the strength ends the run at the travel limit and not as a failure") {
        beam b;
        floe::measure::test_options opt;
        opt.sample_interval = 1e-5;
        // the beam breaks near 1.4 sigma_b; a bound of 0.3 sigma_b ends the run well before
        opt.strength_bound = 0.3e6;
        const auto out = floe::measure::run_specimen_test(b.sim, b.sp, opt, [](double, double) {});
        CHECK(out.end == test_end::travel_limit);
        CHECK_FALSE(out.failed);
        CHECK(b.sim.breaks().empty());
        REQUIRE(!out.curve.empty());
        const double travel = out.curve.back().deflection;
        CHECK(travel >= out.travel_limit);
        CHECK(travel < out.travel_limit + 0.02 * opt.sample_interval + 1e-12); // within a sample of it
        // the load there is about the bound: the compliance is that of the rising branch
        const double reached = floe::measure::stress(b.sp, out.result.p_max);
        CHECK(reached == doctest::Approx(0.3e6).epsilon(0.1));
    }

    TEST_CASE("specimen test: the default bound lets the beam fail and max_time ends it first when shorter") {
        beam whole, cut;
        floe::measure::test_options opt;
        opt.sample_interval = 1e-5;
        opt.strength_bound = 4e6;
        const auto out = floe::measure::run_specimen_test(whole.sim, whole.sp, opt, [](double, double) {});
        CHECK(out.end == test_end::failed);
        CHECK(out.failed);
        const double t_fail = out.curve.back().time;
        opt.max_time = 0.5 * t_fail;
        const auto early = floe::measure::run_specimen_test(cut.sim, cut.sp, opt, [](double, double) {});
        CHECK(early.end == test_end::time_limit);
        CHECK_FALSE(early.failed);
        CHECK(early.curve.back().time == doctest::Approx(0.5 * t_fail).epsilon(0.01));
    }

    TEST_CASE("specimen test: a tool that does not move without a time limit is refused and not run forever") {
        beam b;
        auto sp = b.sp;
        sp.spec.speed = 0.0;
        floe::measure::test_options opt;
        CHECK_THROWS_WITH_AS((void)floe::measure::run_specimen_test(b.sim, sp, opt, [](double, double) {}),
                             doctest::Contains("would never end"), floe::invalid_argument);
        opt.max_time = -1.0;
        CHECK_THROWS_AS((void)floe::measure::run_specimen_test(b.sim, b.sp, opt, [](double, double) {}),
                        floe::invalid_argument);
    }
}
