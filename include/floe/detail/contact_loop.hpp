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
/// line along t = (-n_y, n_x), so the rotated spring is sign(xi . t) |xi| t. When
/// |F_t| > mu F_n the force is scaled to the cap and xi reset to match it:
/// xi = -(F_t + gamma_t v_t) / k_t.
///
/// The loop reads the particle fields through raw pointers taken once (the store does not
/// change size during the loop) and shares one division among 1/|d| and R* = r_i r_j / (r_i + r_j).
#pragma once

#include <floe/contact/pair.hpp>
#include <floe/core/material.hpp>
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

/// Touching pairs per chunk of the staged contact loop; a chunk's scratch (about 24 doubles a
/// pair in 3D) stays in L1.
inline constexpr std::size_t contact_chunk = 128;

/// Scratch of one chunk: the touching pairs found by the first stage and what the second stage
/// derives for them.
template <class S, int D>
struct contact_scratch {
    std::uint32_t slot[contact_chunk], first[contact_chunk], second[contact_chunk];
    S d[D][contact_chunk], dist2[contact_chunk];
    S nrm[D][contact_chunk], ai[contact_chunk], aj[contact_chunk];
    contact::contact_coeffs<S> coeffs[contact_chunk];
};

/// Adds contact forces and torques to `p`; returns the number of touching pairs. Slots with
/// `skip[k]` set (bonded pairs when contacts between bonded particles are off) are passed over.
///
/// Three stages over chunks of touching pairs, in list order (so forces add up in the same order
/// as a single loop would): find the touching pairs (and clear the history of the others), then
/// the geometry and the law's coefficients (a chain of square roots), then velocities,
/// tangential spring, Coulomb cap and forces. Short loop bodies keep many pairs in flight where
/// one long body would wait on each pair's chain of square roots and divisions.
template <class Dim, class Law>
std::size_t contact_forces(particle_store<Dim>& p, const Law& law,
                           const neighbor::verlet_list<typename Dim::scalar, Dim::dim>& nl,
                           std::array<std::vector<typename Dim::scalar>, Dim::dim>& xi,
                           std::span<const pair_moduli<typename Dim::scalar>> moduli,
                           std::size_t n_materials, typename Dim::scalar dt,
                           std::span<const std::uint8_t> skip = {}) noexcept {
    using S = typename Dim::scalar;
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
    S* f[D];
    S* hist[D];
    const S* w[R];
    S* t[R];
    for (int c = 0; c < D; ++c) {
        x[c] = p.x(c).data();
        v[c] = p.v(c).data();
        f[c] = p.f(c).data();
        hist[c] = xi[c].data();
    }
    for (int c = 0; c < R; ++c) {
        w[c] = p.omega(c).data();
        t[c] = p.torque(c).data();
    }
    const S mu = law.template friction<S>();
    std::size_t touching = 0;
    contact_scratch<S, D> sc;

    // stages 2 and 3 on the m touching pairs gathered in sc
    const auto flush = [&](std::size_t m) {
        for (std::size_t e = 0; e < m; ++e) {
            const std::size_t i = sc.first[e], j = sc.second[e];
            const S ri = rad[i], rj = rad[j];
            const S rsum = ri + rj;
            const S dist = std::sqrt(sc.dist2[e]);
            // 1/|d|, 1/(r_i + r_j) and m* = 1/(1/m_i + 1/m_j) from one division
            const S ims = im[i] + im[j];
            S inv_dist, inv_rsum, m_eff;
            if (ims > S(0)) [[likely]] {
                const S q = S(1) / (dist * rsum * ims);
                inv_dist = q * rsum * ims;
                inv_rsum = q * dist * ims;
                m_eff = q * dist * rsum;
            } else {
                inv_dist = S(1) / dist;
                inv_rsum = S(1) / rsum;
                m_eff = effective_mass(im[i], im[j], mass[i], mass[j]);
            }
            for (int c = 0; c < D; ++c) sc.nrm[c][e] = sc.d[c][e] * inv_dist;
            const S delta = rsum - dist;
            sc.ai[e] = ri - S(0.5) * delta;
            sc.aj[e] = rj - S(0.5) * delta;
            const auto& mod = mods[std::size_t(mat[i]) * n_materials + mat[j]];
            const contact::pair_props<S> props{ri * rj * inv_rsum, m_eff, mod.e_eff, mod.g_eff};
            sc.coeffs[e] = law.coefficients(delta, props);
        }
        for (std::size_t e = 0; e < m; ++e) {
            const std::size_t k = sc.slot[e], i = sc.first[e], j = sc.second[e];
            const S ai = sc.ai[e], aj = sc.aj[e];
            const auto cf = sc.coeffs[e];
            S nrm[D];
            for (int c = 0; c < D; ++c) nrm[c] = sc.nrm[c][e];

            // v_rel = dv - u x n with u = a_i w_i + a_j w_j
            S vrel[D];
            if constexpr (D == 2) {
                const S u = ai * w[0][i] + aj * w[0][j];
                vrel[0] = (v[0][j] - v[0][i]) + u * nrm[1];
                vrel[1] = (v[1][j] - v[1][i]) - u * nrm[0];
            } else {
                S u[3];
                for (int c = 0; c < 3; ++c) u[c] = ai * w[c][i] + aj * w[c][j];
                vrel[0] = (v[0][j] - v[0][i]) - (u[1] * nrm[2] - u[2] * nrm[1]);
                vrel[1] = (v[1][j] - v[1][i]) - (u[2] * nrm[0] - u[0] * nrm[2]);
                vrel[2] = (v[2][j] - v[2][i]) - (u[0] * nrm[1] - u[1] * nrm[0]);
            }
            S vn = S(0);
            for (int c = 0; c < D; ++c) vn += vrel[c] * nrm[c];
            S vt[D];
            for (int c = 0; c < D; ++c) vt[c] = vrel[c] - vn * nrm[c];
            const S fn = cf.f_elastic - cf.gamma_n * vn;

            // tangential spring: rotate the stored displacement into the tangent plane
            S s[D];
            S old_len2 = S(0);
            for (int c = 0; c < D; ++c) {
                s[c] = hist[c][k];
                old_len2 += s[c] * s[c];
            }
            if (old_len2 > S(0)) {
                if constexpr (D == 2) {
                    const S st = s[1] * nrm[0] - s[0] * nrm[1]; // s . t
                    if (st != S(0)) {
                        const S len = std::copysign(std::sqrt(old_len2), st);
                        s[0] = -len * nrm[1];
                        s[1] = len * nrm[0];
                    } else {
                        s[0] = s[1] = S(0);
                    }
                } else {
                    const S sn = s[0] * nrm[0] + s[1] * nrm[1] + s[2] * nrm[2];
                    S new_len2 = S(0);
                    for (int c = 0; c < 3; ++c) {
                        s[c] -= sn * nrm[c];
                        new_len2 += s[c] * s[c];
                    }
                    if (new_len2 > S(0)) {
                        const S scale = std::sqrt(old_len2 / new_len2);
                        for (int c = 0; c < 3; ++c) s[c] *= scale;
                    }
                }
            }
            S ft[D];
            S ft2 = S(0);
            for (int c = 0; c < D; ++c) {
                s[c] += vt[c] * dt;
                ft[c] = -cf.k_t * s[c] - cf.gamma_t * vt[c];
                ft2 += ft[c] * ft[c];
            }
            const S cap = mu * (fn > S(0) ? fn : S(0));
            if (ft2 > cap * cap) {
                const S len = std::sqrt(ft2);
                if (cf.k_t > S(0)) {
                    // one division for cap / |F_t| and 1 / k_t
                    const S qk = S(1) / (len * cf.k_t);
                    const S scale = cap * cf.k_t * qk;
                    const S inv_kt = len * qk;
                    for (int c = 0; c < D; ++c) {
                        ft[c] *= scale;
                        s[c] = -(ft[c] + cf.gamma_t * vt[c]) * inv_kt;
                    }
                } else {
                    const S scale = cap / len;
                    for (int c = 0; c < D; ++c) {
                        ft[c] *= scale;
                        s[c] = S(0);
                    }
                }
            }
            for (int c = 0; c < D; ++c) hist[c][k] = s[c];

            S fj[D];
            for (int c = 0; c < D; ++c) {
                fj[c] = fn * nrm[c] + ft[c];
                f[c][i] -= fj[c];
                f[c][j] += fj[c];
            }
            // T_i = -a_i (n x F), T_j = -a_j (n x F)
            if constexpr (D == 2) {
                const S nxf = nrm[0] * fj[1] - nrm[1] * fj[0];
                t[0][i] -= ai * nxf;
                t[0][j] -= aj * nxf;
            } else {
                const S nxf[3] = {nrm[1] * fj[2] - nrm[2] * fj[1], nrm[2] * fj[0] - nrm[0] * fj[2],
                                  nrm[0] * fj[1] - nrm[1] * fj[0]};
                for (int c = 0; c < 3; ++c) {
                    t[c][i] -= ai * nxf[c];
                    t[c][j] -= aj * nxf[c];
                }
            }
        }
    };

    // stage 1: a list built for fewer particles than the store holds covers only those
    const std::size_t n = std::min(p.size(), nl.offsets().empty() ? std::size_t(0) : nl.offsets().size() - 1);
    std::size_t m = 0;
    for (std::size_t i = 0; i < n; ++i) {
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
                continue;
            }
            sc.slot[m] = k;
            sc.first[m] = static_cast<std::uint32_t>(i);
            sc.second[m] = static_cast<std::uint32_t>(j);
            for (int c = 0; c < D; ++c) sc.d[c][m] = d[c];
            sc.dist2[m] = dist2;
            if (++m == contact_chunk) {
                flush(m);
                touching += m;
                m = 0;
            }
        }
    }
    flush(m);
    touching += m;
    return touching;
}

} // namespace floe::detail
