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
/// Elements, 2000, section 6.3). Only the contacts are damped; where an undamped bond acts
/// beside them the row's damping ratio is diluted to zeta sqrt(lambda_damped / lambda), since
/// the dashpot is sized by the contact stiffness alone. The bound is taken row by row.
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
    std::vector<S> trans, rot;         ///< all interactions
    std::vector<S> trans_d, rot_d;     ///< the damped ones only
    double zeta = 0.0; ///< largest damping ratio of the damped interactions
    bool damped = false; ///< whether the add_* calls that follow are damped ones

    void reset(std::size_t n) {
        trans.assign(n, S(0));
        rot.assign(n, S(0));
        trans_d.assign(n, S(0));
        rot_d.assign(n, S(0));
        zeta = 0.0;
        damped = false;
    }
    /// A central (normal) spring of stiffness k between i and j; with `one_sided` only i's row
    /// is charged (a contact that may form with a particle like j).
    void add_normal(std::size_t i, std::size_t j, S k, S inv_mi, S inv_mj, bool one_sided = false) noexcept {
        const S gi = std::sqrt(inv_mi), gj = std::sqrt(inv_mj);
        const S sum = gi + gj;
        add(trans, trans_d, i, k * gi * sum);
        if (!one_sided) add(trans, trans_d, j, k * gj * sum);
    }
    /// A spring of stiffness k on the relative tangential displacement, arms a_i and a_j.
    void add_tangential(std::size_t i, std::size_t j, S k, S inv_mi, S inv_mj, S ai, S aj, S inv_ii,
                        S inv_ij, bool one_sided = false) noexcept {
        const S gi = std::sqrt(inv_mi), gj = std::sqrt(inv_mj);
        const S hi = ai * std::sqrt(inv_ii), hj = aj * std::sqrt(inv_ij);
        const S sum = gi + gj + hi + hj;
        add(trans, trans_d, i, k * gi * sum);
        add(rot, rot_d, i, k * hi * sum);
        if (one_sided) return;
        add(trans, trans_d, j, k * gj * sum);
        add(rot, rot_d, j, k * hj * sum);
    }
    /// A spring of stiffness k on the relative rotation (bending, twisting).
    void add_rotational(std::size_t i, std::size_t j, S k, S inv_ii, S inv_ij) noexcept {
        const S hi = std::sqrt(inv_ii), hj = std::sqrt(inv_ij);
        const S sum = hi + hj;
        add(rot, rot_d, i, k * hi * sum);
        add(rot, rot_d, j, k * hj * sum);
    }
    /// The interactions added from now on are damped with ratio z.
    void begin_damped(double z) noexcept {
        damped = true;
        zeta = std::max(zeta, z);
    }
    void end_damped() noexcept { damped = false; }

    /// min over rows of 2 / sqrt(lambda) (sqrt(1 + z^2) - z), z = zeta sqrt(lambda_d / lambda);
    /// +infinity when nothing couples anything.
    [[nodiscard]] double critical_step() const noexcept {
        double dt = std::numeric_limits<double>::infinity();
        auto scan = [&](const std::vector<S>& all, const std::vector<S>& d) {
            for (std::size_t i = 0; i < all.size(); ++i) {
                const double lam = double(all[i]);
                if (!(lam > 0.0)) continue;
                const double z = zeta * std::sqrt(double(d[i]) / lam);
                dt = std::min(dt, 2.0 / std::sqrt(lam) * (std::sqrt(1.0 + z * z) - z));
            }
        };
        scan(trans, trans_d);
        scan(rot, rot_d);
        return dt;
    }

private:
    void add(std::vector<S>& all, std::vector<S>& d, std::size_t i, S v) noexcept {
        all[i] += v;
        if (damped) d[i] += v;
    }
};

} // namespace floe::detail
