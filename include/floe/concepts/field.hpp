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
///
/// Totals over the particles. A field whose `commit` sums per-particle terms (a structure's
/// load) takes the sum as a second argument, `commit(particles, sum)`, and hands it rows of
/// (group, stable id, `width` values), one per counted particle (`sum.counts(i)`), in particle
/// order within each group; `sum.total(groups, width, rows, totals, counts)` adds them up. In
/// one process (`particle_order_sum`, what `commit(particles)` uses) every particle counts and
/// the rows are added in the order given. A rank's part of a distributed scene
/// (mpi/decomposition.hpp) counts the particles it owns, its ghosts' terms being another rank's,
/// and adds every rank's rows in increasing stable id within each group: the bits of one process
/// whose particles are in stable-id order.
///
/// Parts of a scene. A field that keeps per-particle state (it has `permute`) has two more
/// members, templated on the dimension, so that the state follows its particles when a scene is
/// cut into parts or particles move between them (particle_store::select and append):
///
///   f.template select<Dim>(keep)          keeps the rows keep[new] = old (any order)
///   f.template append<Dim>(from, rows)    appends the rows `rows` of `from`, a copy of this
///                                         field with other particles (the same walls, water)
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

/// The sum of a field's per-particle terms in one process: every particle counts, the rows are
/// added in the order given (see the file comment). `rows`: (group, stable id, `width` values)
/// each; `totals`: groups x width, `counts`: groups, both overwritten.
struct particle_order_sum {
    [[nodiscard]] static constexpr bool counts(std::size_t) noexcept { return true; }
    static void total(std::size_t groups, std::size_t width, std::span<const double> rows, std::span<double> totals,
                      std::span<std::uint64_t> counts) noexcept {
        for (std::size_t k = 0; k < groups * width; ++k) totals[k] = 0.0;
        for (std::size_t g = 0; g < groups; ++g) counts[g] = 0;
        const std::size_t w = width + 2;
        for (std::size_t r = 0; r + w <= rows.size(); r += w) {
            const auto g = static_cast<std::size_t>(rows[r]);
            ++counts[g];
            for (std::size_t k = 0; k < width; ++k) totals[g * width + k] += rows[r + 2 + k];
        }
    }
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
    /// With the ledger, the rows whose terms this part of a distributed scene counts (empty: all;
    /// sim/energy_ledger.hpp). A field adds to `tally` only what `counts(i)` rows give, and keeps
    /// its per-particle state up to date on every row.
    std::span<const std::uint8_t> counted = {};
    [[nodiscard]] bool counts(std::size_t i) const noexcept { return counted.empty() || counted[i] != 0; }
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
        //   f.commit(p, sum)     nothing; or f.commit(p), its totals summed in one process only
        //   f.permute(order)     nothing (a field without per-particle state); order[new] = old
        //   f.select<Dim>(keep), f.append<Dim>(from, rows): with permute (see the file comment)
        //   cf.energy(p, g)      0: the energy the field stores under gravity g, J (buoyancy
        //                        potential, wall springs); cf.energy(p, g, counted) the
        //                        same over the rows `counted` (a part of a distributed scene)
        //   f.serialize(ar)      the bytes of a trivially copyable field
    };

} // namespace floe
