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
#pragma once

#include <floe/bond/parallel_bond.hpp>
#include <floe/store/bond_store.hpp>
#include <floe/store/particle_store.hpp>

#include <cmath>
#include <cstddef>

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

/// Updates and applies every intact bond; calls `on_break(b, mode, sigma, tau)` for each bond
/// that breaks in this step (its force is then not applied).
template <class Dim, class Law, class OnBreak>
void bond_forces(particle_store<Dim>& p, bond_store<typename Dim::scalar, Dim::dim>& bs, const Law& law,
                 typename Dim::scalar dt, OnBreak&& on_break) {
    using S = typename Dim::scalar;
    using V = typename Dim::vector;
    using A = typename Dim::angular;
    constexpr int D = Dim::dim;
    (void)law;
    const auto bi = bs.first();
    const auto bj = bs.second();
    const auto alive = bs.alive();
    const auto kna = bs.kn_area();
    const auto kta = bs.kt_area();
    const auto kni = bs.kn_inertia();
    const auto ktj = bs.kt_polar();
    const auto rad = p.radius();
    auto fn = bs.normal_force();

    for (std::size_t b = 0; b < bs.size(); ++b) {
        if (!alive[b]) continue;
        const std::size_t i = bi[b], j = bj[b];
        const V d = p.position(j) - p.position(i);
        const S dist = d.norm();
        const V n = d / dist;
        const S s = dist / (rad[i] + rad[j]);
        const S ai = rad[i] * s, aj = rad[j] * s;
        const A wi = p.angular_velocity(i), wj = p.angular_velocity(j);
        const V vel = p.velocity(j) + Dim::cross(wj, (-aj) * n) - (p.velocity(i) + Dim::cross(wi, ai * n));
        const A dw = (wj - wi) * dt;

        V ft_vec;
        A m;
        S ft_abs, m_bend_abs, m_twist_abs;
        if constexpr (D == 2) {
            const V t(-n[1], n[0]);
            fn[b] += kna[b] * vel.dot(n) * dt;
            S& ft = bs.shear_force(0)[b];
            ft -= kta[b] * vel.dot(t) * dt;
            S& mz = bs.moment(0)[b];
            mz -= kni[b] * dw[0];
            ft_vec = ft * t;
            m = A(mz);
            ft_abs = std::abs(ft);
            m_bend_abs = std::abs(mz);
            m_twist_abs = S(0);
        } else {
            V old_n(bs.axis(0)[b], bs.axis(1)[b], bs.axis(2)[b]);
            V ft(bs.shear_force(0)[b], bs.shear_force(1)[b], bs.shear_force(2)[b]);
            A mv(bs.moment(0)[b], bs.moment(1)[b], bs.moment(2)[b]);
            ft = rotate_between(old_n, n, ft);
            mv = rotate_between(old_n, n, mv);
            const S spin = S(0.5) * (wi + wj).dot(n) * dt;
            ft = rotate_about(n, spin, ft);
            mv = rotate_about(n, spin, mv);
            const S un = vel.dot(n);
            fn[b] += kna[b] * un * dt;
            ft -= kta[b] * (vel - un * n) * dt;
            ft -= ft.dot(n) * n; // keep it in the section plane
            const S dtw = dw.dot(n);
            mv -= kni[b] * (dw - dtw * n) + ktj[b] * dtw * n;
            for (int k = 0; k < 3; ++k) {
                bs.axis(k)[b] = n[k];
                bs.shear_force(k)[b] = ft[k];
                bs.moment(k)[b] = mv[k];
            }
            const S mtw = mv.dot(n);
            ft_vec = ft;
            m = mv;
            ft_abs = ft.norm();
            m_twist_abs = std::abs(mtw);
            m_bend_abs = (mv - mtw * n).norm();
        }

        const auto st = Law::stress(fn[b], ft_abs, m_bend_abs, m_twist_abs, bs.area()[b], bs.bend_modulus()[b],
                                    bs.polar_modulus()[b]);
        const S rs = st.sigma / bs.sigma_max()[b];
        const S rt = st.tau / bs.tau_max()[b];
        if (rs > S(1) || rt > S(1)) {
            on_break(b, rs >= rt ? bond::break_mode::tension : bond::break_mode::shear, st.sigma, st.tau);
            bs.break_bond(b);
            continue;
        }

        const V fj = -fn[b] * n + ft_vec;
        const A tj = Dim::moment((-aj) * n, ft_vec) + m;
        const A ti = Dim::moment(ai * n, -ft_vec) - m;
        for (int k = 0; k < D; ++k) {
            p.f(k)[j] += fj[k];
            p.f(k)[i] -= fj[k];
        }
        for (int k = 0; k < Dim::rot_dim; ++k) {
            p.torque(k)[j] += tj[k];
            p.torque(k)[i] += ti[k];
        }
    }
}

} // namespace floe::detail
