// SPDX-License-Identifier: MIT
// Lattices and the paper's specimens: geometry from the rows (DESIGN section 6), close packing in
// 3D, tools placed touching at zero overlap.
#include <floe/floe.hpp>
#include <floe/scene/specimen.hpp>

#include <doctest/doctest.h>

#include <cmath>
#include <map>
#include <vector>

namespace {

// positions are sums of a few multiples of d: exact to a few ulps
constexpr double geometry_tol = 1e-12;

double dist(const floe::scene::site& a, const floe::scene::site& b) {
    return std::sqrt((a.x - b.x) * (a.x - b.x) + (a.y - b.y) * (a.y - b.y) + (a.z - b.z) * (a.z - b.z));
}

/// Number of sites at distance d from site k, and the smallest distance of any pair.
std::pair<int, double> contacts_of(const std::vector<floe::scene::site>& s, std::size_t k, double d) {
    int n = 0;
    double min_d = 1e300;
    for (std::size_t i = 0; i < s.size(); ++i) {
        for (std::size_t j = i + 1; j < s.size(); ++j) min_d = std::min(min_d, dist(s[i], s[j]));
        if (i != k && std::abs(dist(s[i], s[k]) - d) < geometry_tol) ++n;
    }
    return {n, min_d};
}

std::size_t central(const std::vector<floe::scene::site>& s, double x, double y, double z) {
    std::size_t best = 0;
    for (std::size_t i = 0; i < s.size(); ++i)
        if (std::hypot(s[i].x - x, s[i].y - y, s[i].z - z) < std::hypot(s[best].x - x, s[best].y - y, s[best].z - z))
            best = i;
    return best;
}

} // namespace

TEST_SUITE("scene") {
    TEST_CASE("lattice: rows from the nominal height give h/d = 7.06 at d = 10 mm") {
        CHECK(floe::scene::rows_for_height(0.07, 0.01) == 8);
        CHECK(floe::scene::hex_height(8, 0.01) / 0.01 == doctest::Approx(7.0622).epsilon(1e-4));
        CHECK(floe::scene::rows_for_height(0.07, 0.0025) == 32);
        CHECK(floe::scene::rows_for_height(0.25, 0.01) == 29);
        CHECK_THROWS_AS((void)floe::scene::rows_for_height(0.07, 0.0), floe::invalid_argument);
        CHECK_THROWS_AS((void)floe::scene::hex_sites(0, 5, 1, 0.01), floe::invalid_argument);
    }

    TEST_CASE("lattice: the 2D hexagonal lattice touches six neighbours at distance d") {
        const double d = 0.01;
        const auto s = floe::scene::hex_sites(7, 9, 1, d);
        CHECK(s.size() == 4 * 9 + 3 * 8); // even rows 9, odd rows one shorter
        const auto [n, min_d] = contacts_of(s, central(s, 4.5 * d, 3 * d * std::sqrt(3.0) / 2 + d / 2, d / 2), d);
        CHECK(n == 6);
        CHECK(min_d == doctest::Approx(d).epsilon(geometry_tol));
        for (const auto& p : s) {
            CHECK(p.x >= d / 2 - geometry_tol);
            CHECK(p.x <= 9 * d - d / 2 + geometry_tol);
        }
    }

    TEST_CASE("lattice: HCP and FCC are close packed and stack differently") {
        const double d = 1.0;
        for (auto st : {floe::scene::stacking::hcp, floe::scene::stacking::fcc}) {
            const auto s = floe::scene::hex_sites(6, 6, 6, d, 0, 0, 0, st);
            const auto [n, min_d] = contacts_of(s, central(s, 3, 2.6, 2.6), d);
            CHECK(n == 12);
            CHECK(min_d == doctest::Approx(d).epsilon(geometry_tol));
        }
        // layer 2 sits over layer 0 in HCP (ABA), not in FCC (ABC)
        auto over = [&](floe::scene::stacking st) {
            const auto s = floe::scene::hex_sites(4, 4, 3, d, 0, 0, 0, st);
            const floe::scene::site& a = s.front(); // layer 0, row 0, first site
            for (const auto& p : s)
                if (p.layer == 2 && std::abs(p.x - a.x) < geometry_tol && std::abs(p.y - a.y) < geometry_tol) return true;
            return false;
        };
        CHECK(over(floe::scene::stacking::hcp));
        CHECK_FALSE(over(floe::scene::stacking::fcc));
    }

    TEST_CASE("specimen: the bending beam at d = 10 mm has the paper geometry and touching tools") {
        using model = floe::model<floe::disk2d<double>, floe::contact::hertz, floe::bond::parallel_bond>;
        const auto spec = floe::scene::paper_specimen(floe::scene::test_kind::bending, 0.01);
        floe::simulation<model> sim{floe::disk2d<double>{spec.thickness}};
        sim.add_material({});
        const auto sp = floe::scene::build_specimen(sim, spec);
        CHECK(sp.rows == 8);
        CHECK(sp.per_row == 70);
        CHECK(sp.specimen_particles == 4 * 70 + 4 * 69);
        CHECK(sp.h_over_d == doctest::Approx(7.0622).epsilon(1e-4));
        CHECK(sp.b == doctest::Approx(0.07));
        // horizontal bonds: 8 rows of 69 or 68; diagonal: two per upper-row particle per row gap
        CHECK(floe::scene::bond_specimen(sim, sp) == 4 * 69 + 4 * 68 + 7 * 2 * 69);
        REQUIRE(sp.loaded.size() == 1);
        REQUIRE(sp.fixed.size() == 2);
        const auto& p = sim.particles();
        // the supports are exactly the span apart, the pin at mid-span
        const auto s0 = p.position(p.index_of(sp.fixed[0])), s1 = p.position(p.index_of(sp.fixed[1]));
        CHECK(s1[0] - s0[0] == doctest::Approx(0.5).epsilon(geometry_tol));
        CHECK(p.position(p.index_of(sp.loaded[0]))[0] == doctest::Approx(0.35).epsilon(geometry_tol));
        // every tool touches its nearest specimen particle at zero overlap and overlaps nothing
        for (auto id : {sp.loaded[0], sp.fixed[0], sp.fixed[1]}) {
            const std::size_t t = p.index_of(id);
            double gap = 1e300;
            for (std::size_t i = 0; i < sp.specimen_particles; ++i)
                gap = std::min(gap, (p.position(i) - p.position(t)).norm() - p.radius()[i] - p.radius()[t]);
            CHECK(std::abs(gap) < 1e-12);
        }
        CHECK(p.motions()[p.index_of(sp.loaded[0])] == floe::motion::driven);
        CHECK(p.velocity(p.index_of(sp.loaded[0]))[1] == doctest::Approx(-0.002));
        CHECK(!sp.gauge_near.empty());
        CHECK(sp.gauge_far.size() >= 2);
    }

    TEST_CASE("specimen: the compression block has a plate particle on every end particle") {
        using model = floe::model<floe::disk2d<double>, floe::contact::hertz, floe::bond::parallel_bond>;
        const auto spec = floe::scene::paper_specimen(floe::scene::test_kind::compression, 0.01);
        floe::simulation<model> sim{floe::disk2d<double>{spec.thickness}};
        sim.add_material({});
        const auto sp = floe::scene::build_specimen(sim, spec);
        CHECK(sp.rows == 29);
        CHECK(sp.h == doctest::Approx(0.1));
        CHECK(sp.h_over_d == doctest::Approx(10.0));
        CHECK(sp.gauge == doctest::Approx(floe::scene::hex_height(29, 0.01)));
        // rows 0 and 28 are even rows of 10 particles
        CHECK(sp.fixed.size() == 10);
        CHECK(sp.loaded.size() == 10);
    }

    TEST_CASE("specimen: 3D beams fill the thickness with HCP or FCC layers") {
        using model = floe::model<floe::sphere3d<double>, floe::contact::hertz, floe::bond::parallel_bond>;
        for (auto st : {floe::scene::stacking::hcp, floe::scene::stacking::fcc}) {
            floe::simulation<model> sim{floe::sphere3d<double>{}};
            sim.add_material({});
            floe::scene::specimen_spec spec;
            spec.d = 0.02;
            spec.packing = st;
            const auto sp = floe::scene::build_specimen(sim, spec);
            CHECK(sp.layers == floe::scene::layers_for_thickness(0.07, 0.02));
            CHECK(sp.b == doctest::Approx(floe::scene::hcp_thickness(sp.layers, 0.02)));
            CHECK(sp.loaded.size() == sp.layers); // one pin sphere per layer
            CHECK(sp.fixed.size() == 2 * sp.layers);
            const std::size_t bonds = floe::scene::bond_specimen(sim, sp);
            // a close packing of n spheres has fewer than 6 n contacts (12 per bulk sphere)
            CHECK(bonds > 3 * sp.specimen_particles);
            CHECK(bonds < 6 * sp.specimen_particles);
        }
    }
}
