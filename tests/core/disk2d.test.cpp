// SPDX-License-Identifier: MIT
/// @file
/// The 2D dimension policy (core/disk2d.hpp): a disk's mass and moment of inertia against their
/// closed forms and against a sum over thin rings (so that a wrong factor in both the header and
/// the closed form written here still shows), the out-of-plane cross product and moment on
/// vectors whose answer is known, the angle update, and the thickness check where it enters.
/// Float and double alike: the scalar comes from the policy.
#include <floe/core/disk2d.hpp>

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
/// Midpoint rule over 2000 rings: relative error about (1 / 2000)^2 / 4 for r^3.
constexpr double ring_sum_tol = 1e-6;

} // namespace

TEST_SUITE("core") {

TEST_CASE_TEMPLATE("disk2d: mass is rho h pi r^2 and inertia m r^2 over 2", S, float, double) {
    const floe::disk2d<S> dim(S(0.05));
    const double rho = 920.0, r = 0.004, h = 0.05;
    const double m = rho * h * std::numbers::pi * r * r;
    CHECK(double(dim.mass(S(rho), S(r))) == near(m, formula_tol<S>));
    CHECK(double(floe::disk2d<S>::inertia(S(m), S(r))) == near(0.5 * m * r * r, formula_tol<S>));
    // twice the radius: four times the mass, sixteen times the inertia
    const S m2 = dim.mass(S(rho), S(2 * r));
    CHECK(double(m2) == near(4.0 * m, formula_tol<S>));
    CHECK(double(floe::disk2d<S>::inertia(m2, S(2 * r))) == near(8.0 * m * r * r, formula_tol<S>));
}

TEST_CASE("disk2d: mass and inertia match the sum over thin rings of the disk") {
    const floe::disk2d<double> dim(0.07);
    const double rho = 920.0, r = 0.01;
    const int rings = 2000;
    const double dr = r / rings;
    double m = 0.0, inertia = 0.0;
    for (int k = 0; k < rings; ++k) {
        const double rk = (k + 0.5) * dr, dm = rho * 0.07 * 2.0 * std::numbers::pi * rk * dr;
        m += dm;
        inertia += dm * rk * rk; // about the out-of-plane axis: every point of a ring at rk
    }
    const double mass = dim.mass(rho, r);
    CHECK(mass == near(m, ring_sum_tol));
    CHECK(floe::disk2d<double>::inertia(mass, r) == near(inertia, ring_sum_tol));
}

TEST_CASE("disk2d: cross and moment are the out-of-plane products") {
    using D = floe::disk2d<double>;
    using V = D::vector;
    using A = D::angular;
    // (0, 0, w) x (x, y, 0) = (-w y, w x, 0)
    const V c = D::cross(A(2.0), V(3.0, -5.0));
    CHECK(c[0] == 10.0);
    CHECK(c[1] == 6.0);
    // it is perpendicular to r and |w| |r| long
    CHECK(c.dot(V(3.0, -5.0)) == 0.0);
    CHECK(c.norm() == near(2.0 * std::sqrt(34.0), formula_tol<double>));
    // z of r x f; a force along r has no moment
    CHECK(D::moment(V(1.0, 0.0), V(0.0, 4.0))[0] == 4.0);
    CHECK(D::moment(V(0.0, 1.0), V(4.0, 0.0))[0] == -4.0);
    CHECK(D::moment(V(2.0, 3.0), V(4.0, 6.0))[0] == 0.0);
}

TEST_CASE("disk2d: the angle advances by omega dt from the identity orientation") {
    using D = floe::disk2d<double>;
    CHECK(D::identity_orientation()[0] == 0.0);
    double theta[2] = {0.0, 1.0};
    const double omega[2] = {0.0, 3.0};
    double* q[1] = {theta};
    const double* w[1] = {omega};
    for (int n = 0; n < 4; ++n) D::rotate(q, 1, w, 0.25);
    CHECK(theta[1] == 4.0); // 1 + 4 * 3 * 0.25, exact in binary
    CHECK(theta[0] == 0.0); // only the particle asked for
}

TEST_CASE("disk2d: a thickness that is not a finite positive number is refused by name") {
    const double nan = std::numeric_limits<double>::quiet_NaN(), inf = std::numeric_limits<double>::infinity();
    for (const double h : {0.0, -0.07, nan, inf}) {
        CAPTURE(h);
        CHECK_THROWS_WITH_AS(floe::disk2d<double>{h}, doctest::Contains("thickness"), floe::invalid_argument);
    }
    CHECK_NOTHROW(floe::disk2d<double>{1e-6});
}

} // TEST_SUITE
