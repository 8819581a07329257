// SPDX-License-Identifier: MIT
/// @file
/// The bond loop: for every intact bond, the kinematics at the bond centre (bond/kinematics.hpp),
/// the law's turn of its stored state and its increments, the law's break test, and the forces
/// and torques on both particles. The loop names no law: the physics is in the law's header
/// (bond/parallel_bond.hpp for the paper's bond), and the law's state lives in the bond store.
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
/// (n . n = 1 up to round-off).
///
/// Speed: N bonds per iteration in the lanes of a `pack<S, N>`, N = `floe::simd_lanes<S>` by
/// default (bit for bit the scalar arithmetic, the forces added lane 0 first, so in bond order); the geometry, with its square root and
/// division, in a pass of its own over a chunk of bonds before the update; in 3D the update and
/// the forces in passes of their own too (short bodies keep many bonds in flight); the law's
/// division-free screen (`may_break`) in front of its break test.
#pragma once

#include <floe/concepts/bond_law.hpp> // the law API: bond::kinematics, bond_force, failure, break_mode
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

/// Marks a lambda of the loops for inlining (GCC leaves a lambda called from two places out of
/// line otherwise).
#if defined(__GNUC__) || defined(__clang__)
#define FLOE_LAMBDA_INLINE __attribute__((always_inline))
#else
#define FLOE_LAMBDA_INLINE
#endif

namespace floe::detail {

namespace bond_loop_detail {

/// Bonds per chunk of the multi-pass loops: the chunk's geometry stays in L1.
inline constexpr std::size_t bond_chunk = 256;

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

/// The N bonds of one lane group of a chunk's loop: b = c0 + e, ..., b + N - 1, their particles
/// i[l] and j[l], `on` (bit l: lane l's bond is intact), and `own(a)`: the group's entries of a
/// per-bond array. `Full` is false only for the last group of a chunk when it has fewer than N
/// bonds: its spare lanes repeat the last bond and are never applied. As a template argument
/// it leaves the common group branch-free loads, which the compiler drops where the law does
/// not read them.
template <class P, bool Full>
struct bond_lanes {
    static constexpr int N = P::lanes;
    static constexpr bool full = Full;
    std::size_t b;
    std::uint32_t k[N], i[N], j[N];
    unsigned on = 0;
    bond_lanes(std::size_t c0, std::size_t e, std::size_t m, const std::uint8_t* alive, const std::uint32_t* bi,
               const std::uint32_t* bj) noexcept
        : b(c0 + e) {
        const std::size_t count = Full ? std::size_t(N) : m - e;
        for (int l = 0; l < N; ++l) {
            const std::size_t bl = b + (Full ? std::size_t(l) : std::min(std::size_t(l), count - 1));
            k[l] = static_cast<std::uint32_t>(bl);
            i[l] = bi[bl];
            j[l] = bj[bl];
            if ((Full || std::size_t(l) < count) && alive[bl] != 0) on |= 1u << l;
        }
    }
    [[nodiscard]] bool idle() const noexcept { return on == 0; }
    [[nodiscard]] bool all_on() const noexcept { return Full && on == (N == 32 ? ~0u : (1u << N) - 1u); }
    [[nodiscard]] P own(const typename P::scalar* a) const noexcept {
        if constexpr (Full) return P::load(a + b);
        else return P::gather(a, k);
    }
};

/// Runs `body(e, std::bool_constant<full>)` for the lane groups e = 0, N, 2N, ... of a chunk of
/// m bonds: full = true for whole groups, false for a last short one.
template <int N, class Body>
FLOE_LANE_INLINE void for_lane_groups(std::size_t m, Body&& body) {
    std::size_t e = 0;
    for (; e + std::size_t(N) <= m; e += std::size_t(N)) body(e, std::true_type{});
    if (e < m) body(e, std::false_type{});
}

/// The law's screen where it has one, else every lane may break.
template <class Law, class V, int D>
[[nodiscard]] FLOE_LANE_INLINE auto may_break(const Law& law, const V (&n)[D], const V* c, const V* h) noexcept {
    if constexpr (requires { law.may_break(n, c, h); }) {
        return law.may_break(n, c, h);
    } else {
        if constexpr (std::is_floating_point_v<V>) return true;
        else return V::mask::from_bits(~0u);
    }
}

/// break_at_midpoint: with the energy ledger on (`Sink::tracks_energy`), a bond that breaks
/// is handed to `on_break` holding the mean of its history before and after this step's
/// increment (after the law's turn, so in this step's frame). Its force last acted at the
/// previous evaluation, which in velocity Verlet covers the motion up to the half step; the
/// strain energy of the mean state is the energy the bond held there, so that is what the
/// ledger counts as released (the trial state over-counts it by half an increment, several per
/// cent of the released energy in a fast crack). The store's history of a broken bond is not
/// used again, so the step's motion is unchanged.
template <class S, int H, bool On>
struct previous_history {};
template <class S, int H>
struct previous_history<S, H, true> {
    alignas(64) S h[H][bond_chunk];
};

/// The loop over bonds [lo, hi), N per iteration in the lanes of a `pack<S, N>` (lane l is
/// bond b + l). Passes over chunks of bonds: the geometry; then the law's turn and increment and,
/// in 2D in the same pass, in 3D in one more, its break test and the forces (reading back the
/// history just stored, from L1).
template <int N, class Dim, class Law, class Sink, class OnBreak>
void bond_forces_lanes(particle_store<Dim>& p, bond_store_of<Dim, Law>& bs, const Law& law, typename Dim::scalar dt,
                       std::size_t lo, std::size_t hi, Sink& sink, OnBreak& on_break) {
    using S = typename Dim::scalar;
    using P = pack<S, N>;
    using M = typename P::mask;
    static_assert(bond_chunk % std::size_t(N) == 0, "a chunk holds whole lane groups");
    constexpr int D = Dim::dim, R = Dim::rot_dim;
    constexpr int C = Law::constant_count;
    constexpr int H = bond::history_size_of<Law, D>;
    constexpr int T = bond::shear_dim<D>;
    constexpr bool fused = D == 2; // the 2D update is short: its forces follow in the same pass
    const std::size_t nbonds = bs.size();
    const std::uint32_t* const bi = bs.first().data();
    const std::uint32_t* const bj = bs.second().data();
    const std::uint8_t* const alive = bs.alive().data();
    const S* con[C];
    for (int k = 0; k < C; ++k) con[k] = bs.constant(k).data();
    // the history is also written by break_bond, so these are not restrict
    S* his[H];
    for (int k = 0; k < H; ++k) his[k] = bs.history(k).data();
    const S* const rad = p.radius().data();
    const S* x[D];
    const S* v[D];
    const S* w[R];
    for (int c = 0; c < D; ++c) {
        x[c] = p.x(c).data();
        v[c] = p.v(c).data();
    }
    for (int c = 0; c < R; ++c) w[c] = p.omega(c).data();
    const P pdt(dt), one(S(1));

    alignas(64) S n_[D][bond_chunk], s_[bond_chunk], inv_len_[bond_chunk];
    previous_history<S, H, Sink::tracks_energy> before; // the energy ledger's break_at_midpoint

    // the law's break test on the risky lanes, then the forces on the particles
    // always inlined: out of line, its packs go through memory (the 3D beam at d = 5 mm took 10 %
    // longer a step with it called)
    const auto finish = [&](const auto& lanes, std::size_t e, const P (&n)[D], const P* c, const P* h,
                            const bond::kinematics<P, D, R>& kin) FLOE_LAMBDA_INLINE {
        const std::size_t b = lanes.b;
        unsigned apply = lanes.on;
        const unsigned risky = (may_break(law, n, c, h) & M::from_bits(lanes.on)).to_bits();
        if (risky != 0) [[unlikely]] {
            for (int l = 0; l < N; ++l) {
                if (((risky >> l) & 1u) == 0) continue;
                const std::size_t bl = b + std::size_t(l);
                S nl[D], cl[C], hl[H];
                for (int q = 0; q < D; ++q) nl[q] = n[q].lane(l);
                for (int q = 0; q < C; ++q) cl[q] = c[q].lane(l);
                for (int q = 0; q < H; ++q) hl[q] = h[q].lane(l);
                const bond::failure<S> f = law.check(nl, cl, hl);
                if (!f.broken) continue;
                if constexpr (Sink::tracks_energy) { // see break_at_midpoint
                    const std::size_t el = e + std::size_t(l);
                    for (int q = 0; q < H; ++q) his[q][bl] = S(0.5) * (before.h[q][el] + hl[q]);
                }
                on_break(bl, f.mode, f.sigma, f.tau);
                apply &= ~(1u << l);
            }
        }
        const P s = P::load(s_ + e);
        const P ai = P::gather(rad, lanes.i) * s, aj = P::gather(rad, lanes.j) * s;
        const bond::bond_force<P, D, R> f = law.force(kin, c, h);
        P fj[D], tj[R], ti[R];
        if constexpr (D == 2) { // -F_n n + F_t t; T_j = M - a_j F_t, T_i = -a_i F_t - M
            fj[0] = -f.normal * n[0] - f.shear[0] * n[1];
            fj[1] = -f.normal * n[1] + f.shear[0] * n[0];
            tj[0] = f.moment[0] - aj * f.shear[0];
            ti[0] = -ai * f.shear[0] - f.moment[0];
        } else { // T_j = M - a_j (n x F_t), T_i = -M - a_i (n x F_t)
            const P nxf[3] = {n[1] * f.shear[2] - n[2] * f.shear[1], n[2] * f.shear[0] - n[0] * f.shear[2],
                              n[0] * f.shear[1] - n[1] * f.shear[0]};
            for (int q = 0; q < 3; ++q) {
                fj[q] = -f.normal * n[q] + f.shear[q];
                tj[q] = f.moment[q] - aj * nxf[q];
                ti[q] = -ai * nxf[q] - f.moment[q];
            }
        }
        alignas(64) S fl[D][N], tjl[R][N], til[R][N];
        for (int q = 0; q < D; ++q) fj[q].store(fl[q]);
        for (int q = 0; q < R; ++q) {
            tj[q].store(tjl[q]);
            ti[q].store(til[q]);
        }
        for (int l = 0; l < N; ++l) {
            if (((apply >> l) & 1u) == 0) continue;
            S fo[D], tjo[R], tio[R];
            for (int q = 0; q < D; ++q) fo[q] = fl[q][l];
            for (int q = 0; q < R; ++q) {
                tjo[q] = tjl[q][l];
                tio[q] = til[q][l];
            }
            sink.bond(b + std::size_t(l), lanes.i[l], lanes.j[l], fo, tjo, tio);
        }
    };

    for (std::size_t c0 = lo; c0 < std::min(hi, nbonds); c0 += bond_chunk) {
        const std::size_t m = std::min({bond_chunk, nbonds - c0, hi - c0});
        // pass 1: geometry
        for_lane_groups<N>(m, [&](std::size_t e, auto full) { // a short last group repeats its last bond
            const bond_lanes<P, decltype(full)::value> lanes(c0, e, m, alive, bi, bj);
            P d[D];
            for (int c = 0; c < D; ++c) d[c] = P::gather(x[c], lanes.j) - P::gather(x[c], lanes.i);
            P dist2 = d[0] * d[0];
            for (int c = 1; c < D; ++c) dist2 = dist2 + d[c] * d[c];
            const P dist = sqrt(dist2);
            const P rsum = P::gather(rad, lanes.i) + P::gather(rad, lanes.j);
            const P q = one / (dist * rsum);
            const P inv_dist = q * rsum;
            for (int c = 0; c < D; ++c) (d[c] * inv_dist).store(n_[c] + e);
            (dist2 * q).store(s_ + e); // |d| / (r_i + r_j)
            inv_dist.store(inv_len_ + e);
        });
        // pass 2: kinematics, the law's turn and increment (and in 2D the rest)
        for_lane_groups<N>(m, [&](std::size_t e, auto full) {
            const bond_lanes<P, decltype(full)::value> lanes(c0, e, m, alive, bi, bj);
            if (lanes.idle()) return;
            const std::size_t b = lanes.b;
            const auto own = [&](const S* a) { return lanes.own(a); };
            bond::kinematics<P, D, R> kin;
            auto& n = kin.n;
            for (int c = 0; c < D; ++c) n[c] = P::load(n_[c] + e);
            const P s = P::load(s_ + e);
            const P ai = P::gather(rad, lanes.i) * s, aj = P::gather(rad, lanes.j) * s;
            P wi[R], wj[R], dv[D];
            for (int c = 0; c < R; ++c) {
                wi[c] = P::gather(w[c], lanes.i);
                wj[c] = P::gather(w[c], lanes.j);
                kin.w_rel[c] = wj[c] - wi[c];
                kin.w_sum[c] = wi[c] + wj[c];
            }
            for (int c = 0; c < D; ++c) dv[c] = P::gather(v[c], lanes.j) - P::gather(v[c], lanes.i);
            kin.dt = pdt;
            if constexpr (D == 2) {
                kin.u_n = stretch_rate(dv[0] * n[0] + dv[1] * n[1], dv[0] * dv[0] + dv[1] * dv[1], P::load(inv_len_ + e), pdt);
                kin.v_t[0] = (dv[1] * n[0] - dv[0] * n[1]) - (ai * wi[0] + aj * wj[0]);
            } else {
                P u[3];
                for (int c = 0; c < 3; ++c) u[c] = ai * wi[c] + aj * wj[c];
                const P uxn[3] = {u[1] * n[2] - u[2] * n[1], u[2] * n[0] - u[0] * n[2], u[0] * n[1] - u[1] * n[0]};
                kin.u_n = stretch_rate(dv[0] * n[0] + dv[1] * n[1] + dv[2] * n[2],
                                       dv[0] * dv[0] + dv[1] * dv[1] + dv[2] * dv[2], P::load(inv_len_ + e), pdt);
                for (int c = 0; c < 3; ++c) kin.v_t[c] = (dv[c] - uxn[c]) - kin.u_n * n[c];
            }
            P c[C], h[H];
            for (int k = 0; k < C; ++k) c[k] = own(con[k]);
            for (int k = 0; k < H; ++k) h[k] = own(his[k]);
            if constexpr (requires { law.turn(kin, h); }) law.turn(kin, h);
            if constexpr (Sink::tracks_energy)
                for (int k = 0; k < H; ++k) h[k].store(before.h[k] + e);
            law.increment(kin, static_cast<const P*>(c), h);
            if (lanes.all_on()) {
                for (int k = 0; k < H; ++k) h[k].store(his[k] + b);
            } else {
                for (int l = 0; l < N; ++l)
                    if ((lanes.on >> l) & 1u)
                        for (int k = 0; k < H; ++k) his[k][b + std::size_t(l)] = h[k].lane(l);
            }
            if constexpr (fused) finish(lanes, e, n, c, h, kin);
        });
        // pass 3 (3D): the break test and the forces, from the history just stored
        if constexpr (!fused) {
            for_lane_groups<N>(m, [&](std::size_t e, auto full) {
                const bond_lanes<P, decltype(full)::value> lanes(c0, e, m, alive, bi, bj);
                if (lanes.idle()) return;
                bond::kinematics<P, D, R> kin;
                for (int q = 0; q < D; ++q) kin.n[q] = P::load(n_[q] + e);
                kin.dt = pdt;
                P c[C], h[H];
                for (int k = 0; k < C; ++k) c[k] = lanes.own(con[k]);
                for (int k = 0; k < H; ++k) h[k] = lanes.own(his[k]);
                finish(lanes, e, kin.n, c, h, kin);
            });
        }
    }
    (void)T;
}

} // namespace bond_loop_detail

/// Updates the intact bonds of [lo, hi) (lo a multiple of `bond_chunk`, so the lanes group the
/// bonds as the whole loop does), `floe::simd_lanes` bonds at a time, and hands their forces and torques to `sink`; calls
/// `on_break(b, mode, sigma, tau)` for each bond that breaks, which must break it (now or
/// before the bond is used again); its force is not handed on.
template <class Dim, class Law, class Sink, class OnBreak>
void bond_forces_range(particle_store<Dim>& p, bond_store_of<Dim, Law>& bs, const Law& law, typename Dim::scalar dt,
                       std::size_t lo, std::size_t hi, Sink& sink, OnBreak& on_break) {
    bond_loop_detail::bond_forces_lanes<simd_lanes<typename Dim::scalar>, Dim, Law>(p, bs, law, dt, lo, hi, sink,
                                                                                   on_break);
}

/// Updates and applies every intact bond; calls `on_break(b, mode, sigma, tau)` for each bond
/// that breaks in this step (its force is then not applied). `on_break` may read the stores but
/// must not add particles or bonds.
template <class Dim, class Law, class OnBreak>
void bond_forces(particle_store<Dim>& p, bond_store_of<Dim, Law>& bs, const Law& law, typename Dim::scalar dt,
                 OnBreak&& on_break) {
    scatter_sink<Dim> sink(p);
    auto report_and_break = [&](std::size_t b, bond::break_mode mode, typename Dim::scalar sigma,
                                typename Dim::scalar tau) {
        on_break(b, mode, sigma, tau);
        bs.break_bond(b);
    };
    bond_forces_range(p, bs, law, dt, 0, bs.size(), sink, report_and_break);
}

} // namespace floe::detail
