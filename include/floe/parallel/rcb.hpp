// SPDX-License-Identifier: MIT
/// @file
/// Recursive coordinate bisection (RCB; Berger and Bokhari 1987, as in Zoltan's RCB and
/// LAMMPS's `balance rcb`): the domain is cut by a plane normal to its longest side into two
/// boxes holding parts P_l = floor(P / 2) and P_r = P - P_l, the cut placed so the left box
/// holds P_l / P of the weight; each box is cut again until there is one box per part.
///
/// The result depends on the points' coordinates and integer weights only, not on their order
/// or on which process holds them: a cut is the smallest coordinate c (a double of the box's
/// range) with
///
///   W(x_axis < c) >= ceil(W_box P_l / P),
///
/// found by bisection over the ordered bit patterns of doubles (at most 64 evaluations of the
/// weight below a trial cut, exact in integers). The weight below a cut is the only thing the
/// search asks for (`weight_below`), so a distributed caller answers it with one integer sum
/// over all ranks and every rank finds the same cuts. A point at a cut belongs to the right box;
/// boxes are half-open, [lo, hi) on each axis.
///
/// Points at one coordinate cannot be split (a lattice row): the cut falls beside the row, and
/// the imbalance is at most the row's weight.
#pragma once

#include <floe/core/error.hpp>

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <span>
#include <string>
#include <vector>

namespace floe::parallel {

/// A half-open box [lo, hi) in D dimensions.
template <int D>
struct box {
    std::array<double, std::size_t(D)> lo{}, hi{};

    [[nodiscard]] bool contains(const std::array<double, std::size_t(D)>& x) const noexcept {
        for (std::size_t c = 0; c < std::size_t(D); ++c)
            if (!(x[c] >= lo[c] && x[c] < hi[c])) return false;
        return true;
    }
    /// Distance from x to the box, m (0 inside).
    [[nodiscard]] double distance(const std::array<double, std::size_t(D)>& x) const noexcept {
        double d2 = 0.0;
        for (std::size_t c = 0; c < std::size_t(D); ++c) {
            const double out = std::max({lo[c] - x[c], 0.0, x[c] - hi[c]});
            d2 += out * out;
        }
        return std::sqrt(d2);
    }
    /// The axis of the longest side (the lowest axis of equal ones).
    [[nodiscard]] int longest_axis() const noexcept {
        int a = 0;
        for (int c = 1; c < D; ++c)
            if (hi[std::size_t(c)] - lo[std::size_t(c)] > hi[std::size_t(a)] - lo[std::size_t(a)]) a = c;
        return a;
    }
    friend bool operator==(const box&, const box&) = default;
};

namespace rcb_detail {

/// Doubles in order as unsigned integers: a < b iff key(a) < key(b) (for non-NaN values, -0 and
/// +0 as one).
[[nodiscard]] inline std::uint64_t order_key(double x) noexcept {
    if (x == 0.0) x = 0.0;
    const auto u = std::bit_cast<std::uint64_t>(x);
    return (u >> 63) != 0 ? ~u : u | (1ull << 63);
}
[[nodiscard]] inline double from_order_key(std::uint64_t k) noexcept {
    const std::uint64_t u = (k >> 63) != 0 ? k & ~(1ull << 63) : ~k;
    return std::bit_cast<double>(u);
}

} // namespace rcb_detail

/// The smallest c in [lo, hi] with weight_below(c) >= target (hi where none below it is), for
/// a weight_below that does not decrease with c.
template <class WeightBelow>
[[nodiscard]] double rcb_cut(double lo, double hi, std::uint64_t target, WeightBelow&& weight_below) {
    std::uint64_t a = rcb_detail::order_key(lo), b = rcb_detail::order_key(hi);
    while (a < b) { // invariant: the answer lies in [a, b]
        const std::uint64_t m = a + (b - a) / 2;
        if (weight_below(rcb_detail::from_order_key(m)) >= target) b = m;
        else a = m + 1;
    }
    return rcb_detail::from_order_key(a);
}

/// The boxes of `parts` parts of `domain` (see the file comment), in part order: the left box
/// of each cut before the right one. `weight_below(box, axis, c)` is the weight of the points
/// in `box` with coordinate `axis` below c; `weight_in(box)` the weight in the box.
template <int D, class WeightBelow, class WeightIn>
[[nodiscard]] std::vector<box<D>> rcb_boxes(const box<D>& domain, int parts, WeightBelow&& weight_below,
                                            WeightIn&& weight_in) {
    if (parts < 1) throw invalid_argument("recursive bisection needs at least one part, got " + std::to_string(parts));
    std::vector<box<D>> out;
    out.reserve(std::size_t(parts));
    const auto split = [&](auto& self, const box<D>& b, int p) -> void {
        if (p == 1) {
            out.push_back(b);
            return;
        }
        const int left = p / 2;
        const int axis = b.longest_axis();
        const std::uint64_t w = weight_in(b);
        // ceil(w left / p) without overflow for any weight below 2^63
        const std::uint64_t target = w / std::uint64_t(p) * std::uint64_t(left) +
                                     (w % std::uint64_t(p) * std::uint64_t(left) + std::uint64_t(p) - 1) / std::uint64_t(p);
        const double c = rcb_cut(b.lo[std::size_t(axis)], b.hi[std::size_t(axis)], target,
                                 [&](double cut) { return weight_below(b, axis, cut); });
        box<D> l = b, r = b;
        l.hi[std::size_t(axis)] = c;
        r.lo[std::size_t(axis)] = c;
        self(self, l, left);
        self(self, r, p - left);
    };
    split(split, domain, parts);
    return out;
}

/// A partition of points: the boxes of the parts, and each point's part.
template <int D>
struct partition {
    std::vector<box<D>> boxes;
    std::vector<int> part; ///< of point k
    std::vector<std::uint64_t> weight; ///< of part q
};

/// The bounding box of the points x[c][k], its upper sides moved up by one representable step so
/// that every point lies inside [lo, hi). Throws `floe::invalid_argument` for no points or a
/// coordinate that is not finite.
template <int D>
[[nodiscard]] box<D> bounding_box(const std::array<std::span<const double>, std::size_t(D)>& x) {
    const std::size_t n = x[0].size();
    if (n == 0) throw invalid_argument("recursive bisection of no points");
    box<D> b;
    for (std::size_t c = 0; c < std::size_t(D); ++c) {
        if (x[c].size() != n) throw invalid_argument("recursive bisection: coordinate arrays of different lengths");
        b.lo[c] = std::numeric_limits<double>::infinity();
        b.hi[c] = -std::numeric_limits<double>::infinity();
        for (const double v : x[c]) {
            if (!std::isfinite(v)) throw invalid_argument("recursive bisection: a coordinate is not finite");
            b.lo[c] = std::min(b.lo[c], v);
            b.hi[c] = std::max(b.hi[c], v);
        }
        b.hi[c] = std::nextafter(b.hi[c], std::numeric_limits<double>::infinity());
    }
    return b;
}

/// Recursive bisection of the points x[c][k] with weights w[k] (each >= 1) into `parts` parts
/// over their bounding box: the serial form, which answers the weight below a cut by a pass over
/// the points (a distributed caller passes its own `weight_below` to `rcb_boxes`).
template <int D>
[[nodiscard]] partition<D> rcb_partition(const std::array<std::span<const double>, std::size_t(D)>& x,
                                         std::span<const std::uint64_t> w, int parts) {
    const std::size_t n = x[0].size();
    if (w.size() != n) throw invalid_argument("recursive bisection: one weight per point is needed");
    for (const std::uint64_t v : w)
        if (v == 0) throw invalid_argument("recursive bisection: a weight is zero");
    const box<D> domain = bounding_box<D>(x);
    const auto point = [&](std::size_t k) {
        std::array<double, std::size_t(D)> p;
        for (std::size_t c = 0; c < std::size_t(D); ++c) p[c] = x[c][k];
        return p;
    };
    const auto weight_in = [&](const box<D>& b) {
        std::uint64_t s = 0;
        for (std::size_t k = 0; k < n; ++k)
            if (b.contains(point(k))) s += w[k];
        return s;
    };
    const auto weight_below = [&](const box<D>& b, int axis, double cut) {
        std::uint64_t s = 0;
        for (std::size_t k = 0; k < n; ++k)
            if (x[std::size_t(axis)][k] < cut && b.contains(point(k))) s += w[k];
        return s;
    };
    partition<D> out;
    out.boxes = rcb_boxes<D>(domain, parts, weight_below, weight_in);
    out.part.assign(n, -1);
    out.weight.assign(out.boxes.size(), 0);
    for (std::size_t k = 0; k < n; ++k)
        for (std::size_t q = 0; q < out.boxes.size(); ++q)
            if (out.boxes[q].contains(point(k))) {
                out.part[k] = int(q);
                out.weight[q] += w[k];
                break;
            }
    return out;
}

} // namespace floe::parallel
