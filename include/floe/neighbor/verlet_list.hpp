// SPDX-License-Identifier: MIT
/// @file
/// Half Verlet list with a skin, built from a cell list.
///
/// A pair (i, j), i < j, is listed when |x_j - x_i| < r_i + r_j + skin. The list stays valid
/// until some particle has moved more than skin/2 since the build: two particles that each moved
/// at most skin/2 cannot have closed a gap larger than the skin, so no contact is missed.
///
/// Layout is CSR: `offsets()` (n + 1 entries) into `partners()`, partners of i sorted by index,
/// so results do not depend on the order in which cells are visited. After each build
/// `previous_slot()[k]` names the slot the pair in slot k held in the list before (or `npos`),
/// so per-pair history (tangential springs) carries over a rebuild.
#pragma once

#include <floe/core/error.hpp>
#include <floe/neighbor/cell_list.hpp>

#include <algorithm>
#include <array>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <span>
#include <vector>

namespace floe::neighbor {

template <class S, int D>
class verlet_list {
public:
    static constexpr std::uint32_t npos = std::numeric_limits<std::uint32_t>::max();

    verlet_list() = default;
    explicit verlet_list(S skin) { set_skin(skin); }

    /// Skin distance, m (>= 0).
    void set_skin(S skin) {
        detail::require_non_negative("skin", skin);
        skin_ = skin;
        valid_ = false;
    }
    [[nodiscard]] S skin() const noexcept { return skin_; }
    /// Forces a rebuild at the next `update` (after particles were added or moved by hand).
    void invalidate() noexcept { valid_ = false; }

    /// True when the list must be rebuilt: never built, particles added, or some particle moved
    /// more than skin/2 since the last build.
    [[nodiscard]] bool needs_rebuild(const std::array<std::span<const S>, D>& x, std::size_t n) const noexcept {
        if (!valid_ || n != ref_n_) return true;
        const S limit = S(0.25) * skin_ * skin_;
        for (std::size_t i = 0; i < n; ++i) {
            S d2 = S(0);
            for (int k = 0; k < D; ++k) {
                const S d = x[k][i] - ref_[k][i];
                d2 += d * d;
            }
            if (!(d2 <= limit)) return true; // also catches NaN
        }
        return false;
    }

    /// Rebuilds if needed; returns true when it did.
    bool update(const std::array<std::span<const S>, D>& x, std::span<const S> radius,
                std::span<const S> mobility = {}) {
        if (!needs_rebuild(x, radius.size())) return false;
        build(x, radius, mobility);
        return true;
    }

    /// Unconditional rebuild. With `mobility` (e.g. the inverse masses) given, pairs where both
    /// entries are zero (two fixed or driven particles, which no force can move) are left out.
    void build(const std::array<std::span<const S>, D>& x, std::span<const S> radius,
               std::span<const S> mobility = {}) {
        const std::size_t n = radius.size();
        S rmax = S(0);
        for (S r : radius) rmax = std::max(rmax, r);
        cells_.build(x, n, std::max(S(2) * rmax + skin_, std::numeric_limits<S>::min()));

        old_offsets_.swap(offsets_);
        old_partners_.swap(partners_);
        // an invalidated list still holds its pairs: particles are only ever appended, so old
        // indices still name the same particles and the history maps across
        const std::size_t old_n = built_ ? std::min(ref_n_, n) : 0;

        offsets_.assign(n + 1, 0);
        partners_.clear();
        for (std::size_t i = 0; i < n; ++i) {
            const std::size_t first = partners_.size();
            const S ri = radius[i];
            cells_.for_each_near(i, [&](std::uint32_t j) {
                if (j <= i) return;
                if (!mobility.empty() && mobility[i] == S(0) && mobility[j] == S(0)) return;
                S d2 = S(0);
                for (int k = 0; k < D; ++k) {
                    const S d = x[k][j] - x[k][i];
                    d2 += d * d;
                }
                const S cut = ri + radius[j] + skin_;
                if (d2 < cut * cut) partners_.push_back(j);
            });
            std::sort(partners_.begin() + std::ptrdiff_t(first), partners_.end());
            offsets_[i + 1] = static_cast<std::uint32_t>(partners_.size());
        }

        previous_.assign(partners_.size(), npos);
        for (std::size_t i = 0; i < old_n; ++i) {
            // both partner runs are sorted: merge
            std::uint32_t a = offsets_[i], ae = offsets_[i + 1];
            std::uint32_t b = old_offsets_[i], be = old_offsets_[i + 1];
            while (a < ae && b < be) {
                if (partners_[a] < old_partners_[b]) ++a;
                else if (old_partners_[b] < partners_[a]) ++b;
                else previous_[a++] = b++;
            }
        }

        for (int k = 0; k < D; ++k) ref_[k].assign(x[k].begin(), x[k].end());
        ref_n_ = n;
        valid_ = true;
        built_ = true;
        ++builds_;
    }

    [[nodiscard]] std::span<const std::uint32_t> offsets() const noexcept { return offsets_; }
    [[nodiscard]] std::span<const std::uint32_t> partners() const noexcept { return partners_; }
    [[nodiscard]] std::span<const std::uint32_t> previous_slot() const noexcept { return previous_; }
    [[nodiscard]] std::size_t pair_count() const noexcept { return partners_.size(); }
    /// Number of builds so far.
    [[nodiscard]] std::size_t builds() const noexcept { return builds_; }
    [[nodiscard]] const cell_list<S, D>& cells() const noexcept { return cells_; }

private:
    S skin_ = S(0);
    bool valid_ = false;
    bool built_ = false;
    std::size_t ref_n_ = 0;
    std::size_t builds_ = 0;
    cell_list<S, D> cells_;
    std::array<std::vector<S>, D> ref_;
    std::vector<std::uint32_t> offsets_, partners_, old_offsets_, old_partners_, previous_;
};

} // namespace floe::neighbor
