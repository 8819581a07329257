// SPDX-License-Identifier: MIT
/// @file
/// Bond cross-sections (core/bond_section.hpp) as the two dimension policies give them, against
/// the section properties of their shapes written out here: in 2D the paper's cuboid of width
/// 2 R_b (in the plane) and thickness h_b = h_d (eqs. 5-14), in 3D a cylinder of radius R_b
/// (Potyondy & Cundall 2004). Bond stiffness and beam-theory stress scale with these, so a
/// wrong factor here is a wrong bond everywhere. Each property is also checked against a sum
/// over a grid of the section, which knows nothing of the closed forms.
#include <floe/core/disk2d.hpp>
#include <floe/core/sphere3d.hpp>

#include <doctest/doctest.h>

#include <cmath>
#include <limits>
#include <numbers>

namespace {

/// `expected` within `tol` relative (doctest's Approx adds 1 to the scale by default, which
/// would pass any two values as small as these).
[[nodiscard]] doctest::Approx near(double expected, double tol) {
    return doctest::Approx(expected).epsilon(tol).scale(0.0);
}

/// Closed forms of the scalar against the policy's: a few roundings of S in either order.
template <class S>
constexpr double formula_tol = 16 * std::numeric_limits<S>::epsilon();
/// Midpoint rule on a 400 x 400 grid of the section: a rectangle's moments are off by about
/// (1 / 400)^2, a disk's by about 2e-4 from the cells its edge cuts.
constexpr double grid_tol = 1e-3;

/// Area and second moments of a section shape, summed over a grid of cells across it; y is
/// the in-plane direction across the bond (the bending a 2D model resolves), z the other.
struct moments {
    double area = 0.0, i_yy = 0.0, i_zz = 0.0; // i_yy = int z^2 dA (bending about y), i_zz = int y^2 dA
};
template <class Inside>
moments grid_sum(double half_y, double half_z, Inside&& inside) {
    const int n = 400;
    const double dy = 2.0 * half_y / n, dz = 2.0 * half_z / n;
    moments m;
    for (int a = 0; a < n; ++a)
        for (int b = 0; b < n; ++b) {
            const double y = -half_y + (a + 0.5) * dy, z = -half_z + (b + 0.5) * dz;
            if (!inside(y, z)) continue;
            m.area += dy * dz;
            m.i_zz += y * y * dy * dz;
            m.i_yy += z * z * dy * dz;
        }
    return m;
}

} // namespace

TEST_SUITE("core") {

TEST_CASE_TEMPLATE("bond_section: the 2D cuboid has S = 2 R h and I = h (2R)^3 over 12 in the plane", S, float,
                   double) {
    const double h = 0.07, r = 0.004;
    const floe::bond_section<S> s = floe::disk2d<S>(S(h)).section(S(r));
    const double w = 2.0 * r; // the section's width in the plane
    CHECK(double(s.area) == near(w * h, formula_tol<S>));
    CHECK(double(s.i_bend) == near(h * w * w * w / 12.0, formula_tol<S>));
    CHECK(double(s.i_out) == near(w * h * h * h / 12.0, formula_tol<S>));
    // perpendicular axes: J = I_y + I_z
    CHECK(double(s.j_polar) == near(h * w * w * w / 12.0 + w * h * h * h / 12.0, formula_tol<S>));
    CHECK(s.half_width == S(r)); // the outer fibre in the plane
}

TEST_CASE_TEMPLATE("bond_section: the 3D cylinder has A = pi R^2 and I = pi R^4 over 4 and J = 2 I", S, float, double) {
    const double r = 0.004, pi = std::numbers::pi;
    const floe::bond_section<S> s = floe::sphere3d<S>::section(S(r));
    CHECK(double(s.area) == near(pi * r * r, formula_tol<S>));
    CHECK(double(s.i_bend) == near(pi * r * r * r * r / 4.0, formula_tol<S>));
    CHECK(s.i_out == s.i_bend); // round: every bending axis alike
    CHECK(double(s.j_polar) == near(pi * r * r * r * r / 2.0, formula_tol<S>));
    CHECK(s.half_width == S(r));
}

TEST_CASE("bond_section: both sections match the sums over a grid of their shapes") {
    const double h = 0.07, r = 0.004;
    const auto cuboid = floe::disk2d<double>(h).section(r);
    const auto box = grid_sum(r, 0.5 * h, [](double, double) { return true; });
    CHECK(cuboid.area == near(box.area, grid_tol));
    CHECK(cuboid.i_bend == near(box.i_zz, grid_tol));
    CHECK(cuboid.i_out == near(box.i_yy, grid_tol));
    CHECK(cuboid.j_polar == near(box.i_yy + box.i_zz, grid_tol));

    const auto cylinder = floe::sphere3d<double>::section(r);
    const auto disk = grid_sum(r, r, [r](double y, double z) { return y * y + z * z < r * r; });
    CHECK(cylinder.area == near(disk.area, grid_tol));
    CHECK(cylinder.i_bend == near(disk.i_zz, grid_tol));
    CHECK(cylinder.i_out == near(disk.i_yy, grid_tol));
    CHECK(cylinder.j_polar == near(disk.i_yy + disk.i_zz, grid_tol));
}

TEST_CASE("bond_section: the in-plane properties scale with R_b as a beam's do") {
    // 2D: width 2 R, so S ~ R, I_z ~ R^3, I_x ~ R; 3D: A ~ R^2, I ~ R^4
    const floe::disk2d<double> dim(0.07);
    const auto a = dim.section(0.002), b = dim.section(0.004);
    CHECK(b.area == near(2.0 * a.area, formula_tol<double>));
    CHECK(b.i_bend == near(8.0 * a.i_bend, formula_tol<double>));
    CHECK(b.i_out == near(2.0 * a.i_out, formula_tol<double>));
    const auto c = floe::sphere3d<double>::section(0.002), d = floe::sphere3d<double>::section(0.004);
    CHECK(d.area == near(4.0 * c.area, formula_tol<double>));
    CHECK(d.i_bend == near(16.0 * c.i_bend, formula_tol<double>));
    CHECK(d.j_polar == near(16.0 * c.j_polar, formula_tol<double>));
}

} // TEST_SUITE
