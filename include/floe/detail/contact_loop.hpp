// SPDX-License-Identifier: MIT
/// @file
/// The contact loop: every listed pair that overlaps gets its law's force (contact/pair.hpp
/// for the kinematics the loop gathers and how it applies the force and couple; the law's
/// header for the physics). The loop names no law: it gathers, calls `law.force`, keeps the
/// law's history per neighbour-list slot, and scatters.
///
/// Speed: the particle fields are read through raw pointers taken once (the store does not
/// change size during the loop); 1/|d|, 1/(r_i + r_j) (for R* = r_i r_j / (r_i + r_j)) and
/// m* = 1/(1/m_i + 1/m_j) come from one division; the touching pairs go through the stages
/// described at `contact_forces_rows`, N at a time in the lanes of a `pack<S, N>` (N =
/// `floe::simd_lanes<S>`), the law's formulas included (they are templates over the lane type).
#pragma once

#include <floe/concepts/contact_law.hpp>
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

/// Touching pairs per chunk of the staged contact loop (a multiple of every lane count); a
/// chunk's scratch, about 20 values a pair, stays in L1.
inline constexpr std::size_t contact_chunk = 128;

/// Scratch of one chunk: the touching pairs found by the first stage, their geometry and
/// kinematics from the second, the law's H history entries and the force it returns. N extra
/// entries, so the last lane group of a short chunk reads defined data.
template <class S, int D, int R, int H, bool Couples, int N>
struct contact_scratch {
    static constexpr std::size_t n = contact_chunk + std::size_t(N);
    std::uint32_t slot[n], first[n], second[n];
    alignas(64) S d[D][n];
    alignas(64) S dist2[n];
    alignas(64) S nrm[D][n];
    alignas(64) S ai[n];
    alignas(64) S aj[n];
    alignas(64) S delta[n];
    alignas(64) S r_eff[n];
    alignas(64) S m_eff[n];
    alignas(64) S e_eff[n];
    alignas(64) S g_eff[n];
    alignas(64) S v_n[n];
    alignas(64) S v_t[D][n];
    alignas(64) S w_rel[R][n];
    alignas(64) S hist[H > 0 ? H : 1][n];
    alignas(64) S force[D][n];
    alignas(64) S couple[Couples ? R : 1][n];
};

/// The law's history of every listed pair, one array per entry, by neighbour-list slot.
template <class Dim, class Law>
using contact_history =
    std::array<std::vector<typename Dim::scalar>, std::size_t(contact::history_size_of<Law, Dim::dim, Dim::rot_dim>)>;

/// Adds contact forces and torques to `p`; returns the number of touching pairs. Slots with
/// `skip[k]` set (bonded pairs when contacts between bonded particles are off) are passed over.
///
/// Stages over chunks of touching pairs, in list order (so forces add up in the order a single
/// loop gives): 1. find the touching pairs (and clear the history of the others); 2. their
/// geometry and kinematics; 3. the law's force; 4. the torques and the scatter, lane 0 first.
/// Stages 2 to 4 take N pairs at a time in the lanes of a `pack<S, N>`. Each chain of square roots
/// and divisions (the geometry's; the law's, e.g. Hertz's coefficients, the spring's turn and the
/// Coulomb cap) runs in a short loop of its own, which keeps several pairs in flight: in one
/// loop with the gathers and the scatter, the 3D Hertz beam's step took 4 % longer.
///
/// This form covers the rows [row_lo, row_hi) of the list (the pairs whose first particle lies
/// there) and hands each touching pair's force and torques to `sink` (force_sink.hpp): added to
/// the particles at once, or kept per slot for a per-particle sum afterwards (threads). N is
/// the lane count, the target's own by default (the tests run the others).
template <class Dim, class Law, class Sink, int N = simd_lanes<typename Dim::scalar>>
std::size_t contact_forces_rows(particle_store<Dim>& p, const Law& law,
                                const neighbor::verlet_list<typename Dim::scalar, Dim::dim>& nl,
                                contact_history<Dim, Law>& history,
                                std::span<const pair_moduli<typename Dim::scalar>> moduli, std::size_t n_materials,
                                typename Dim::scalar dt, std::span<const std::uint8_t> skip, std::size_t row_lo,
                                std::size_t row_hi, Sink& sink) noexcept {
    using S = typename Dim::scalar;
    using P = pack<S, N>;
    static_assert(contact_chunk % std::size_t(N) == 0, "a chunk holds whole lane groups");
    constexpr int D = Dim::dim;
    constexpr int R = Dim::rot_dim;
    constexpr int H = contact::history_size_of<Law, D, R>;
    constexpr bool couples = contact::has_couples<Law>;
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
    S* hist[H > 0 ? H : 1];
    const S* w[R];
    for (int c = 0; c < D; ++c) {
        x[c] = p.x(c).data();
        v[c] = p.v(c).data();
    }
    for (int c = 0; c < H; ++c) hist[c] = history[std::size_t(c)].data();
    for (int c = 0; c < R; ++c) w[c] = p.omega(c).data();
    const P pdt(dt), zero(S(0)), one(S(1)), half(S(0.5));
    std::size_t touching = 0;
    contact_scratch<S, D, R, H, couples, N> sc;

    // the energy ledger's tallies (Sink::tracks_energy), kept in lanes through a chunk: nothing
    // at a force evaluation without a step
    P damped = zero, slid_off = zero;
    const P tally(dt > S(0) ? S(1) : S(0));
    (void)tally;

    // stages 2 and 3 on the m touching pairs gathered in sc
    const auto flush = [&](std::size_t m) {
        if (m == 0) return;
        for (std::size_t e = m; e % std::size_t(N) != 0; ++e) { // pad with copies of the last pair, never applied
            sc.slot[e] = sc.slot[m - 1];
            sc.first[e] = sc.first[m - 1];
            sc.second[e] = sc.second[m - 1];
            for (int c = 0; c < D; ++c) sc.d[c][e] = sc.d[c][m - 1];
            for (int c = 0; c < H; ++c) sc.hist[c][e] = sc.hist[c][m - 1];
            sc.dist2[e] = sc.dist2[m - 1];
        }
        // stage 2: geometry and kinematics; 1/|d|, 1/(r_i + r_j) and m* = 1/(1/m_i + 1/m_j)
        // from one division
        for (std::size_t e = 0; e < m; e += std::size_t(N)) {
            const std::uint32_t* const ii = sc.first + e;
            const std::uint32_t* const jj = sc.second + e;
            const P ri = P::gather(rad, ii), rj = P::gather(rad, jj);
            const P rsum = ri + rj;
            const P dist = sqrt(P::load(sc.dist2 + e));
            const P ims = P::gather(im, ii) + P::gather(im, jj);
            const auto movable = ims > zero;
            const P q = one / (dist * rsum * ims);
            P inv_dist = q * rsum * ims, inv_rsum = q * dist * ims, m_eff = q * dist * rsum;
            if (!movable.all()) [[unlikely]] { // lanes with a fixed or driven particle on both sides
                // lane by lane, so a pair's bits do not depend on the pairs beside it in the lanes
                inv_dist = select(movable, inv_dist, one / dist);
                inv_rsum = select(movable, inv_rsum, one / rsum);
                m_eff = select(movable, m_eff, P::generate([&](int l) {
                                   return effective_mass(im[ii[l]], im[jj[l]], mass[ii[l]], mass[jj[l]]);
                               }));
            }
            P nrm[D];
            for (int c = 0; c < D; ++c) {
                nrm[c] = P::load(sc.d[c] + e) * inv_dist;
                nrm[c].store(sc.nrm[c] + e);
            }
            const P delta = rsum - dist;
            const P ai = ri - half * delta, aj = rj - half * delta;
            delta.store(sc.delta + e);
            ai.store(sc.ai + e);
            aj.store(sc.aj + e);
            (ri * rj * inv_rsum).store(sc.r_eff + e);
            m_eff.store(sc.m_eff + e);
            for (int l = 0; l < N; ++l) {
                const auto& mod = mods[std::size_t(mat[ii[l]]) * n_materials + mat[jj[l]]];
                sc.e_eff[e + std::size_t(l)] = mod.e_eff;
                sc.g_eff[e + std::size_t(l)] = mod.g_eff;
            }

            // v_rel = dv - u x n with u = a_i w_i + a_j w_j
            P vrel[D];
            for (int c = 0; c < D; ++c) vrel[c] = P::gather(v[c], jj) - P::gather(v[c], ii);
            P wi[R], wj[R];
            for (int c = 0; c < R; ++c) {
                wi[c] = P::gather(w[c], ii);
                wj[c] = P::gather(w[c], jj);
                (wj[c] - wi[c]).store(sc.w_rel[c] + e);
            }
            if constexpr (D == 2) {
                const P u = ai * wi[0] + aj * wj[0];
                vrel[0] = vrel[0] + u * nrm[1];
                vrel[1] = vrel[1] - u * nrm[0];
            } else {
                P u[3];
                for (int c = 0; c < 3; ++c) u[c] = ai * wi[c] + aj * wj[c];
                vrel[0] = vrel[0] - (u[1] * nrm[2] - u[2] * nrm[1]);
                vrel[1] = vrel[1] - (u[2] * nrm[0] - u[0] * nrm[2]);
                vrel[2] = vrel[2] - (u[0] * nrm[1] - u[1] * nrm[0]);
            }
            P vn = vrel[0] * nrm[0];
            for (int c = 1; c < D; ++c) vn = vn + vrel[c] * nrm[c];
            vn.store(sc.v_n + e);
            for (int c = 0; c < D; ++c) (vrel[c] - vn * nrm[c]).store(sc.v_t[c] + e);
        }
        // stage 3: the law, in a short body of its own, so that the square roots and divisions
        // of several pairs are in flight at once
        for (std::size_t e = 0; e < m; e += std::size_t(N)) {
            const int count = int(std::min(std::size_t(N), m - e));
            const std::uint32_t* const kk = sc.slot + e;
            contact::kinematics<P, D, R> kin;
            for (int c = 0; c < D; ++c) {
                kin.n[c] = P::load(sc.nrm[c] + e);
                kin.v_t[c] = P::load(sc.v_t[c] + e);
            }
            for (int c = 0; c < R; ++c) kin.w_rel[c] = P::load(sc.w_rel[c] + e);
            kin.delta = P::load(sc.delta + e);
            kin.v_n = P::load(sc.v_n + e);
            kin.a_i = P::load(sc.ai + e);
            kin.a_j = P::load(sc.aj + e);
            kin.props = {P::load(sc.r_eff + e), P::load(sc.m_eff + e), P::load(sc.e_eff + e),
                         P::load(sc.g_eff + e)};
            kin.dt = pdt;
            P h[H > 0 ? H : 1];
            for (int c = 0; c < H; ++c) h[c] = P::load(sc.hist[c] + e);
            const contact::contact_force<P, D, R> f = law.force(kin, h);
            for (int c = 0; c < H; ++c) {
                alignas(64) S hl[N];
                h[c].store(hl);
                for (int l = 0; l < count; ++l) hist[c][kk[l]] = hl[l];
            }
            for (int c = 0; c < D; ++c) (f.normal * kin.n[c] + f.tangential[c]).store(sc.force[c] + e);
            if constexpr (couples)
                for (int c = 0; c < R; ++c) f.couple[c].store(sc.couple[c] + e);

            if constexpr (Sink::tracks_energy) {
                // the normal dashpot: -(F_before + F_now) / 2 . v_n dt; the rest of the force
                // (tangential and couple): what it took out of the relative motion over the
                // step, less what the law's springs store more. Friction where the law says the
                // pair slides, damping where it sticks.
                auto& mem = *sink.memory;
                // the lanes of this group's pairs that this part counts (all of them in one process)
                const P valid = sink.counted == nullptr
                                    ? P::generate([count](int l) { return l < count ? S(1) : S(0); })
                                    : P::generate([&](int l) {
                                          return l < count && sink.counts(sc.first[e + std::size_t(l)],
                                                                          sc.second[e + std::size_t(l)])
                                                     ? S(1)
                                                     : S(0);
                                      });
                // the memory of lane l is mem[kk[l]]; a short group writes its own lanes only
                const auto keep = [&](S* mem_of, const P& now) {
                    alignas(64) S nl[N];
                    now.store(nl);
                    for (int l = 0; l < count; ++l) mem_of[kk[l]] = nl[l];
                };
                S* const mem_fd = mem.fd.data();
                damped = damped - half * (P::gather(mem_fd, kk) + f.damping) * kin.v_n * pdt * tally * valid;
                keep(mem_fd, f.damping);
                P work = zero;
                for (int c = 0; c < D; ++c) {
                    S* const prev = mem.ft[std::size_t(c)].data();
                    work = work + (P::gather(prev, kk) + f.tangential[c]) * kin.v_t[c];
                    keep(prev, f.tangential[c]);
                }
                if constexpr (couples)
                    for (int c = 0; c < R; ++c) {
                        S* const prev = mem.couple[std::size_t(c)].data();
                        work = work + (P::gather(prev, kk) + f.couple[c]) * kin.w_rel[c];
                        keep(prev, f.couple[c]);
                    }
                const P spring = contact::spring_energy_of(law, kin, static_cast<const P*>(h));
                S* const stored = mem.spring.data();
                const P lost = (-half * work * pdt - (spring - P::gather(stored, kk))) * tally * valid;
                keep(stored, spring);
                const P slid = select(f.sliding, lost, zero);
                slid_off = slid_off + slid;
                damped = damped + (lost - slid);
            }
        }
        // stage 4: torques, and the force and torques to the sink, lane 0 first
        for (std::size_t e = 0; e < m; e += std::size_t(N)) {
            const int count = int(std::min(std::size_t(N), m - e));
            P nrm[D], fj[D];
            for (int c = 0; c < D; ++c) {
                nrm[c] = P::load(sc.nrm[c] + e);
                fj[c] = P::load(sc.force[c] + e);
            }
            const P ai = P::load(sc.ai + e), aj = P::load(sc.aj + e);
            // T_i = -a_i (n x F) - C, T_j = -a_j (n x F) + C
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
            if constexpr (couples)
                for (int c = 0; c < R; ++c) {
                    const P cp = P::load(sc.couple[c] + e);
                    ti[c] = ti[c] + cp; // the sink applies -ti and -tj
                    tj[c] = tj[c] - cp;
                }
            alignas(64) S fl[D][N], til[R][N], tjl[R][N];
            for (int c = 0; c < D; ++c) fj[c].store(fl[c]);
            for (int c = 0; c < R; ++c) {
                ti[c].store(til[c]);
                tj[c].store(tjl[c]);
            }
            for (int l = 0; l < count; ++l) {
                const std::size_t el = e + std::size_t(l);
                S fo[D], tio[R], tjo[R];
                for (int c = 0; c < D; ++c) fo[c] = fl[c][l];
                for (int c = 0; c < R; ++c) {
                    tio[c] = til[c][l];
                    tjo[c] = tjl[c][l];
                }
                sink.contact(sc.slot[el], sc.first[el], sc.second[el], fo, tio, tjo);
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
                for (int c = 0; c < H; ++c) hist[c][k] = S(0);
                sink.no_contact(k, i, j);
                continue;
            }
            sc.slot[m] = k;
            sc.first[m] = static_cast<std::uint32_t>(i);
            sc.second[m] = static_cast<std::uint32_t>(j);
            for (int c = 0; c < D; ++c) sc.d[c][m] = d[c];
            for (int c = 0; c < H; ++c) sc.hist[c][m] = hist[c][k];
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
    if constexpr (Sink::tracks_energy)
        for (int l = 0; l < N; ++l) {
            sink.damping += double(damped.lane(l));
            sink.friction += double(slid_off.lane(l));
        }
    return touching;
}

/// Every row of the list, forces and torques added to the particles at once.
template <class Dim, class Law>
std::size_t contact_forces(particle_store<Dim>& p, const Law& law,
                           const neighbor::verlet_list<typename Dim::scalar, Dim::dim>& nl,
                           contact_history<Dim, Law>& xi,
                           std::span<const pair_moduli<typename Dim::scalar>> moduli,
                           std::size_t n_materials, typename Dim::scalar dt,
                           std::span<const std::uint8_t> skip = {}) noexcept {
    scatter_sink<Dim> sink(p);
    return contact_forces_rows(p, law, nl, xi, moduli, n_materials, dt, skip, 0, p.size(), sink);
}

} // namespace floe::detail
