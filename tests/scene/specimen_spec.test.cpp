// SPDX-License-Identifier: MIT
// What a specimen spec promises before anything is built: the geometry checks of
// specimen_spec::validate, each with a message that names the field and the bound, and
// shape_of, whose counts must equal what build_specimen then builds.
#include "../support/test_support.hpp"

#include <floe/floe.hpp>
#include <floe/scene/specimen.hpp>

#include <doctest/doctest.h>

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
        s.length = 0.03;
        CHECK(says(refusal(s), "beam length 0.03 m is under 4 particle diameters"));
        auto comp = floe_test::specimen_of(test_kind::compression, 0.01);
        comp.tool_radius = 1e-9; // compression has no pin: its tool radius is not used
        CHECK(refusal(comp).empty());
        comp.length = 0.03;
        CHECK(says(refusal(comp), "specimen height 0.03 m"));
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
