// SPDX-License-Identifier: MIT
/// @file
/// Kinetic energy and momenta of a particle store, summed in double whatever the scalar.
///
///   E_kin = sum m v^2 / 2 + I omega^2 / 2
///   P     = sum m v
///   L     = sum x x (m v) + I omega       (about the origin; in 2D the z-component)
#pragma once

#include <floe/store/particle_store.hpp>

#include <Eigen/Core>
#include <cstddef>

namespace floe::measure {

/// Translational plus rotational kinetic energy, J.
template <class Dim>
[[nodiscard]] double kinetic_energy(const particle_store<Dim>& p) noexcept {
    double e = 0.0;
    const auto m = p.mass();
    const auto in = p.inertia();
    for (std::size_t i = 0; i < p.size(); ++i) {
        double v2 = 0.0, w2 = 0.0;
        for (int k = 0; k < Dim::dim; ++k) v2 += double(p.v(k)[i]) * double(p.v(k)[i]);
        for (int k = 0; k < Dim::rot_dim; ++k) w2 += double(p.omega(k)[i]) * double(p.omega(k)[i]);
        e += 0.5 * double(m[i]) * v2 + 0.5 * double(in[i]) * w2;
    }
    return e;
}

/// Total linear momentum, kg m/s.
template <class Dim>
[[nodiscard]] Eigen::Matrix<double, Dim::dim, 1> linear_momentum(const particle_store<Dim>& p) noexcept {
    Eigen::Matrix<double, Dim::dim, 1> out = Eigen::Matrix<double, Dim::dim, 1>::Zero();
    for (std::size_t i = 0; i < p.size(); ++i)
        out += double(p.mass()[i]) * p.velocity(i).template cast<double>();
    return out;
}

/// Total angular momentum about the origin, orbital plus spin, kg m^2/s.
template <class Dim>
[[nodiscard]] Eigen::Matrix<double, Dim::rot_dim, 1> angular_momentum(const particle_store<Dim>& p) noexcept {
    using A = Eigen::Matrix<double, Dim::rot_dim, 1>;
    A out = A::Zero();
    for (std::size_t i = 0; i < p.size(); ++i) {
        const auto x = p.position(i).template cast<double>();
        const auto mv = (double(p.mass()[i]) * p.velocity(i).template cast<double>()).eval();
        if constexpr (Dim::dim == 2) out[0] += x[0] * mv[1] - x[1] * mv[0];
        else out += Eigen::Matrix<double, 3, 1>(x[1] * mv[2] - x[2] * mv[1], x[2] * mv[0] - x[0] * mv[2],
                                                x[0] * mv[1] - x[1] * mv[0]);
        out += double(p.inertia()[i]) * p.angular_velocity(i).template cast<double>();
    }
    return out;
}

} // namespace floe::measure
