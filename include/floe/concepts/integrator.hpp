// SPDX-License-Identifier: MIT
/// @file
/// `Integrator<I, Dim>`: a time integrator split around the force evaluation. A step is
///   I::before_force(particles, dt); compute forces at the new positions; I::after_force(...)
/// and the forces present at `before_force` are those of the current positions.
#pragma once

#include <floe/concepts/dimension.hpp>
#include <floe/store/particle_store.hpp>

#include <concepts>
#include <cstddef>

namespace floe {

template <class I, class Dim>
concept Integrator =
    Dimension<Dim> &&
    requires(particle_store<Dim>& p, typename Dim::scalar dt) {
        // order of accuracy in dt, for the convergence tests and the docs
        { I::order } -> std::convertible_to<int>;
        // everything up to the new positions
        { I::before_force(p, dt) } -> std::same_as<void>;
        // everything after the forces at the new positions are known
        { I::after_force(p, dt) } -> std::same_as<void>;
    };

/// An integrator whose two halves also run on a range [lo, hi) of particles, each particle on
/// its own (no coupling between particles): the simulation then splits them over threads.
/// Integrators without the range forms run on one thread.
template <class I, class Dim>
concept RangeIntegrator =
    Integrator<I, Dim> && requires(particle_store<Dim>& p, typename Dim::scalar dt, std::size_t lo, std::size_t hi) {
        { I::before_force(p, dt, lo, hi) } -> std::same_as<void>;
        { I::after_force(p, dt, lo, hi) } -> std::same_as<void>;
    };

} // namespace floe
