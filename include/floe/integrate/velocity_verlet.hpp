// SPDX-License-Identifier: MIT
/// @file
/// Velocity Verlet (second order, symplectic for conservative forces), in kick-drift-kick form:
///
///   v_{n+1/2} = v_n + dt/2 F_n / m,     x_{n+1} = x_n + dt v_{n+1/2}
///   F_{n+1} = F(x_{n+1}, v_{n+1/2})     (velocity-dependent forces see the half-step velocity,
///                                         as in LAMMPS and LIGGGHTS)
///   v_{n+1} = v_{n+1/2} + dt/2 F_{n+1} / m
///
/// and the same for the rotation with torque and inertia. The inverse mass and inertia of fixed
/// and driven particles are zero, so they keep their prescribed velocity without a branch.
#pragma once

#include <floe/concepts/integrator.hpp>
#include <floe/core/disk2d.hpp>
#include <floe/core/sphere3d.hpp>
#include <floe/store/particle_store.hpp>

#include <cstddef>
#include <cstdint>
#include <span>

namespace floe::integrate {

namespace detail {
/// v += h F / m and omega += h T / I for the particles [lo, hi).
template <class Dim>
void kick(particle_store<Dim>& p, typename Dim::scalar h, std::size_t lo, std::size_t n) noexcept {
    using S = typename Dim::scalar;
    const S* im = p.inv_mass().data();
    const S* ii = p.inv_inertia().data();
    for (int k = 0; k < Dim::dim; ++k) {
        S* v = p.v(k).data();
        const S* f = p.f(k).data();
        for (std::size_t i = lo; i < n; ++i) v[i] += h * f[i] * im[i];
    }
    for (int k = 0; k < Dim::rot_dim; ++k) {
        S* w = p.omega(k).data();
        const S* t = p.torque(k).data();
        for (std::size_t i = lo; i < n; ++i) w[i] += h * t[i] * ii[i];
    }
}

/// x += dt v and orientation += dt omega for the particles [lo, hi).
template <class Dim>
void drift(particle_store<Dim>& p, typename Dim::scalar dt, std::size_t lo, std::size_t n) noexcept {
    using S = typename Dim::scalar;
    for (int k = 0; k < Dim::dim; ++k) {
        S* x = p.x(k).data();
        const S* v = p.v(k).data();
        for (std::size_t i = lo; i < n; ++i) x[i] += dt * v[i];
    }
    S* q[Dim::orient_dim];
    const S* w[Dim::rot_dim];
    for (int k = 0; k < Dim::orient_dim; ++k) q[k] = p.orientation(k).data();
    for (int k = 0; k < Dim::rot_dim; ++k) w[k] = p.omega(k).data();
    for (std::size_t i = lo; i < n; ++i) Dim::rotate(q, i, w, dt);
}
/// sum over free particles of |F|^2 / m + |T|^2 / I (over the rows where `counted` is nonzero;
/// empty: all).
template <class Dim>
[[nodiscard]] double force_norm_over_mass(const particle_store<Dim>& p, std::span<const std::uint8_t> counted = {}) noexcept {
    const auto im = p.inv_mass();
    const auto ii = p.inv_inertia();
    double sum = 0.0;
    for (std::size_t i = 0; i < p.size(); ++i) {
        if (!counted.empty() && counted[i] == 0) continue;
        double f2 = 0.0, t2 = 0.0;
        for (int k = 0; k < Dim::dim; ++k) f2 += double(p.f(k)[i]) * double(p.f(k)[i]);
        for (int k = 0; k < Dim::rot_dim; ++k) t2 += double(p.torque(k)[i]) * double(p.torque(k)[i]);
        sum += f2 * double(im[i]) + t2 * double(ii[i]);
    }
    return sum;
}

/// sum over free particles of F . v + T . w (over the rows where `counted` is nonzero; empty: all).
template <class Dim>
[[nodiscard]] double force_dot_velocity(const particle_store<Dim>& p, std::span<const std::uint8_t> counted = {}) noexcept {
    const auto im = p.inv_mass();
    const auto ii = p.inv_inertia();
    double sum = 0.0;
    for (std::size_t i = 0; i < p.size(); ++i) {
        if (!counted.empty() && counted[i] == 0) continue;
        double fv = 0.0, tw = 0.0;
        for (int k = 0; k < Dim::dim; ++k) fv += double(p.f(k)[i]) * double(p.v(k)[i]);
        for (int k = 0; k < Dim::rot_dim; ++k) tw += double(p.torque(k)[i]) * double(p.omega(k)[i]);
        sum += (im[i] > 0 ? fv : 0.0) + (ii[i] > 0 ? tw : 0.0);
    }
    return sum;
}
} // namespace detail

struct velocity_verlet {
    static constexpr int order = 2;

    template <class Dim>
    static void before_force(particle_store<Dim>& p, typename Dim::scalar dt) noexcept {
        before_force(p, dt, 0, p.size());
    }
    template <class Dim>
    static void after_force(particle_store<Dim>& p, typename Dim::scalar dt) noexcept {
        after_force(p, dt, 0, p.size());
    }
    /// The same on the particles [lo, hi) only (one thread's share; see `RangeIntegrator`).
    template <class Dim>
    static void before_force(particle_store<Dim>& p, typename Dim::scalar dt, std::size_t lo, std::size_t hi) noexcept {
        detail::kick(p, typename Dim::scalar(0.5) * dt, lo, hi);
        detail::drift(p, dt, lo, hi);
    }
    template <class Dim>
    static void after_force(particle_store<Dim>& p, typename Dim::scalar dt, std::size_t lo, std::size_t hi) noexcept {
        detail::kick(p, typename Dim::scalar(0.5) * dt, lo, hi);
    }

    /// m v_{n-1/2} . v_{n+1/2} / 2 - m v_n^2 / 2 = -dt^2 |F_n|^2 / (8 m), summed over the free
    /// particles with their torques, J. The kinetic energy in that form plus the potential is
    /// what the scheme conserves exactly for linear forces (the leapfrog invariant), while
    /// m v_n^2 / 2 swings by up to (omega dt)^2 / 8 of a mode's energy; the energy ledger uses it.
    /// `counted`: the rows summed (empty: all; a part of a distributed scene counts its own).
    template <class Dim>
    [[nodiscard]] static double kinetic_energy_correction(const particle_store<Dim>& p, typename Dim::scalar dt,
                                                          std::span<const std::uint8_t> counted = {}) noexcept {
        return -0.125 * double(dt) * double(dt) * detail::force_norm_over_mass(p, counted);
    }
};

static_assert(Integrator<velocity_verlet, disk2d<double>>);
static_assert(Integrator<velocity_verlet, sphere3d<float>>);
static_assert(RangeIntegrator<velocity_verlet, disk2d<double>>);

} // namespace floe::integrate
