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
        return needs_rebuild(x, n, 0, n);
    }
    /// The same test for the particles [lo, hi) of n only (one thread's share): true for every
    /// share when the list is not current, else when a particle of the share moved more than
    /// skin/2. The list needs a rebuild exactly when some share of [0, n) says so.
    [[nodiscard]] bool needs_rebuild(const std::array<std::span<const S>, D>& x, std::size_t n, std::size_t lo,
                                     std::size_t hi) const noexcept {
        if (!valid_ || n != ref_n_) return true;
        const S limit = S(0.25) * skin_ * skin_;
        // blocks without a branch inside (so the compiler can vectorise), an exit after each
        constexpr std::size_t block = 256;
        // one pointer per axis, written out: with arrays of pointers GCC does not vectorise
        const S* const x0 = x[0].data();
        const S* const x1 = x[1].data();
        const S* const x2 = x[D - 1].data();
        const S* const r0 = ref_[0].data();
        const S* const r1 = ref_[1].data();
        const S* const r2 = ref_[D - 1].data();
        hi = std::min(hi, n);
        for (std::size_t i0 = lo; i0 < hi; i0 += block) {
            const std::size_t i1 = std::min(hi, i0 + block);
            S moved = S(0); // a count in S: a mixed-type reduction does not vectorise on SSE2
            for (std::size_t i = i0; i < i1; ++i) {
                const S d0 = x0[i] - r0[i];
                const S d1 = x1[i] - r1[i];
                S d2 = d0 * d0 + d1 * d1;
                if constexpr (D == 3) {
                    const S dz = x2[i] - r2[i];
                    d2 += dz * dz;
                }
                moved += d2 <= limit ? S(0) : S(1); // NaN counts as moved
            }
            if (moved > S(0)) return true;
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
    ///
    /// Each pair of neighbouring cells is visited once (a half stencil: the cell itself and the
    /// 4 (2D) or 13 (3D) neighbours that come after it, see `find_pairs`), over copies of the
    /// coordinates and radii in cell order, so the candidates are read from contiguous memory;
    /// the pairs are then sorted into rows by counting.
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

        find_pairs(x, radius, mobility);

        // rows by counting: offsets_[i + 1] counts the pairs whose smaller index is i
        offsets_.assign(n + 1, 0);
        for (const std::uint32_t a : pair_lo_) ++offsets_[std::size_t(a) + 1];
        for (std::size_t i = 0; i < n; ++i) offsets_[i + 1] += offsets_[i];
        detail::reserve_headroom(partners_, pair_lo_.size());
        partners_.resize(pair_lo_.size());
        fill_.assign(offsets_.begin(), offsets_.end() - 1);
        for (std::size_t p = 0; p < pair_lo_.size(); ++p) partners_[fill_[pair_lo_[p]]++] = pair_hi_[p];
        for (std::size_t i = 0; i < n; ++i) {
            // rows are short: insertion sort
            std::uint32_t* const row = partners_.data() + offsets_[i];
            const std::uint32_t len = offsets_[i + 1] - offsets_[i];
            for (std::uint32_t u = 1; u < len; ++u) {
                const std::uint32_t key = row[u];
                std::uint32_t w = u;
                for (; w > 0 && row[w - 1] > key; --w) row[w] = row[w - 1];
                row[w] = key;
            }
        }

        detail::reserve_headroom(previous_, partners_.size());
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

    /// The list and what its next update compares with, for checkpoints (io/checkpoint.hpp):
    /// a resumed run rebuilds it at the same steps as the run that wrote it. The cell grid is
    /// scratch of a build and is not kept.
    template <class Archive>
    void serialize(Archive& ar) {
        ar(skin_)(valid_)(built_)(ref_n_)(builds_)(ref_)(offsets_)(partners_)(old_offsets_)(old_partners_)(previous_);
        if constexpr (Archive::loading) {
            bool ok = !built_ || offsets_.size() == ref_n_ + 1;
            for (const auto& r : ref_) ok = ok && (!built_ || r.size() == ref_n_);
            ok = ok && (offsets_.empty() || (offsets_.front() == 0 && offsets_.back() == partners_.size()));
            for (std::size_t i = 0; ok && i + 1 < offsets_.size(); ++i) ok = offsets_[i] <= offsets_[i + 1];
            for (const std::uint32_t j : partners_) ok = ok && j < ref_n_;
            if (!ok) ar.fail("corrupt: the neighbour list is inconsistent");
        }
    }

private:
    /// Every pair closer than the cut-off into pair_lo_ / pair_hi_ (smaller index first), in
    /// no particular order.
    ///
    /// The half stencil of cell (c_0, c_1[, c_2]) as runs of consecutive cells (cells are stored
    /// with c_0 fastest): the cell itself (partners after the particle), the next cell along c_0,
    /// and the rows of three, c_0 - 1 .. c_0 + 1, at (c_1 + 1[, c_2]) and in 3D at
    /// (c_1 - 1 .. c_1 + 1, c_2 + 1), clipped at the grid's edges. Their particles are contiguous
    /// in cell order, so each particle's candidates are a few contiguous runs; a pair is written
    /// whether it is accepted or not and only the count advances, so there is no branch on the
    /// distance test.
    void find_pairs(const std::array<std::span<const S>, D>& x, std::span<const S> radius,
                    std::span<const S> mobility) {
        const std::size_t n = radius.size();
        const std::uint32_t* const start = cells_.cell_start().data();
        const std::uint32_t* const ids = cells_.cell_particles().data();
        const auto& dims = cells_.dims();
        for (int k = 0; k < D; ++k) {
            xs_[k].resize(n);
            for (std::size_t s = 0; s < n; ++s) xs_[k][s] = x[k][ids[s]];
        }
        rs_.resize(n);
        pinned_.resize(n);
        for (std::size_t s = 0; s < n; ++s) {
            rs_[s] = radius[ids[s]];
            pinned_[s] = !mobility.empty() && mobility[ids[s]] == S(0);
        }
        const S* xs[D];
        for (int k = 0; k < D; ++k) xs[k] = xs_[k].data();
        const S* const rs = rs_.data();
        const std::uint8_t* const pinned = pinned_.data();
        const S skin = skin_;
        std::size_t np = 0; // pairs written so far

        std::array<std::int64_t, D> cc{}; // coordinates of cell c
        const std::size_t n_cells = cells_.cell_count();
        const std::size_t row = std::size_t(dims[0]), layer = D == 3 ? row * std::size_t(dims[1]) : 0;
        for (std::size_t c = 0; c < n_cells; ++c) {
            const std::uint32_t c_begin = start[c], c_end = start[c + 1];
            if (c_begin != c_end) {
                // runs of candidate cells after this one: [first cell, last cell]
                std::array<std::uint32_t, 2 * 5> run{};
                std::size_t n_run = 0;
                const auto add_run = [&](std::size_t first_cell, std::size_t last_cell) {
                    run[n_run++] = start[first_cell];
                    run[n_run++] = start[last_cell + 1];
                };
                if (cc[0] + 1 < dims[0]) add_run(c + 1, c + 1);
                const std::size_t x_lo = cc[0] > 0 ? 1 : 0, x_hi = cc[0] + 1 < dims[0] ? 1 : 0;
                const auto add_row = [&](std::size_t centre) { add_run(centre - x_lo, centre + x_hi); };
                if (cc[1] + 1 < dims[1]) add_row(c + row);
                if constexpr (D == 3) {
                    if (cc[2] + 1 < dims[2]) {
                        if (cc[1] > 0) add_row(c + layer - row);
                        add_row(c + layer);
                        if (cc[1] + 1 < dims[1]) add_row(c + layer + row);
                    }
                }
                // room for every candidate of this cell
                std::size_t candidates = 0;
                for (std::size_t r = 0; r < n_run; r += 2) candidates += run[r + 1] - run[r];
                const std::size_t m = c_end - c_begin;
                const std::size_t need = np + m * candidates + m * (m - 1) / 2;
                if (pair_lo_.size() < need) {
                    pair_lo_.resize(std::max(need, 2 * pair_lo_.size()));
                    pair_hi_.resize(pair_lo_.size());
                }
                std::uint32_t* const lo = pair_lo_.data();
                std::uint32_t* const hi = pair_hi_.data();
                for (std::uint32_t s = c_begin; s < c_end; ++s) {
                    S xi[D];
                    for (int k = 0; k < D; ++k) xi[k] = xs[k][s];
                    const S ri = rs[s];
                    const bool pin = pinned[s] != 0;
                    const std::uint32_t a = ids[s];
                    const auto scan = [&](std::uint32_t t_begin, std::uint32_t t_end) {
                        for (std::uint32_t t = t_begin; t < t_end; ++t) {
                            S d2 = S(0);
                            for (int k = 0; k < D; ++k) {
                                const S d = xs[k][t] - xi[k];
                                d2 += d * d;
                            }
                            const S cut = ri + rs[t] + skin; // as r_i + r_j + skin for i < j
                            const std::uint32_t b = ids[t];
                            lo[np] = std::min(a, b);
                            hi[np] = std::max(a, b);
                            np += (d2 < cut * cut) & !(pin & (pinned[t] != 0)) ? 1 : 0;
                        }
                    };
                    scan(s + 1, c_end);
                    for (std::size_t r = 0; r < n_run; r += 2) scan(run[r], run[r + 1]);
                }
            }
            for (int k = 0; k < D && ++cc[k] == dims[k]; ++k) cc[k] = 0;
        }
        pair_lo_.resize(np);
        pair_hi_.resize(np);
    }

    S skin_ = S(0);
    bool valid_ = false;
    bool built_ = false;
    std::size_t ref_n_ = 0;
    std::size_t builds_ = 0;
    cell_list<S, D> cells_;
    std::array<std::vector<S>, D> ref_;
    std::vector<std::uint32_t> offsets_, partners_, old_offsets_, old_partners_, previous_;
    // scratch of a build: coordinates, radii and pinned flags in cell order, the pairs found
    std::array<std::vector<S>, D> xs_;
    std::vector<S> rs_;
    std::vector<std::uint8_t> pinned_;
    std::vector<std::uint32_t> pair_lo_, pair_hi_, fill_;
};

} // namespace floe::neighbor
