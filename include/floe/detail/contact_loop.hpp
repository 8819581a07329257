// SPDX-License-Identifier: MIT
/// @file
/// The contact loop: every listed pair that overlaps gets the law's normal and tangential force.
///
/// Geometry (n from i to j, delta = r_i + r_j - |x_j - x_i|): the contact point sits at
/// x_i + (r_i - delta/2) n = x_j - (r_j - delta/2) n, and both torques use those arms, so
/// angular momentum is conserved to round-off. The relative velocity of j's contact point
/// against i's is v_rel = v_j + w_j x (-a_j n) - v_i - w_i x (a_i n)
/// = (v_j - v_i) - (a_i w_i + a_j w_j) x n; v_n = v_rel . n, v_t = v_rel - v_n n. With the force
/// on j, F = F_n n + F_t, the torques are T_i = (a_i n) x (-F) = -a_i (n x F) and
/// T_j = (-a_j n) x F = -a_j (n x F).
///
/// Tangential history xi (LIGGGHTS `tangential history`, Cundall & Strack 1979): each step the
/// stored displacement is projected onto the current tangent plane and rescaled to its old
/// length (a rigid rotation with the contact), then xi += v_t dt. In 2D the tangent plane is the
/// line along t = (-n_y, n_x), so the rotated spring is sign(xi . t) |xi| t. The spring force
/// -k_t xi is tested against the cap: when |k_t xi| > mu F_n the pair slides, F_t is the spring
/// force scaled to mu F_n and xi is cut to the same length (|xi| = mu F_n / k_t), with no
/// tangential dashpot; otherwise F_t = -k_t xi - gamma_t v_t. (Capping spring plus dashpot
/// and resetting xi = -(F_t + gamma_t v_t) / k_t instead stores up to the pair's kinetic energy
/// in the spring when mu is small: the energy ledger shows it as energy made from nothing.)
///
/// Speed: the particle fields are read through raw pointers taken once (the store does not
/// change size during the loop); 1/|d|, 1/(r_i + r_j) (for R* = r_i r_j / (r_i + r_j)) and
/// m* = 1/(1/m_i + 1/m_j) come from one division; the touching pairs go through the stages
/// described at `contact_forces`, two at a time in the lanes of a `pack2` where the loop's own
/// square roots and divisions are.
#pragma once

#include <floe/contact/pair.hpp>
#include <floe/core/material.hpp>
#include <floe/detail/force_sink.hpp>
#include <floe/detail/pack.hpp>
#include <floe/neighbor/verlet_list.hpp>
#include <floe/store/particle_store.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

namespace floe::detail {

/// Effective mass of a pair: a fixed or driven partner is infinitely heavy; two of those use
/// their true masses so the damping stays finite.
template <class S>
[[nodiscard]] inline S effective_mass(S inv_mi, S inv_mj, S mi, S mj) noexcept {
    const S s = inv_mi + inv_mj;
    return s > S(0) ? S(1) / s : mi * mj / (mi + mj);
}

/// Touching pairs per chunk of the staged contact loop (even, for the two lanes); a chunk's
/// scratch, about 20 values a pair, stays in L1.
inline constexpr std::size_t contact_chunk = 128;

/// Scratch of one chunk: the touching pairs found by the first stage and what the second stage
/// derives for them. One extra entry, so the last lane pair of an odd chunk reads defined data.
template <class S, int D>
struct contact_scratch {
    static constexpr std::size_t n = contact_chunk + 2;
    std::uint32_t slot[n], first[n], second[n];
    alignas(16) S d[D][n];
    alignas(16) S dist2[n];
    alignas(16) S nrm[D][n];
    alignas(16) S ai[n];
    alignas(16) S aj[n];
    alignas(16) S delta[n];
    alignas(16) S r_eff[n];
    alignas(16) S m_eff[n];
    alignas(16) S f_elastic[n];
    alignas(16) S gamma_n[n];
    alignas(16) S k_t[n];
    alignas(16) S gamma_t[n];
    alignas(16) S hist[D][n]; ///< the stored spring, then the updated one
    alignas(16) S ft[D][n];
    alignas(16) S fn[n];
};

/// Adds contact forces and torques to `p`; returns the number of touching pairs. Slots with
/// `skip[k]` set (bonded pairs when contacts between bonded particles are off) are passed over.
///
/// Stages over chunks of touching pairs, in list order (so forces add up in the order a single
/// loop gives): 1. find the touching pairs (and clear the history of the others); 2. their
/// geometry, two pairs at a time in the lanes of a `pack2`; 3. the law's coefficients, one pair
/// at a time, run a few pairs ahead inside the loop of 4. relative velocity, normal force and
/// tangential spring; 5. Coulomb cap and forces, two pairs at a time, lane 0 first. Short loop
/// bodies keep many pairs in flight where one long body would wait on each pair's chain of
/// square roots and divisions, and the lanes halve the cost of those.
///
/// This form covers the rows [row_lo, row_hi) of the list (the pairs whose first particle lies
/// there) and hands each touching pair's force and torques to `sink` (force_sink.hpp): added to
/// the particles at once, or kept per slot for a per-particle sum afterwards (threads).
template <class Dim, class Law, class Sink>
std::size_t contact_forces_rows(particle_store<Dim>& p, const Law& law,
                                const neighbor::verlet_list<typename Dim::scalar, Dim::dim>& nl,
                                std::array<std::vector<typename Dim::scalar>, Dim::dim>& xi,
                                std::span<const pair_moduli<typename Dim::scalar>> moduli, std::size_t n_materials,
                                typename Dim::scalar dt, std::span<const std::uint8_t> skip, std::size_t row_lo,
                                std::size_t row_hi, Sink& sink) noexcept {
    using S = typename Dim::scalar;
    using P = pack2<S>;
    using M = typename P::mask;
    constexpr int D = Dim::dim;
    constexpr int R = Dim::rot_dim;
    const std::uint32_t* const off = nl.offsets().data();
    const std::uint32_t* const nb = nl.partners().data();
    const S* const rad = p.radius().data();
    const S* const im = p.inv_mass().data();
    const S* const mass = p.mass().data();
    const std::uint16_t* const mat = p.material_index().data();
    const pair_moduli<S>* const mods = moduli.data();
    const std::uint8_t* const skp = skip.empty() ? nullptr : skip.data();
    const S* x[D];
    const S* v[D];
    S* hist[D];
    const S* w[R];
    for (int c = 0; c < D; ++c) {
        x[c] = p.x(c).data();
        v[c] = p.v(c).data();
        hist[c] = xi[c].data();
    }
    for (int c = 0; c < R; ++c) w[c] = p.omega(c).data();
    const S mu = law.template friction<S>();
    const P pdt(dt), pmu(mu), zero(S(0)), one(S(1)), half(S(0.5));
    std::size_t touching = 0;
    contact_scratch<S, D> sc;

    // the energy ledger's tallies (Sink::tracks_energy), kept in lanes through a chunk: nothing
    // at a force evaluation without a step
    P damped = zero, slid_off = zero;
    const P tally(dt > S(0) ? S(1) : S(0));
    (void)tally;

    // stages 2 to 5 on the m touching pairs gathered in sc
    const auto flush = [&](std::size_t m) {
        if (m == 0) return;
        if (m % 2 != 0) { // pad with a copy of the last pair; its lane is never applied
            sc.slot[m] = sc.slot[m - 1];
            sc.first[m] = sc.first[m - 1];
            sc.second[m] = sc.second[m - 1];
            for (int c = 0; c < D; ++c) {
                sc.d[c][m] = sc.d[c][m - 1];
                sc.hist[c][m] = sc.hist[c][m - 1];
            }
            sc.dist2[m] = sc.dist2[m - 1];
        }
        // stage 2: geometry; 1/|d|, 1/(r_i + r_j) and m* = 1/(1/m_i + 1/m_j) from one division
        for (std::size_t e = 0; e < m; e += 2) {
            const std::size_t i0 = sc.first[e], i1 = sc.first[e + 1];
            const std::size_t j0 = sc.second[e], j1 = sc.second[e + 1];
            const P ri = P::gather(rad, i0, i1), rj = P::gather(rad, j0, j1);
            const P rsum = ri + rj;
            const P dist = sqrt(P::load(sc.dist2 + e));
            const P ims = P::gather(im, i0, i1) + P::gather(im, j0, j1);
            P inv_dist, inv_rsum, m_eff;
            if ((ims > zero).lane(0) && (ims > zero).lane(1)) [[likely]] {
                const P q = one / (dist * rsum * ims);
                inv_dist = q * rsum * ims;
                inv_rsum = q * dist * ims;
                m_eff = q * dist * rsum;
            } else { // a fixed or driven particle on both sides
                inv_dist = one / dist;
                inv_rsum = one / rsum;
                m_eff = P(effective_mass(im[i0], im[j0], mass[i0], mass[j0]),
                          effective_mass(im[i1], im[j1], mass[i1], mass[j1]));
            }
            for (int c = 0; c < D; ++c) (P::load(sc.d[c] + e) * inv_dist).store(sc.nrm[c] + e);
            const P delta = rsum - dist;
            delta.store(sc.delta + e);
            (ri - half * delta).store(sc.ai + e);
            (rj - half * delta).store(sc.aj + e);
            (ri * rj * inv_rsum).store(sc.r_eff + e);
            m_eff.store(sc.m_eff + e);
        }
        // stage 3: the law, one pair at a time (also on the padding entry). Its square roots
        // keep the divider busy while the other units do stage 4, so it runs inside stage 4's
        // loop, law_ahead entries ahead of the pairs that use it.
        const std::size_t m2 = m + (m % 2);
        const auto law_at = [&](std::size_t e) {
            const auto& mod = mods[std::size_t(mat[sc.first[e]]) * n_materials + mat[sc.second[e]]];
            const auto cf =
                law.coefficients(sc.delta[e], contact::pair_props<S>{sc.r_eff[e], sc.m_eff[e], mod.e_eff, mod.g_eff});
            sc.f_elastic[e] = cf.f_elastic;
            sc.gamma_n[e] = cf.gamma_n;
            sc.k_t[e] = cf.k_t;
            sc.gamma_t[e] = cf.gamma_t;
        };
        constexpr std::size_t law_ahead = 8;
        for (std::size_t e = 0; e < std::min(law_ahead, m2); ++e) law_at(e);
        // stage 4: relative velocity, normal force, tangential spring
        for (std::size_t e = 0; e < m; e += 2) {
            if (e + law_ahead < m2) {
                law_at(e + law_ahead);
                law_at(e + law_ahead + 1);
            }
            const std::size_t i0 = sc.first[e], i1 = sc.first[e + 1];
            const std::size_t j0 = sc.second[e], j1 = sc.second[e + 1];
            const P ai = P::load(sc.ai + e), aj = P::load(sc.aj + e);
            const P kt = P::load(sc.k_t + e);
            P nrm[D];
            for (int c = 0; c < D; ++c) nrm[c] = P::load(sc.nrm[c] + e);

            // v_rel = dv - u x n with u = a_i w_i + a_j w_j
            P vrel[D];
            for (int c = 0; c < D; ++c) vrel[c] = P::gather(v[c], j0, j1) - P::gather(v[c], i0, i1);
            if constexpr (D == 2) {
                const P u = ai * P::gather(w[0], i0, i1) + aj * P::gather(w[0], j0, j1);
                vrel[0] = vrel[0] + u * nrm[1];
                vrel[1] = vrel[1] - u * nrm[0];
            } else {
                P u[3];
                for (int c = 0; c < 3; ++c) u[c] = ai * P::gather(w[c], i0, i1) + aj * P::gather(w[c], j0, j1);
                vrel[0] = vrel[0] - (u[1] * nrm[2] - u[2] * nrm[1]);
                vrel[1] = vrel[1] - (u[2] * nrm[0] - u[0] * nrm[2]);
                vrel[2] = vrel[2] - (u[0] * nrm[1] - u[1] * nrm[0]);
            }
            P vn = vrel[0] * nrm[0];
            for (int c = 1; c < D; ++c) vn = vn + vrel[c] * nrm[c];
            P vt[D];
            for (int c = 0; c < D; ++c) vt[c] = vrel[c] - vn * nrm[c];
            (P::load(sc.f_elastic + e) - P::load(sc.gamma_n + e) * vn).store(sc.fn + e);
            if constexpr (Sink::tracks_energy) { // the normal dashpot: -(F_before + F_now) / 2 . v_n dt
                S* const mem_fd = sink.memory->fd.data();
                const std::size_t k0 = sc.slot[e], k1 = sc.slot[e + 1];
                const P fd = -P::load(sc.gamma_n + e) * vn;
                const P valid(S(1), e + 1 < m ? S(1) : S(0));
                damped = damped - half * (P::gather(mem_fd, k0, k1) + fd) * vn * pdt * tally * valid;
                mem_fd[k0] = fd.lane(0);
                if (e + 1 < m) mem_fd[k1] = fd.lane(1);
            }

            // tangential spring: rotate the stored displacement into the tangent plane
            P s[D];
            for (int c = 0; c < D; ++c) s[c] = P::load(sc.hist[c] + e);
            P old_len2 = s[0] * s[0];
            for (int c = 1; c < D; ++c) old_len2 = old_len2 + s[c] * s[c];
            const M had = old_len2 > zero;
            if (had.any()) {
                if constexpr (D == 2) {
                    const P st = s[1] * nrm[0] - s[0] * nrm[1]; // s . t
                    const P len = copysign(sqrt(old_len2), st);
                    const M along = st != zero;
                    s[0] = select(had, select(along, -len * nrm[1], zero), s[0]);
                    s[1] = select(had, select(along, len * nrm[0], zero), s[1]);
                } else {
                    const P sn = s[0] * nrm[0] + s[1] * nrm[1] + s[2] * nrm[2];
                    P sp[3];
                    for (int c = 0; c < 3; ++c) sp[c] = s[c] - sn * nrm[c];
                    const P new_len2 = sp[0] * sp[0] + sp[1] * sp[1] + sp[2] * sp[2];
                    const P scale = sqrt(old_len2 / new_len2);
                    const M left = new_len2 > zero;
                    for (int c = 0; c < 3; ++c) s[c] = select(had, select(left, sp[c] * scale, sp[c]), s[c]);
                }
            }
            for (int c = 0; c < D; ++c) {
                s[c] = s[c] + vt[c] * pdt;
                (-kt * s[c]).store(sc.ft[c] + e); // the spring's force; the dashpot's comes in stage 5
                s[c].store(sc.hist[c] + e);
                vt[c].store(sc.d[c] + e); // d is not needed any more: it keeps v_t for stage 5
            }
        }
        // stage 5: Coulomb cap, forces
        for (std::size_t e = 0; e < m; e += 2) {
            const bool two = e + 1 < m;
            const std::size_t k0 = sc.slot[e], k1 = sc.slot[e + 1];
            const std::size_t i0 = sc.first[e], i1 = sc.first[e + 1];
            const std::size_t j0 = sc.second[e], j1 = sc.second[e + 1];
            const P fn = P::load(sc.fn + e);
            P ft[D], s[D], nrm[D];
            for (int c = 0; c < D; ++c) {
                ft[c] = P::load(sc.ft[c] + e);
                s[c] = P::load(sc.hist[c] + e);
                nrm[c] = P::load(sc.nrm[c] + e);
            }
            // the spring alone against the cap (LIGGGHTS `tangential history`): a sliding pair
            // feels mu F_n along the spring, whose length is cut to match; a sticking one the
            // spring plus its dashpot
            P ft2 = ft[0] * ft[0];
            for (int c = 1; c < D; ++c) ft2 = ft2 + ft[c] * ft[c];
            const P cap = pmu * select(fn > zero, fn, zero);
            const M slide = ft2 > cap * cap;
            const P gt = P::load(sc.gamma_t + e);
            if (slide.any()) {
                const P scale = select(slide, cap / sqrt(select(slide, ft2, one)), one);
                for (int c = 0; c < D; ++c) {
                    const P vt = P::load(sc.d[c] + e);
                    s[c] = select(slide, s[c] * scale, s[c]);
                    ft[c] = select(slide, ft[c] * scale, ft[c] - gt * vt);
                }
            } else {
                for (int c = 0; c < D; ++c) ft[c] = ft[c] - gt * P::load(sc.d[c] + e);
            }
            for (int c = 0; c < D; ++c) {
                hist[c][k0] = s[c].lane(0);
                if (two) hist[c][k1] = s[c].lane(1);
            }
            if constexpr (Sink::tracks_energy) {
                // what the tangential force took out of the relative motion over the step,
                // -(F_before + F_now) / 2 . v_t dt, less what its spring stores more: friction
                // where the pair slides, damping where it sticks
                auto& mem = *sink.memory;
                P work = zero, now2 = zero;
                for (int c = 0; c < D; ++c) {
                    S* const prev = mem.ft[std::size_t(c)].data();
                    work = work + (P::gather(prev, k0, k1) + ft[c]) * P::load(sc.d[c] + e);
                    now2 = now2 + s[c] * s[c];
                    prev[k0] = ft[c].lane(0);
                    if (two) prev[k1] = ft[c].lane(1);
                }
                const P spring = half * P::load(sc.k_t + e) * now2;
                S* const stored = mem.spring.data();
                const P valid(S(1), two ? S(1) : S(0));
                const P lost = (-half * work * pdt - (spring - P::gather(stored, k0, k1))) * tally * valid;
                stored[k0] = spring.lane(0);
                if (two) stored[k1] = spring.lane(1);
                const P slid = select(slide, lost, zero);
                slid_off = slid_off + slid;
                damped = damped + (lost - slid);
            }
            const P ai = P::load(sc.ai + e), aj = P::load(sc.aj + e);
            P fj[D];
            for (int c = 0; c < D; ++c) fj[c] = fn * nrm[c] + ft[c];
            // T_i = -a_i (n x F), T_j = -a_j (n x F)
            P ti[R], tj[R];
            if constexpr (D == 2) {
                const P nxf = nrm[0] * fj[1] - nrm[1] * fj[0];
                ti[0] = ai * nxf;
                tj[0] = aj * nxf;
            } else {
                const P nxf[3] = {nrm[1] * fj[2] - nrm[2] * fj[1], nrm[2] * fj[0] - nrm[0] * fj[2],
                                  nrm[0] * fj[1] - nrm[1] * fj[0]};
                for (int c = 0; c < 3; ++c) {
                    ti[c] = ai * nxf[c];
                    tj[c] = aj * nxf[c];
                }
            }
            const std::size_t kk[2] = {k0, k1}, ii[2] = {i0, i1}, jj[2] = {j0, j1};
            for (int l = 0; l < (two ? 2 : 1); ++l) {
                S fl[D], til[R], tjl[R];
                for (int c = 0; c < D; ++c) fl[c] = fj[c].lane(l);
                for (int c = 0; c < R; ++c) {
                    til[c] = ti[c].lane(l);
                    tjl[c] = tj[c].lane(l);
                }
                sink.contact(kk[l], ii[l], jj[l], fl, til, tjl);
            }
        }
    };

    // stage 1: a list built for fewer particles than the store holds covers only those
    const std::size_t n =
        std::min({p.size(), nl.offsets().empty() ? std::size_t(0) : nl.offsets().size() - 1, row_hi});
    std::size_t m = 0;
    for (std::size_t i = row_lo; i < n; ++i) {
        const std::uint32_t k_end = off[i + 1];
        if (off[i] == k_end) continue;
        S xi_pos[D];
        for (int c = 0; c < D; ++c) xi_pos[c] = x[c][i];
        const S ri = rad[i];
        for (std::uint32_t k = off[i]; k < k_end; ++k) {
            const std::size_t j = nb[k];
            S d[D];
            S dist2 = S(0);
            for (int c = 0; c < D; ++c) {
                d[c] = x[c][j] - xi_pos[c];
                dist2 += d[c] * d[c];
            }
            const S rsum = ri + rad[j];
            if (!(dist2 < rsum * rsum) || dist2 <= S(0) || (skp && skp[k])) {
                for (int c = 0; c < D; ++c) hist[c][k] = S(0);
                sink.no_contact(k);
                continue;
            }
            sc.slot[m] = k;
            sc.first[m] = static_cast<std::uint32_t>(i);
            sc.second[m] = static_cast<std::uint32_t>(j);
            for (int c = 0; c < D; ++c) {
                sc.d[c][m] = d[c];
                sc.hist[c][m] = hist[c][k];
            }
            sc.dist2[m] = dist2;
            ++m;
            if (m == contact_chunk) {
                flush(m);
                touching += m;
                m = 0;
            }
        }
    }
    flush(m);
    touching += m;
    if constexpr (Sink::tracks_energy) {
        sink.damping += double(damped.lane(0)) + double(damped.lane(1));
        sink.friction += double(slid_off.lane(0)) + double(slid_off.lane(1));
    }
    return touching;
}

/// Every row of the list, forces and torques added to the particles at once.
template <class Dim, class Law>
std::size_t contact_forces(particle_store<Dim>& p, const Law& law,
                           const neighbor::verlet_list<typename Dim::scalar, Dim::dim>& nl,
                           std::array<std::vector<typename Dim::scalar>, Dim::dim>& xi,
                           std::span<const pair_moduli<typename Dim::scalar>> moduli,
                           std::size_t n_materials, typename Dim::scalar dt,
                           std::span<const std::uint8_t> skip = {}) noexcept {
    scatter_sink<Dim> sink(p);
    return contact_forces_rows(p, law, nl, xi, moduli, n_materials, dt, skip, 0, p.size(), sink);
}

} // namespace floe::detail
