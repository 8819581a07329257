// SPDX-License-Identifier: MIT
/// @file
/// Critical time step of the explicit integrators.
///
/// A linear spring network with mass matrix M and stiffness K is stable under velocity Verlet
/// (central differences) while dt < 2 / omega_max, omega_max^2 the largest eigenvalue of
/// M^-1/2 K M^-1/2. floe bounds it from above by Gershgorin's theorem: every interaction is a
/// rank-one stiffness k g g^T over the degrees of freedom it couples, and adds to each row a
/// the amount k |g~_a| sum_b |g~_b|, with g~ = M^-1/2 g. For a normal spring between i and j
/// (g~ = (1/sqrt m_i, 1/sqrt m_j)) the translational row of i gets k (1/m_i + 1/sqrt(m_i m_j)),
/// which is exact for two particles on one spring. A tangential spring also couples the
/// rotations through the arms a_i, a_j: g~ = (1/sqrt m_i, 1/sqrt m_j, a_i/sqrt I_i, a_j/sqrt I_j).
/// Fixed and driven particles have zero inverse mass and add nothing to their own rows.
///
/// Damping lowers the limit: for a damped oscillator with ratio zeta central differences are
/// stable while omega dt < 2 (sqrt(1 + zeta^2) - zeta) (Belytschko et al., Nonlinear Finite
/// Elements, 2000, section 6.3).
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <vector>

namespace floe::detail {

/// Row sums of the Gershgorin bound, per particle: translational and rotational.
template <class S>
struct stiffness_rows {
    std::vector<S> trans, rot;
    double zeta = 0.0; ///< largest damping ratio seen

    void reset(std::size_t n) {
        trans.assign(n, S(0));
        rot.assign(n, S(0));
        zeta = 0.0;
    }
    /// A central (normal) spring of stiffness k between i and j.
    void add_normal(std::size_t i, std::size_t j, S k, S inv_mi, S inv_mj) noexcept {
        const S gi = std::sqrt(inv_mi), gj = std::sqrt(inv_mj);
        const S sum = gi + gj;
        trans[i] += k * gi * sum;
        trans[j] += k * gj * sum;
    }
    /// A spring of stiffness k on the relative tangential displacement, arms a_i and a_j.
    void add_tangential(std::size_t i, std::size_t j, S k, S inv_mi, S inv_mj, S ai, S aj, S inv_ii,
                        S inv_ij) noexcept {
        const S gi = std::sqrt(inv_mi), gj = std::sqrt(inv_mj);
        const S hi = ai * std::sqrt(inv_ii), hj = aj * std::sqrt(inv_ij);
        const S sum = gi + gj + hi + hj;
        trans[i] += k * gi * sum;
        trans[j] += k * gj * sum;
        rot[i] += k * hi * sum;
        rot[j] += k * hj * sum;
    }
    /// A spring of stiffness k on the relative rotation (bending, twisting).
    void add_rotational(std::size_t i, std::size_t j, S k, S inv_ii, S inv_ij) noexcept {
        const S hi = std::sqrt(inv_ii), hj = std::sqrt(inv_ij);
        const S sum = hi + hj;
        rot[i] += k * hi * sum;
        rot[j] += k * hj * sum;
    }
    void add_damping(double z) noexcept { zeta = std::max(zeta, z); }

    /// 2 / omega_max (sqrt(1 + zeta^2) - zeta); +infinity when nothing couples anything.
    [[nodiscard]] double critical_step() const noexcept {
        double lam = 0.0;
        for (S v : trans) lam = std::max(lam, double(v));
        for (S v : rot) lam = std::max(lam, double(v));
        if (!(lam > 0.0)) return std::numeric_limits<double>::infinity();
        return 2.0 / std::sqrt(lam) * (std::sqrt(1.0 + zeta * zeta) - zeta);
    }
};

} // namespace floe::detail
