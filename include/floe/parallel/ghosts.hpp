// SPDX-License-Identifier: MIT
/// @file
/// Ghosts of a partition (parallel/rcb.hpp): the copies of other parts' particles a part needs
/// to compute every contact and bond of its own particles.
///
/// A part computes each pair that touches a particle it owns ("newton off": a pair across two
/// parts is computed by both, from the same inputs). A pair (i, j) with i owned by part q
/// interacts only while |x_j - x_i| <= reach, so j lies within reach of q's box; the ghosts of
/// q are therefore every particle of another part within `reach` of q's box:
///
///   ghost of q:  part(j) != q  and  dist(x_j, box_q) <= reach,
///   reach = max(the neighbour list's cutoff, 2 r_max + skin; the longest intact bond).
///
/// The list's cutoff covers every contact until the next rebuild (a pair closer than it is
/// listed, and the list is rebuilt before any particle has moved half the skin); a bond longer
/// than the reach would lose its far particle, so the reach takes the longest bond, and a
/// bond that outgrows it is an error (`check_bond_reach`). A particle near a corner is a ghost
/// of up to 3 parts in 2D and 7 in 3D.
#pragma once

#include <floe/core/error.hpp>
#include <floe/parallel/rcb.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

namespace floe::parallel {

/// The ghost reach, m: the larger of the neighbour list's cutoff (2 r_max + skin) and the
/// longest intact bond. Throws `floe::invalid_argument` for a negative or non-finite input.
[[nodiscard]] inline double ghost_reach(double max_radius, double skin, double longest_bond) {
    floe::detail::require_non_negative("ghost reach: largest radius", max_radius);
    floe::detail::require_non_negative("ghost reach: skin", skin);
    floe::detail::require_non_negative("ghost reach: longest bond", longest_bond);
    return std::max(2.0 * max_radius + skin, longest_bond);
}

/// For each part q of `p`, the points of other parts within `reach` of its box, in increasing
/// point order (see the file comment). x[c][k]: the coordinates of point k, as given to
/// `rcb_partition`.
template <int D>
[[nodiscard]] std::vector<std::vector<std::uint32_t>> ghost_sets(const std::array<std::span<const double>, std::size_t(D)>& x,
                                                                 const partition<D>& p, double reach) {
    floe::detail::require_non_negative("ghost reach", reach);
    const std::size_t n = x[0].size();
    if (p.part.size() != n) throw invalid_argument("ghost sets: the partition is of another set of points");
    std::vector<std::vector<std::uint32_t>> out(p.boxes.size());
    for (std::size_t k = 0; k < n; ++k) {
        std::array<double, std::size_t(D)> xk;
        for (std::size_t c = 0; c < std::size_t(D); ++c) xk[c] = x[c][k];
        for (std::size_t q = 0; q < p.boxes.size(); ++q)
            if (int(q) != p.part[k] && p.boxes[q].distance(xk) <= reach) out[q].push_back(static_cast<std::uint32_t>(k));
    }
    return out;
}

/// The parts whose box lies within `reach` of the bounding box of the points x[c][k] (none for no
/// points), in increasing order: the only parts that can need one of the points as an owned
/// particle or a ghost, so a rank tests its particles against these boxes alone instead of
/// every rank's.
template <int D>
[[nodiscard]] std::vector<int> parts_near(const std::vector<box<D>>& boxes,
                                          const std::array<std::span<const double>, std::size_t(D)>& x, double reach) {
    std::vector<int> out;
    if (x[0].empty()) return out;
    std::array<double, std::size_t(D)> lo, hi;
    for (std::size_t c = 0; c < std::size_t(D); ++c) {
        const auto [a, b] = std::minmax_element(x[c].begin(), x[c].end());
        lo[c] = *a;
        hi[c] = *b;
    }
    for (std::size_t q = 0; q < boxes.size(); ++q) {
        double d2 = 0.0; // box to box: the gap along each axis
        for (std::size_t c = 0; c < std::size_t(D); ++c) {
            const double gap = std::max({boxes[q].lo[c] - hi[c], 0.0, lo[c] - boxes[q].hi[c]});
            d2 += gap * gap;
        }
        if (std::sqrt(d2) <= reach) out.push_back(int(q));
    }
    return out;
}

/// Throws `floe::invalid_argument` naming the bond and its length where an intact bond between
/// the points a[b] and c[b] is longer than `reach`: its far particle could be missing from the
/// ghosts of its near particle's part.
template <int D>
void check_bond_reach(const std::array<std::span<const double>, std::size_t(D)>& x, std::span<const std::uint32_t> a,
                      std::span<const std::uint32_t> c, std::span<const std::uint8_t> alive, double reach) {
    for (std::size_t b = 0; b < a.size(); ++b) {
        if (!alive.empty() && alive[b] == 0) continue;
        double d2 = 0.0;
        for (std::size_t q = 0; q < std::size_t(D); ++q) {
            const double d = x[q][c[b]] - x[q][a[b]];
            d2 += d * d;
        }
        if (std::sqrt(d2) > reach)
            throw invalid_argument("bond " + std::to_string(b) + " is " + floe::detail::format_value(std::sqrt(d2)) +
                                   " m long, longer than the ghost reach " + floe::detail::format_value(reach) +
                                   " m: widen the reach (the skin) or re-partition");
    }
}

} // namespace floe::parallel
