// SPDX-License-Identifier: MIT
// Uniaxial compression between flat rigid platens (scene/specimen.hpp, plate_kind::platens;
// measure/specimen_test.hpp, tool_load and fixed_reaction) at the paper's defaults, d = 10 mm,
// loaded at 0.02 m/s (quasi-static, docs/validation.md):
//  - the load on the top platen is balanced by the bottom platen's reaction;
//  - the platen travel is the block's own shortening plus the Hertz indentation of the end
//    particles against the two flat walls: before the first bond breaks, E_s from the travel
//    less that indentation is the gauge's E_s within a few per cent; the raw platen travel
//    gives a far lower E_s (the indentation is about three times the block's shortening) but
//    higher than the particle plates' (whose contacts are softer still: R* = r/2, E* of ice on
//    ice).
#include <floe/field/walls.hpp>
#include <floe/floe.hpp>
#include <floe/measure/specimen_test.hpp>

#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <vector>

namespace {

using walls = floe::field::walls<floe::contact::hertz>;
using model = floe::model<floe::disk2d<double>, floe::contact::hertz, floe::bond::parallel_bond,
                          floe::integrate::velocity_verlet, walls>;

constexpr double e_ice = 1e9, nu = 0.3, e_steel = 200e9;

struct sample {
    double travel, gauge, load, reaction;
    std::size_t top_contacts, bottom_contacts, broken;
};

struct platen_run {
    floe::scene::specimen sp;
    floe::measure::test_outcome out;
    std::vector<sample> samples;
};

platen_run run(floe::scene::plate_kind plates) {
    auto spec = floe::scene::paper_specimen(floe::scene::test_kind::compression, 0.01);
    spec.speed = 0.02;
    spec.plates = plates;
    floe::simulation<model> sim{floe::disk2d<double>{spec.thickness},
                                floe::contact::hertz{{.restitution = 0.3, .friction = 0.015}},
                                floe::bond::parallel_bond{{.youngs_modulus = e_ice, .tensile_strength = 1e6}}};
    sim.field<walls>().set_law(floe::contact::hertz{{.restitution = 0.3, .friction = 0.015}});
    spec.material = sim.add_material({.density = 920, .youngs_modulus = e_ice, .poisson = nu});
    const bool platens = plates == floe::scene::plate_kind::platens;
    spec.tool_material = sim.add_material({.density = 920, .youngs_modulus = platens ? e_steel : e_ice, .poisson = nu});
    platen_run r;
    r.sp = floe::scene::build_specimen(sim, spec);
    floe::scene::bond_specimen(sim, r.sp);
    sim.set_time_step(floe::scene::paper_time_step(sim));
    floe::measure::test_options opt;
    opt.sample_interval = 1e-5;
    floe::measure::test_state state;
    const auto& w = sim.field<walls>();
    r.out = floe::measure::run_specimen_test(
        sim, r.sp, opt, state, [](double, double) {},
        [&](const auto& s, const floe::measure::test_state& st) {
            const auto& c = st.curve.back();
            r.samples.push_back({c.deflection, c.gauge, c.load, floe::measure::fixed_reaction(s, r.sp),
                                 platens ? w.load(r.sp.top_platen).contacts : 0,
                                 platens ? w.load(r.sp.bottom_platen).contacts : 0, c.broken});
            return true;
        });
    REQUIRE(r.out.failed);
    return r;
}

/// Least-squares slope of y against x.
double slope(const std::vector<double>& x, const std::vector<double>& y) {
    double sx = 0, sy = 0, sxx = 0, sxy = 0;
    const double n = double(x.size());
    for (std::size_t k = 0; k < x.size(); ++k) {
        sx += x[k];
        sy += y[k];
        sxx += x[k] * x[k];
        sxy += x[k] * y[k];
    }
    return (n * sxy - sx * sy) / (n * sxx - sx * sx);
}

/// The Hertz indentation of a particle of radius r pressed on a flat rigid wall by F, m:
/// F = (4/3) E* sqrt(r) delta^(3/2) (contact/hertz.hpp with R* = r, field/walls.hpp), E* of the
/// ice on the steel (core/material.hpp).
double wall_indentation(double f, double r) {
    const double e_star = 1.0 / ((1 - nu * nu) / e_ice + (1 - nu * nu) / e_steel);
    return f > 0.0 ? std::pow(3.0 * f / (4.0 * e_star * std::sqrt(r)), 2.0 / 3.0) : 0.0;
}

} // namespace

// Each case runs the compression test to fracture (a few seconds in Release, minutes under the
// sanitizers): the validation suite, which the asan preset leaves out.
TEST_SUITE("validation") {
    TEST_CASE("platens: the bottom platen's reaction balances the top platen's load while the block is loaded") {
        const auto r = run(floe::scene::plate_kind::platens);
        const double p_max = r.out.result.p_max;
        // the rising branch from 10 % of P_max to the peak
        double worst = 0.0;
        std::size_t n = 0;
        for (const auto& s : r.samples) {
            if (s.load < 0.1 * p_max) continue;
            worst = std::max(worst, std::abs(s.reaction - s.load) / p_max);
            ++n;
            if (s.load >= p_max) break;
        }
        MESSAGE("top load and bottom reaction differ by at most " << 100 * worst << " % of P_max over " << n
                                                                  << " samples");
        REQUIRE(n > 100);
        // measured 1e-7: what differs is the block's mass times its acceleration, and at 0.02 m/s
        // the block is quasi-static; 1e-3 would still show a wave from a break or a bad sum
        constexpr double balance_tol = 1e-3;
        CHECK(worst < balance_tol);
    }

    TEST_CASE("platens: E_s from the platen travel less the end particles' Hertz indentation is the gauge's") {
        const auto r = run(floe::scene::plate_kind::platens);
        const double p_max = r.out.result.p_max;
        const double r_end = r.sp.spec.d / 2, area = r.sp.b * r.sp.h;
        // the elastic branch: from 10 % of P_max to the first broken bond (a corner of an end row,
        // at about 36 % of P_max)
        std::vector<double> stress, gauge_strain, travel_strain, corrected_strain;
        for (const auto& s : r.samples) {
            if (s.broken > 0) break;
            if (s.load < 0.1 * p_max) continue;
            REQUIRE(s.top_contacts > 0);
            REQUIRE(s.bottom_contacts > 0);
            // both platens are rigid: every end particle in contact is pressed to the same depth
            const double indentation = wall_indentation(s.load / double(s.top_contacts), r_end) +
                                       wall_indentation(s.reaction / double(s.bottom_contacts), r_end);
            stress.push_back(s.load / area);
            gauge_strain.push_back(s.gauge / r.out.gauge_length);
            travel_strain.push_back(s.travel / r.sp.gauge);
            corrected_strain.push_back((s.travel - indentation) / r.sp.gauge);
        }
        REQUIRE(stress.size() > 100);
        const double e_gauge = slope(gauge_strain, stress), e_travel = slope(travel_strain, stress),
                     e_corrected = slope(corrected_strain, stress);
        MESSAGE("before the first break: E_s/E_b from the gauge " << e_gauge / e_ice << ", from the platen travel "
                                                                  << e_travel / e_ice << ", less the indentation "
                                                                  << e_corrected / e_ice);
        // measured +2.6 %: the end rows, with half the bonds of an inner row and pressed at
        // single points, are not the uniform material the gauge's middle half is
        constexpr double corrected_tol = 0.05;
        CHECK(std::abs(e_corrected / e_gauge - 1.0) < corrected_tol);
        // the indentation is the larger part of the travel (measured E_s 0.32 E_b)
        CHECK(e_travel < 0.5 * e_gauge);

        // the test's own E_s (20-60 % of P_max): gauge as with particle plates, and a platen travel
        // stiffer than the particle plates' (measured 0.28 against 0.16 E_b)
        const auto plates = run(floe::scene::plate_kind::particles);
        const auto tool = floe::measure::analyse(r.sp, r.out.curve, floe::measure::deformation::tool);
        const auto plate_tool = floe::measure::analyse(plates.sp, plates.out.curve, floe::measure::deformation::tool);
        MESSAGE("E_s/E_b 20-60 %: gauge " << r.out.result.modulus / e_ice << " (particle plates "
                                          << plates.out.result.modulus / e_ice << "), platen travel "
                                          << tool.modulus / e_ice << " (plate travel " << plate_tool.modulus / e_ice
                                          << ")");
        CHECK(std::abs(r.out.result.modulus / plates.out.result.modulus - 1.0) < 0.02);
        CHECK(tool.modulus > 1.5 * plate_tool.modulus);
    }
}
