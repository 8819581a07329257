// SPDX-License-Identifier: MIT
/// @file
/// Per-particle Cauchy stress from the forces of the interactions, the Love-Weber (virial)
/// average (Christoffersen, Mehrabadi & Nemat-Nasser 1981, J. Appl. Mech. 48, 339; for bonded
/// particles, the measured stress of Potyondy & Cundall 2004, Int. J. Rock Mech. Min. Sci. 41,
/// 1329):
///
///   sigma_i = (1 / V_i) sum_c sym(r_ic (x) f_ic),   sym(A) = (A + A^T) / 2
///
/// f_ic is the force on particle i from interaction c and r_ic the branch vector from i's centre
/// to the point where c acts; V_i = pi r^2 h_d for a disk of thickness h_d, (4/3) pi r^3 for a
/// sphere. Tension is positive: a stretched bond pulls i towards its partner, along r_ic. The
/// points are those whose arms give the loops' torques (n from i to j, d = x_j - x_i):
///
///   intact bond       force on j  -F_n n + F_t  (2D: F_t t, t = z x n), the stored forces;
///                     point at a_i = r_i |d| / (r_i + r_j) along n (detail/bond_loop.hpp)
///   touching contact  force on j  F_n n + F_t, recomputed from the overlap, the velocities and
///                     the stored tangential spring as the step does; point at a_i = r_i - delta/2
///                     along n (detail/contact_loop.hpp)
///
/// A pair's two terms add up to sym(d (x) f_ij) with f_ij the force on i, so
/// sum_i V_i sigma_i = sum over interacting pairs sym(d (x) f_ij) whatever the points, and
/// sum_i V_i sigma_i / V_region is the continuum stress of a region (V_i is the particle's own
/// volume, not its cell's: the mean of sigma_i over a packing is the continuum stress divided by
/// the solid fraction). Bond moments are couples and enter no Cauchy stress (a micropolar
/// average would give them a couple stress); gravity and the reactions at driven or fixed
/// particles are not interactions between particles and are left out.
///
/// The contact forces depend on the velocities the last force evaluation saw. Symplectic Euler
/// evaluates them at the stored velocities; velocity Verlet at the half step, recovered here as
/// v_{n+1/2} = v_{n+1} - (dt/2) F_{n+1} / m (and the same for the spin) from the stored forces,
/// which are the ones its last kick used; any other integrator is read at the stored velocities.
/// Each pair's force is its law's `force` on the stored state (kinematics::dt = 0, on a copy of
/// the history): a spring that the step cut to the Coulomb cap is still taken as sliding (see
/// contact/spring_dashpot.hpp). A law's couples enter no Cauchy stress, as bond moments do not.
///
/// The state read is that after a step: positions, neighbour list and springs of the last force
/// evaluation. Between editing particles by hand and the next step, the list and the springs
/// still belong to the old positions. With contacts between bonded particles off, a pair whose
/// bond broke in the last step counts its contact here, though that step still skipped it.
#pragma once

#include <floe/bond/kinematics.hpp>
#include <floe/contact/pair.hpp>
#include <floe/core/material.hpp>
#include <floe/core/math.hpp>
#include <floe/detail/contact_loop.hpp>
#include <floe/integrate/velocity_verlet.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <type_traits>
#include <vector>

namespace floe::measure {

/// Symmetric 3x3 stress tensor, Pa, row-major (xx, xy, xz, yx, yy, yz, zx, zy, zz); zeros out of plane in 2D.
using stress_tensor = std::array<double, 9>;

namespace particle_stress_detail {

/// t += sym(r (x) f), in double.
template <class V>
inline void add_dyad(stress_tensor& t, const V& r, const V& f) noexcept {
    constexpr int D = V::RowsAtCompileTime;
    for (int a = 0; a < D; ++a)
        for (int b = 0; b < D; ++b)
            t[std::size_t(3 * a + b)] += 0.5 * (double(r[a]) * double(f[b]) + double(r[b]) * double(f[a]));
}

/// The velocities and spins the last force evaluation of `sim` saw (see the file comment).
template <class Sim>
struct force_velocities {
    using scalar = typename Sim::scalar;
    std::array<std::vector<scalar>, Sim::dim> velocities; ///< per component, per particle
    std::array<std::vector<scalar>, Sim::rot_dim> spins;  ///< per component, per particle

    explicit force_velocities(const Sim& sim) {
        const auto& p = sim.particles();
        const bool half_step =
            std::is_same_v<typename Sim::integrator, integrate::velocity_verlet> && sim.step_count() > 0;
        // the kick of velocity_verlet::after_force: v += (dt / 2) F / m
        const scalar h = half_step ? scalar(0.5) * static_cast<scalar>(sim.time_step()) : scalar(0);
        const auto im = p.inv_mass();
        const auto ii = p.inv_inertia();
        for (int c = 0; c < Sim::dim; ++c) {
            velocities[std::size_t(c)].assign(p.v(c).begin(), p.v(c).end());
            for (std::size_t i = 0; i < p.size(); ++i) velocities[std::size_t(c)][i] -= h * p.f(c)[i] * im[i];
        }
        for (int c = 0; c < Sim::rot_dim; ++c) {
            spins[std::size_t(c)].assign(p.omega(c).begin(), p.omega(c).end());
            for (std::size_t i = 0; i < p.size(); ++i) spins[std::size_t(c)][i] -= h * p.torque(c)[i] * ii[i];
        }
    }
    [[nodiscard]] typename Sim::vector velocity(std::size_t i) const noexcept {
        typename Sim::vector out;
        for (int c = 0; c < Sim::dim; ++c) out[c] = velocities[std::size_t(c)][i];
        return out;
    }
};

/// Calls add(i, r_ic, f_ic) for both particles of every touching contact.
template <class Sim, class Add>
void contact_terms(const Sim& sim, Add&& add) {
    using S = typename Sim::scalar;
    using V = typename Sim::vector;
    constexpr int D = Sim::dim;
    const auto& p = sim.particles();
    const auto& nl = sim.neighbors();
    const auto off = nl.offsets();
    const auto nb = nl.partners();
    if (off.empty()) return;
    const std::size_t rows = std::min(p.size(), off.size() - 1);

    // slots whose contact the step skips: bonded pairs, when contacts between them are off
    std::vector<std::uint8_t> skip;
    if constexpr (Sim::has_bonds) {
        if (!sim.contact_between_bonded()) {
            skip.assign(nb.size(), 0);
            const auto& bs = sim.bonds();
            for (std::size_t b = 0; b < bs.size(); ++b)
                if (bs.alive()[b] && bs.slot()[b] < skip.size()) skip[bs.slot()[b]] = 1;
        }
    }

    const force_velocities<Sim> vel(sim);
    const auto rad = p.radius();
    const auto im = p.inv_mass();
    const auto mass = p.mass();
    const auto mat = p.material_index();
    const auto& mats = p.materials();
    const auto& law = sim.contact();
    constexpr int R = Sim::rot_dim;
    for (std::size_t i = 0; i < rows; ++i)
        for (std::uint32_t k = off[i]; k < off[i + 1]; ++k) {
            const std::size_t j = nb[k];
            const V d = p.position(j) - p.position(i);
            const S dist2 = d.squaredNorm();
            const S rsum = rad[i] + rad[j];
            if (!(dist2 < rsum * rsum) || dist2 <= S(0) || (!skip.empty() && skip[k])) continue;
            const S dist = std::sqrt(dist2);
            const V n = d / dist;
            const S delta = rsum - dist;
            const auto mod = combine(mats[mat[i]], mats[mat[j]]);
            const contact::pair_props<S> props{rad[i] * rad[j] / rsum,
                                               floe::detail::effective_mass(im[i], im[j], mass[i], mass[j]),
                                               mod.e_eff, mod.g_eff};
            // the kinematics the step saw, and the law's force on its stored state (dt = 0)
            auto kin = Sim::contact_state::resting_kinematics(sim.particles(), i, j, delta, props, n);
            V vrel = vel.velocity(j) - vel.velocity(i);
            if constexpr (D == 2) {
                const S u = kin.a_i * vel.spins[0][i] + kin.a_j * vel.spins[0][j];
                vrel[0] += u * n[1];
                vrel[1] -= u * n[0];
            } else {
                S u[3];
                for (int c = 0; c < 3; ++c)
                    u[c] = kin.a_i * vel.spins[std::size_t(c)][i] + kin.a_j * vel.spins[std::size_t(c)][j];
                vrel[0] -= u[1] * n[2] - u[2] * n[1];
                vrel[1] -= u[2] * n[0] - u[0] * n[2];
                vrel[2] -= u[0] * n[1] - u[1] * n[0];
            }
            kin.v_n = vrel.dot(n);
            for (int c = 0; c < D; ++c) kin.v_t[c] = vrel[c] - kin.v_n * n[c];
            for (int c = 0; c < R; ++c) kin.w_rel[c] = vel.spins[std::size_t(c)][j] - vel.spins[std::size_t(c)][i];
            auto h = sim.history_at(k);
            const auto f = law.force(kin, h.data());

            V fj = f.normal * n;
            for (int c = 0; c < D; ++c) fj[c] += f.tangential[c];
            add(i, V(kin.a_i * n), V(-fj));
            add(j, V(-kin.a_j * n), fj);
        }
}

/// Calls add(i, r_ic, f_ic) for both particles of every intact bond.
template <class Sim, class Add>
void bond_terms(const Sim& sim, Add&& add) {
    using S = typename Sim::scalar;
    using V = typename Sim::vector;
    const auto& p = sim.particles();
    const auto& bs = sim.bonds();
    const auto rad = p.radius();
    for (std::size_t b = 0; b < bs.size(); ++b) {
        if (!bs.alive()[b]) continue;
        const std::size_t i = bs.first()[b], j = bs.second()[b];
        const V d = p.position(j) - p.position(i);
        const S dist = d.norm();
        if (!(dist > S(0))) continue;
        const V n = d / dist;
        const S s = dist / (rad[i] + rad[j]);
        const auto c = bs.constants_of(b);
        const auto h = bs.history_of(b);
        const auto f = sim.bond().force(bond::kinematics<S, Sim::dim, Sim::rot_dim>{}, c.data(), h.data());
        V fj = -f.normal * n;
        if constexpr (Sim::dim == 2) {
            fj += f.shear[0] * V(-n[1], n[0]);
        } else {
            for (int q = 0; q < 3; ++q) fj[q] += f.shear[q];
        }
        add(i, V(rad[i] * s * n), V(-fj));
        add(j, V(-rad[j] * s * n), fj);
    }
}

} // namespace particle_stress_detail

/// Per-particle Cauchy stress, indexed like sim.particles() (store index, not stable id).
template <class Sim>
[[nodiscard]] std::vector<stress_tensor> particle_stress(const Sim& sim) {
    using V = typename Sim::vector;
    const auto& p = sim.particles();
    std::vector<stress_tensor> out(p.size(), stress_tensor{});
    const auto add = [&](std::size_t i, const V& r, const V& f) { particle_stress_detail::add_dyad(out[i], r, f); };
    if constexpr (Sim::has_contacts) particle_stress_detail::contact_terms(sim, add);
    if constexpr (Sim::has_bonds) particle_stress_detail::bond_terms(sim, add);
    const auto rad = p.radius();
    for (std::size_t i = 0; i < p.size(); ++i) {
        const double r = rad[i];
        double volume = 4.0 / 3.0 * pi<double> * r * r * r;
        if constexpr (Sim::dim == 2) volume = pi<double> * r * r * double(p.dimension().thickness);
        for (double& c : out[i]) c /= volume;
    }
    return out;
}

} // namespace floe::measure
