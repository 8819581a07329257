// SPDX-License-Identifier: MIT
/// @file
/// The 3D dimension policy (core/sphere3d.hpp): a sphere's mass and moment of inertia against
/// their closed forms and against a sum over thin shells, the cross product and moment on the
/// unit vectors, and the quaternion update, whose result for a constant spin about a fixed axis
/// is known exactly: each step turns the half angle by atan(omega dt / 2), so after n steps
/// q = (cos(n atan(omega dt / 2)), 0, 0, sin(...)) for a spin about z, which approaches the
/// exact rotation omega t to third order in dt per step.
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
/// Midpoint rule over 2000 shells: relative error about (1 / 2000)^2 for r^4.
constexpr double shell_sum_tol = 1e-6;
/// 1000 quaternion updates, each a few roundings off the closed form of the update.
constexpr double quaternion_tol = 1e-12;

} // namespace

TEST_SUITE("core") {

TEST_CASE_TEMPLATE("sphere3d: mass is 4 over 3 pi r^3 rho and inertia 2 over 5 m r^2", S, float, double) {
    const double rho = 920.0, r = 0.004;
    const double m = 4.0 / 3.0 * std::numbers::pi * r * r * r * rho;
    CHECK(double(floe::sphere3d<S>::mass(S(rho), S(r))) == near(m, formula_tol<S>));
    CHECK(double(floe::sphere3d<S>::inertia(S(m), S(r))) == near(0.4 * m * r * r, formula_tol<S>));
    // twice the radius: eight times the mass
    CHECK(double(floe::sphere3d<S>::mass(S(rho), S(2 * r))) == near(8.0 * m, formula_tol<S>));
}

TEST_CASE("sphere3d: mass and inertia match the sum over thin shells of the sphere") {
    const double rho = 920.0, r = 0.01;
    const int shells = 2000;
    const double dr = r / shells;
    double m = 0.0, inertia = 0.0;
    for (int k = 0; k < shells; ++k) {
        const double rk = (k + 0.5) * dr, dm = rho * 4.0 * std::numbers::pi * rk * rk * dr;
        m += dm;
        inertia += 2.0 / 3.0 * rk * rk * dm; // a thin shell's moment about a diameter
    }
    const double mass = floe::sphere3d<double>::mass(rho, r);
    CHECK(mass == near(m, shell_sum_tol));
    CHECK(floe::sphere3d<double>::inertia(mass, r) == near(inertia, shell_sum_tol));
}

TEST_CASE("sphere3d: cross is right-handed and moment is r x f") {
    using D = floe::sphere3d<double>;
    using V = D::vector;
    const V x = V::UnitX(), y = V::UnitY(), z = V::UnitZ();
    CHECK(D::cross(x, y) == z);
    CHECK(D::cross(y, z) == x);
    CHECK(D::cross(z, x) == y);
    CHECK(D::cross(y, x) == -z);
    const V a(1.0, -2.0, 3.0), b(4.0, 0.5, -1.0);
    const V axb(0.5, 13.0, 8.5); // (a1 b2 - a2 b1, a2 b0 - a0 b2, a0 b1 - a1 b0), exact in binary
    CHECK(D::cross(a, b) == axb);
    CHECK(D::cross(a, b).dot(a) == 0.0);
    CHECK(D::moment(a, b) == axb);
    CHECK(D::moment(a, 2.0 * a) == V::Zero()); // a force along the arm has no moment
}

TEST_CASE("sphere3d: a constant spin turns the quaternion by atan(omega dt over 2) per step and keeps it unit") {
    using D = floe::sphere3d<double>;
    const auto id = D::identity_orientation();
    CHECK(id[0] == 1.0);
    CHECK(id.tail<3>().norm() == 0.0);
    double qs[4] = {1.0, 0.0, 0.0, 0.0};
    double* q[4] = {&qs[0], &qs[1], &qs[2], &qs[3]};
    const double wx = 0.0, wy = 0.0, wz = 20.0, dt = 1e-3;
    const double* w[3] = {&wx, &wy, &wz};
    const int steps = 1000;
    for (int n = 0; n < steps; ++n) D::rotate(q, 0, w, dt);
    const double half = steps * std::atan(0.5 * wz * dt);
    CHECK(qs[0] == near(std::cos(half), quaternion_tol));
    CHECK(qs[3] == near(std::sin(half), quaternion_tol));
    CHECK(qs[1] == 0.0);
    CHECK(qs[2] == 0.0);
    CHECK(std::abs(qs[0] * qs[0] + qs[3] * qs[3] - 1.0) < quaternion_tol);
    // against the exact rotation by wz t: each step's half angle is (wz dt / 2)^3 / 3 short
    const double exact = 0.5 * wz * dt * steps, lag = steps * std::pow(0.5 * wz * dt, 3) / 3.0;
    CHECK(std::abs(half - (exact - lag)) < 1e-3 * lag);
    // a spin about x turns x alone
    qs[0] = 1.0;
    qs[1] = qs[2] = qs[3] = 0.0;
    const double* wxonly[3] = {&wz, &wx, &wy};
    D::rotate(q, 0, wxonly, dt);
    CHECK(qs[1] == near(std::sin(std::atan(0.5 * wz * dt)), quaternion_tol));
    CHECK(qs[2] == 0.0);
    CHECK(qs[3] == 0.0);
}

} // TEST_SUITE
