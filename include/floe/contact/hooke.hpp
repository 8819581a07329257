// SPDX-License-Identifier: MIT
/// @file
/// Linear spring-dashpot contact with Coulomb friction, as LIGGGHTS
/// `pair_style gran model hooke tangential history` (or `hooke/stiffness` with a given k_n).
///
///   F_n     = k_n delta - gamma_n v_n
///   k_t     = kt_ratio k_n            (LIGGGHTS: kt = kn; 2/7 with ktToKnUser)
///   gamma_n = 2 zeta sqrt(k_n m*),  gamma_t = 2 zeta sqrt(k_t m*)   (tangential damping on)
///   zeta    = -ln e / sqrt(pi^2 + ln^2 e)
///   F_t     = -k_t xi - gamma_t v_t  while k_t |xi| <= mu F_n; else mu F_n along -xi (sliding)
///
/// k_n is either given (`stiffness`, N/m) or, with stiffness = 0, taken from the materials at
/// a characteristic impact velocity V as LIGGGHTS does:
///   k_n = (16/15) sqrt(R*) E* (15 m* V^2 / (16 sqrt(R*) E*))^(1/5).
/// Head-on: contact time pi / sqrt(k_n/m* - (gamma_n / 2m*)^2), restitution exactly e.
/// The material-derived k_n costs a pow() per pair and step; give `stiffness` where speed counts.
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

struct hooke {
    static constexpr bool enabled = true;

    struct parameters {
        double stiffness = 0.0;               ///< k_n, N/m; 0 = from the materials at `characteristic_velocity`
        double characteristic_velocity = 1.0; ///< V, m/s (only when stiffness = 0)
        double kt_ratio = 1.0;                ///< k_t / k_n >= 0
        double restitution = 0.3;             ///< e in (0, 1]
        double friction = 0.015;              ///< mu >= 0
    };

    hooke() : hooke(parameters{}) {}
    explicit hooke(const parameters& p) : p_(p) {
        floe::detail::require_non_negative("stiffness", p.stiffness);
        floe::detail::require_positive("characteristic_velocity", p.characteristic_velocity);
        floe::detail::require_non_negative("kt_ratio", p.kt_ratio);
        floe::detail::require_in_range("restitution", p.restitution, 1e-6, 1.0);
        floe::detail::require_non_negative("friction", p.friction);
        zeta_ = linear_damping_ratio(p.restitution);
    }

    [[nodiscard]] const parameters& params() const noexcept { return p_; }

    /// k_n of a pair, N/m.
    template <class V>
    [[nodiscard]] V normal_stiffness(const pair_props<V>& p) const noexcept {
        using S = lane_scalar<V>;
        using std::pow;
        using std::sqrt;
        if (p_.stiffness > 0.0) return V(static_cast<S>(p_.stiffness));
        const V v(static_cast<S>(p_.characteristic_velocity));
        const V sr = sqrt(p.r_eff);
        return V(S(16) / S(15)) * sr * p.e_eff * pow(V(S(15)) * p.m_eff * v * v / (V(S(16)) * sr * p.e_eff), V(S(0.2)));
    }

    template <class V>
    [[nodiscard]] contact_coeffs<V> coefficients(V delta, const pair_props<V>& p) const noexcept {
        using S = lane_scalar<V>;
        using std::sqrt;
        const V kn = normal_stiffness(p);
        const V kt = V(static_cast<S>(p_.kt_ratio)) * kn;
        const V z2(S(2) * static_cast<S>(zeta_));
        return {kn * delta, z2 * sqrt(kn * p.m_eff), kt, z2 * sqrt(kt * p.m_eff)};
    }

    /// The contact force (contact/spring_dashpot.hpp); history: the tangential spring.
    template <class V, int D, int R>
    [[nodiscard]] FLOE_LANE_INLINE contact_force<V, D, R> force(const kinematics<V, D, R>& k, V* history) const noexcept {
        return spring_dashpot(k, coefficients(k.delta, k.props), V(friction<lane_scalar<V>>()), history);
    }

    template <class S>
    [[nodiscard]] S friction() const noexcept { return static_cast<S>(p_.friction); }

    /// k_n and k_t (constant), N/m.
    template <class S>
    [[nodiscard]] stiffness_bound<S> reference_stiffness(const pair_props<S>& p, S /*current_overlap*/) const noexcept {
        const S kn = normal_stiffness(p);
        return {kn, static_cast<S>(p_.kt_ratio) * kn};
    }

    /// Elastic energy of the normal spring, k_n delta^2 / 2, J.
    template <class S>
    [[nodiscard]] S normal_energy(S delta, const pair_props<S>& p) const noexcept {
        return S(0.5) * normal_stiffness(p) * delta * delta;
    }

    /// Energy of the tangential spring, k_t |xi|^2 / 2, J.
    template <class V, int D, int R>
    [[nodiscard]] V spring_energy(const kinematics<V, D, R>& k, const V* history) const noexcept {
        return tangential_spring_energy(coefficients(k.delta, k.props).k_t, history, D);
    }

    [[nodiscard]] double damping_ratio() const noexcept { return zeta_; }

private:
    parameters p_;
    double zeta_ = 0.0;
};

static_assert(ContactLaw<hooke, disk2d<double>>);
static_assert(ContactLaw<hooke, disk2d<float>>);
static_assert(ContactLaw<hooke, sphere3d<double>>);
static_assert(ContactLaw<hooke, sphere3d<float>>);

} // namespace floe::contact
