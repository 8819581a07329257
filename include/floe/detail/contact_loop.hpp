// SPDX-License-Identifier: MIT
/// @file
/// The contact loop: every listed pair that overlaps gets the law's normal and tangential force.
///
/// Geometry (n from i to j, delta = r_i + r_j - |x_j - x_i|): the contact point sits at
/// x_i + (r_i - delta/2) n = x_j - (r_j - delta/2) n, and both torques use those arms, so
/// angular momentum is conserved to round-off. The relative velocity of j's contact point
/// against i's is v_rel = v_j + w_j x (-a_j n) - v_i - w_i x (a_i n); v_n = v_rel . n,
/// v_t = v_rel - v_n n.
///
/// Tangential history xi (LIGGGHTS `tangential history`, Cundall & Strack 1979): each step the
/// stored displacement is projected onto the current tangent plane and rescaled to its old
/// length (a rigid rotation with the contact), then xi += v_t dt. When |F_t| > mu F_n the force
/// is scaled to the cap and xi reset to match it: xi = -(F_t + gamma_t v_t) / k_t.
#pragma once

#include <floe/contact/pair.hpp>
#include <floe/core/material.hpp>
#include <floe/neighbor/verlet_list.hpp>
#include <floe/store/particle_store.hpp>

#include <array>
#include <cmath>
#include <cstddef>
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

/// Adds contact forces and torques to `p`; returns the number of touching pairs. Slots with
/// `skip[k]` set (bonded pairs when contacts between bonded particles are off) are passed over.
template <class Dim, class Law>
std::size_t contact_forces(particle_store<Dim>& p, const Law& law,
                           const neighbor::verlet_list<typename Dim::scalar, Dim::dim>& nl,
                           std::array<std::vector<typename Dim::scalar>, Dim::dim>& xi,
                           std::span<const pair_moduli<typename Dim::scalar>> moduli,
                           std::size_t n_materials, typename Dim::scalar dt,
                           std::span<const std::uint8_t> skip = {}) noexcept {
    using S = typename Dim::scalar;
    using V = typename Dim::vector;
    using A = typename Dim::angular;
    constexpr int D = Dim::dim;
    const auto off = nl.offsets();
    const auto nb = nl.partners();
    const auto rad = p.radius();
    const auto im = p.inv_mass();
    const auto mass = p.mass();
    const auto mat = p.material_index();
    const S mu = law.template friction<S>();
    std::size_t touching = 0;

    const std::size_t n = p.size();
    for (std::size_t i = 0; i < n; ++i) {
        const V xi_pos = p.position(i);
        for (std::uint32_t k = off[i]; k < off[i + 1]; ++k) {
            const std::size_t j = nb[k];
            const V d = p.position(j) - xi_pos;
            const S dist2 = d.squaredNorm();
            const S rsum = rad[i] + rad[j];
            if (!(dist2 < rsum * rsum) || dist2 <= S(0) || (!skip.empty() && skip[k])) {
                for (int c = 0; c < D; ++c) xi[c][k] = S(0);
                continue;
            }
            ++touching;
            const S dist = std::sqrt(dist2);
            const V nrm = d / dist;
            const S delta = rsum - dist;
            const S ai = rad[i] - S(0.5) * delta;
            const S aj = rad[j] - S(0.5) * delta;
            const A wi = p.angular_velocity(i), wj = p.angular_velocity(j);
            const V vrel = p.velocity(j) + Dim::cross(wj, (-aj) * nrm) - p.velocity(i) - Dim::cross(wi, ai * nrm);
            const S vn = vrel.dot(nrm);
            const V vt = vrel - vn * nrm;

            const auto& mod = moduli[std::size_t(mat[i]) * n_materials + mat[j]];
            const contact::pair_props<S> props{rad[i] * rad[j] / rsum,
                                               effective_mass(im[i], im[j], mass[i], mass[j]),
                                               mod.e_eff, mod.g_eff};
            const auto c = law.coefficients(delta, props);
            const S fn = c.f_elastic - c.gamma_n * vn;

            // tangential spring: rotate the stored displacement into the tangent plane
            V s;
            for (int q = 0; q < D; ++q) s[q] = xi[q][k];
            const S old_len2 = s.squaredNorm();
            if (old_len2 > S(0)) {
                s -= s.dot(nrm) * nrm;
                const S new_len2 = s.squaredNorm();
                if (new_len2 > S(0)) s *= std::sqrt(old_len2 / new_len2);
            }
            s += vt * dt;
            V ft = -c.k_t * s - c.gamma_t * vt;
            const S cap = mu * (fn > S(0) ? fn : S(0));
            const S ft2 = ft.squaredNorm();
            if (ft2 > cap * cap) {
                const S scale = cap / std::sqrt(ft2);
                ft *= scale;
                if (c.k_t > S(0)) s = -(ft + c.gamma_t * vt) / c.k_t;
                else s.setZero();
            }
            for (int q = 0; q < D; ++q) xi[q][k] = s[q];

            const V fj = fn * nrm + ft;
            const A ti = Dim::moment(ai * nrm, -fj);
            const A tj = Dim::moment((-aj) * nrm, fj);
            for (int q = 0; q < D; ++q) {
                p.f(q)[i] -= fj[q];
                p.f(q)[j] += fj[q];
            }
            for (int q = 0; q < Dim::rot_dim; ++q) {
                p.torque(q)[i] += ti[q];
                p.torque(q)[j] += tj[q];
            }
        }
    }
    return touching;
}

} // namespace floe::detail
