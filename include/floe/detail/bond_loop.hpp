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
/// Forms used by the loops (each symmetric under i <-> j, so the swap stays exact):
///   V = (v_j - v_i) - u x n,  u = a_i w_i + a_j w_j     (the two arm terms share one cross)
///   T_j = M - a_j (n x F_t),  T_i = -M - a_i (n x F_t)
///   1 / |d| and s from one division, q = 1 / (|d| (r_i + r_j)): 1/|d| = q (r_i + r_j), s = |d|^2 q.
/// In 2D with t = (-n_y, n_x): V . n = (v_j - v_i) . n and V . t = (v_j - v_i) . t - u_z
/// (n . n = 1 up to round-off). In 3D the stored shear force and moment turn with the axis by
/// Rodrigues' formula: first the rotation taking the old axis a to n (k = a x n, c = a . n:
/// R v = c v + k x v + k (k . v) / (1 + c)), then the mean spin phi = (w_i + w_j) . n dt / 2
/// about n (R v = cos(phi) v + sin(phi) n x v + (1 - cos(phi)) (n . v) n).
///
/// Speed (see the loops): two bonds per iteration in the lanes of a `pack2` (bit for bit the
/// scalar arithmetic, the forces added lane 0 first, so in bond order); the geometry, with its
/// square root and division, in a pass of its own over a chunk of bonds before the update; a
/// division-free screen in front of the law's breakage test.
#pragma once

#include <floe/bond/parallel_bond.hpp>
#include <floe/detail/force_sink.hpp>
#include <floe/detail/pack.hpp>
#include <floe/store/bond_store.hpp>
#include <floe/store/particle_store.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <type_traits>

namespace floe::detail {

/// sin(phi) and 1 - cos(phi). Below |phi| = 1/64 (the spin of a bond in one stable step is far
/// smaller) by their Taylor series, whose first omitted terms, phi^11/11! and phi^10/10!, lie
/// below 1e-20 relative there; above by std::sin and std::cos.
template <class S>
inline void sin_one_minus_cos(S phi, S& sin_phi, S& one_minus_cos) noexcept {
    const S p2 = phi * phi;
    if (p2 < S(1) / S(4096)) {
        // Horner with the reciprocals as constants (a division each would cost more than the rest)
        constexpr S c6 = S(1) / S(6), c20 = S(1) / S(20), c42 = S(1) / S(42), c72 = S(1) / S(72);
        constexpr S c12 = S(1) / S(12), c30 = S(1) / S(30), c56 = S(1) / S(56);
        sin_phi = phi * (S(1) - p2 * c6 * (S(1) - p2 * c20 * (S(1) - p2 * c42 * (S(1) - p2 * c72))));
        one_minus_cos = S(0.5) * p2 * (S(1) - p2 * c12 * (S(1) - p2 * c30 * (S(1) - p2 * c56)));
    } else {
        sin_phi = std::sin(phi);
        one_minus_cos = S(1) - std::cos(phi);
    }
}

/// `sin_one_minus_cos` lane by lane: the series on both lanes when both angles are small.
template <class S>
inline void sin_one_minus_cos(pack2<S> phi, pack2<S>& sin_phi, pack2<S>& one_minus_cos) noexcept {
    const pack2<S> p2 = phi * phi;
    if ((p2 < pack2<S>(S(1) / S(4096))).lane(0) && (p2 < pack2<S>(S(1) / S(4096))).lane(1)) [[likely]] {
        const pack2<S> c6(S(1) / S(6)), c20(S(1) / S(20)), c42(S(1) / S(42)), c72(S(1) / S(72));
        const pack2<S> c12(S(1) / S(12)), c30(S(1) / S(30)), c56(S(1) / S(56)), one(S(1)), half(S(0.5));
        sin_phi = phi * (one - p2 * c6 * (one - p2 * c20 * (one - p2 * c42 * (one - p2 * c72))));
        one_minus_cos = half * p2 * (one - p2 * c12 * (one - p2 * c30 * (one - p2 * c56)));
    } else {
        S s0, s1, o0, o1;
        sin_one_minus_cos(phi.lane(0), s0, o0);
        sin_one_minus_cos(phi.lane(1), s1, o1);
        sin_phi = pack2<S>(s0, s1);
        one_minus_cos = pack2<S>(o0, o1);
    }
}

namespace bond_loop_detail {

/// Relative margin of the division-free break screen: its products and sums differ from the
/// law's quotients by a few ulp of the largest term, far below this.
inline constexpr double screen_margin = 1e-12;

/// Bonds per chunk of the multi-pass loops: the chunk's geometry stays in L1.
inline constexpr std::size_t bond_chunk = 256;

/// False only when the bond is certainly below both strengths (lane-wise for a `pack2`). For the
/// parallel bond, sigma = F_n / S + M_b / W_b > sigma_b is multiplied out by S W_b > 0 (and tau
/// likewise by S W_p), so the common case needs no division; a bond within the margin of a
/// strength, and every bond of another law, gets the law's own test. `Twist` false: the plane
/// case, M_tw = 0 and tau = |F_t| / S.
template <class Law, bool Twist, class V>
[[nodiscard]] inline auto may_break(V fn, V ft_abs, V m_bend_abs, V m_twist_abs, V area, V bend, V polar, V sigma_max,
                                    V tau_max) noexcept {
    if constexpr (std::is_same_v<Law, bond::parallel_bond>) {
        using std::abs;
        const V eps(screen_margin);
        const V a = fn * bend, m = m_bend_abs * area, rs = sigma_max * area * bend;
        // NaN stresses compare false in the law's test too
        const auto tension = (a + m) + eps * (abs(a) + m + rs) > rs;
        const auto shear = [&] {
            if constexpr (Twist) {
                const V t = ft_abs * polar, tw = m_twist_abs * area, rt = tau_max * area * polar;
                return (t + tw) + eps * (t + tw + rt) > rt;
            } else {
                (void)m_twist_abs, (void)polar;
                const V rt = tau_max * area;
                return ft_abs + eps * (ft_abs + rt) > rt;
            }
        }();
        if constexpr (std::is_floating_point_v<V>) return tension || shear;
        else return tension | shear;
    } else {
        (void)fn, (void)ft_abs, (void)m_bend_abs, (void)m_twist_abs, (void)area, (void)bend, (void)polar;
        (void)sigma_max, (void)tau_max;
        if constexpr (std::is_floating_point_v<V>) return true;
        else return V::mask::from(true, true);
    }
}

/// Called for a bond whose stress exceeds a strength: reports it (`on_break` breaks it, at once
/// or after the loop; its force is not applied either way).
template <class S, int D, class Stress, class OnBreak>
inline void report_break(bond_store<S, D>& bs, std::size_t b, const Stress& st, OnBreak& on_break) {
    const S rs = st.sigma / bs.sigma_max()[b];
    const S rt = st.tau / bs.tau_max()[b];
    on_break(b, rs >= rt ? bond::break_mode::tension : bond::break_mode::shear, st.sigma, st.tau);
}

/// The rate at which the bond's length changed over the step, from the relative velocity of
/// the centres dv (the displacement of the step is dv dt, exactly, in both integrators), with
/// v_n = dv . n along the axis n at the end of the step and |d| the length there. With
/// a = v_n dt along the axis and b^2 = dt^2 (|dv|^2 - v_n^2) across it, the length before was
/// |d - dv dt| = sqrt((|d| - a)^2 + b^2), so
///
///   (|d| - |d - dv dt|) / dt = v_n - dt (|dv|^2 - v_n^2) / (2 (|d| - a)) + O(b^4 / |d|^3)
///
/// with 1 / (|d| - a) = (1 + a / |d|) / |d| to the same order. Taking v_n alone (the stretch
/// along the end axis) counts |d| (1 - cos dtheta) of stretch in every step the bond turns by
/// dtheta: a spinning floe would build tension and gain energy as (omega dt)^2 per step; here a
/// rigid turn leaves an error of order dtheta^4.
template <class P>
[[nodiscard]] inline P stretch_rate(P vn, P dv2, P inv_len, P dt) noexcept {
    using S = typename P::scalar;
    return vn - P(S(0.5)) * dt * (dv2 - vn * vn) * inv_len * (P(S(1)) + vn * dt * inv_len);
}

/// break_at_midpoint: with the energy ledger on (`Sink::tracks_energy`), a bond that breaks
/// is handed to `on_break` holding the mean of its forces before and after this step's
/// increment. Its force last acted at the previous evaluation, which in velocity Verlet covers
/// the motion up to the half step; the strain energy of the mean state is the energy the bond
/// held there, so that is what the ledger counts as released (the trial state over-counts it by
/// half an increment, several per cent of the released energy in a fast crack). The store's
/// history of a broken bond is not used again, so the step's motion is unchanged.
///
/// A chunk's forces and moments before the increment, in the history's frame of this step
/// (3D loop, ledger on).
template <class S, bool On>
struct previous_history {};
template <class S>
struct previous_history<S, true> {
    alignas(16) S fn[bond_chunk];
    alignas(16) S fs[3][bond_chunk];
    alignas(16) S ms[3][bond_chunk];
};

/// The two bonds of one lane pair of a chunk's loop: b = c0 + e and b + 1 (the last odd bond of
/// a chunk runs in both lanes; lane 1 is then dropped), their particles, which are intact, and
/// `own(a)`: the pair's entries of a per-bond array.
template <class P>
struct bond_lanes {
    std::size_t b, i0, j0, i1, j1;
    bool two, on0, on1;
    bond_lanes(std::size_t c0, std::size_t e, std::size_t m, const std::uint8_t* alive, const std::uint32_t* bi,
               const std::uint32_t* bj) noexcept
        : b(c0 + e), two(e + 1 < m) {
        const std::size_t b1 = two ? b + 1 : b;
        i0 = bi[b], j0 = bj[b], i1 = bi[b1], j1 = bj[b1];
        on0 = alive[b] != 0;
        on1 = two && alive[b + 1] != 0;
    }
    [[nodiscard]] bool idle() const noexcept { return !on0 && !on1; }
    [[nodiscard]] P own(const typename P::scalar* a) const noexcept { return two ? P::load(a + b) : P(a[b]); }
};

/// The 2D loop, two bonds per iteration in the lanes of a `pack2` (lane l is bond b + l). Forces
/// are added lane 0 first, so the sums come out as a one-bond loop would give them.
template <class Dim, class Law, class Sink, class OnBreak>
void bond_forces_2d(particle_store<Dim>& p, bond_store<typename Dim::scalar, 2>& bs, typename Dim::scalar dt,
                    std::size_t lo, std::size_t hi, Sink& sink, OnBreak& on_break) {
    using S = typename Dim::scalar;
    using P = pack2<S>;
    using M = typename P::mask;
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
    const P pdt(dt);

    // two passes over chunks of bonds: the geometry (a square root and a division per bond, a
    // long dependency chain) in a short loop body, so many bonds are in flight at once, then the
    // update and the forces
    alignas(16) S nx_[bond_chunk], ny_[bond_chunk], s_[bond_chunk], inv_len_[bond_chunk];
    for (std::size_t c0 = lo; c0 < std::min(hi, nbonds); c0 += bond_chunk) {
        const std::size_t m = std::min({bond_chunk, nbonds - c0, hi - c0});
        for (std::size_t e = 0; e < m; e += 2) { // bonds c0 + e and c0 + e + 1 (the last one twice)
            const std::size_t b = c0 + e, b1 = e + 1 < m ? b + 1 : b;
            const std::size_t i0 = bi[b], j0 = bj[b], i1 = bi[b1], j1 = bj[b1];
            const P dx = P::gather(x0, j0, j1) - P::gather(x0, i0, i1);
            const P dy = P::gather(x1, j0, j1) - P::gather(x1, i0, i1);
            const P dist2 = dx * dx + dy * dy;
            const P dist = sqrt(dist2);
            const P rsum = P::gather(rad, i0, i1) + P::gather(rad, j0, j1);
            const P q = P(S(1)) / (dist * rsum);
            const P inv_dist = q * rsum;
            (dx * inv_dist).store(nx_ + e);
            (dy * inv_dist).store(ny_ + e);
            (dist2 * q).store(s_ + e); // |d| / (r_i + r_j)
            inv_dist.store(inv_len_ + e);
        }
        for (std::size_t e = 0; e < m; e += 2) {
            const bond_lanes<P> lanes(c0, e, m, alive, bi, bj);
            if (lanes.idle()) continue;
            const auto [b, i0, j0, i1, j1, two, on0, on1] = lanes;
            const auto own = [&](const S* a) { return lanes.own(a); };
            const auto at_i = [&](const S* a) { return P::gather(a, i0, i1); };
            const auto at_j = [&](const S* a) { return P::gather(a, j0, j1); };

            const P nx = P::load(nx_ + e), ny = P::load(ny_ + e), s = P::load(s_ + e);
            const P ai = at_i(rad) * s, aj = at_j(rad) * s;
            const P wi = at_i(w), wj = at_j(w);
            const P dvx = at_j(v0) - at_i(v0), dvy = at_j(v1) - at_i(v1);
            const P un = stretch_rate(dvx * nx + dvy * ny, dvx * dvx + dvy * dvy, P::load(inv_len_ + e), pdt);
            const P ut = (dvy * nx - dvx * ny) - (ai * wi + aj * wj);

            const P fn0 = own(fn), ft0 = own(ft), mz0 = own(mz);
            const P fnb = fn0 + own(kna) * un * pdt;
            const P ftb = ft0 - own(kta) * ut * pdt;
            const P mzb = mz0 - own(kni) * ((wj - wi) * pdt);
            if (on0 && on1) {
                fnb.store(fn + b);
                ftb.store(ft + b);
                mzb.store(mz + b);
            } else {
                const int l = on0 ? 0 : 1;
                fn[b + std::size_t(l)] = fnb.lane(l);
                ft[b + std::size_t(l)] = ftb.lane(l);
                mz[b + std::size_t(l)] = mzb.lane(l);
            }

            // no twist in 2D: M_tw = 0 over a unit modulus adds nothing to tau
            const P ft_abs = abs(ftb), mz_abs = abs(mzb);
            bool apply[2] = {on0, on1};
            const M risky = may_break<Law, false>(fnb, ft_abs, mz_abs, P(S(0)), own(area), own(bend), P(S(1)),
                                                  own(smax), own(tmax)) &
                            M::from(on0, on1);
            if (risky.any()) [[unlikely]] {
                for (int l = 0; l < 2; ++l) {
                    if (!risky.lane(l)) continue;
                    const std::size_t bl = b + std::size_t(l);
                    const auto st =
                        Law::stress(fnb.lane(l), ft_abs.lane(l), mz_abs.lane(l), S(0), area[bl], bend[bl], S(1));
                    if (st.sigma > smax[bl] || st.tau > tmax[bl]) {
                        if constexpr (Sink::tracks_energy) { // see break_at_midpoint
                            fn[bl] = S(0.5) * (fn0.lane(l) + fnb.lane(l));
                            ft[bl] = S(0.5) * (ft0.lane(l) + ftb.lane(l));
                            mz[bl] = S(0.5) * (mz0.lane(l) + mzb.lane(l));
                        }
                        report_break(bs, bl, st, on_break);
                        apply[l] = false;
                    }
                }
            }

            const P fx = -fnb * nx - ftb * ny; // -F_n n + F_t t
            const P fy = -fnb * ny + ftb * nx;
            const P tj = mzb - aj * ftb;
            const P ti = -ai * ftb - mzb;
            const std::size_t pi[2] = {i0, i1}, pj[2] = {j0, j1};
            for (int l = 0; l < 2; ++l) {
                if (!apply[l]) continue;
                const S fl[2] = {fx.lane(l), fy.lane(l)}, tjl[1] = {tj.lane(l)}, til[1] = {ti.lane(l)};
                sink.bond(b + std::size_t(l), pi[l], pj[l], fl, tjl, til);
            }
        }
    }
}

template <class Dim, class Law, class Sink, class OnBreak>
void bond_forces_3d(particle_store<Dim>& p, bond_store<typename Dim::scalar, 3>& bs, typename Dim::scalar dt,
                    std::size_t lo, std::size_t hi, Sink& sink, OnBreak& on_break) {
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
    for (int c = 0; c < 3; ++c) {
        x[c] = p.x(c).data();
        v[c] = p.v(c).data();
        w[c] = p.omega(c).data();
    }
    using P = pack2<S>;
    using M = typename P::mask;
    using V3 = std::array<P, 3>;
    const auto cross = [](const V3& a, const V3& b) {
        return V3{a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
    };
    const auto dot = [](const V3& a, const V3& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; };
    const P pdt(dt), one(S(1)), half(S(0.5));

    // three passes over chunks of bonds, two bonds per iteration in the lanes of a pack2 (see the
    // 2D loop): geometry; history update; stress check and forces (reading back the history just
    // stored, from L1). Short bodies keep many bonds in flight.
    alignas(16) S n_[3][bond_chunk], s_[bond_chunk], inv_len_[bond_chunk];
    previous_history<S, Sink::tracks_energy> before; // the energy ledger's break_at_midpoint
    for (std::size_t c0 = lo; c0 < std::min(hi, nbonds); c0 += bond_chunk) {
        const std::size_t m = std::min({bond_chunk, nbonds - c0, hi - c0});
        for (std::size_t e = 0; e < m; e += 2) { // bonds c0 + e and c0 + e + 1 (the last one twice)
            const std::size_t b = c0 + e, b1 = e + 1 < m ? b + 1 : b;
            const std::size_t i0 = bi[b], j0 = bj[b], i1 = bi[b1], j1 = bj[b1];
            V3 d;
            for (int c = 0; c < 3; ++c) d[c] = P::gather(x[c], j0, j1) - P::gather(x[c], i0, i1);
            const P dist2 = dot(d, d);
            const P dist = sqrt(dist2);
            const P rsum = P::gather(rad, i0, i1) + P::gather(rad, j0, j1);
            const P q = one / (dist * rsum);
            const P inv_dist = q * rsum;
            for (int c = 0; c < 3; ++c) (d[c] * inv_dist).store(n_[c] + e);
            (dist2 * q).store(s_ + e); // |d| / (r_i + r_j)
            inv_dist.store(inv_len_ + e);
        }
        for (std::size_t e = 0; e < m; e += 2) {
            const bond_lanes<P> lanes(c0, e, m, alive, bi, bj);
            if (lanes.idle()) continue;
            const auto [b, i0, j0, i1, j1, two, on0, on1] = lanes;
            const auto own = [&](const S* a) { return lanes.own(a); };
            const P s = P::load(s_ + e);
            const P ai = P::gather(rad, i0, i1) * s, aj = P::gather(rad, j0, j1) * s;
            V3 n, wi, wj, u, dw, dv;
            for (int c = 0; c < 3; ++c) {
                n[c] = P::load(n_[c] + e);
                wi[c] = P::gather(w[c], i0, i1);
                wj[c] = P::gather(w[c], j0, j1);
                u[c] = ai * wi[c] + aj * wj[c];
                dw[c] = (wj[c] - wi[c]) * pdt;
                dv[c] = P::gather(v[c], j0, j1) - P::gather(v[c], i0, i1);
            }
            const V3 uxn = cross(u, n);
            V3 vel;
            for (int c = 0; c < 3; ++c) vel[c] = dv[c] - uxn[c];

            V3 old_n, fv, mv;
            for (int c = 0; c < 3; ++c) {
                old_n[c] = own(ax[c]);
                fv[c] = own(fs[c]);
                mv[c] = own(ms[c]);
            }
            // turn the stored shear force and moment with the axis: old n -> n (Rodrigues with
            // k = old x n, c = old . n), then by the mean spin about n
            {
                const V3 k = cross(old_n, n);
                const P cb = dot(old_n, n);
                // axis flipped in one step (cannot happen with a stable dt): -v
                const M flip = cb <= P(S(-0.999999));
                const P inv1c = one / (one + cb);
                const V3 kxf = cross(k, fv), kxm = cross(k, mv);
                const P kf = dot(k, fv) * inv1c, km = dot(k, mv) * inv1c;
                for (int c = 0; c < 3; ++c) {
                    fv[c] = select(flip, -fv[c], cb * fv[c] + kxf[c] + k[c] * kf);
                    mv[c] = select(flip, -mv[c], cb * mv[c] + kxm[c] + k[c] * km);
                }
            }
            {
                V3 wsum;
                for (int c = 0; c < 3; ++c) wsum[c] = wi[c] + wj[c];
                const P spin = half * dot(wsum, n) * pdt;
                P sn, omc;
                sin_one_minus_cos(spin, sn, omc);
                const P cs = one - omc;
                const V3 nxf = cross(n, fv), nxm = cross(n, mv);
                const P nf = omc * dot(n, fv), nm = omc * dot(n, mv);
                for (int c = 0; c < 3; ++c) {
                    fv[c] = cs * fv[c] + sn * nxf[c] + nf * n[c];
                    mv[c] = cs * mv[c] + sn * nxm[c] + nm * n[c];
                }
            }
            if constexpr (Sink::tracks_energy) {
                own(fn).store(before.fn + e);
                for (int c = 0; c < 3; ++c) {
                    fv[c].store(before.fs[c] + e);
                    mv[c].store(before.ms[c] + e);
                }
            }
            const P un = stretch_rate(dot(dv, n), dot(dv, dv), P::load(inv_len_ + e), pdt);
            const P fnb = own(fn) + own(kna) * un * pdt;
            const P kt = own(kta);
            for (int c = 0; c < 3; ++c) fv[c] = fv[c] - kt * (vel[c] - un * n[c]) * pdt;
            const P fdn = dot(fv, n);
            for (int c = 0; c < 3; ++c) fv[c] = fv[c] - fdn * n[c]; // keep it in the section plane
            const P dtw = dot(dw, n);
            const P kb = own(kni), ktw = own(ktj);
            for (int c = 0; c < 3; ++c) mv[c] = mv[c] - (kb * (dw[c] - dtw * n[c]) + ktw * dtw * n[c]);
            const auto put = [&](S* a, P val) {
                if (on0 && on1) {
                    val.store(a + b);
                } else {
                    const int l = on0 ? 0 : 1;
                    a[b + std::size_t(l)] = val.lane(l);
                }
            };
            put(fn, fnb);
            for (int c = 0; c < 3; ++c) {
                put(ax[c], n[c]);
                put(fs[c], fv[c]);
                put(ms[c], mv[c]);
            }
        }
        for (std::size_t e = 0; e < m; e += 2) {
            const bond_lanes<P> lanes(c0, e, m, alive, bi, bj);
            if (lanes.idle()) continue;
            const auto [b, i0, j0, i1, j1, two, on0, on1] = lanes;
            const auto own = [&](const S* a) { return lanes.own(a); };
            const P s = P::load(s_ + e);
            const P ai = P::gather(rad, i0, i1) * s, aj = P::gather(rad, j0, j1) * s;
            const P fnb = own(fn);
            V3 n, fv, mv;
            for (int c = 0; c < 3; ++c) {
                n[c] = P::load(n_[c] + e);
                fv[c] = own(fs[c]);
                mv[c] = own(ms[c]);
            }
            const P mtw = dot(mv, n);
            V3 mb;
            for (int c = 0; c < 3; ++c) mb[c] = mv[c] - mtw * n[c];
            const P ft_abs = sqrt(dot(fv, fv)), mb_abs = sqrt(dot(mb, mb)), mtw_abs = abs(mtw);
            bool apply[2] = {on0, on1};
            const M risky = may_break<Law, true>(fnb, ft_abs, mb_abs, mtw_abs, own(area), own(bend), own(polar),
                                                 own(smax), own(tmax)) &
                            M::from(on0, on1);
            if (risky.any()) [[unlikely]] {
                for (int l = 0; l < 2; ++l) {
                    if (!risky.lane(l)) continue;
                    const std::size_t bl = b + std::size_t(l);
                    const auto st = Law::stress(fnb.lane(l), ft_abs.lane(l), mb_abs.lane(l), mtw_abs.lane(l), area[bl],
                                                bend[bl], polar[bl]);
                    if (st.sigma > smax[bl] || st.tau > tmax[bl]) {
                        if constexpr (Sink::tracks_energy) { // see break_at_midpoint
                            const std::size_t el = e + std::size_t(l);
                            fn[bl] = S(0.5) * (before.fn[el] + fn[bl]);
                            for (int c = 0; c < 3; ++c) {
                                fs[c][bl] = S(0.5) * (before.fs[c][el] + fs[c][bl]);
                                ms[c][bl] = S(0.5) * (before.ms[c][el] + ms[c][bl]);
                            }
                        }
                        report_break(bs, bl, st, on_break);
                        apply[l] = false;
                    }
                }
            }

            // force on j: -F_n n + F_t; torques T_j = M - a_j (n x F_t), T_i = -M - a_i (n x F_t)
            const V3 nxf = cross(n, fv);
            V3 fj, tj, ti;
            for (int c = 0; c < 3; ++c) {
                fj[c] = -fnb * n[c] + fv[c];
                tj[c] = mv[c] - aj * nxf[c];
                ti[c] = -ai * nxf[c] - mv[c];
            }
            const std::size_t pi[2] = {i0, i1}, pj[2] = {j0, j1};
            for (int l = 0; l < 2; ++l) {
                if (!apply[l]) continue;
                S fl[3], tjl[3], til[3];
                for (int c = 0; c < 3; ++c) {
                    fl[c] = fj[c].lane(l);
                    tjl[c] = tj[c].lane(l);
                    til[c] = ti[c].lane(l);
                }
                sink.bond(b + std::size_t(l), pi[l], pj[l], fl, tjl, til);
            }
        }
    }
}

} // namespace bond_loop_detail

/// Updates the intact bonds of [lo, hi) (lo a multiple of `bond_chunk`, so the lanes pair the
/// bonds as the whole loop does) and hands their forces and torques to `sink`; calls
/// `on_break(b, mode, sigma, tau)` for each bond that breaks, which must break it (now or
/// before the bond is used again); its force is not handed on.
template <class Dim, class Law, class Sink, class OnBreak>
void bond_forces_range(particle_store<Dim>& p, bond_store<typename Dim::scalar, Dim::dim>& bs, const Law& law,
                       typename Dim::scalar dt, std::size_t lo, std::size_t hi, Sink& sink, OnBreak& on_break) {
    (void)law;
    if constexpr (Dim::dim == 2) bond_loop_detail::bond_forces_2d<Dim, Law>(p, bs, dt, lo, hi, sink, on_break);
    else bond_loop_detail::bond_forces_3d<Dim, Law>(p, bs, dt, lo, hi, sink, on_break);
}

/// Updates and applies every intact bond; calls `on_break(b, mode, sigma, tau)` for each bond
/// that breaks in this step (its force is then not applied). `on_break` may read the stores but
/// must not add particles or bonds.
template <class Dim, class Law, class OnBreak>
void bond_forces(particle_store<Dim>& p, bond_store<typename Dim::scalar, Dim::dim>& bs, const Law& law,
                 typename Dim::scalar dt, OnBreak&& on_break) {
    scatter_sink<Dim> sink(p);
    auto report_and_break = [&](std::size_t b, bond::break_mode mode, typename Dim::scalar sigma,
                                typename Dim::scalar tau) {
        on_break(b, mode, sigma, tau);
        bs.break_bond(b);
    };
    bond_forces_range(p, bs, law, dt, 0, bs.size(), sink, report_and_break);
}

} // namespace floe::detail
