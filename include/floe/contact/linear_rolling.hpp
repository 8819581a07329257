// SPDX-License-Identifier: MIT
/// @file
/// Linear spring-dashpot contact with Coulomb friction and an elastic-plastic spring-dashpot
/// rolling resistance: the EPSD model ("type C") compared by Ai, Chen, Rotter & Ooi (2011),
/// Powder Technology 206, 269-282.
///
/// Normal and tangential parts (contact/spring_dashpot.hpp), stiffnesses from the user:
///   F_n = k_n delta - gamma_n v_n,   F_t = -k_t xi - gamma_t v_t, capped at mu max(F_n, 0)
///   gamma_n = 2 zeta sqrt(k_n m*),   gamma_t = 2 zeta sqrt(k_t m*),
///   zeta = -ln e / sqrt(pi^2 + ln^2 e)
///
/// Rolling: the relative rotation of j against i, w_r = w_j - w_i (in 3D its part normal to n:
/// the twist about n is not resisted), accumulates in a rolling spring theta (history, turned
/// with the contact like xi). The couple on j (its opposite on i) is
///   M_k = -k_r theta                       (theta += w_r dt)
///   |M_k| <= M_max = mu_r R* max(F_n, 0)   (full mobilisation: theta is cut back)
///   M   = M_k - eta_r w_r  while |M_k| < M_max;  M = M_k at the cap (no damping: Ai's f = 0)
/// and |M| is kept within M_max in every case, so the couple never exceeds its cap.
///   k_r   = rolling_stiffness, or 2.25 k_n mu_r^2 R*^2 when 0 (Ai et al., after Iwashita & Oda)
///   eta_r = 2 zeta_r sqrt(I_r k_r)
/// with I_r the rotational inertia of the pair about its contact point. Ai et al. take
/// I_r = 1 / (1/(I_i + m_i r_i^2) + 1/(I_j + m_j r_j^2)); the loop hands a law no particle
/// inertia, so here I_r = (1 + beta) m* R*^2 (beta = 1/2 for disks, 2/5 for spheres): the same
/// for a particle on a fixed wall, a quarter of it (half the eta_r) for two free equal ones.
///
/// A disk or sphere of mass m, inertia I and radius r rolling on a fixed flat body under its
/// weight m g loses (m + I/r^2) v0^2 / 2 over the distance s = (m + I/r^2) v0^2 r /
/// (2 M_max), M_max = mu_r r m g (tests/contact/linear_rolling.test.cpp). The energy ledger
/// books a pair's loss as friction while either spring is at its cap, else as damping.
#pragma once

#include <floe/concepts/contact_law.hpp>
#include <floe/contact/pair.hpp>
#include <floe/contact/restitution.hpp>
#include <floe/contact/spring_dashpot.hpp>
#include <floe/core/disk2d.hpp>
#include <floe/core/error.hpp>
#include <floe/core/lanes.hpp>
#include <floe/core/sphere3d.hpp>

#include <algorithm>
#include <cmath>

namespace floe::contact {

struct linear_rolling {
    static constexpr bool enabled = true;
    /// The tangential spring xi (D) and the rolling spring theta (R), per pair.
    template <int D, int R>
    static constexpr int history_size = D + R;
    /// `force` sets the rolling couple.
    static constexpr bool couples = true;

    struct parameters {
        double normal_stiffness = 1e6;     ///< k_n, N/m (> 0)
        double tangential_stiffness = 1e6; ///< k_t, N/m (>= 0)
        double restitution = 0.5;          ///< e in (0, 1]: normal and tangential damping
        double friction = 0.5;             ///< mu >= 0
        double rolling_friction = 0.1;     ///< mu_r >= 0: M_max = mu_r R* F_n
        double rolling_stiffness = 0.0;    ///< k_r, N m/rad (>= 0); 0 = 2.25 k_n mu_r^2 R*^2
        double rolling_damping = 0.3;      ///< zeta_r in [0, 1]: eta_r = 2 zeta_r sqrt(I_r k_r)
    };

    linear_rolling() : linear_rolling(parameters{}) {}
    explicit linear_rolling(const parameters& p) : p_(p) {
        floe::detail::require_positive("normal_stiffness", p.normal_stiffness);
        floe::detail::require_non_negative("tangential_stiffness", p.tangential_stiffness);
        floe::detail::require_in_range("restitution", p.restitution, 1e-6, 1.0);
        floe::detail::require_non_negative("friction", p.friction);
        floe::detail::require_non_negative("rolling_friction", p.rolling_friction);
        floe::detail::require_non_negative("rolling_stiffness", p.rolling_stiffness);
        floe::detail::require_in_range("rolling_damping", p.rolling_damping, 0.0, 1.0);
        zeta_ = linear_damping_ratio(p.restitution);
    }

    [[nodiscard]] const parameters& params() const noexcept { return p_; }

    /// The spring-dashpot coefficients of the normal and tangential parts.
    template <class V>
    [[nodiscard]] contact_coeffs<V> coefficients(V delta, const pair_props<V>& p) const noexcept {
        using S = lane_scalar<V>;
        using std::sqrt;
        const V kn(static_cast<S>(p_.normal_stiffness)), kt(static_cast<S>(p_.tangential_stiffness));
        const V z2(S(2) * static_cast<S>(zeta_));
        return {kn * delta, z2 * sqrt(kn * p.m_eff), kt, z2 * sqrt(kt * p.m_eff)};
    }

    /// k_r of a pair, N m/rad.
    template <class V>
    [[nodiscard]] V rolling_stiffness(const pair_props<V>& p) const noexcept {
        using S = lane_scalar<V>;
        if (p_.rolling_stiffness > 0.0) return V(static_cast<S>(p_.rolling_stiffness));
        const S mr = static_cast<S>(p_.rolling_friction);
        return V(S(2.25) * static_cast<S>(p_.normal_stiffness) * mr * mr) * p.r_eff * p.r_eff;
    }

    template <class V, int D, int R>
    [[nodiscard]] FLOE_LANE_INLINE contact_force<V, D, R> force(const kinematics<V, D, R>& k, V* history) const noexcept {
        using S = lane_scalar<V>;
        using std::sqrt;
        contact_force<V, D, R> out =
            spring_dashpot(k, coefficients(k.delta, k.props), V(static_cast<S>(p_.friction)), history);

        // the rolling part of the relative spin: normal to n in 3D, all of it in 2D
        V wr[R];
        for (int c = 0; c < R; ++c) wr[c] = k.w_rel[c];
        if constexpr (R == 3) {
            const V twist = wr[0] * k.n[0] + wr[1] * k.n[1] + wr[2] * k.n[2];
            for (int c = 0; c < 3; ++c) wr[c] = wr[c] - twist * k.n[c];
        }
        V* const theta = history + D;
        if constexpr (R == 3) turn_into_tangent_plane(k.n, theta);
        const V kr = rolling_stiffness(k.props);
        V mk[R];
        for (int c = 0; c < R; ++c) {
            theta[c] = theta[c] + wr[c] * k.dt;
            mk[c] = -kr * theta[c];
        }
        const V zero(S(0));
        const V m_max = V(static_cast<S>(p_.rolling_friction)) * k.props.r_eff * select(out.normal > zero, out.normal, zero);
        const auto rolling_slides = cap_spring(mk, theta, m_max, k.dt);
        constexpr S beta = D == 2 ? S(0.5) : S(0.4);
        const V eta = V(S(2) * static_cast<S>(p_.rolling_damping)) *
                      sqrt(kr * V(S(1) + beta) * k.props.m_eff * k.props.r_eff * k.props.r_eff);
        V m2 = zero;
        for (int c = 0; c < R; ++c) {
            out.couple[c] = select(rolling_slides, mk[c], mk[c] - eta * wr[c]);
            m2 = m2 + out.couple[c] * out.couple[c];
        }
        // the dashpot may not push the couple past the cap either
        const auto over = m2 > m_max * m_max;
        if (any(over)) {
            const V scale = select(over, m_max / sqrt(select(over, m2, V(S(1)))), V(S(1)));
            for (int c = 0; c < R; ++c) out.couple[c] = out.couple[c] * scale;
        }
        out.sliding = out.sliding | rolling_slides;
        return out;
    }

    template <class S>
    [[nodiscard]] S friction() const noexcept { return static_cast<S>(p_.friction); }

    /// k_n, k_t and k_r (constant), N/m and N m/rad.
    template <class S>
    [[nodiscard]] stiffness_bound<S> reference_stiffness(const pair_props<S>& p, S /*current_overlap*/) const noexcept {
        return {static_cast<S>(p_.normal_stiffness), static_cast<S>(p_.tangential_stiffness), rolling_stiffness(p)};
    }

    /// k_n delta^2 / 2, J.
    template <class S>
    [[nodiscard]] S normal_energy(S delta, const pair_props<S>&) const noexcept {
        return S(0.5) * static_cast<S>(p_.normal_stiffness) * delta * delta;
    }

    /// k_t |xi|^2 / 2 + k_r |theta|^2 / 2, J.
    template <class V, int D, int R>
    [[nodiscard]] V spring_energy(const kinematics<V, D, R>& k, const V* history) const noexcept {
        using S = lane_scalar<V>;
        return tangential_spring_energy(V(static_cast<S>(p_.tangential_stiffness)), history, D) +
               tangential_spring_energy(rolling_stiffness(k.props), history + D, R);
    }

    /// The larger of the normal and the rolling damping ratios.
    [[nodiscard]] double damping_ratio() const noexcept { return std::max(zeta_, p_.rolling_damping); }

private:
    parameters p_;
    double zeta_ = 0.0;
};

static_assert(ContactLaw<linear_rolling, disk2d<double>>);
static_assert(ContactLaw<linear_rolling, disk2d<float>>);
static_assert(ContactLaw<linear_rolling, sphere3d<double>>);
static_assert(ContactLaw<linear_rolling, sphere3d<float>>);

} // namespace floe::contact
