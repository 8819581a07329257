// SPDX-License-Identifier: MIT
/// @file
/// Hertz-Mindlin contact with restitution damping and Coulomb friction, as LIGGGHTS
/// `pair_style gran model hertz tangential history` (the paper's contact law, section 2.1).
///
///   a        = sqrt(R* delta)
///   F_n      = (4/3) E* a delta - gamma_n v_n
///   S_n      = 2 E* a          (tangent normal stiffness dF/d delta)
///   k_t      = S_t = 8 G* a    (Mindlin)
///   gamma_n  = 2 sqrt(5/6) zeta sqrt(S_n m*),  gamma_t = 2 sqrt(5/6) zeta sqrt(S_t m*)
///   zeta     = -ln e / sqrt(pi^2 + ln^2 e)
///   F_t      = -k_t xi - gamma_t v_t  while k_t |xi| <= mu F_n; else mu F_n along -xi (sliding)
///
/// E*, G*, R*, m* as in core/material.hpp and contact/pair.hpp. Head-on contact duration for
/// e = 1 (Johnson 1985): t_c = 2.87 (m*^2 / (R* E*^2 v))^(1/5).
///
/// The time-step estimate needs a stiffness before contacts exist: `reference_stiffness` is S_n
/// at the overlap that a head-on impact at `impact_velocity` reaches,
///   delta_max = (15 m* v^2 / (16 E* sqrt(R*)))^(2/5).
#pragma once

#include <floe/concepts/contact_law.hpp>
#include <floe/contact/pair.hpp>
#include <floe/contact/restitution.hpp>
#include <floe/contact/spring_dashpot.hpp>
#include <floe/core/disk2d.hpp>
#include <floe/core/error.hpp>
#include <floe/core/sphere3d.hpp>

#include <algorithm>
#include <cmath>

namespace floe::contact {

struct hertz {
    static constexpr bool enabled = true;

    struct parameters {
        double restitution = 0.3;     ///< e in (0, 1], paper Table 1
        double friction = 0.015;      ///< mu >= 0, paper Table 1
        double impact_velocity = 1.0; ///< v_ref > 0, m/s, for `reference_stiffness`
    };

    hertz() : hertz(parameters{}) {}
    explicit hertz(const parameters& p) : p_(p) {
        floe::detail::require_in_range("restitution", p.restitution, 1e-6, 1.0);
        floe::detail::require_non_negative("friction", p.friction);
        floe::detail::require_positive("impact_velocity", p.impact_velocity);
        c_ = hertz_damping_factor(p.restitution);
    }

    [[nodiscard]] const parameters& params() const noexcept { return p_; }

    template <class V>
    [[nodiscard]] contact_coeffs<V> coefficients(V delta, const pair_props<V>& p) const noexcept {
        using S = lane_scalar<V>;
        using std::sqrt;
        const V a = sqrt(p.r_eff * delta);
        const V sn = V(S(2)) * p.e_eff * a;
        const V st = V(S(8)) * p.g_eff * a;
        const V c(static_cast<S>(c_));
        return {V(S(2) / S(3)) * sn * delta, c * sqrt(sn * p.m_eff), st, c * sqrt(st * p.m_eff)};
    }

    /// The contact force (contact/spring_dashpot.hpp); history: the tangential spring.
    template <class V, int D, int R>
    [[nodiscard]] FLOE_LANE_INLINE contact_force<V, D, R> force(const kinematics<V, D, R>& k, V* history) const noexcept {
        return spring_dashpot(k, coefficients(k.delta, k.props), V(friction<lane_scalar<V>>()), history);
    }

    /// Energy of the tangential spring at the current Mindlin stiffness, k_t |xi|^2 / 2, J
    /// (not a potential: k_t changes with the overlap; see core/energy.hpp).
    template <class V, int D, int R>
    [[nodiscard]] V spring_energy(const kinematics<V, D, R>& k, const V* history) const noexcept {
        return tangential_spring_energy(coefficients(k.delta, k.props).k_t, history, D);
    }

    template <class S>
    [[nodiscard]] S friction() const noexcept { return static_cast<S>(p_.friction); }

    /// Tangent normal stiffness S_n and Mindlin k_t at the larger of the current overlap and the
    /// reference impact's, N/m.
    template <class S>
    [[nodiscard]] stiffness_bound<S> reference_stiffness(const pair_props<S>& p, S current_overlap) const noexcept {
        const S v = static_cast<S>(p_.impact_velocity);
        const S dmax = std::pow(S(15) * p.m_eff * v * v / (S(16) * p.e_eff * std::sqrt(p.r_eff)), S(0.4));
        const S a = std::sqrt(p.r_eff * std::max(dmax, current_overlap));
        return {S(2) * p.e_eff * a, S(8) * p.g_eff * a};
    }

    /// Elastic energy of the normal spring, (8/15) E* sqrt(R*) delta^(5/2), J.
    template <class S>
    [[nodiscard]] S normal_energy(S delta, const pair_props<S>& p) const noexcept {
        return S(8) / S(15) * p.e_eff * std::sqrt(p.r_eff) * delta * delta * std::sqrt(delta);
    }

    /// Damping ratio of the linearised contact, gamma / (2 sqrt(S m*)) = sqrt(5/6) zeta.
    [[nodiscard]] double damping_ratio() const noexcept { return 0.5 * c_; }

private:
    parameters p_;
    double c_ = 0.0;
};

static_assert(ContactLaw<hertz, disk2d<double>>);
static_assert(ContactLaw<hertz, disk2d<float>>);
static_assert(ContactLaw<hertz, sphere3d<double>>);
static_assert(ContactLaw<hertz, sphere3d<float>>);

} // namespace floe::contact
