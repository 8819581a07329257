// SPDX-License-Identifier: MIT
/// @file
/// Bonds between touching particles: how a lattice of particles becomes a bonded solid.
///
/// Two particles of radii r_i, r_j at distance |x_j - x_i| touch when
///
///   |x_j - x_i| <= (r_i + r_j) (1 + tolerance),
///
/// tolerance being the gap, relative to the radius sum, that still counts as touching. The
/// sites of a lattice (scene/lattice.hpp) carry the round-off of their coordinates, so the
/// tolerance is never taken finer than the scalar resolves at the scene's largest coordinate
/// (`detail::roundoff_tolerance`). The candidates come from a neighbour list of its own, with a
/// skin of twice the tolerance of the largest radius, so the search costs O(n) and leaves the
/// simulation's list alone. Each pair is bonded once, with the bond law's constants for its
/// radii (`simulation::add_bond`).
#pragma once

#include <floe/core/error.hpp>
#include <floe/core/math.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <span>

namespace floe::scene {

/// Bonds every pair of particles of `sim` whose gap is at most `tolerance` times the sum of
/// their radii (see the file comment). Returns the number of bonds made. Throws
/// `floe::invalid_argument` for a negative tolerance.
template <class Sim>
    requires(Sim::has_bonds)
std::size_t bond_touching(Sim& sim, typename Sim::scalar tolerance = typename Sim::scalar(1e-6)) {
    using scalar = typename Sim::scalar;
    constexpr int D = Sim::dim;
    detail::require_non_negative("bond tolerance", tolerance);
    const auto& p = sim.particles();
    if (p.empty()) return 0;
    // no finer than the scalar resolves at the scene's coordinates
    double extent = 0.0;
    for (int k = 0; k < D; ++k)
        for (scalar v : p.x(k)) extent = std::max(extent, std::abs(double(v)));
    tolerance = std::max(tolerance,
                         scalar(detail::roundoff_tolerance<scalar>(extent, 2.0 * double(p.min_radius()))));
    typename Sim::neighbor_list nl(scalar(2) * tolerance * p.max_radius());
    std::array<std::span<const scalar>, D> x;
    for (int k = 0; k < D; ++k) x[k] = p.x(k);
    nl.build(x, p.radius());
    const auto off = nl.offsets();
    const auto nb = nl.partners();
    const auto rad = p.radius();
    const auto ids = p.ids();
    std::size_t made = 0;
    for (std::size_t i = 0; i < p.size(); ++i)
        for (std::uint32_t k = off[i]; k < off[i + 1]; ++k) {
            const std::size_t j = nb[k];
            const scalar dist = (p.position(j) - p.position(i)).norm();
            if (dist <= (rad[i] + rad[j]) * (scalar(1) + tolerance)) {
                sim.add_bond(ids[i], ids[j]);
                ++made;
            }
        }
    return made;
}

} // namespace floe::scene
