// SPDX-License-Identifier: MIT
// field::water and its geometry (field/submerged.hpp): the exact submerged volume against a
// brute-force count, the buoyancy potential against the integral of the volume, a disk and a
// sphere at their analytic drafts, the heave period of a floating disk and of a bonded sheet
// against the water-plane stiffness, the terminal speed of quadratic drag, the added mass's
// acceleration, the ledger with water, and a model without water unchanged.
#include "../support/test_support.hpp"

#include <floe/field/water.hpp>
#include <floe/floe.hpp>
#include <floe/scene/bonding.hpp>
#include <floe/scene/lattice.hpp>

#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <vector>

namespace {

using floe::field::submerged_disk;
using floe::field::submerged_sphere;
using floe::field::water;
constexpr double pi = std::numbers::pi;
constexpr double g = 9.81;

/// The part of a disk (2D) or sphere below the line, by counting the points of a fine grid.
double counted_volume(int dim, double r, double z) {
    const int n = dim == 2 ? 2000 : 200;
    const double h = 2.0 * r / n;
    double inside = 0.0;
    for (int a = 0; a < n; ++a)
        for (int b = 0; b < n; ++b)
            for (int c = 0; c < (dim == 2 ? 1 : n); ++c) {
                const double x = -r + (a + 0.5) * h, y = -r + (b + 0.5) * h;
                const double w = dim == 2 ? 0.0 : -r + (c + 0.5) * h;
                if (x * x + y * y + w * w <= r * r && z + y < 0.0) inside += 1.0;
            }
    return inside * (dim == 2 ? h * h : h * h * h);
}

/// The centre height z at which a body of density rho_i floats: V_sub(z) = (rho_i / rho_w) V.
template <class Part>
double draft_height(Part&& part, double whole, double ratio) {
    double lo = -1.0, hi = 1.0; // in units of r = 1
    for (int k = 0; k < 200; ++k) {
        const double mid = 0.5 * (lo + hi);
        (part(mid) > ratio * whole ? lo : hi) = mid;
    }
    return 0.5 * (lo + hi);
}

template <class Dim, class... Options>
using water_model = floe::model<Dim, floe::contact::hertz, floe::bond::no_bond, floe::integrate::velocity_verlet,
                                water, Options...>;

/// One ice particle of radius r with its centre z above the water line, under gravity.
template <class Sim>
Sim& one_particle(Sim& sim, double r, double z, const water::parameters& wp, double density = 920.0) {
    using Dim = typename Sim::dimension;
    sim.add_material({typename Dim::scalar(density), 1e9, 0.3});
    floe::particle_spec<Dim> p;
    p.radius = r;
    p.position[Dim::dim - 1] = z;
    sim.add_particle(p);
    sim.set_gravity(floe_test::axis_vector<Dim>(Dim::dim - 1, -g));
    sim.template field<water>() = water(wp);
    return sim;
}

/// Times at which x(t) - x0 changes sign upwards, by linear interpolation between steps.
std::vector<double> upward_crossings(const std::vector<double>& t, const std::vector<double>& x, double x0) {
    std::vector<double> out;
    for (std::size_t k = 1; k < x.size(); ++k)
        if (x[k - 1] < x0 && x[k] >= x0) out.push_back(t[k - 1] + (t[k] - t[k - 1]) * (x0 - x[k - 1]) / (x[k] - x[k - 1]));
    return out;
}

water::parameters no_drag() {
    water::parameters wp;
    wp.form_drag = wp.skin_drag = wp.heave_drag = wp.rotational_drag = 0.0;
    return wp;
}

} // namespace

TEST_SUITE("field") {

TEST_CASE("water: the submerged volume of a disk and a sphere matches a brute-force count") {
    const double r = 1.0;
    for (double z : {-1.5, -0.8, -0.3, 0.0, 0.25, 0.7, 0.99, 1.2}) {
        const double disk = submerged_disk(r, 1.0, z).volume;
        CHECK(disk == doctest::Approx(counted_volume(2, r, z)).epsilon(2e-3).scale(1.0));
        const double sphere = submerged_sphere(r, z).volume;
        CHECK(sphere == doctest::Approx(counted_volume(3, r, z)).epsilon(2e-2).scale(1.0));
    }
    CHECK(submerged_disk(r, 2.0, 0.0).volume == doctest::Approx(pi));      // half of pi r^2, times b = 2
    CHECK(submerged_sphere(r, -5.0).volume == doctest::Approx(4.0 / 3.0 * pi));
    CHECK(submerged_sphere(r, 1.0).volume == 0.0);
}

TEST_CASE("water: the buoyancy potential is the volume integrated over the height") {
    const double r = 0.3, b = 0.07;
    for (double z0 : {-0.7, -0.3, -0.1, 0.0, 0.12, 0.29}) {
        // P(z0) = integral from z0 to r of V(z) dz, by the trapezoidal rule on a fine grid
        const int n = 20000;
        const double h = (r - z0) / n;
        double disk = 0.0, sphere = 0.0;
        for (int k = 0; k <= n; ++k) {
            const double z = z0 + k * h, w = (k == 0 || k == n) ? 0.5 : 1.0;
            disk += w * h * submerged_disk(r, b, z).volume;
            sphere += w * h * submerged_sphere(r, z).volume;
        }
        CHECK(submerged_disk(r, b, z0).potential == doctest::Approx(disk).epsilon(1e-6));
        CHECK(submerged_sphere(r, z0).potential == doctest::Approx(sphere).epsilon(1e-6));
        // and the water-plane area is -dV/dz (away from the kinks at z = -r and r)
        const double e = 1e-6;
        if (std::abs(z0) > r - 10 * e) continue;
        CHECK(submerged_disk(r, b, z0).waterplane ==
              doctest::Approx((submerged_disk(r, b, z0 - e).volume - submerged_disk(r, b, z0 + e).volume) / (2 * e))
                  .epsilon(1e-5)
                  .scale(1e-6));
        CHECK(submerged_sphere(r, z0).waterplane ==
              doctest::Approx((submerged_sphere(r, z0 - e).volume - submerged_sphere(r, z0 + e).volume) / (2 * e))
                  .epsilon(1e-5)
                  .scale(1e-6));
    }
}

TEST_CASE_TEMPLATE("water: a particle settles at its analytic draft", Dim, floe::disk2d<double>, floe::sphere3d<double>) {
    const double r = 0.05, rho_i = 917.0, rho_w = 1025.0;
    water::parameters wp;
    wp.density = rho_w;
    wp.linear_heave = 5.0; // settle within the run
    floe::simulation<water_model<Dim>> sim(floe_test::make_dimension<Dim>());
    one_particle(sim, r, 0.02, wp, rho_i);
    sim.set_time_step(1e-4);
    sim.step(40000);
    const double b = floe_test::thickness;
    const double z = Dim::dim == 2 ? draft_height([&](double s) { return submerged_disk(1.0, 1.0, s).volume; }, pi, rho_i / rho_w)
                                   : draft_height([&](double s) { return submerged_sphere(1.0, s).volume; }, 4.0 / 3.0 * pi,
                                                  rho_i / rho_w);
    const double settled = sim.particles().x(Dim::dim - 1)[0];
    CHECK(settled == doctest::Approx(z * r).epsilon(1e-3 * r / std::abs(z * r)));
    // and the submerged fraction is rho_i / rho_w
    const auto part = water::part_of(sim.particles(), 0, 0.0);
    const double whole = Dim::dim == 2 ? pi * r * r * b : 4.0 / 3.0 * pi * r * r * r;
    CHECK(part.volume / whole == doctest::Approx(rho_i / rho_w).epsilon(1e-3));
}

TEST_CASE_TEMPLATE("water: a floating particle heaves with the period of its water-plane stiffness", Dim,
                   floe::disk2d<double>, floe::sphere3d<double>) {
    const double r = 0.05, rho_i = 917.0, rho_w = 1025.0;
    water::parameters wp = no_drag();
    wp.density = rho_w;
    const double z_eq = r * (Dim::dim == 2 ? draft_height([](double s) { return submerged_disk(1.0, 1.0, s).volume; }, pi,
                                                          rho_i / rho_w)
                                           : draft_height([](double s) { return submerged_sphere(1.0, s).volume; },
                                                          4.0 / 3.0 * pi, rho_i / rho_w));
    floe::simulation<water_model<Dim>> sim(floe_test::make_dimension<Dim>());
    one_particle(sim, r, z_eq + 0.002 * r, wp, rho_i); // a small heave
    const double m = sim.particles().mass()[0];
    const double k = rho_w * g * submerged_disk(r, floe_test::thickness, z_eq).waterplane; // 2D
    const double k3 = rho_w * g * submerged_sphere(r, z_eq).waterplane;                    // 3D
    const double period = 2.0 * pi * std::sqrt(m / (Dim::dim == 2 ? k : k3));
    const double dt = period / 2000.0;
    sim.set_time_step(dt);
    std::vector<double> t, x;
    for (int s = 0; s < 8000; ++s) {
        sim.step(1);
        t.push_back(sim.time());
        x.push_back(sim.particles().x(Dim::dim - 1)[0]);
    }
    const auto up = upward_crossings(t, x, z_eq);
    REQUIRE(up.size() >= 3);
    const double measured = (up.back() - up.front()) / double(up.size() - 1);
    CHECK(measured == doctest::Approx(period).epsilon(0.01));
}

TEST_CASE("water: a bonded sheet floats at rho_i / rho_w and heaves with its lattice's water-plane stiffness") {
    using Dim = floe::disk2d<double>;
    using model = floe::model<Dim, floe::contact::hertz, floe::bond::parallel_bond, floe::integrate::velocity_verlet, water>;
    const double d = 0.05, rho_i = 917.0, rho_w = 1025.0;
    floe::simulation<model> sim(floe_test::make_dimension<Dim>(), floe::contact::hertz{},
                                floe::bond::parallel_bond{{.youngs_modulus = 1e8, .tensile_strength = 1e12}});
    sim.add_material({rho_i, 1e8, 0.3});
    for (const auto& s : floe::scene::hex_sites(3, 12, 1, d, 0.0, -0.1)) {
        floe::particle_spec<Dim> p;
        p.radius = d / 2;
        p.position = {s.x, s.y};
        sim.add_particle(p);
    }
    floe::scene::bond_touching(sim);
    sim.set_gravity({0.0, -g});
    water::parameters wp;
    wp.density = rho_w;
    wp.linear_heave = 6.0;
    wp.linear_rotational = 6.0;
    sim.field<water>() = water(wp);
    sim.set_time_step(0.3 * sim.critical_time_step());
    sim.step(std::size_t(1.5 / sim.time_step())); // settle
    const auto& p = sim.particles();
    double v_sub = 0.0, v_all = 0.0, wp_width = 0.0, mass = 0.0;
    for (std::size_t i = 0; i < p.size(); ++i) {
        const auto part = water::part_of(p, i, 0.0);
        v_sub += part.volume;
        v_all += pi * d * d / 4 * floe_test::thickness;
        mass += p.mass()[i];
        wp_width += part.waterplane; // dV/dz: the particles cut by the line
    }
    CHECK(v_sub / v_all == doctest::Approx(rho_i / rho_w).epsilon(0.01));
    // heave: push the settled sheet down by a little, no drag, and count the period
    water::parameters still = no_drag();
    still.density = rho_w;
    sim.field<water>() = water(still);
    auto& q = sim.particles();
    for (std::size_t i = 0; i < q.size(); ++i) {
        q.x(1)[i] -= 0.002 * d;
        q.v(0)[i] = q.v(1)[i] = 0.0;
        q.omega(0)[i] = 0.0;
    }
    sim.refresh();
    const double period = 2.0 * pi * std::sqrt(mass / (rho_w * g * wp_width));
    std::vector<double> t, x;
    const std::size_t per = std::max<std::size_t>(1, std::size_t(period / 200.0 / sim.time_step()));
    for (int s = 0; s < 800; ++s) {
        sim.step(per);
        double mean = 0.0;
        for (std::size_t i = 0; i < q.size(); ++i) mean += q.x(1)[i] / double(q.size());
        t.push_back(sim.time());
        x.push_back(mean);
    }
    // about the middle of the swing (the settling leaves the sheet a hair off its equilibrium)
    const auto [lo, hi] = std::minmax_element(x.begin(), x.end());
    const auto up = upward_crossings(t, x, 0.5 * (*lo + *hi));
    REQUIRE(up.size() >= 2);
    const double measured = (up.back() - up.front()) / double(up.size() - 1);
    CHECK(measured == doctest::Approx(period).epsilon(0.05));
}

TEST_CASE("water: a sinking sphere reaches the terminal speed of its heave drag") {
    using Dim = floe::sphere3d<double>;
    const double r = 0.02, rho_s = 2000.0, rho_w = 1025.0, cv = 1.0;
    water::parameters wp = no_drag();
    wp.density = rho_w;
    wp.heave_drag = cv;
    floe::simulation<water_model<Dim>> sim(Dim{});
    one_particle(sim, r, -0.5, wp, rho_s);
    sim.set_time_step(1e-4);
    sim.step(20000);
    const double v_sub = 4.0 / 3.0 * pi * r * r * r, area = pi * r * r;
    const double terminal = std::sqrt(2.0 * (rho_s - rho_w) * v_sub * g / (rho_w * cv * area));
    CHECK(-sim.particles().v(2)[0] == doctest::Approx(terminal).epsilon(1e-4));
}

TEST_CASE("water: with added mass a submerged disk accelerates as a body of mass m + C_a rho_w V") {
    using Dim = floe::disk2d<double>;
    const double r = 0.02, rho_s = 2000.0, rho_w = 1025.0, ca = 1.0;
    water::parameters wp = no_drag();
    wp.density = rho_w;
    wp.added_mass = ca;
    floe::simulation<water_model<Dim>> sim(floe_test::make_dimension<Dim>());
    one_particle(sim, r, -1.0, wp, rho_s);
    sim.set_time_step(1e-4);
    sim.step(1000);
    const double v = pi * r * r * floe_test::thickness, m = rho_s * v;
    const double a = (m - rho_w * v) * g / (m + ca * rho_w * v);
    CHECK(-sim.particles().v(1)[0] == doctest::Approx(a * sim.time()).epsilon(1e-9));
}

TEST_CASE_TEMPLATE("water: the energy ledger closes for a bobbing particle with drag", Dim, floe::disk2d<double>,
                   floe::sphere3d<double>) {
    const double r = 0.05;
    water::parameters wp;
    wp.heave_drag = 0.5;
    wp.linear_drag = 0.5;
    floe::simulation<water_model<Dim, floe::track_energy>> sim(floe_test::make_dimension<Dim>());
    one_particle(sim, r, 0.04, wp);
    auto& p = sim.particles();
    p.v(0)[0] = 0.2;
    p.omega(Dim::rot_dim - 1)[0] = 3.0;
    sim.refresh();
    sim.set_time_step(1e-4);
    sim.step(1);
    const double start = sim.energy().stored();
    sim.step(20000);
    const auto e = sim.energy();
    CHECK(e.field_dissipated > 0.1 * start); // the drag took a real share
    CHECK(std::abs(e.residual()) < 1e-3 * start);
}

TEST_CASE("water: a model without water is the model it was") {
    using plain = floe::model<floe::disk2d<double>, floe::contact::hertz, floe::bond::no_bond>;
    static_assert(!floe::simulation<plain>::has_fields);
    static_assert(floe::simulation<water_model<floe::disk2d<double>>>::has_fields);
    static_assert(std::is_same_v<water_model<floe::disk2d<double>, floe::track_energy>::energy_tracking, floe::track_energy>);
    CHECK(std::tuple_size_v<plain::fields> == 0);
}

TEST_CASE("water: bad parameters are refused with their name") {
    water::parameters wp;
    wp.density = -1.0;
    CHECK_THROWS_WITH_AS(water{wp}, doctest::Contains("water density"), floe::invalid_argument);
    wp = {};
    wp.heave_drag = -0.1;
    CHECK_THROWS_WITH_AS(water{wp}, doctest::Contains("heave drag"), floe::invalid_argument);
    wp = {};
    wp.current[0] = std::nan("");
    CHECK_THROWS_WITH_AS(water{wp}, doctest::Contains("current"), floe::invalid_argument);
}

} // TEST_SUITE
