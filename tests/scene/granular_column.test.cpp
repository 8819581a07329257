// SPDX-License-Identifier: MIT
// scene::add_granular_column: the count, the corner and the floor it stands on, no two grains
// overlapping, radii within the size ratio, every other layer shifted; bad specs refused.
#include <floe/floe.hpp>
#include <floe/scene/granular_box.hpp>

#include <doctest/doctest.h>

#include <cstddef>

namespace {

template <class Dim>
void check_column(Dim dim, std::size_t deep) {
    using model = floe::model<Dim, floe::contact::hertz, floe::bond::no_bond>;
    floe::simulation<model> sim{dim};
    floe::scene::granular_column_spec spec;
    spec.across = 5;
    spec.up = 7;
    spec.deep = deep;
    spec.material = sim.add_material({920.0, 1e6, 0.3});
    constexpr int D = Dim::dim;
    const std::size_t want = 5 * 7 * (D == 3 ? deep : 1);
    CHECK(floe::scene::add_granular_column(sim, spec) == want);
    const auto& p = sim.particles();
    REQUIRE(p.size() == want);
    double lowest = 1e300, left = 1e300;
    std::size_t overlapping = 0;
    for (std::size_t i = 0; i < p.size(); ++i) {
        const double r = p.radius()[i];
        CHECK(r <= spec.radius);
        CHECK(r >= spec.size_ratio * spec.radius * (1 - 1e-12));
        lowest = std::min(lowest, double(p.x(D - 1)[i]) - r);
        left = std::min(left, double(p.x(0)[i]) - r);
        for (std::size_t j = i + 1; j < p.size(); ++j)
            overlapping += (p.position(j) - p.position(i)).norm() < p.radius()[i] + p.radius()[j];
    }
    CHECK(overlapping == 0);
    CHECK(lowest > 0.0); // above the floor
    CHECK(left > 0.0);   // right of the left wall
    CHECK(lowest < 0.1 * spec.pitch);
    // the second layer is shifted by a tenth of the pitch
    CHECK(double(p.x(0)[want / 7]) == doctest::Approx(0.6 * spec.pitch));
}

} // namespace

TEST_CASE("granular column: 2D and 3D, on the floor in the corner, no overlaps") {
    check_column(floe::disk2d<double>{0.01}, 1);
    check_column(floe::sphere3d<double>{}, 3);
}

TEST_CASE("granular column: bad specs are refused") {
    using model = floe::model<floe::disk2d<double>, floe::contact::hertz, floe::bond::no_bond>;
    floe::simulation<model> sim{floe::disk2d<double>{0.01}};
    floe::scene::granular_column_spec spec;
    spec.material = sim.add_material({920.0, 1e6, 0.3});
    auto bad = spec;
    bad.up = 0;
    CHECK_THROWS_AS(floe::scene::add_granular_column(sim, bad), floe::invalid_argument);
    bad = spec;
    bad.pitch = 0.009; // under a diameter
    CHECK_THROWS_WITH_AS(floe::scene::add_granular_column(sim, bad), doctest::Contains("at least a diameter"),
                         floe::invalid_argument);
    bad = spec;
    bad.radius = -1.0;
    CHECK_THROWS_AS(floe::scene::add_granular_column(sim, bad), floe::invalid_argument);
    CHECK(sim.particles().size() == 0);
}
