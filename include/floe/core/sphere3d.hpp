// SPDX-License-Identifier: MIT
/// @file
/// Three-dimensional spheres.
///
///   mass             m = (4/3) pi r^3 rho
///   moment of inertia I = (2/5) m r^2   (isotropic, so no gyroscopic term)
///   rotation state   unit quaternion q = (w, x, y, z) and angular velocity omega (world frame)
///   orientation update q <- normalize(q + dt/2 (0, omega) q)
///
/// Bond section: a cylinder of radius R_b (Potyondy & Cundall 2004, the parallel bond in 3D):
///   A = pi R_b^2, I = pi R_b^4 / 4, J = pi R_b^4 / 2.
#pragma once

#include <floe/core/bond_section.hpp>
#include <floe/core/math.hpp>

#include <cmath>
#include <concepts>
#include <cstddef>

namespace floe {

/// Dimension policy: spheres in 3D space.
template <std::floating_point Scalar>
struct sphere3d {
    using scalar = Scalar;
    static constexpr int dim = 3;
    static constexpr int rot_dim = 3;
    static constexpr int orient_dim = 4;
    using vector = vec<Scalar, 3>;
    using angular = vec<Scalar, 3>;

    /// m = (4/3) pi r^3 rho, kg.
    [[nodiscard]] static Scalar mass(Scalar density, Scalar radius) noexcept {
        return Scalar(4) / Scalar(3) * pi<Scalar> * radius * radius * radius * density;
    }
    /// I = (2/5) m r^2, kg m^2.
    [[nodiscard]] static Scalar inertia(Scalar mass, Scalar radius) noexcept {
        return Scalar(0.4) * mass * radius * radius;
    }
    [[nodiscard]] static vector cross(const angular& a, const vector& b) noexcept {
        return vector(a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]);
    }
    /// r x f.
    [[nodiscard]] static angular moment(const vector& r, const vector& f) noexcept { return cross(r, f); }
    /// q = (1, 0, 0, 0).
    [[nodiscard]] static vec<Scalar, 4> identity_orientation() noexcept {
        return vec<Scalar, 4>(1, 0, 0, 0);
    }
    /// First-order quaternion update followed by renormalisation.
    static void rotate(Scalar* q[orient_dim], std::size_t i, const Scalar* w[rot_dim], Scalar dt) noexcept {
        const Scalar h = Scalar(0.5) * dt;
        const Scalar wx = w[0][i], wy = w[1][i], wz = w[2][i];
        const Scalar q0 = q[0][i], q1 = q[1][i], q2 = q[2][i], q3 = q[3][i];
        // (0, w) * q, Hamilton product
        Scalar n0 = q0 + h * (-wx * q1 - wy * q2 - wz * q3);
        Scalar n1 = q1 + h * (wx * q0 + wy * q3 - wz * q2);
        Scalar n2 = q2 + h * (-wx * q3 + wy * q0 + wz * q1);
        Scalar n3 = q3 + h * (wx * q2 - wy * q1 + wz * q0);
        const Scalar inv = Scalar(1) / std::sqrt(n0 * n0 + n1 * n1 + n2 * n2 + n3 * n3);
        q[0][i] = n0 * inv;
        q[1][i] = n1 * inv;
        q[2][i] = n2 * inv;
        q[3][i] = n3 * inv;
    }
    /// Cylindrical bond of radius r_b.
    [[nodiscard]] static bond_section<Scalar> section(Scalar r_b) noexcept {
        const Scalar a = pi<Scalar> * r_b * r_b;
        const Scalar i = a * r_b * r_b / Scalar(4);
        return {a, i, i, Scalar(2) * i, r_b};
    }
};

} // namespace floe
