// SPDX-License-Identifier: MIT
/// @file
/// The set-up's cut of a distributed simulation (mpi/decomposition.hpp): the whole scene, the
/// same on every rank, cut by recursive bisection (parallel/rcb.hpp) into one box per rank, each
/// particle weighted 1 + its intact bonds, and the particles this rank keeps: the ones whose
/// centres its box holds and its ghosts, those within the reach of its box,
///
///   reach = max(2 r_max + skin, the longest bond) + margin.
#pragma once

#include <floe/core/error.hpp>
#include <floe/mpi/communicator.hpp>
#include <floe/parallel/ghosts.hpp>
#include <floe/parallel/rcb.hpp>
#include <floe/store/particle_store.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

namespace floe::mpi::parts {

/// A rank's part of the cut, and what it is measured against.
template <int D>
struct plan {
    std::vector<std::uint32_t> local;   ///< at the set-up: whole-scene indices kept here, increasing
    std::vector<std::uint32_t> owned;   ///< local indices of the owned ones
    std::vector<std::uint8_t> is_owned; ///< by local index
    std::vector<int> owner;             ///< by local index
    std::vector<parallel::box<D>> boxes;
    double reach = 0.0;
    double margin = 0.0;
    std::size_t id_count = 0; ///< one past the largest stable id
};

/// The distance between particles i and j of `p`, m.
template <class Store>
[[nodiscard]] double bond_length(const Store& p, std::size_t i, std::size_t j) {
    constexpr int D = Store::dimension_type::dim;
    double d2 = 0.0;
    for (int c = 0; c < D; ++c) {
        const double d = double(p.x(c)[j]) - double(p.x(c)[i]);
        d2 += d * d;
    }
    return std::sqrt(d2);
}

/// Throws `floe::invalid_argument` when a part of `part` (of a scene of n particles) is empty.
template <int D>
void require_weights(const parallel::partition<D>& part, std::uint64_t n) {
    for (std::size_t q = 0; q < part.weight.size(); ++q)
        if (part.weight[q] == 0)
            throw invalid_argument(std::to_string(part.weight.size()) + " ranks are more than this scene of " +
                                   std::to_string(n) + " particles can be cut into: part " + std::to_string(q) +
                                   " holds none");
}

/// This rank's part of `whole` (the same on every rank of `comm`) with `margin` (see the file
/// comment); the owned list and the ghost lists are left to the caller. Throws
/// `floe::invalid_argument` for a bad margin, an empty scene, one out of stable-id order, or more
/// ranks than it can be cut into.
template <class Sim>
[[nodiscard]] plan<Sim::dimension::dim> make_plan(const communicator& comm, const Sim& whole, double margin) {
    constexpr int D = Sim::dimension::dim;
    if (!std::isfinite(margin) || margin < 0.0)
        throw invalid_argument("decomposition margin must be a finite number >= 0, got " +
                               floe::detail::format_value(margin));
    const auto& p = whole.particles();
    const std::size_t n = p.size();
    if (n == 0) throw invalid_argument("the scene is empty: add particles before distributing it");
    for (std::size_t i = 1; i < n; ++i)
        if (p.ids()[i] <= p.ids()[i - 1])
            throw invalid_argument("distribute a scene whose particles are in increasing stable id (sort_particles "
                                   "reorders them; distribute before it)");
    std::array<std::vector<double>, std::size_t(D)> x;
    std::array<std::span<const double>, std::size_t(D)> xs;
    for (int c = 0; c < D; ++c) {
        x[std::size_t(c)].assign(p.x(c).begin(), p.x(c).end());
        xs[std::size_t(c)] = x[std::size_t(c)];
    }
    std::vector<std::uint64_t> w(n, 1);
    double longest = 0.0;
    if constexpr (Sim::has_bonds) {
        const auto& bs = whole.bonds();
        for (std::size_t b = 0; b < bs.size(); ++b) {
            if (bs.alive()[b] == 0) continue;
            ++w[bs.first()[b]];
            ++w[bs.second()[b]];
            longest = std::max(longest, bond_length(p, bs.first()[b], bs.second()[b]));
        }
    }
    const int ranks = comm.size(), me = comm.rank();
    const auto part = parallel::rcb_partition<D>(xs, w, ranks);
    require_weights(part, n);
    plan<D> out;
    out.margin = margin;
    out.reach = parallel::ghost_reach(double(p.max_radius()), double(whole.skin()), longest) + margin;
    out.boxes = part.boxes;
    for (const particle_id id : p.ids()) out.id_count = std::max(out.id_count, std::size_t(id) + 1);
    const auto ghosts = parallel::ghost_sets<D>(xs, part, out.reach);
    std::vector<std::uint32_t> keep;
    for (std::size_t i = 0; i < n; ++i)
        if (part.part[i] == me) keep.push_back(std::uint32_t(i));
    keep.insert(keep.end(), ghosts[std::size_t(me)].begin(), ghosts[std::size_t(me)].end());
    std::sort(keep.begin(), keep.end());
    for (const std::uint32_t i : keep) out.owner.push_back(part.part[i]); // owned, send, recv: the caller
    out.local = std::move(keep);
    return out;
}

} // namespace floe::mpi::parts
