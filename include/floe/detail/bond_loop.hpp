// SPDX-License-Identifier: MIT
/// @file
/// The bond loop: incremental update of every intact bond's forces and moments from the
/// relative motion of its particles, the breakage check, and the forces and torques on both
/// particles. The maths is in bond/parallel_bond.hpp.
///
/// The bond centre sits at a_i = r_i s and a_j = r_j s from the centres, s = |d| / (r_i + r_j),
/// written symmetrically so that swapping the two particles of a bond changes nothing but
/// signs (no round-off asymmetry). Force on j: -F_n n + F_t; torque on j: (-a_j n) x F_t + M;
/// i gets the opposite force and moment and its own arm, so momentum and angular momentum are
/// conserved.
///
/// Forms used by the loop (each symmetric under i <-> j, so the swap stays exact):
///   V = (v_j - v_i) - u x n,  u = a_i w_i + a_j w_j     (the two arm terms share one cross)
///   T_j = M - a_j (n x F_t),  T_i = -M - a_i (n x F_t)
///   1 / |d| and 1 / (r_i + r_j) from one division, q = 1 / (|d| (r_i + r_j)).
/// In 2D with t = (-n_y, n_x): V . n = (v_j - v_i) . n and V . t = (v_j - v_i) . t - u_z
/// (n . n = 1 up to round-off), so the stored scalars need no vector temporaries. The break
/// test compares the law's stresses with the strengths directly; the ratios that pick the mode
/// are only formed for a bond that breaks.
#pragma once

#include <floe/bond/parallel_bond.hpp>
#include <floe/store/bond_store.hpp>
#include <floe/store/particle_store.hpp>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <type_traits>

namespace floe::detail {

/// Rotates v by the rotation that takes unit vector a to unit vector b (Rodrigues, with
/// k = a x b, c = a . b: R v = c v + k x v + k (k . v) / (1 + c)).
template <class V>
[[nodiscard]] inline V rotate_between(const V& a, const V& b, const V& v) noexcept {
    using S = typename V::Scalar;
    const V k(a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]);
    const S c = a.dot(b);
    if (c <= S(-0.999999)) return -v; // axis flipped in one step: cannot happen with a stable dt
    const V kxv(k[1] * v[2] - k[2] * v[1], k[2] * v[0] - k[0] * v[2], k[0] * v[1] - k[1] * v[0]);
    return c * v + kxv + k * (k.dot(v) / (S(1) + c));
}

/// Rotates v about unit axis n by angle phi (small angles; exact Rodrigues).
template <class V>
[[nodiscard]] inline V rotate_about(const V& n, typename V::Scalar phi, const V& v) noexcept {
    using S = typename V::Scalar;
    const S c = std::cos(phi), s = std::sin(phi);
    const V nxv(n[1] * v[2] - n[2] * v[1], n[2] * v[0] - n[0] * v[2], n[0] * v[1] - n[1] * v[0]);
    return c * v + s * nxv + (S(1) - c) * n.dot(v) * n;
}

/// sin(phi) and 1 - cos(phi). Below |phi| = 1/64 (the spin of a bond in one stable step is far
/// smaller) by their Taylor series, whose first omitted terms, phi^9/9! and phi^10/10!, lie
/// below 1e-22 relative there; above by std::sin and std::cos.
template <class S>
inline void sin_one_minus_cos(S phi, S& sin_phi, S& one_minus_cos) noexcept {
    const S p2 = phi * phi;
    if (p2 < S(1) / S(4096)) {
        sin_phi = phi * (S(1) - p2 / S(6) * (S(1) - p2 / S(20) * (S(1) - p2 / S(42) * (S(1) - p2 / S(72)))));
        one_minus_cos = p2 / S(2) * (S(1) - p2 / S(12) * (S(1) - p2 / S(30) * (S(1) - p2 / S(56))));
    } else {
        sin_phi = std::sin(phi);
        one_minus_cos = S(1) - std::cos(phi);
    }
}

namespace bond_loop_detail {

/// Relative margin of the division-free break screen: its products and sums differ from the
/// law's quotients by a few ulp of the largest term, far below this.
inline constexpr double screen_margin = 1e-12;

/// Bonds per chunk of the two-pass loops: the chunk's geometry stays in L1.
inline constexpr std::size_t bond_chunk = 256;

/// False only when the bond is certainly below both strengths. For the parallel bond,
/// sigma = F_n / S + M_b / W_b > sigma_b is multiplied out by S W_b > 0 (and tau likewise by
/// S W_p), so the common case needs no division; a bond within the margin of a strength, and
/// every bond of another law, gets the law's own test.
template <class Law, class S>
[[nodiscard]] inline bool may_break(S fn, S ft_abs, S m_bend_abs, S m_twist_abs, S area, S bend, S polar, S sigma_max,
                                    S tau_max) noexcept {
    if constexpr (std::is_same_v<Law, bond::parallel_bond>) {
        const S eps = static_cast<S>(screen_margin);
        const S a = fn * bend, m = m_bend_abs * area, rs = sigma_max * area * bend;
        const S t = ft_abs * polar, tw = m_twist_abs * area, rt = tau_max * area * polar;
        // NaN stresses compare false in the law's test too
        return (a + m) + eps * (std::abs(a) + m + rs) > rs || (t + tw) + eps * (t + tw + rt) > rt;
    } else {
        (void)fn, (void)ft_abs, (void)m_bend_abs, (void)m_twist_abs, (void)area, (void)bend, (void)polar;
        (void)sigma_max, (void)tau_max;
        return true;
    }
}

/// Called for a bond whose stress exceeds a strength: reports it and breaks it.
template <class S, int D, class Stress, class OnBreak>
inline void report_break(bond_store<S, D>& bs, std::size_t b, const Stress& st, OnBreak& on_break) {
    const S rs = st.sigma / bs.sigma_max()[b];
    const S rt = st.tau / bs.tau_max()[b];
    on_break(b, rs >= rt ? bond::break_mode::tension : bond::break_mode::shear, st.sigma, st.tau);
    bs.break_bond(b);
}

template <class Dim, class Law, class OnBreak>
void bond_forces_2d(particle_store<Dim>& p, bond_store<typename Dim::scalar, 2>& bs, typename Dim::scalar dt,
                    OnBreak& on_break) {
    using S = typename Dim::scalar;
    const std::size_t nbonds = bs.size();
    const std::uint32_t* const bi = bs.first().data();
    const std::uint32_t* const bj = bs.second().data();
    const std::uint8_t* const alive = bs.alive().data();
    const S* const kna = bs.kn_area().data();
    const S* const kta = bs.kt_area().data();
    const S* const kni = bs.kn_inertia().data();
    const S* const area = bs.area().data();
    const S* const bend = bs.bend_modulus().data();
    const S* const smax = bs.sigma_max().data();
    const S* const tmax = bs.tau_max().data();
    // the history is also written by break_bond, so these are not restrict
    S* const fn = bs.normal_force().data();
    S* const ft = bs.shear_force(0).data();
    S* const mz = bs.moment(0).data();
    const S* const rad = p.radius().data();
    const S* const x0 = p.x(0).data();
    const S* const x1 = p.x(1).data();
    const S* const v0 = p.v(0).data();
    const S* const v1 = p.v(1).data();
    const S* const w = p.omega(0).data();
    S* const f0 = p.f(0).data();
    S* const f1 = p.f(1).data();
    S* const tz = p.torque(0).data();

    // two passes over chunks of bonds: the geometry (one sqrt and one division per bond, a long
    // dependency chain) in a short loop body, so many bonds are in flight at once, then the
    // update and the forces
    S nx_[bond_chunk], ny_[bond_chunk], s_[bond_chunk];
    for (std::size_t b0 = 0; b0 < nbonds; b0 += bond_chunk) {
        const std::size_t m = std::min(bond_chunk, nbonds - b0);
        for (std::size_t c = 0; c < m; ++c) {
            const std::size_t b = b0 + c, i = bi[b], j = bj[b];
            const S dx = x0[j] - x0[i], dy = x1[j] - x1[i];
            const S dist2 = dx * dx + dy * dy;
            const S dist = std::sqrt(dist2);
            const S rsum = rad[i] + rad[j];
            const S q = S(1) / (dist * rsum);
            const S inv_dist = q * rsum;
            nx_[c] = dx * inv_dist;
            ny_[c] = dy * inv_dist;
            s_[c] = dist2 * q; // |d| / (r_i + r_j)
        }
        for (std::size_t c = 0; c < m; ++c) {
            const std::size_t b = b0 + c;
            if (!alive[b]) continue;
            const std::size_t i = bi[b], j = bj[b];
            const S nx = nx_[c], ny = ny_[c];
            const S ai = rad[i] * s_[c], aj = rad[j] * s_[c];
            const S wi = w[i], wj = w[j];
            const S dvx = v0[j] - v0[i], dvy = v1[j] - v1[i];
            const S un = dvx * nx + dvy * ny;
            const S ut = (dvy * nx - dvx * ny) - (ai * wi + aj * wj);

            const S fnb = fn[b] + kna[b] * un * dt;
            const S ftb = ft[b] - kta[b] * ut * dt;
            const S mzb = mz[b] - kni[b] * ((wj - wi) * dt);
            fn[b] = fnb;
            ft[b] = ftb;
            mz[b] = mzb;

            // no twist in 2D: M_tw = 0 over a unit modulus adds nothing to tau
            const S ft_abs = std::abs(ftb), mz_abs = std::abs(mzb);
            if (may_break<Law>(fnb, ft_abs, mz_abs, S(0), area[b], bend[b], S(1), smax[b], tmax[b])) [[unlikely]] {
                const auto st = Law::stress(fnb, ft_abs, mz_abs, S(0), area[b], bend[b], S(1));
                if (st.sigma > smax[b] || st.tau > tmax[b]) {
                    report_break(bs, b, st, on_break);
                    continue;
                }
            }

            const S fx = -fnb * nx - ftb * ny; // -F_n n + F_t t
            const S fy = -fnb * ny + ftb * nx;
            f0[j] += fx;
            f1[j] += fy;
            f0[i] -= fx;
            f1[i] -= fy;
            tz[j] += mzb - aj * ftb;
            tz[i] += -ai * ftb - mzb;
        }
    }
}

template <class Dim, class Law, class OnBreak>
void bond_forces_3d(particle_store<Dim>& p, bond_store<typename Dim::scalar, 3>& bs, typename Dim::scalar dt,
                    OnBreak& on_break) {
    using S = typename Dim::scalar;
    const std::size_t nbonds = bs.size();
    const std::uint32_t* const bi = bs.first().data();
    const std::uint32_t* const bj = bs.second().data();
    const std::uint8_t* const alive = bs.alive().data();
    const S* const kna = bs.kn_area().data();
    const S* const kta = bs.kt_area().data();
    const S* const kni = bs.kn_inertia().data();
    const S* const ktj = bs.kt_polar().data();
    const S* const area = bs.area().data();
    const S* const bend = bs.bend_modulus().data();
    const S* const polar = bs.polar_modulus().data();
    const S* const smax = bs.sigma_max().data();
    const S* const tmax = bs.tau_max().data();
    // the history is also written by break_bond, so these are not restrict
    S* const fn = bs.normal_force().data();
    S* const ax[3] = {bs.axis(0).data(), bs.axis(1).data(), bs.axis(2).data()};
    S* const fs[3] = {bs.shear_force(0).data(), bs.shear_force(1).data(), bs.shear_force(2).data()};
    S* const ms[3] = {bs.moment(0).data(), bs.moment(1).data(), bs.moment(2).data()};
    const S* const rad = p.radius().data();
    const S* x[3];
    const S* v[3];
    const S* w[3];
    S* f[3];
    S* t[3];
    for (int c = 0; c < 3; ++c) {
        x[c] = p.x(c).data();
        v[c] = p.v(c).data();
        w[c] = p.omega(c).data();
        f[c] = p.f(c).data();
        t[c] = p.torque(c).data();
    }
    const auto cross = [](const S* a, const S* b, S* out) {
        out[0] = a[1] * b[2] - a[2] * b[1];
        out[1] = a[2] * b[0] - a[0] * b[2];
        out[2] = a[0] * b[1] - a[1] * b[0];
    };
    const auto dot = [](const S* a, const S* b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; };

    for (std::size_t b = 0; b < nbonds; ++b) {
        if (!alive[b]) continue;
        const std::size_t i = bi[b], j = bj[b];
        S d[3];
        for (int c = 0; c < 3; ++c) d[c] = x[c][j] - x[c][i];
        const S dist2 = dot(d, d);
        const S dist = std::sqrt(dist2);
        const S rsum = rad[i] + rad[j];
        const S q = S(1) / (dist * rsum);
        const S inv_dist = q * rsum;
        const S s = dist2 * q; // |d| / (r_i + r_j)
        const S ai = rad[i] * s, aj = rad[j] * s;
        S n[3], wi[3], wj[3], u[3], dw[3], vel[3];
        for (int c = 0; c < 3; ++c) {
            n[c] = d[c] * inv_dist;
            wi[c] = w[c][i];
            wj[c] = w[c][j];
            u[c] = ai * wi[c] + aj * wj[c];
            dw[c] = (wj[c] - wi[c]) * dt;
        }
        S uxn[3];
        cross(u, n, uxn);
        for (int c = 0; c < 3; ++c) vel[c] = (v[c][j] - v[c][i]) - uxn[c];

        S old_n[3], fv[3], mv[3];
        for (int c = 0; c < 3; ++c) {
            old_n[c] = ax[c][b];
            fv[c] = fs[c][b];
            mv[c] = ms[c][b];
        }
        // turn the stored shear force and moment with the axis: old n -> n (Rodrigues with
        // k = old x n, c = old . n), then by the mean spin about n
        S k[3];
        cross(old_n, n, k);
        const S cb = dot(old_n, n);
        if (cb <= S(-0.999999)) [[unlikely]] { // axis flipped in one step: cannot happen with a stable dt
            for (int c = 0; c < 3; ++c) {
                fv[c] = -fv[c];
                mv[c] = -mv[c];
            }
        } else {
            const S inv1c = S(1) / (S(1) + cb);
            S kxf[3], kxm[3];
            cross(k, fv, kxf);
            cross(k, mv, kxm);
            const S kf = dot(k, fv) * inv1c, km = dot(k, mv) * inv1c;
            for (int c = 0; c < 3; ++c) {
                fv[c] = cb * fv[c] + kxf[c] + k[c] * kf;
                mv[c] = cb * mv[c] + kxm[c] + k[c] * km;
            }
        }
        {
            S wsum[3];
            for (int c = 0; c < 3; ++c) wsum[c] = wi[c] + wj[c];
            const S spin = S(0.5) * dot(wsum, n) * dt;
            S sn, omc;
            sin_one_minus_cos(spin, sn, omc);
            const S cs = S(1) - omc;
            S nxf[3], nxm[3];
            cross(n, fv, nxf);
            cross(n, mv, nxm);
            const S nf = omc * dot(n, fv), nm = omc * dot(n, mv);
            for (int c = 0; c < 3; ++c) {
                fv[c] = cs * fv[c] + sn * nxf[c] + nf * n[c];
                mv[c] = cs * mv[c] + sn * nxm[c] + nm * n[c];
            }
        }
        const S un = dot(vel, n);
        fn[b] += kna[b] * un * dt;
        const S fnb = fn[b];
        for (int c = 0; c < 3; ++c) fv[c] -= kta[b] * (vel[c] - un * n[c]) * dt;
        const S fdn = dot(fv, n);
        for (int c = 0; c < 3; ++c) fv[c] -= fdn * n[c]; // keep it in the section plane
        const S dtw = dot(dw, n);
        for (int c = 0; c < 3; ++c) mv[c] -= kni[b] * (dw[c] - dtw * n[c]) + ktj[b] * dtw * n[c];
        for (int c = 0; c < 3; ++c) {
            ax[c][b] = n[c];
            fs[c][b] = fv[c];
            ms[c][b] = mv[c];
        }
        const S mtw = dot(mv, n);
        S mb[3];
        for (int c = 0; c < 3; ++c) mb[c] = mv[c] - mtw * n[c];
        const S ft_abs = std::sqrt(dot(fv, fv)), mb_abs = std::sqrt(dot(mb, mb)), mtw_abs = std::abs(mtw);
        if (may_break<Law>(fnb, ft_abs, mb_abs, mtw_abs, area[b], bend[b], polar[b], smax[b], tmax[b])) [[unlikely]] {
            const auto st = Law::stress(fnb, ft_abs, mb_abs, mtw_abs, area[b], bend[b], polar[b]);
            if (st.sigma > smax[b] || st.tau > tmax[b]) {
                report_break(bs, b, st, on_break);
                continue;
            }
        }

        S nxf[3];
        cross(n, fv, nxf);
        for (int c = 0; c < 3; ++c) {
            const S fj = -fnb * n[c] + fv[c];
            f[c][j] += fj;
            f[c][i] -= fj;
            t[c][j] += mv[c] - aj * nxf[c];
            t[c][i] += -ai * nxf[c] - mv[c];
        }
    }
}

} // namespace bond_loop_detail

/// Updates and applies every intact bond; calls `on_break(b, mode, sigma, tau)` for each bond
/// that breaks in this step (its force is then not applied). `on_break` may read the stores but
/// must not add particles or bonds.
template <class Dim, class Law, class OnBreak>
void bond_forces(particle_store<Dim>& p, bond_store<typename Dim::scalar, Dim::dim>& bs, const Law& law,
                 typename Dim::scalar dt, OnBreak&& on_break) {
    (void)law;
    if constexpr (Dim::dim == 2) bond_loop_detail::bond_forces_2d<Dim, Law>(p, bs, dt, on_break);
    else bond_loop_detail::bond_forces_3d<Dim, Law>(p, bs, dt, on_break);
}

} // namespace floe::detail
