// SPDX-License-Identifier: MIT
/// @file
/// Structure-of-arrays bond store: the pair, NC constants the bond law derived for it once and
/// NH numbers of history the law accumulates, one array per field (the law names the fields;
/// bond/parallel_bond.hpp lists its own and their sizes).
///
/// Broken bonds stay in the arrays with `alive = 0` (so indices are stable during a run); they
/// carry no force and their history is cleared. Spans go stale when a bond is added.
#pragma once

#include <algorithm>
#include <array>
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

namespace floe {

template <class S, int NC, int NH>
class bond_store {
public:
    static constexpr int constant_count = NC;
    static constexpr int history_count = NH;
    static constexpr std::uint32_t npos = 0xffffffffu;

    /// Appends a bond between particle indices i < j with its constants and initial history.
    void add(std::uint32_t i, std::uint32_t j, const std::array<S, std::size_t(NC)>& constants,
             const std::array<S, std::size_t(NH)>& history) {
        i_.push_back(i);
        j_.push_back(j);
        for (std::size_t k = 0; k < std::size_t(NC); ++k) c_[k].push_back(constants[k]);
        for (std::size_t k = 0; k < std::size_t(NH); ++k) h_[k].push_back(history[k]);
        alive_.push_back(1);
        slot_.push_back(npos);
        ++intact_;
    }

    [[nodiscard]] std::size_t size() const noexcept { return i_.size(); }
    [[nodiscard]] std::size_t intact() const noexcept { return intact_; }

    [[nodiscard]] std::span<const std::uint32_t> first() const noexcept { return i_; }
    [[nodiscard]] std::span<const std::uint32_t> second() const noexcept { return j_; }
    [[nodiscard]] std::span<const std::uint8_t> alive() const noexcept { return alive_; }
    /// Constant field k of every bond (the law's numbering).
    [[nodiscard]] std::span<const S> constant(int k) const noexcept { return c_[std::size_t(k)]; }
    /// History field k of every bond (the law's numbering).
    [[nodiscard]] std::span<S> history(int k) noexcept { return h_[std::size_t(k)]; }
    [[nodiscard]] std::span<const S> history(int k) const noexcept { return h_[std::size_t(k)]; }
    /// Bond b's constants and history, gathered.
    [[nodiscard]] std::array<S, std::size_t(NC)> constants_of(std::size_t b) const noexcept {
        std::array<S, std::size_t(NC)> out{};
        for (std::size_t k = 0; k < std::size_t(NC); ++k) out[k] = c_[k][b];
        return out;
    }
    [[nodiscard]] std::array<S, std::size_t(NH)> history_of(std::size_t b) const noexcept {
        std::array<S, std::size_t(NH)> out{};
        for (std::size_t k = 0; k < std::size_t(NH); ++k) out[k] = h_[k][b];
        return out;
    }
    /// Neighbour-list slot of the bonded pair (to switch its contact off), or npos.
    [[nodiscard]] std::span<std::uint32_t> slot() noexcept { return slot_; }
    [[nodiscard]] std::span<const std::uint32_t> slot() const noexcept { return slot_; }

    /// Marks bond b broken and clears its history.
    void break_bond(std::size_t b) noexcept {
        if (!alive_[b]) return;
        alive_[b] = 0;
        --intact_;
        for (auto& v : h_) v[b] = S(0);
    }

    /// After the particles were reordered (`new_index[old]`): renames the bonds' particles,
    /// keeps first < second (swapping a bond's ends multiplies history field k by parity[k],
    /// +1 or -1, as the law says), and sorts the bonds by (first, second) for locality. Bond
    /// indices change.
    void renumber(std::span<const std::uint32_t> new_index, const std::array<signed char, std::size_t(NH)>& parity) {
        const std::size_t n = size();
        for (std::size_t b = 0; b < n; ++b) rename(b, new_index[i_[b]], new_index[j_[b]], parity);
        std::vector<std::uint32_t> order(n);
        for (std::size_t b = 0; b < n; ++b) order[b] = static_cast<std::uint32_t>(b);
        std::stable_sort(order.begin(), order.end(), [&](std::uint32_t x, std::uint32_t y) {
            return i_[x] != i_[y] ? i_[x] < i_[y] : j_[x] < j_[y];
        });
        reorder(order);
    }

    /// After the particles were cut down to a part (`new_index[old]`, npos for a particle
    /// dropped; particle_store::select): keeps the bonds whose two particles stay, in their
    /// order, their particles renamed (keeping first < second: a bond whose ends swap gets
    /// history field k times parity[k], as in `renumber`). Returns the kept bonds' old indices.
    std::vector<std::uint32_t> select(std::span<const std::uint32_t> new_index,
                                      const std::array<signed char, std::size_t(NH)>& parity) {
        std::vector<std::uint32_t> kept;
        for (std::size_t b = 0; b < size(); ++b)
            if (new_index[i_[b]] != npos && new_index[j_[b]] != npos) kept.push_back(static_cast<std::uint32_t>(b));
        reorder(kept);
        intact_ = 0;
        for (std::size_t m = 0; m < kept.size(); ++m) {
            rename(m, new_index[i_[m]], new_index[j_[m]], parity);
            slot_[m] = npos;
            intact_ += alive_[m] != 0;
        }
        return kept;
    }

    /// Every field in a fixed order, for checkpoints (io/checkpoint.hpp); loading fails
    /// (`ar.fail`) when the fields disagree in length (the simulation checks the indices).
    template <class Archive>
    void serialize(Archive& ar) {
        ar(i_)(j_)(c_)(h_);
        ar(alive_)(slot_)(intact_);
        if constexpr (Archive::loading) {
            const std::size_t n = i_.size();
            bool same = j_.size() == n && alive_.size() == n && slot_.size() == n;
            for (const auto& v : c_) same = same && v.size() == n;
            for (const auto& v : h_) same = same && v.size() == n;
            std::size_t alive = 0;
            for (std::size_t b = 0; same && b < n; ++b) {
                same = i_[b] < j_[b];
                alive += alive_[b] != 0;
            }
            if (!same || alive != intact_) ar.fail("corrupt: the bond fields disagree");
        }
    }

private:
    /// Bond b's particles become a and c, first < second: a bond whose ends swap gets history
    /// field k times parity[k].
    void rename(std::size_t b, std::uint32_t a, std::uint32_t c, const std::array<signed char, std::size_t(NH)>& parity) {
        if (a > c) {
            std::swap(a, c);
            for (std::size_t k = 0; k < std::size_t(NH); ++k)
                if (parity[k] < 0) h_[k][b] = -h_[k][b];
        }
        i_[b] = a;
        j_[b] = c;
    }
    /// The bonds order[0], order[1], ... (old indices) become bonds 0, 1, ...; the others go.
    void reorder(const std::vector<std::uint32_t>& order) {
        const auto apply = [&](auto& v) {
            auto old = v;
            v.resize(order.size());
            for (std::size_t m = 0; m < order.size(); ++m) v[m] = old[order[m]];
        };
        apply(i_);
        apply(j_);
        for (auto& v : c_) apply(v);
        for (auto& v : h_) apply(v);
        apply(alive_);
        apply(slot_);
    }

    std::vector<std::uint32_t> i_, j_;
    std::array<std::vector<S>, std::size_t(NC)> c_;
    std::array<std::vector<S>, std::size_t(NH)> h_;
    std::vector<std::uint8_t> alive_;
    std::vector<std::uint32_t> slot_;
    std::size_t intact_ = 0;
};

} // namespace floe
