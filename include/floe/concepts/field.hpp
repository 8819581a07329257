// SPDX-License-Identifier: MIT
/// @file
/// `Field<F, Dim, Contact>`: an external field, a policy that puts forces on each particle from
/// the particle's own state and from bodies outside the particle store (water, rigid walls).
///
/// A model lists its fields after the integrator, in any order and beside `floe::track_energy`:
///
///   floe::model<floe::disk2d<double>, floe::contact::hertz, floe::bond::parallel_bond,
///               floe::integrate::velocity_verlet, floe::field::water, floe::field::walls<floe::contact::hertz>>
///
/// and a model without fields compiles none of their code. Each force evaluation calls, for
/// each field in the model's order:
///
///   prepare(particles, time)   once, on one thread, before the forces (per-particle state sized,
///                              moving bodies placed at `time`)
///   apply(ctx)                 on the particles [ctx.lo, ctx.hi) of a thread's share, after the
///                              contacts, bonds and gravity are summed
///   finish(ctx)                the same range, after every field's `apply` (added mass: the
///                              whole force is known)
///   commit(particles)          once, on one thread, after the forces (totals such as the load
///                              on a structure, summed in particle order from the field's own
///                              per-particle state: the particles may have moved on by then)
///
/// `apply` and `finish` must write only the forces and per-particle state of their range, and
/// read nothing another range writes: then the results are the same bits for any thread count.
#pragma once

#include <floe/concepts/dimension.hpp>
#include <floe/store/particle_store.hpp>

#include <concepts>
#include <cstddef>
#include <cstdint>
#include <span>

namespace floe {

/// What a field's force evaluation exchanges with the energy ledger, J and W.
struct field_tally {
    double dissipated = 0.0; ///< J taken out of the particles' motion over the step (drag, dashpots, slip)
    double power_in = 0.0;   ///< W put into the scene by moving bodies at this evaluation
};

/// What a field's `apply` and `finish` see (see the file comment).
template <class Dim, class Contact>
struct field_context {
    particle_store<Dim>& particles;
    const Contact& contact;          ///< the model's contact law (`no_contact` in a model without one)
    std::size_t lo, hi;              ///< the particles of this call
    typename Dim::scalar dt;         ///< the step this evaluation ends (0: the first evaluation)
    double time;                     ///< time of the positions, s
    const typename Dim::vector& gravity; ///< the simulation's g, m/s^2 (buoyancy acts against it)
    field_tally* tally;              ///< with the energy ledger: this thread's tally; else nullptr
};

template <class F, class Dim, class Contact>
concept Field =
    Dimension<Dim> && std::copy_constructible<F> &&
    requires(F& f, const F& cf, field_context<Dim, Contact>& ctx, const particle_store<Dim>& p,
             std::span<const std::uint32_t> order, double time) {
        // marks the type as a field (a model option that is not `track_energy`)
        requires F::is_field;
        // the forces on the particles [ctx.lo, ctx.hi)
        { f.apply(ctx) } -> std::same_as<void>;
        // optional, with their defaults in sim/fields.hpp:
        //   f.prepare(p, time)   nothing
        //   f.finish(ctx)        nothing
        //   f.commit(p)          nothing
        //   f.permute(order)     nothing (a field without per-particle state); order[new] = old
        //   cf.energy(p, g)      0: the energy the field stores under gravity g, J (buoyancy
        //                        potential, wall springs)
        //   f.serialize(ar)      the bytes of a trivially copyable field
    };

} // namespace floe
