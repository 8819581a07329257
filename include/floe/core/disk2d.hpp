// SPDX-License-Identifier: MIT
/// @file
/// Two-dimensional disks with a thickness h_d (the paper's particle, section 2.1).
///
///   mass             m = rho h_d pi r^2
///   moment of inertia I = m r^2 / 2      (about the out-of-plane axis)
///   rotation state   one angle theta and one angular velocity omega_z
///
/// Bond section (paper eqs. 5-14, the cuboid of width 2 R_b and thickness h_b = h_d):
///   S_b = 2 R_b h_b, I_z = (2/3) h_b R_b^3 (in-plane bending), I_x = I_y = (1/6) h_b^3 R_b,
///   J = I_y + I_z.
#pragma once

#include <floe/core/bond_section.hpp>
#include <floe/core/error.hpp>
#include <floe/core/math.hpp>

#include <concepts>

namespace floe {

/// Dimension policy: disks in the x-y plane with thickness `thickness` (h_d) along z.
template <std::floating_point Scalar>
struct disk2d {
    using scalar = Scalar;
    static constexpr int dim = 2;        ///< translational degrees of freedom
    static constexpr int rot_dim = 1;    ///< components of angular velocity (omega_z)
    static constexpr int orient_dim = 1; ///< components of orientation (angle theta)
    using vector = vec<Scalar, 2>;
    using angular = vec<Scalar, 1>;

    Scalar thickness; ///< h_d, m

    explicit disk2d(Scalar h_d) : thickness(h_d) { detail::require_positive("thickness", h_d); }

    /// m = rho h_d pi r^2, kg.
    [[nodiscard]] Scalar mass(Scalar density, Scalar radius) const noexcept {
        return density * thickness * pi<Scalar> * radius * radius;
    }
    /// I = m r^2 / 2, kg m^2.
    [[nodiscard]] static Scalar inertia(Scalar mass, Scalar radius) noexcept {
        return Scalar(0.5) * mass * radius * radius;
    }
    /// omega x r with omega = (0, 0, w).
    [[nodiscard]] static vector cross(const angular& w, const vector& r) noexcept {
        return vector(-w[0] * r[1], w[0] * r[0]);
    }
    /// z-component of r x f.
    [[nodiscard]] static angular moment(const vector& r, const vector& f) noexcept {
        return angular(r[0] * f[1] - r[1] * f[0]);
    }
    /// The identity orientation (theta = 0).
    [[nodiscard]] static vec<Scalar, 1> identity_orientation() noexcept { return vec<Scalar, 1>(0); }
    /// theta += omega dt.
    static void rotate(Scalar* q[orient_dim], std::size_t i, const Scalar* w[rot_dim], Scalar dt) noexcept {
        q[0][i] += w[0][i] * dt;
    }
    /// The paper's cuboid bond (eqs. 5-14) of half-width r_b and thickness h_b = h_d.
    [[nodiscard]] bond_section<Scalar> section(Scalar r_b) const noexcept {
        const Scalar h = thickness;
        const Scalar iz = Scalar(2) / Scalar(3) * h * r_b * r_b * r_b;
        const Scalar ix = Scalar(1) / Scalar(6) * h * h * h * r_b;
        return {Scalar(2) * r_b * h, iz, ix, ix + iz, r_b};
    }
};

} // namespace floe
