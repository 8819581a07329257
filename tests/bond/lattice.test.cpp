// SPDX-License-Identifier: MIT
/// @file
/// A bonded hexagonal (triangular) lattice of equal disks (scene::hex_sites, every touching
/// pair bonded by bond_touching) under homogeneous strain: the virial stress of the parallel
/// bonds against the elastic constants of the lattice, at several strain directions (the
/// triangular lattice is isotropic), and the affine deformation as the lattice's equilibrium.
///
/// Elastic constants (derived here; SI, per unit thickness, N/m). Each bond of direction n,
/// length d, is a normal spring k_n = k_bn S_b and a shear spring k_s = k_bt S_b on the relative
/// displacement of the bond centre, plus a bending spring on the relative rotation. Under a
/// homogeneous strain eps (symmetric) with the particles not rotating, a bond's normal and shear
/// displacements are d n.eps.n and d t.eps.n (t = z x n) and it bends not at all, so the energy
/// per unit area is, with 3 bonds per site and A_cell = (sqrt 3 / 2) d^2 per site,
///   W = (d^2 / (2 A_cell)) sum_{n = 0, 60, 120 deg} [k_n (n.eps.n)^2 + k_s (t.eps.n)^2].
/// With sum n_x^4 = sum n_y^4 = 9/8 and sum n_x^2 n_y^2 = 3/8 over the three directions, and
/// t.eps.n = n_x n_y (eps_yy - eps_xx) + eps_xy (n_x^2 - n_y^2):
///   C11 = (2/sqrt 3)(9 k_n + 3 k_s)/8 = (3 k_n + k_s) sqrt 3 / 4,
///   C12 = (2/sqrt 3)(3 k_n - 3 k_s)/8 = (k_n - k_s) sqrt 3 / 4,
///   nu = C12 / C11 = (k_n - k_s) / (3 k_n + k_s),
///   E_2D = C11 - C12^2 / C11 = 2 sqrt 3 k_n (k_n + k_s) / (3 k_n + k_s),   E_3D = E_2D / h_d.
/// Checks: k_s = 0 gives the central-force lattice E = 2 k_n / sqrt 3, nu = 1/3; k_s = k_n makes
/// each bond an isotropic spring (k/2)|du|^2, W = (sqrt 3 / 2) k eps_xx^2, so nu = 0 and
/// E = sqrt 3 k. (The form 2 k_n (k_n + 3 k_s) / (sqrt 3 (3 k_n + k_s)) gives 2 k / sqrt 3 there:
/// it is not this lattice's modulus.) For the paper's bond (k_s = k_n / 2, k_n = E_b h_d for
/// equal disks) E_3D = (3 sqrt 3 / 3.5) E_b = 1.485 E_b and nu = 1/7.
///
/// Why the affine field with the rotations held is the relaxed answer: every site of a Bravais
/// lattice is a centre of inversion, so under homogeneous strain the bonds at +n and -n pull
/// equally and opposite and no site is pushed off its affine place; their shear forces give
/// torques of the same sign, but summed over the three directions the torque is proportional to
/// sum n_x n_y = 0 and sum (n_x^2 - n_y^2) = 0, so the particles do not rotate either. The last
/// test case checks exactly that with free interior particles.
#include "bond_support.hpp"

#include <floe/floe.hpp>
#include <floe/scene/lattice.hpp>

#include <doctest/doctest.h>

#include <cmath>
#include <cstddef>
#include <numbers>
#include <vector>

namespace {

using namespace floe_bond_test;
using Dim = floe::disk2d<double>;
using floe::motion;
using floe_test::rel_err;

/// The strain is 1e-5: geometric nonlinearity (the bond axes turn and stretch) is of that order
/// relative; the rest is round-off.
constexpr double modulus_tol = 1e-4;
/// A bonded lattice deformed affinely stays affine up to round-off in the force sums and
/// second-order (eps^2) torques: relative to the affine displacement.
constexpr double affine_tol = 1e-6;

constexpr double d = 0.01; // m, particle diameter = lattice spacing
constexpr double strain = 1e-5;
constexpr double lattice_dt = 1e-6; // s (all particles driven: no stability limit)
constexpr std::size_t strain_steps = 10;

/// The analytic constants of the lattice of equal disks of diameter d (k_n = k_bn S_b,
/// k_s = k_bt S_b; see the file comment).
struct lattice_constants {
    double kn, ks, c11, c12, e2d, nu;
};
lattice_constants lattice_theory() {
    const auto b = bond_of<Dim>(d / 2, d / 2);
    lattice_constants c{};
    c.kn = b.kn_area();
    c.ks = b.kt_area();
    const double s3 = std::sqrt(3.0);
    c.c11 = (3.0 * c.kn + c.ks) * s3 / 4.0;
    c.c12 = (c.kn - c.ks) * s3 / 4.0;
    c.e2d = 2.0 * s3 * c.kn * (c.kn + c.ks) / (3.0 * c.kn + c.ks);
    c.nu = (c.kn - c.ks) / (3.0 * c.kn + c.ks);
    return c;
}

/// A lattice of `rows` x `per_row` disks, all added with motion m; every touching pair bonded.
struct lattice {
    bonded_sim<Dim> sim = make_sim<Dim>();
    std::vector<floe::scene::site> sites;
    std::vector<Eigen::Vector2d> x0; ///< reference positions, by index
    Eigen::Vector2d centre = Eigen::Vector2d::Zero();
    std::size_t bonds_made = 0;

    lattice(std::size_t rows, std::size_t per_row) : sites(floe::scene::hex_sites(rows, per_row, 1, d)) {
        for (const auto& s : sites) {
            add(sim, vec<Dim>(s.x, s.y), d / 2, motion::driven);
            x0.emplace_back(s.x, s.y);
            centre += x0.back() / double(sites.size());
        }
        bonds_made = floe::scene::bond_touching(sim);
    }
    /// Bonds expected: n_r - 1 along each row, and two per site of every shorter (odd) row to each
    /// neighbouring full row.
    [[nodiscard]] static std::size_t expected_bonds(std::size_t rows, std::size_t per_row) {
        std::size_t n = 0;
        for (std::size_t r = 0; r < rows; ++r) n += (r % 2 == 0 ? per_row : per_row - 1) - 1;
        return n + (rows - 1) * 2 * (per_row - 1);
    }
};

/// The force bond b puts on its second particle, from the stored state and the documented
/// conventions: F_n tension positive along n from first to second, the 2D shear force along
/// t = z x n on the second particle.
Eigen::Vector2d bond_force_on_second(const bonded_sim<Dim>& sim, std::size_t b) {
    const auto& bs = sim.bonds();
    const auto& ps = sim.particles();
    const Eigen::Vector2d dvec = ps.position(bs.second()[b]) - ps.position(bs.first()[b]);
    const Eigen::Vector2d n = dvec / dvec.norm(), t(-n[1], n[0]);
    return -double(floe_test::bond_history(bs, floe_test::bond_field::normal)[b]) * n + double(floe_test::bond_history(bs, floe_test::bond_field::shear, 0)[b]) * t;
}

/// Virial stress (tension positive, N/m) of the bonds whose centre lies in the reference window
/// [x_lo, x_lo + w) x [y_lo, y_lo + h): sigma = -(1 / (w h)) sum d (x) f_second.
struct window_stress {
    Eigen::Matrix2d sigma = Eigen::Matrix2d::Zero();
    std::size_t bonds = 0;
};
window_stress virial(const lattice& lat, double x_lo, double w, double y_lo, double h) {
    window_stress out;
    const auto& bs = lat.sim.bonds();
    const auto& ps = lat.sim.particles();
    for (std::size_t b = 0; b < bs.size(); ++b) {
        const std::size_t i = bs.first()[b], j = bs.second()[b];
        const Eigen::Vector2d mid = 0.5 * (lat.x0[i] + lat.x0[j]);
        if (mid[0] < x_lo || mid[0] >= x_lo + w || mid[1] < y_lo || mid[1] >= y_lo + h) continue;
        const Eigen::Vector2d dvec = ps.position(j) - ps.position(i);
        out.sigma -= dvec * bond_force_on_second(lat.sim, b).transpose();
        ++out.bonds;
    }
    out.sigma /= w * h;
    return out;
}

} // namespace

TEST_SUITE("bond") {

TEST_CASE("bonded lattice: bond_touching bonds every touching pair of hex_sites once") {
    for (std::size_t rows : {1u, 2u, 7u}) {
        for (std::size_t per_row : {2u, 5u}) {
            CAPTURE(rows);
            CAPTURE(per_row);
            lattice lat(rows, per_row);
            CHECK(lat.bonds_made == lattice::expected_bonds(rows, per_row));
            CHECK(lat.sim.bonds().size() == lat.bonds_made);
            // all at distance d, first index below second
            const auto& bs = lat.sim.bonds();
            for (std::size_t b = 0; b < bs.size(); ++b) {
                CHECK(bs.first()[b] < bs.second()[b]);
                CHECK(rel_err((lat.x0[bs.second()[b]] - lat.x0[bs.first()[b]]).norm(), d) < 1e-12);
            }
        }
    }
}

TEST_CASE("bonded lattice: uniaxial strain gives the triangular-lattice C11 and C12 in every direction") {
    constexpr std::size_t rows = 24, per_row = 24;
    const auto th = lattice_theory();
    // The window: 12 d wide, 12 rows (6 periods of 2 rows, sqrt 3 d) high, set off by d/8 and a
    // quarter row from the bond centres (on multiples of d/4 in x and half rows in y), so that it
    // holds exactly W H / A_cell centres of each of the three bond directions.
    const double dy = d * std::sqrt(3.0) / 2.0;
    const double w = 12.0 * d, h = 12.0 * dy;
    const double x_lo = 6.0 * d + d / 8.0, y_lo = d / 2.0 + 6.0 * dy + dy / 4.0;
    const auto in_window = std::size_t(std::lround(3.0 * w * h / (dy * d)));

    for (double deg : {0.0, 15.0, 30.0, 90.0}) {
        CAPTURE(deg);
        lattice lat(rows, per_row);
        REQUIRE(lat.bonds_made == lattice::expected_bonds(rows, per_row));
        const double a = deg * pi / 180.0;
        const Eigen::Vector2d e(std::cos(a), std::sin(a)), p(-e[1], e[0]);
        // every particle driven along the affine field v = (strain rate) e e^T (x - c)
        const Eigen::Matrix2d grad = strain / (double(strain_steps) * lattice_dt) * e * e.transpose();
        auto& ps = lat.sim.particles();
        for (std::size_t i = 0; i < ps.size(); ++i) ps.set_velocity(i, grad * (lat.x0[i] - lat.centre));
        lat.sim.set_time_step(lattice_dt);
        lat.sim.step(strain_steps);

        const auto st = virial(lat, x_lo, w, y_lo, h);
        CHECK(st.bonds == in_window);
        const double s_ee = e.dot(st.sigma * e), s_pp = p.dot(st.sigma * p), s_ep = e.dot(st.sigma * p);
        CAPTURE(s_ee / strain);
        CAPTURE(s_pp / strain);
        CHECK(rel_err(s_ee / strain, th.c11) < modulus_tol);
        CHECK(rel_err(s_pp / strain, th.c12) < modulus_tol);
        CHECK(std::abs(s_ep) < modulus_tol * th.c11 * strain);
        // the virial stress is symmetric: the bond moments and the shear arms balance
        CHECK(std::abs(st.sigma(0, 1) - st.sigma(1, 0)) < modulus_tol * th.c11 * strain);

        // the modulus and Poisson ratio these give, and the 3D-equivalent modulus
        const double c11 = s_ee / strain, c12 = s_pp / strain;
        CHECK(rel_err(c11 - c12 * c12 / c11, th.e2d) < modulus_tol);
        CHECK(rel_err(c12 / c11, th.nu) < modulus_tol);
        CHECK(rel_err((c11 - c12 * c12 / c11) / floe_test::thickness, 3.0 * std::sqrt(3.0) / 3.5 * bond_modulus) <
              modulus_tol);
    }
}

TEST_CASE("bonded lattice: the stress reconstruction is the force the bond loop applies") {
    // the virial above rebuilds each bond's force from the store; the particles' forces are
    // the sums of the same forces (a boundary particle's do not cancel)
    lattice lat(6, 6);
    auto& ps = lat.sim.particles();
    for (std::size_t i = 0; i < ps.size(); ++i)
        ps.set_velocity(i, Eigen::Vector2d(0.3 * (lat.x0[i] - lat.centre)[0] + 0.1 * (lat.x0[i] - lat.centre)[1],
                                           -0.2 * (lat.x0[i] - lat.centre)[1]));
    lat.sim.set_time_step(lattice_dt);
    lat.sim.step(strain_steps);
    std::vector<Eigen::Vector2d> sum(ps.size(), Eigen::Vector2d::Zero());
    const auto& bs = lat.sim.bonds();
    double scale = 0.0;
    for (std::size_t b = 0; b < bs.size(); ++b) {
        const Eigen::Vector2d f = bond_force_on_second(lat.sim, b);
        sum[bs.second()[b]] += f;
        sum[bs.first()[b]] -= f;
        scale = std::max(scale, f.norm());
    }
    REQUIRE(scale > 0.0);
    for (std::size_t i = 0; i < ps.size(); ++i) CHECK((Eigen::Vector2d(ps.force(i)) - sum[i]).norm() < 1e-9 * scale);
}

TEST_CASE("bonded lattice: free interior particles follow the affine deformation without rotating") {
    constexpr std::size_t rows = 20, per_row = 20;
    lattice lat(rows, per_row);
    auto& ps = lat.sim.particles();
    // the outer two rings driven along the field, the interior free and started on it
    const double lo_x = 1.6 * d, hi_x = double(per_row) * d - 1.6 * d;
    const double lo_y = 1.6 * d, hi_y = floe::scene::hex_height(rows, d) - 1.6 * d;
    std::size_t free_count = 0;
    for (std::size_t i = 0; i < ps.size(); ++i)
        if (lat.x0[i][0] > lo_x && lat.x0[i][0] < hi_x && lat.x0[i][1] > lo_y && lat.x0[i][1] < hi_y) {
            ps.set_motion(i, motion::free);
            ++free_count;
        }
    REQUIRE(free_count > 200);
    const double dt = lat.sim.set_time_step_fraction(0.5);
    constexpr std::size_t steps = 2000;
    // a general strain: stretch, contraction and shear at once, of order 1e-5 at the end
    const Eigen::Matrix2d rate =
        (Eigen::Matrix2d() << 1.0, 0.4, 0.4, -0.6).finished() * (strain / (double(steps) * dt));
    for (std::size_t i = 0; i < ps.size(); ++i) ps.set_velocity(i, rate * (lat.x0[i] - lat.centre));
    lat.sim.step(steps);

    const double t = double(steps) * dt;
    double max_disp = 0.0, max_dev = 0.0, max_v = 0.0, max_w = 0.0;
    for (std::size_t i = 0; i < ps.size(); ++i) {
        const Eigen::Vector2d u = t * rate * (lat.x0[i] - lat.centre);
        max_disp = std::max(max_disp, u.norm());
        max_v = std::max(max_v, (rate * (lat.x0[i] - lat.centre)).norm());
        if (ps.motions()[i] != motion::free) continue;
        max_dev = std::max(max_dev, (Eigen::Vector2d(ps.position(i)) - lat.x0[i] - u).norm());
        max_w = std::max(max_w, std::abs(double(ps.omega(0)[i])));
    }
    CAPTURE(max_dev / max_disp);
    CAPTURE(max_w * d / max_v);
    CHECK(max_dev < affine_tol * max_disp);
    CHECK(max_w * d / 2 < affine_tol * max_v);
    // and the lattice was loaded: a bond force of the order k_n eps d
    const auto th = lattice_theory();
    double max_fn = 0.0;
    for (std::size_t b = 0; b < lat.sim.bonds().size(); ++b)
        max_fn = std::max(max_fn, std::abs(double(floe_test::bond_history(lat.sim.bonds(), floe_test::bond_field::normal)[b])));
    CHECK(max_fn > 0.1 * th.kn * t * rate.norm() * d);
}

} // TEST_SUITE
