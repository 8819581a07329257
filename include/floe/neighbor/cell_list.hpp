// SPDX-License-Identifier: MIT
/// @file
/// Uniform cell list over the bounding box of the current positions.
///
/// Particles are binned by a counting sort into cells of edge >= the largest interaction range,
/// so every pair closer than that range lies in the same or adjacent cells. The grid spans the
/// bounding box of the positions at build time, so particles that left the initial box are
/// still found. When the box is huge compared with the cell (one particle far away), the cell
/// edge grows so that the grid holds at most `max_cells_per_particle` cells per particle: the
/// search stays correct and the memory bounded, only slower.
///
/// The result is CSR: `cell_start()` (cells + 1 offsets) into `cell_particles()`.
#pragma once

#include <floe/core/error.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

namespace floe::detail {

/// Grows v's capacity to n plus a quarter when it holds less, so lists whose length drifts from
/// one rebuild to the next (pairs, cells) stop reallocating after the first few rebuilds.
template <class V>
void reserve_headroom(V& v, std::size_t n) {
    if (v.capacity() < n) v.reserve(n + n / 4 + 16);
}

} // namespace floe::detail

namespace floe::neighbor {

template <class S, int D>
class cell_list {
public:
    static constexpr std::size_t max_cells_per_particle = 4;

    /// Bins `n` particles with coordinates `x[0..D)` into cells of edge at least `min_edge`.
    /// Throws `std::runtime_error` for a non-finite coordinate (the simulation has blown up).
    void build(const std::array<std::span<const S>, D>& x, std::size_t n, S min_edge) {
        n_ = n;
        for (int k = 0; k < D; ++k) {
            lo_[k] = std::numeric_limits<S>::infinity();
            S hi = -std::numeric_limits<S>::infinity();
            for (std::size_t i = 0; i < n; ++i) {
                const S c = x[k][i];
                if (!std::isfinite(c))
                    throw std::runtime_error("non-finite position (coordinate " + std::to_string(k) +
                                             ") of particle at index " + std::to_string(i));
                lo_[k] = std::min(lo_[k], c);
                hi = std::max(hi, c);
            }
            extent_[k] = n ? hi - lo_[k] : S(0);
        }
        edge_ = min_edge;
        const double limit = double(max_cells_per_particle) * double(std::max<std::size_t>(n, 1)) + 27.0;
        for (;;) {
            double cells = 1;
            for (int k = 0; k < D; ++k) cells *= std::floor(double(extent_[k]) / double(edge_)) + 1.0;
            if (cells <= limit) break;
            edge_ *= S(2);
        }
        inv_edge_ = S(1) / edge_;
        std::size_t total = 1;
        for (int k = 0; k < D; ++k) {
            dims_[k] = static_cast<std::int64_t>(std::floor(extent_[k] * inv_edge_)) + 1;
            total *= static_cast<std::size_t>(dims_[k]);
        }
        cell_of_.resize(n);
        detail::reserve_headroom(start_, total + 1);
        detail::reserve_headroom(fill_, total + 1);
        start_.assign(total + 1, 0);
        for (std::size_t i = 0; i < n; ++i) {
            std::size_t c = 0;
            for (int k = D - 1; k >= 0; --k) c = c * std::size_t(dims_[k]) + std::size_t(coord(x[k][i], k));
            cell_of_[i] = static_cast<std::uint32_t>(c);
            ++start_[c + 1];
        }
        for (std::size_t c = 0; c < total; ++c) start_[c + 1] += start_[c];
        fill_.assign(start_.begin(), start_.end() - 1);
        particles_.resize(n);
        for (std::size_t i = 0; i < n; ++i) particles_[fill_[cell_of_[i]]++] = static_cast<std::uint32_t>(i);
    }

    /// Calls `fn(j)` for every particle j in the cells around (and including) particle i's cell.
    template <class Fn>
    void for_each_near(std::size_t i, Fn&& fn) const {
        std::array<std::int64_t, D> c{};
        std::size_t lin = cell_of_[i];
        for (int k = 0; k < D; ++k) {
            c[k] = static_cast<std::int64_t>(lin % std::size_t(dims_[k]));
            lin /= std::size_t(dims_[k]);
        }
        std::array<std::int64_t, D> off{};
        off.fill(-1);
        for (;;) {
            bool inside = true;
            std::size_t cell = 0;
            for (int k = D - 1; k >= 0; --k) {
                const std::int64_t q = c[k] + off[k];
                if (q < 0 || q >= dims_[k]) { inside = false; break; }
                cell = cell * std::size_t(dims_[k]) + std::size_t(q);
            }
            if (inside)
                for (std::uint32_t s = start_[cell]; s < start_[cell + 1]; ++s) fn(particles_[s]);
            int k = 0;
            while (k < D && ++off[k] > 1) off[k++] = -1;
            if (k == D) break;
        }
    }

    [[nodiscard]] S edge() const noexcept { return edge_; }
    /// Cells along each axis; cell (c_0, c_1[, c_2]) has the linear index c_0 + n_0 (c_1 + n_1 c_2).
    [[nodiscard]] const std::array<std::int64_t, D>& dims() const noexcept { return dims_; }
    [[nodiscard]] std::size_t cell_count() const noexcept { return start_.empty() ? 0 : start_.size() - 1; }
    [[nodiscard]] std::span<const std::uint32_t> cell_start() const noexcept { return start_; }
    [[nodiscard]] std::span<const std::uint32_t> cell_particles() const noexcept { return particles_; }
    [[nodiscard]] std::span<const std::uint32_t> cell_of() const noexcept { return cell_of_; }

private:
    [[nodiscard]] std::int64_t coord(S x, int k) const noexcept {
        // x >= lo_[k], so truncation is floor (and needs no libm call without SSE4.1)
        const auto q = static_cast<std::int64_t>((x - lo_[k]) * inv_edge_);
        return std::clamp<std::int64_t>(q, 0, dims_[k] - 1);
    }

    std::size_t n_ = 0;
    std::array<S, D> lo_{}, extent_{};
    std::array<std::int64_t, D> dims_{};
    S edge_ = S(1), inv_edge_ = S(1);
    std::vector<std::uint32_t> start_, fill_, particles_, cell_of_;
};

} // namespace floe::neighbor
