// SPDX-License-Identifier: MIT
/// @file
/// Symplectic (semi-implicit) Euler, first order, one force evaluation and one pass less over
/// the velocities than velocity Verlet:
///
///   v_{n+1} = v_n + dt F(x_n) / m,   x_{n+1} = x_n + dt v_{n+1}
///
/// Velocity-dependent forces at step n+1 see v_{n+1}.
#pragma once

#include <floe/concepts/integrator.hpp>
#include <floe/integrate/velocity_verlet.hpp>

namespace floe::integrate {

struct symplectic_euler {
    static constexpr int order = 1;

    template <class Dim>
    static void before_force(particle_store<Dim>& p, typename Dim::scalar dt) noexcept {
        before_force(p, dt, 0, p.size());
    }
    template <class Dim>
    static void after_force(particle_store<Dim>&, typename Dim::scalar) noexcept {}
    /// The same on the particles [lo, hi) only.
    template <class Dim>
    static void before_force(particle_store<Dim>& p, typename Dim::scalar dt, std::size_t lo, std::size_t hi) noexcept {
        detail::kick(p, dt, lo, hi);
        detail::drift(p, dt, lo, hi);
    }
    template <class Dim>
    static void after_force(particle_store<Dim>&, typename Dim::scalar, std::size_t, std::size_t) noexcept {}

    /// The stored v is the leapfrog's v_{n-1/2} (it moved the particles from x_{n-1} to x_n);
    /// m v_{n-1/2} . v_{n+1/2} / 2 - m v^2 / 2 = dt F_n . v / 2 over the free particles, J
    /// (see velocity_verlet::kinetic_energy_correction).
    template <class Dim>
    [[nodiscard]] static double kinetic_energy_correction(const particle_store<Dim>& p, typename Dim::scalar dt,
                                                          std::span<const std::uint8_t> counted = {}) noexcept {
        return 0.5 * double(dt) * detail::force_dot_velocity(p, counted);
    }
};

static_assert(Integrator<symplectic_euler, disk2d<double>>);
static_assert(Integrator<symplectic_euler, sphere3d<float>>);
static_assert(RangeIntegrator<symplectic_euler, disk2d<double>>);

} // namespace floe::integrate
