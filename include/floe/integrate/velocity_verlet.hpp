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
};

static_assert(Integrator<velocity_verlet, disk2d<double>>);
static_assert(Integrator<velocity_verlet, sphere3d<float>>);
static_assert(RangeIntegrator<velocity_verlet, disk2d<double>>);

} // namespace floe::integrate
