// SPDX-License-Identifier: MIT
// What a specimen spec promises before anything is built: the geometry checks of
// specimen_spec::validate, each with a message that names the field and the bound, and
// shape_of, whose counts must equal what build_specimen then builds.
#include "../support/test_support.hpp"

#include <floe/floe.hpp>
#include <floe/scene/specimen.hpp>

#include <doctest/doctest.h>

#include <cmath>
#include <limits>
#include <string>

namespace {

using floe::scene::test_kind;

/// The message `spec.validate()` throws ("" if it does not).
std::string refusal(const floe::scene::specimen_spec& spec) {
    try {
        spec.validate();
    } catch (const floe::invalid_argument& e) {
        return e.what();
    }
    return "";
}

bool says(const std::string& what, const std::string& text) { return what.find(text) != std::string::npos; }

template <class Dim>
void check_shape(test_kind kind, double d, floe::scene::stacking packing = floe::scene::stacking::hcp) {
    using model = floe::model<Dim, floe::contact::hertz, floe::bond::parallel_bond>;
    const auto spec = floe_test::specimen_of(kind, d, packing);
    floe::simulation<model> sim{floe_test::make_dimension<Dim>()};
    sim.add_material(floe_test::ice<double>());
    const auto sp = floe::scene::build_specimen(sim, spec);
    const auto shape = floe::scene::shape_of(spec, Dim::dim);
    CHECK(shape.per_row == sp.per_row);
    CHECK(shape.rows == sp.rows);
    CHECK(shape.layers == sp.layers);
    CHECK(shape.particles == double(sp.specimen_particles));
    CHECK(shape.tool_particles == double(sim.particles().size() - sp.specimen_particles));
    const auto bonds = floe::scene::bond_specimen(sim, sp);
    CHECK(double(bonds) <= shape.bonds_bound);
    CHECK(double(bonds) >= 0.7 * shape.bonds_bound); // a bound, but not a loose one (3D edges: 75 %)
}

} // namespace

TEST_SUITE("scene") {
    TEST_CASE("paper specimen: the geometry and loading of the paper's Fig. 2") {
        constexpr auto bend = floe::scene::paper_specimen(test_kind::bending, 0.005);
        static_assert(bend.width == 0.7 && bend.height == 0.07 && bend.thickness == 0.07); // L, h, b
        CHECK(bend.kind == test_kind::bending);
        CHECK(bend.d == 0.005);
        CHECK(bend.span == 0.5);
        CHECK(bend.tool_radius == 0.01);
        CHECK(bend.speed == 0.002);
        const auto comp = floe::scene::paper_specimen(test_kind::compression, 0.005);
        CHECK(comp.kind == test_kind::compression);
        CHECK(comp.width == 0.1);  // h
        CHECK(comp.height == 0.25); // l, between the plates
        CHECK(comp.thickness == 0.1);
        CHECK(comp.speed == 0.002);
        CHECK(comp.material == 0);
        CHECK(comp.tool_material == 0);
        // a default spec is the paper's beam at d = 10 mm
        CHECK(floe::scene::specimen_spec{} == floe::scene::paper_specimen(test_kind::bending, 0.01));
    }

    TEST_CASE("paper time step: the paper's 2e-6 s, or a fraction of the stable step where smaller") {
        using floe::scene::paper_time_step;
        CHECK(floe::scene::paper_dt == 2e-6);
        CHECK(paper_time_step(1e-5) == 2e-6);
        CHECK(paper_time_step(3e-6) == 1.5e-6); // halving is exact
        CHECK(paper_time_step(3e-6, 0.25) == 0.75e-6);
        CHECK(paper_time_step(3e-6, 1.0) == 2e-6);
        CHECK(paper_time_step(std::numeric_limits<double>::infinity()) == 2e-6);
        for (const double f : {0.0, -0.5, 1.5, std::nan("")})
            CHECK_THROWS_WITH_AS((void)paper_time_step(1e-6, f), doctest::Contains("must lie in (0, 1]"),
                                 floe::invalid_argument);
        for (const double c : {0.0, -1e-6, std::nan("")})
            CHECK_THROWS_AS((void)paper_time_step(c), floe::invalid_argument);
        // of a built scene: at its stable step (the beam at d = 10 mm is below the paper's step)
        using model = floe::model<floe::disk2d<double>, floe::contact::hertz, floe::bond::parallel_bond>;
        const auto spec = floe_test::specimen_of(test_kind::bending, 0.01);
        floe::simulation<model> sim{floe::disk2d<double>{spec.thickness}};
        sim.add_material(floe_test::ice<double>());
        const auto sp = floe::scene::build_specimen(sim, spec);
        floe::scene::bond_specimen(sim, sp);
        const double critical = sim.critical_time_step();
        CHECK(paper_time_step(sim) == paper_time_step(critical));
        CHECK(paper_time_step(sim, 0.3) == 0.3 * critical);
        CHECK(paper_time_step(sim) < 2e-6);
    }

    TEST_CASE("specimen spec: the paper's two specimens are valid") {
        CHECK(refusal(floe_test::specimen_of(test_kind::bending, 0.01)).empty());
        CHECK(refusal(floe_test::specimen_of(test_kind::compression, 0.01)).empty());
        CHECK(refusal(floe_test::specimen_of(test_kind::bending, 0.02)).empty()); // h/d = 3.5, the coarsest study
    }

    TEST_CASE("specimen spec: tools and spans and sizes out of proportion are refused with the bound") {
        auto bend = floe_test::specimen_of(test_kind::bending, 0.01);
        auto s = bend;
        s.tool_radius = 1e-9;
        CHECK(says(refusal(s), "tool radius 1e-09 m is under a quarter of d"));
        s = bend;
        s.tool_radius = 0.2;
        CHECK(says(refusal(s), "over a quarter of the span"));
        s = bend;
        s.span = 0.69;
        CHECK(says(refusal(s), "at most 0.68 m"));
        s.span = 0.68;
        CHECK(refusal(s).empty());
        s = bend;
        s.span = 0.1;
        CHECK(says(refusal(s), "under twice the beam height"));
        s = bend;
        s.height = 0.015;
        CHECK(says(refusal(s), "beam height 0.015 m is under 2 particle diameters"));
        s = bend;
        s.width = 0.03;
        CHECK(says(refusal(s), "beam length 0.03 m is under 4 particle diameters"));
        auto comp = floe_test::specimen_of(test_kind::compression, 0.01);
        comp.tool_radius = 1e-9; // compression has no pin: its tool radius is not used
        CHECK(refusal(comp).empty());
        auto c = comp;
        c.height = 0.03; // the height between the plates, along y as the beam's
        CHECK(says(refusal(c), "specimen height 0.03 m is under 4 particle diameters"));
        c = comp;
        c.width = 0.015;
        CHECK(says(refusal(c), "specimen width 0.015 m is under 2 particle diameters"));
    }

    TEST_CASE("specimen spec: shape_of counts what build_specimen builds") {
        check_shape<floe::disk2d<double>>(test_kind::bending, 0.01);
        check_shape<floe::disk2d<double>>(test_kind::compression, 0.01);
        check_shape<floe::disk2d<double>>(test_kind::bending, 0.0025);
        check_shape<floe::sphere3d<double>>(test_kind::bending, 0.02);
        check_shape<floe::sphere3d<double>>(test_kind::compression, 0.02, floe::scene::stacking::fcc);
    }

    TEST_CASE("specimen spec: a mistyped size gives its order of magnitude without overflowing") {
        auto s = floe_test::specimen_of(test_kind::bending, 1e-10);
        const auto shape = floe::scene::shape_of(s, 3);
        CHECK(shape.particles > 1e20);
        CHECK(shape.per_row == 0); // not countable: build_specimen refuses it
        using model = floe::model<floe::disk2d<double>, floe::contact::hertz, floe::bond::parallel_bond>;
        floe::simulation<model> sim{floe::disk2d<double>{0.07}};
        sim.add_material({});
        s.d = 1e-12;
        CHECK_THROWS_WITH_AS((void)floe::scene::build_specimen(sim, s), doctest::Contains("more than any memory holds"),
                             floe::invalid_argument);
    }
}
