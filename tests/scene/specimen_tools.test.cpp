// SPDX-License-Identifier: MIT
// Tools and plates of the specimen tests start touching the specimen with zero overlap against
// every specimen particle, in 2D and in both 3D packings: a tool pressed into a neighbouring
// layer breaks bonds in the first steps, a gap delays the load.
#include "../support/test_support.hpp"

#include <floe/floe.hpp>
#include <floe/scene/specimen.hpp>

#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <vector>

namespace {

/// The smallest centre gap (distance minus radius sum) between particle `t` and any specimen
/// particle: negative is an overlap.
template <class Store>
double smallest_gap(const Store& p, const floe::scene::specimen& sp, std::size_t t) {
    double gap = 1e300;
    for (std::size_t k = 0; k < sp.specimen_particles; ++k) {
        const std::size_t i = p.index_of(static_cast<floe::particle_id>(sp.first_specimen + k));
        gap = std::min(gap, (p.position(i) - p.position(t)).norm() - p.radius()[i] - p.radius()[t]);
    }
    return gap;
}

/// Every tool and plate particle: no overlap beyond 1e-9 d, and touching within 1e-6 d.
template <class Sim>
void check_tools(const Sim& sim, const floe::scene::specimen& sp) {
    const auto& p = sim.particles();
    const double d = sp.spec.d;
    std::vector<floe::particle_id> tools(sp.loaded);
    tools.insert(tools.end(), sp.fixed.begin(), sp.fixed.end());
    REQUIRE(!tools.empty());
    double worst_overlap = 0.0, worst_gap = 0.0;
    for (auto id : tools) {
        const double gap = smallest_gap(p, sp, p.index_of(id));
        worst_overlap = std::max(worst_overlap, -gap);
        worst_gap = std::max(worst_gap, gap);
    }
    CHECK(worst_overlap <= 1e-9 * d);
    CHECK(worst_gap <= 1e-6 * d);
}

using floe_test::specimen_of;

} // namespace

TEST_SUITE("scene") {
    TEST_CASE("specimen tools: 2D pins, supports and plates touch without overlap") {
        using model = floe::model<floe::disk2d<double>, floe::contact::hertz, floe::bond::parallel_bond>;
        for (auto kind : {floe::scene::test_kind::bending, floe::scene::test_kind::compression})
            for (double d : {0.02, 0.01, 0.005}) {
                CAPTURE(int(kind));
                CAPTURE(d);
                const auto spec = specimen_of(kind, d, floe::scene::stacking::hcp);
                floe::simulation<model> sim{floe::disk2d<double>{spec.thickness}};
                sim.add_material({});
                const auto sp = floe::scene::build_specimen(sim, spec);
                check_tools(sim, sp);
            }
    }

    TEST_CASE("specimen tools: 3D tool spheres clear the neighbouring layers in HCP and FCC") {
        using model = floe::model<floe::sphere3d<double>, floe::contact::hertz, floe::bond::parallel_bond>;
        for (auto st : {floe::scene::stacking::hcp, floe::scene::stacking::fcc})
            for (auto kind : {floe::scene::test_kind::bending, floe::scene::test_kind::compression})
                for (double d : {0.01, 0.005}) {
                    CAPTURE(int(st));
                    CAPTURE(int(kind));
                    CAPTURE(d);
                    const auto spec = specimen_of(kind, d, st);
                    floe::simulation<model> sim{floe::sphere3d<double>{}};
                    sim.add_material({});
                    const auto sp = floe::scene::build_specimen(sim, spec);
                    check_tools(sim, sp);
                    if (kind == floe::scene::test_kind::bending) {
                        // the tools keep their nominal x: the span is exact, the pin at mid-span
                        const auto& p = sim.particles();
                        for (std::size_t l = 0; l < sp.layers; ++l) {
                            const auto s0 = p.position(p.index_of(sp.fixed[2 * l]));
                            const auto s1 = p.position(p.index_of(sp.fixed[2 * l + 1]));
                            CHECK(s1[0] - s0[0] == doctest::Approx(spec.span).epsilon(1e-12));
                            CHECK(p.position(p.index_of(sp.loaded[l]))[0] == doctest::Approx(spec.width / 2).epsilon(1e-12));
                        }
                    }
                }
    }
}
