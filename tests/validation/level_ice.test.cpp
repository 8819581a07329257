// SPDX-License-Identifier: MIT
// The level-ice ladder against closed-form theory (docs/ice-structure.md):
//   V0  a sheet built by scene::build_level_ice floats at rho_i / rho_w and settles unbroken;
//   V1  a long floating sheet under a point load deflects as a beam on an elastic foundation
//       (Hetenyi): w = 2 P beta / k at a free end with the e^(-beta x) cos(beta x) profile,
//       P beta / (2 k) in the middle, beta = (k / 4 E I)^(1/4), E the lattice's own bending
//       modulus (scene::bending_ratios) and k its water-plane stiffness per length;
//   V2  under a growing end load it breaks at P_b = sigma_f b h^2 beta / (6 * 0.3224), at
//       pi / (4 beta) from the load.
// A scaled sheet (h = 0.1 m, d = 0.025 m, E = 10 MPa: 1 / beta = 0.7 m) keeps the runs short;
// the theory has no scale of its own, so the check is the same as at sea-ice sizes.
#include "../support/test_support.hpp"

#include <floe/floe.hpp>
#include <floe/scene/level_ice.hpp>

#include <doctest/doctest.h>

#include <cmath>
#include <cstddef>
#include <cstdlib>
#include <fstream>
#include <string>
#include <numbers>
#include <vector>

namespace {

using Dim = floe::disk2d<double>;
using model = floe::model<Dim, floe::contact::hertz, floe::bond::parallel_bond, floe::integrate::velocity_verlet,
                          floe::field::water>;
using Sim = floe::simulation<model>;

constexpr double g = 9.81, rho_i = 900.0, rho_w = 1025.0;
constexpr double youngs = 1e7, h_ice = 0.1, d = 0.025, b = 1.0; // b: the width of the 2D section

/// A floating sheet of `lengths` characteristic lengths with bonds of strength `sigma_f`.
struct sheet {
    Sim sim;
    floe::scene::level_ice ice;
    double k = 0.0, ei = 0.0, beta = 0.0;
    sheet(double lengths, double sigma_f, bool hold)
        : sim(Dim(b), floe::contact::hertz{},
              floe::bond::parallel_bond{floe::scene::calibrated_bond(2, youngs, sigma_f, lattice_h() / d)}) {
        sim.add_material({rho_i, youngs, 0.3});
        const double h = lattice_h();
        ei = youngs * b * h * h * h / 12.0;
        floe::scene::level_ice_spec spec;
        spec.thickness = h_ice;
        spec.d = d;
        spec.rho_w = rho_w;
        spec.length = lengths * std::pow(4.0 * ei / (rho_w * g * b), 0.25);
        spec.hold_far_end = hold;
        ice = floe::scene::build_level_ice(sim, spec);
        sim.set_gravity({0.0, -g});
        floe::field::water::parameters wp;
        wp.density = rho_w;
        wp.linear_heave = wp.linear_drag = wp.linear_rotational = 10.0; // settle quickly
        sim.field<floe::field::water>() = floe::field::water(wp);
        sim.set_local_damping(0.3);
        sim.set_time_step(0.4 * sim.critical_time_step());
        // the lattice's water-plane stiffness per length: rho_w g dV/dz of the particles cut by the line
        double wp_area = 0.0;
        for (std::size_t i = 0; i < sim.particles().size(); ++i)
            wp_area += floe::field::water::part_of(sim.particles(), i, 0.0).waterplane;
        k = rho_w * g * wp_area / (ice.front - ice.back);
        beta = std::pow(k / (4.0 * ei), 0.25);
    }
    static double lattice_h() { return floe::scene::hex_height(floe::scene::rows_for_height(h_ice, d), d); }
    /// The top-row particle nearest x.
    [[nodiscard]] std::size_t top_particle_at(double x) const {
        const auto& p = sim.particles();
        std::size_t best = 0;
        double best_score = 1e300;
        for (std::size_t i = 0; i < p.size(); ++i) {
            if (p.x(1)[i] < ice.top - 0.6 * d) continue;
            const double s = std::abs(p.x(0)[i] - x);
            if (s < best_score) best_score = s, best = i;
        }
        return best;
    }
    /// The mean height of the particles within d/2 of x (the section's mean deflection).
    [[nodiscard]] double height_at(double x) const {
        const auto& p = sim.particles();
        double s = 0.0;
        int n = 0;
        for (std::size_t i = 0; i < p.size(); ++i)
            if (std::abs(p.x(0)[i] - x) < 0.51 * d) s += p.x(1)[i], ++n;
        return s / n;
    }
    void run(double seconds) { sim.step(std::size_t(seconds / sim.time_step())); }
};

} // namespace

TEST_SUITE("validation") {

TEST_CASE("level ice V0: the sheet floats at rho_i / rho_w and settles unbroken") {
    sheet s(4.0, 3e3, true);
    const double start = s.height_at(s.ice.front - 0.5 * d);
    s.run(1.0);
    const auto& p = s.sim.particles();
    double v_sub = 0.0;
    for (std::size_t i = 0; i < p.size(); ++i) v_sub += floe::field::water::part_of(p, i, 0.0).volume;
    const double v_all = double(p.size()) * std::numbers::pi * d * d / 4.0 * b;
    CHECK(v_sub / v_all == doctest::Approx(rho_i / rho_w).epsilon(0.01));
    CHECK(s.sim.breaks().empty());
    CHECK(std::abs(s.height_at(s.ice.front - 0.5 * d) - start) < 0.01 * d); // built at its draft
    CHECK(s.ice.rows == 4);
    CHECK(s.ice.h_over_d == doctest::Approx(3.598).epsilon(1e-3));
}

/// Two equal sheets of `lengths` characteristic lengths settled 2 s, one carrying `load` N on
/// its top particle nearest `where` of the way from its front to its far end; `w(x)`: how much
/// lower the loaded one lies at x.
struct loaded_pair {
    sheet unloaded, loaded;
    double x_load = 0.0;
    loaded_pair(double lengths, double load, double where) : unloaded(lengths, 1e9, false), loaded(lengths, 1e9, false) {
        const double x = loaded.ice.front - 0.5 * d - where * (loaded.ice.front - loaded.ice.back - d);
        const std::size_t i = loaded.top_particle_at(x);
        auto& p = loaded.sim.particles();
        p.set_mass(i, p.mass()[i] + load / g);
        loaded.sim.refresh();
        unloaded.run(2.0);
        loaded.run(2.0);
        x_load = p.x(0)[i];
    }
    [[nodiscard]] double w(double x) const { return unloaded.height_at(x) - loaded.height_at(x); }
};

TEST_CASE("level ice V1: a point load at the free end deflects the sheet as Hetenyi's beam") {
    const double load = 1.0; // N over b = 1 m
    const loaded_pair s(6.0, load, 0.0);
    const double beta = s.loaded.beta, k = s.loaded.k;
    const double w0 = s.w(s.x_load);
    CHECK(w0 == doctest::Approx(2.0 * load * beta / k).epsilon(0.05));
    // the profile: e^(-beta x) cos(beta x), against the end value
    for (double bx : {0.5, 1.0, 2.0})
        CHECK(s.w(s.x_load - bx / beta) / w0 == doctest::Approx(std::exp(-bx) * std::cos(bx)).epsilon(0.05).scale(0.05));
    CHECK(k == doctest::Approx(rho_w * g * b).epsilon(0.02)); // the lattice's k is near the continuum's
    // the whole profile for docs/ice-structure.md's plot (scripts/ice-ladder-plot.sh sets the directory)
    if (const char* dir = std::getenv("FLOE_LADDER_DIR")) {
        std::ofstream out(std::string(dir) + "/v1_profile.csv");
        REQUIRE(out);
        out << "beta_x,w_over_w0,hetenyi\n";
        for (double bx = 0.0; bx <= 5.0; bx += d * beta)
            out << bx << ',' << s.w(s.x_load - bx / beta) / w0 << ',' << std::exp(-bx) * std::cos(bx) << '\n';
    }
}

TEST_CASE("level ice V1: a point load in the middle deflects the sheet by P beta / (2 k)") {
    const double load = 1.0;
    const loaded_pair s(8.0, load, 0.5);
    CHECK(s.w(s.x_load) == doctest::Approx(load * s.loaded.beta / (2.0 * s.loaded.k)).epsilon(0.05));
}

TEST_CASE("level ice V2: a growing end load breaks the floating sheet at Hetenyi's moment") {
    const double sigma_f = 3e3; // sigma_f / E = 3e-4, as sea ice
    sheet s(5.0, sigma_f, false);
    const double h = sheet::lattice_h();
    const double p_b = sigma_f * b * h * h * s.beta / (6.0 * 0.3224);
    const double x_load = s.ice.front - 0.5 * d;
    const std::size_t i = s.top_particle_at(x_load);
    auto& p = s.sim.particles();
    const double m0 = p.mass()[i];
    const double xi = p.x(0)[i];
    s.run(0.5); // settle
    // the load grows at 2 p_b per 10 s, in steps of 1 % of p_b
    double load = 0.0;
    const double ramp = 2.0 * p_b / 10.0;
    while (s.sim.breaks().empty() && load < 2.0 * p_b) {
        load += 0.01 * p_b;
        p.set_mass(i, m0 + load / g);
        s.sim.refresh();
        s.run(0.01 * p_b / ramp);
    }
    REQUIRE_FALSE(s.sim.breaks().empty());
    CHECK(load == doctest::Approx(p_b).epsilon(0.15));
    const double crack = xi - s.sim.breaks().front().position[0];
    const double expected = std::numbers::pi / (4.0 * s.beta);
    CHECK(std::abs(crack - expected) < 0.15 * expected + d);
}

} // TEST_SUITE
