// SPDX-License-Identifier: MIT
/// @file
/// Recursive coordinate bisection (parallel/rcb.hpp) of points spread over the ranks of a
/// communicator: each rank passes its own points, and every rank gets the boxes that the serial
/// `parallel::rcb_partition` finds for all the points together, bit for bit. The bounding box is
/// an exact minimum and maximum over the ranks, and the cut search's only question, the weight
/// below a trial cut, is an integer sum over the ranks (`communicator::sum`); so no rank's share
/// of the points, nor their order, changes a cut.
///
/// Bad input on any rank (a weight of zero, a coordinate that is not finite, arrays of unequal
/// length) is found by all ranks together and refused by all of them with the same message, so
/// no rank is left waiting in a collective call.
#pragma once

#include <floe/mpi/communicator.hpp>
#include <floe/parallel/rcb.hpp>

#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <span>
#include <string>
#include <vector>

namespace floe::mpi {

/// The partition of the points of all ranks into `parts` parts: the boxes (the same on every
/// rank), the part of each of this rank's points, and the weight of each part over all ranks.
template <int D>
[[nodiscard]] parallel::partition<D> rcb_partition(const communicator& comm,
                                                   const std::array<std::span<const double>, std::size_t(D)>& x,
                                                   std::span<const std::uint64_t> w, int parts) {
    const std::size_t n = x[0].size();
    // every rank checks its own points, then all agree before any throws
    const auto refuse_if = [&](bool bad_here, const std::string& what) {
        if (comm.any(bad_here)) throw invalid_argument("recursive bisection: " + what + " (on some rank)");
    };
    bool lengths = w.size() != n;
    for (std::size_t c = 0; c < std::size_t(D); ++c) lengths = lengths || x[c].size() != n;
    refuse_if(lengths, "coordinate and weight arrays of different lengths");
    bool zero = false, finite = true;
    for (std::size_t k = 0; k < n; ++k) zero = zero || w[k] == 0;
    for (std::size_t c = 0; c < std::size_t(D); ++c)
        for (const double v : x[c]) finite = finite && std::isfinite(v);
    refuse_if(zero, "a weight is zero");
    refuse_if(!finite, "a coordinate is not finite");
    if (comm.sum(n) == 0) throw invalid_argument("recursive bisection of no points");
    if (parts < 1) throw invalid_argument("recursive bisection needs at least one part, got " + std::to_string(parts));

    auto lo = std::vector<double>(std::size_t(D), std::numeric_limits<double>::infinity());
    auto hi = std::vector<double>(std::size_t(D), -std::numeric_limits<double>::infinity());
    for (std::size_t c = 0; c < std::size_t(D); ++c)
        for (const double v : x[c]) {
            lo[c] = std::min(lo[c], v);
            hi[c] = std::max(hi[c], v);
        }
    comm.min_max(lo, hi);
    parallel::box<D> domain;
    for (std::size_t c = 0; c < std::size_t(D); ++c) {
        domain.lo[c] = lo[c];
        domain.hi[c] = std::nextafter(hi[c], std::numeric_limits<double>::infinity()); // as bounding_box
    }
    const auto point = [&](std::size_t k) {
        std::array<double, std::size_t(D)> p;
        for (std::size_t c = 0; c < std::size_t(D); ++c) p[c] = x[c][k];
        return p;
    };
    const auto weight_in = [&](const parallel::box<D>& b) {
        std::uint64_t s = 0;
        for (std::size_t k = 0; k < n; ++k)
            if (b.contains(point(k))) s += w[k];
        return comm.sum(s);
    };
    const auto weight_below = [&](const parallel::box<D>& b, int axis, double cut) {
        std::uint64_t s = 0;
        for (std::size_t k = 0; k < n; ++k)
            if (x[std::size_t(axis)][k] < cut && b.contains(point(k))) s += w[k];
        return comm.sum(s);
    };
    parallel::partition<D> out;
    out.boxes = parallel::rcb_boxes<D>(domain, parts, weight_below, weight_in);
    out.part.assign(n, -1);
    std::vector<std::uint64_t> local(out.boxes.size(), 0);
    for (std::size_t k = 0; k < n; ++k)
        for (std::size_t q = 0; q < out.boxes.size(); ++q)
            if (out.boxes[q].contains(point(k))) {
                out.part[k] = int(q);
                local[q] += w[k];
                break;
            }
    out.weight.resize(out.boxes.size());
    for (std::size_t q = 0; q < out.boxes.size(); ++q) out.weight[q] = comm.sum(local[q]);
    return out;
}

} // namespace floe::mpi
