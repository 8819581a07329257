// SPDX-License-Identifier: MIT
// The compression test with flat rigid platens (scene/specimen.hpp, plate_kind::platens): two
// walls of field::walls instead of plate particles, the bottom one fixed under the lowest
// particle, the top one over the highest, moving down at the drive speed, both of the tool
// material; they start touching the end faces with zero overlap, and the block carries the top
// one's load to the bottom one; bending and a model without walls refuse platens.
#include "../support/test_support.hpp"

#include <floe/field/walls.hpp>
#include <floe/floe.hpp>
#include <floe/scene/specimen.hpp>

#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <cstddef>

namespace {

using walls = floe::field::walls<floe::contact::hertz>;
template <class Dim>
using platen_model = floe::model<Dim, floe::contact::hertz, floe::bond::parallel_bond,
                                 floe::integrate::velocity_verlet, walls>;

// placement is exact up to round-off of the lattice sites (a few ulps of 0.25 m)
constexpr double place_tol = 1e-12;

floe::scene::specimen_spec platen_spec(double d, floe::scene::stacking packing = floe::scene::stacking::hcp) {
    auto spec = floe_test::specimen_of(floe::scene::test_kind::compression, d, packing);
    spec.plates = floe::scene::plate_kind::platens;
    spec.material = 0;
    spec.tool_material = 1;
    return spec;
}

/// The lowest and highest particle edge (y -+ r) of the specimen, m.
template <class Store>
std::pair<double, double> edges(const Store& p) {
    double lo = 1e300, hi = -1e300;
    for (std::size_t i = 0; i < p.size(); ++i) {
        lo = std::min(lo, double(p.x(1)[i] - p.radius()[i]));
        hi = std::max(hi, double(p.x(1)[i] + p.radius()[i]));
    }
    return {lo, hi};
}

} // namespace

TEST_SUITE("scene") {
    TEST_CASE_TEMPLATE("specimen platens: two walls at the end faces, the top one driven, no plate particles", Dim,
                       floe::disk2d<double>, floe::sphere3d<double>) {
        for (auto packing : {floe::scene::stacking::hcp, floe::scene::stacking::fcc}) {
            if (Dim::dim == 2 && packing == floe::scene::stacking::fcc) continue;
            CAPTURE(int(packing));
            floe::simulation<platen_model<Dim>> sim{floe_test::make_dimension<Dim>()};
            sim.add_material(floe_test::ice<double>());
            sim.add_material({7850.0, 200e9, 0.3}); // steel
            const auto spec = platen_spec(0.02, packing);
            const auto sp = floe::scene::build_specimen(sim, spec);
            CHECK(sp.loaded.empty());
            CHECK(sp.fixed.empty());
            CHECK(sim.particles().size() == sp.specimen_particles);
            CHECK(floe::scene::shape_of(spec, Dim::dim).tool_particles == 0.0);
            const auto& w = sim.template field<walls>();
            REQUIRE(w.size() == 2);
            const auto [lo, hi] = edges(sim.particles());
            const auto& bottom = w.wall(sp.bottom_platen);
            const auto& top = w.wall(sp.top_platen);
            CHECK(bottom.normal[1] == 1.0);
            CHECK(top.normal[1] == -1.0);
            CHECK(bottom.velocity[1] == 0.0);
            CHECK(top.velocity[1] == -spec.speed);
            CHECK(std::abs(w.point_at(sp.bottom_platen, 0.0)[1] - lo) < place_tol);
            CHECK(std::abs(w.point_at(sp.top_platen, 0.0)[1] - hi) < place_tol);
            CHECK(bottom.material.youngs_modulus == 200e9);
            CHECK(top.material.poisson == 0.3);

            // moving down, the top platen presses on the block and the block on the bottom one
            floe::scene::bond_specimen(sim, sp);
            sim.set_time_step(floe::scene::paper_time_step(sim));
            sim.step(2000);
            CHECK(w.load(sp.top_platen).force[1] > 0.0);
            CHECK(w.load(sp.top_platen).contacts > 0);
            CHECK(w.load(sp.bottom_platen).force[1] < 0.0);
        }
    }

    TEST_CASE("specimen platens: 2D end rows all touch their platen") {
        floe::simulation<platen_model<floe::disk2d<double>>> sim{floe_test::make_dimension<floe::disk2d<double>>()};
        sim.add_material(floe_test::ice<double>());
        sim.add_material({7850.0, 200e9, 0.3});
        const auto sp = floe::scene::build_specimen(sim, platen_spec(0.01));
        const auto& p = sim.particles();
        const auto& w = sim.template field<walls>();
        const double y0 = w.point_at(sp.bottom_platen, 0.0)[1], y1 = w.point_at(sp.top_platen, 0.0)[1];
        std::size_t at_bottom = 0, at_top = 0;
        for (std::size_t i = 0; i < p.size(); ++i) {
            if (std::abs(double(p.x(1)[i] - p.radius()[i]) - y0) < place_tol) ++at_bottom;
            if (std::abs(double(p.x(1)[i] + p.radius()[i]) - y1) < place_tol) ++at_top;
        }
        CHECK(at_bottom == sp.per_row); // row 0 is a full row
        CHECK(at_top >= sp.per_row - 1);
    }

    TEST_CASE("specimen platens: refused in bending and without a walls field") {
        auto bend = floe_test::specimen_of(floe::scene::test_kind::bending, 0.01);
        bend.plates = floe::scene::plate_kind::platens;
        CHECK_THROWS_WITH_AS(bend.validate(), doctest::Contains("compression test's plates"), floe::invalid_argument);
        using plain = floe::model<floe::disk2d<double>, floe::contact::hertz, floe::bond::parallel_bond>;
        static_assert(!floe::scene::has_platen_field<floe::simulation<plain>>);
        static_assert(floe::scene::has_platen_field<floe::simulation<platen_model<floe::disk2d<double>>>>);
        floe::simulation<plain> sim{floe_test::make_dimension<floe::disk2d<double>>()};
        sim.add_material(floe_test::ice<double>());
        sim.add_material({7850.0, 200e9, 0.3});
        CHECK_THROWS_WITH_AS((void)floe::scene::build_specimen(sim, platen_spec(0.02)),
                             doctest::Contains("floe::field::walls"), floe::invalid_argument);
    }
}
