// SPDX-License-Identifier: MIT
/// @file
/// The spring-dashpot contact with a tangential history, shared by the laws of that family
/// (hooke, hertz, linear_rolling): each law turns the overlap into its coefficients
/// (contact_coeffs) and hands them here.
///
///   F_n = f_elastic(delta) - gamma_n v_n
///   F_t = -k_t xi - gamma_t v_t   while k_t |xi| <= mu max(F_n, 0)
///   F_t = -mu max(F_n, 0) xi/|xi| otherwise (sliding, no dashpot), xi cut to |xi| = mu F_n / k_t
///
/// Tangential history xi (LIGGGHTS `tangential history`, Cundall & Strack 1979): each step the
/// stored displacement is turned into the current tangent plane and rescaled to its old length
/// (a rigid rotation with the contact), then xi += v_t dt. In 2D the tangent plane is the line
/// along t = (-n_y, n_x), so the turned spring is sign(xi . t) |xi| t. Capping the spring alone
/// and dropping the dashpot while sliding (rather than capping spring plus dashpot and resetting
/// xi = -(F_t + gamma_t v_t) / k_t) keeps the spring from storing up to the pair's kinetic
/// energy when mu is small: the energy ledger would show that as energy made from nothing.
///
/// A re-evaluation of the stored state (kinematics::dt = 0) leaves xi where it is; a spring that
/// the step cut to its cap then sits at the cap within round-off, and counts as sliding when it
/// is within `reevaluation_slack` ulp of it, so the probe sees the force the step applied.
#pragma once

#include <floe/contact/pair.hpp>
#include <floe/core/lanes.hpp>

#include <cmath>
#include <limits>

namespace floe::contact {

/// Relative margin on |F_t|^2 against the cap^2 when the state is re-evaluated (dt = 0), in
/// units of the scalar's epsilon: the cut spring's length is the cap to a few ulp.
inline constexpr int reevaluation_slack = 128;

/// Turns a stored spring s (a displacement or a rotation, tangent to the contact) into the
/// plane normal to n, keeping its length: the rigid rotation of the spring with the contact.
template <class V, int D>
FLOE_LANE_INLINE void turn_into_tangent_plane(const V (&n)[D], V* s) noexcept {
    using std::copysign;
    using std::sqrt;
    const V zero(lane_scalar<V>(0));
    V old_len2 = s[0] * s[0];
    for (int c = 1; c < D; ++c) old_len2 = old_len2 + s[c] * s[c];
    const auto had = old_len2 > zero;
    if (!any(had)) return;
    if constexpr (D == 2) {
        const V st = s[1] * n[0] - s[0] * n[1]; // s . t
        const V len = copysign(sqrt(old_len2), st);
        const auto along = st != zero;
        s[0] = select(had, select(along, -len * n[1], zero), s[0]);
        s[1] = select(had, select(along, len * n[0], zero), s[1]);
    } else {
        const V sn = s[0] * n[0] + s[1] * n[1] + s[2] * n[2];
        V sp[3];
        for (int c = 0; c < 3; ++c) sp[c] = s[c] - sn * n[c];
        const V new_len2 = sp[0] * sp[0] + sp[1] * sp[1] + sp[2] * sp[2];
        const V scale = sqrt(old_len2 / new_len2);
        const auto left = new_len2 > zero;
        for (int c = 0; c < 3; ++c) s[c] = select(had, select(left, sp[c] * scale, sp[c]), s[c]);
    }
}

/// The cap test of a spring force f (N or N m) against `cap` >= 0: where |f| > cap (or, when
/// dt = 0, |f| >= cap within `reevaluation_slack`) f and the spring s are scaled down to the cap;
/// the mask says where.
template <class V, int N>
[[nodiscard]] FLOE_LANE_INLINE lane_mask<V> cap_spring(V (&f)[N], V* s, V cap, V dt) noexcept {
    using S = lane_scalar<V>;
    using std::sqrt;
    V f2 = f[0] * f[0];
    for (int c = 1; c < N; ++c) f2 = f2 + f[c] * f[c];
    // a step: beyond the cap. A re-evaluation (dt = 0): at the cap within the slack, a spring the
    // step cut to zero under a zero cap included
    const V cap2 = cap * cap;
    const V slack(S(1) - S(reevaluation_slack) * std::numeric_limits<S>::epsilon());
    const auto slide = (f2 > cap2) | ((dt <= V(S(0))) & (cap2 * slack <= f2));
    if (any(slide)) {
        // a spring without force under a zero cap is cut to zero too (cap / 1, not 0 / 0)
        const V scale = select(slide, cap / sqrt(select(slide & (f2 > V(S(0))), f2, V(S(1)))), V(S(1)));
        for (int c = 0; c < N; ++c) {
            s[c] = select(slide, s[c] * scale, s[c]);
            f[c] = select(slide, f[c] * scale, f[c]);
        }
    }
    return slide;
}

/// The force of a spring-dashpot contact with coefficients c and friction coefficient mu; xi:
/// the pair's D history entries (the tangential spring, m), updated.
template <class V, int D, int R>
[[nodiscard]] FLOE_LANE_INLINE contact_force<V, D, R> spring_dashpot(const kinematics<V, D, R>& k, const contact_coeffs<V>& c,
                                                           V mu, V* xi) noexcept {
    using S = lane_scalar<V>;
    contact_force<V, D, R> out;
    out.damping = -c.gamma_n * k.v_n;
    out.normal = c.f_elastic - c.gamma_n * k.v_n;
    for (int q = 0; q < R; ++q) out.couple[q] = V(S(0));

    turn_into_tangent_plane(k.n, xi);
    for (int q = 0; q < D; ++q) {
        xi[q] = xi[q] + k.v_t[q] * k.dt;
        out.tangential[q] = -c.k_t * xi[q]; // the spring's force; the dashpot's below
    }
    // the spring alone against the cap: a sliding pair feels mu F_n along the spring, whose
    // length is cut to match; a sticking one the spring plus its dashpot
    const V zero(S(0));
    const V cap = mu * select(out.normal > zero, out.normal, zero);
    V ft[D];
    for (int q = 0; q < D; ++q) ft[q] = out.tangential[q];
    out.sliding = cap_spring(ft, xi, cap, k.dt);
    for (int q = 0; q < D; ++q)
        out.tangential[q] = select(out.sliding, ft[q], out.tangential[q] - c.gamma_t * k.v_t[q]);
    return out;
}

/// k |s|^2 / 2 over the n entries of s, J: the energy of a spring of stiffness k.
template <class V>
[[nodiscard]] inline V tangential_spring_energy(V k, const V* s, int n) noexcept {
    V s2 = s[0] * s[0];
    for (int c = 1; c < n; ++c) s2 = s2 + s[c] * s[c];
    return V(lane_scalar<V>(0.5)) * k * s2;
}

} // namespace floe::contact
