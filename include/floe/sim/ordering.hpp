// SPDX-License-Identifier: MIT
/// @file
/// The memory order of the particles: a Morton (Z-order) curve, and the contact history
/// carried across a reorder.
///
/// The cells of one largest diameter are numbered along the Morton curve, whose key
/// interleaves the bits of the cell's coordinates (bit b of axis c becomes bit b D + c), so
/// cells near in space get near keys; particles sorted by the key of their cell (stably, so a
/// cell keeps its particles' order) then have their neighbours in a few cache lines instead
/// of all over the store. 31 bits per axis in 2D and 21 in 3D fill 62 and 63 bits of the key.
///
/// A reorder renumbers the particles, and the neighbour list is built again in the new
/// numbering; the contact law's history of each touching pair (its tangential spring) must
/// follow its pair. `spring_carry` keys it by the pair's stable ids (a < b) before the reorder
/// and finds it again after. A spring is the second particle's displacement relative to the
/// first, so it changes sign where the reorder swaps which of the two comes first.
#pragma once

#include <floe/store/particle_store.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

namespace floe::sim {

/// Bits per axis of a Morton key in D dimensions.
template <int D>
inline constexpr int morton_bits = D == 2 ? 31 : 21;

/// The Morton key of the cell with coordinates `cell` (each below `2^morton_bits<D>`).
template <int D>
[[nodiscard]] constexpr std::uint64_t morton_key(const std::array<std::uint64_t, std::size_t(D)>& cell) noexcept {
    std::uint64_t k = 0;
    for (int c = 0; c < D; ++c)
        for (int bit = 0; bit < morton_bits<D>; ++bit) k |= ((cell[std::size_t(c)] >> bit) & 1ull) << (bit * D + c);
    return k;
}

/// The particles of `p` in Morton order over cells of one largest diameter, from the lowest
/// corner of the scene: order[m] is the index of the particle that goes to place m.
template <class Dim>
[[nodiscard]] std::vector<std::uint32_t> morton_order(const particle_store<Dim>& p) {
    constexpr int D = Dim::dim;
    constexpr int bits = morton_bits<D>;
    const std::size_t n = p.size();
    typename Dim::vector lo;
    for (int c = 0; c < D; ++c) {
        const auto x = p.x(c);
        lo[c] = *std::min_element(x.begin(), x.end());
    }
    const double cell = 2.0 * double(p.max_radius());
    std::vector<std::uint64_t> key(n);
    for (std::size_t i = 0; i < n; ++i) {
        std::array<std::uint64_t, std::size_t(D)> u;
        for (int c = 0; c < D; ++c) {
            const double q = std::floor((double(p.x(c)[i]) - double(lo[c])) / cell);
            u[std::size_t(c)] = static_cast<std::uint64_t>(std::clamp(q, 0.0, double((1ull << bits) - 1)));
        }
        key[i] = morton_key<D>(u);
    }
    std::vector<std::uint32_t> order(n);
    for (std::size_t i = 0; i < n; ++i) order[i] = static_cast<std::uint32_t>(i);
    std::stable_sort(order.begin(), order.end(), [&](std::uint32_t a, std::uint32_t b) { return key[a] < key[b]; });
    return order;
}

/// new_index[order[m]] = m: where each particle went.
[[nodiscard]] inline std::vector<std::uint32_t> inverse_order(std::span<const std::uint32_t> order) {
    std::vector<std::uint32_t> new_index(order.size());
    for (std::size_t m = 0; m < order.size(); ++m) new_index[order[m]] = static_cast<std::uint32_t>(m);
    return new_index;
}

/// The contact histories of a neighbour list, H numbers of scalar S per pair, held by the
/// pairs' stable ids across a reorder (see the file comment). Each number changes sign with the
/// pair's orientation, except the last `Even` (a scalar such as an energy, which does not).
template <class S, int H, int Even = 0>
class spring_carry {
    static_assert(Even >= 0 && Even <= H);

public:
    /// Numbers a pair.
    static constexpr int width = H;
    /// Takes the nonzero histories `xi[c][k]` of the half list `list` (CSR `offsets()`,
    /// `partners()`) over the first n particles, whose stable ids are `ids`.
    template <class List, class History>
    void take(std::span<const particle_id> ids, const List& list, const History& xi, std::size_t n) {
        const auto offsets = list.offsets();
        const auto partners = list.partners();
        springs_.clear();
        for (std::size_t i = 0; i + 1 < offsets.size() && i < n; ++i)
            for (std::uint32_t k = offsets[i]; k < offsets[i + 1]; ++k) {
                const particle_id a = ids[i], b = ids[partners[k]];
                const S sign = a < b ? S(1) : S(-1);
                std::array<S, std::size_t(H)> v;
                bool any = false;
                for (int c = 0; c < H; ++c)
                    any |= (v[std::size_t(c)] = (c < H - Even ? sign : S(1)) * xi[std::size_t(c)][k]) != S(0);
                if (any) springs_.push_back({std::min(a, b), std::max(a, b), v});
            }
        std::sort(springs_.begin(), springs_.end(), before);
    }
    /// Writes the histories taken into `xi` for `list` in the new order (zero for a pair that
    /// had none).
    template <class List, class History>
    void give(std::span<const particle_id> ids, const List& list, History& xi, std::size_t n) const {
        const auto offsets = list.offsets();
        const auto partners = list.partners();
        for (std::size_t i = 0; i + 1 < offsets.size() && i < n; ++i)
            for (std::uint32_t k = offsets[i]; k < offsets[i + 1]; ++k) {
                const particle_id a = ids[i], b = ids[partners[k]];
                const S sign = a < b ? S(1) : S(-1);
                const spring key{std::min(a, b), std::max(a, b), {}};
                const auto it = std::lower_bound(springs_.begin(), springs_.end(), key, before);
                const bool found = it != springs_.end() && it->a == key.a && it->b == key.b;
                for (int c = 0; c < H; ++c)
                    xi[std::size_t(c)][k] = found ? (c < H - Even ? sign : S(1)) * it->xi[std::size_t(c)] : S(0);
            }
    }
    /// Pairs with a history taken.
    [[nodiscard]] std::size_t size() const noexcept { return springs_.size(); }
    /// Calls `fn(a, b, xi)` for each pair taken, a < b (stable ids), its history as seen from a,
    /// in increasing (a, b).
    template <class Fn>
    void for_each(Fn&& fn) const {
        for (const spring& s : springs_) fn(s.a, s.b, s.xi);
    }
    /// Adds the history xi (as seen from a) of the pair of stable ids a < b, as `for_each`
    /// hands it out: how a rank gathers the springs of the pairs that move to it
    /// (mpi/decomposition.hpp). Call `sort` after the last before `give`.
    void add(particle_id a, particle_id b, const std::array<S, std::size_t(H)>& xi) { springs_.push_back({a, b, xi}); }
    void sort() { std::sort(springs_.begin(), springs_.end(), before); }

private:
    struct spring {
        particle_id a, b; // stable ids, a < b
        std::array<S, std::size_t(H)> xi;
    };
    static bool before(const spring& x, const spring& y) noexcept { return x.a != y.a ? x.a < y.a : x.b < y.b; }
    std::vector<spring> springs_;
};

} // namespace floe::sim
