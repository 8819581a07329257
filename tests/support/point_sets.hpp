// SPDX-License-Identifier: MIT
/// @file
/// Point sets for the neighbour-search tests, and the O(N^2) reference they are compared with.
#pragma once

#include <floe/floe.hpp> // floe::scene::splitmix64

#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <span>
#include <utility>
#include <vector>

namespace floe_test {

/// Positions (one vector per component) and radii.
template <class S, int D>
struct point_set {
    std::array<std::vector<S>, D> x;
    std::vector<S> r;

    [[nodiscard]] std::size_t size() const noexcept { return r.size(); }
    [[nodiscard]] std::array<std::span<const S>, D> spans() const {
        std::array<std::span<const S>, D> s;
        for (int k = 0; k < D; ++k) s[k] = x[k];
        return s;
    }
    void add(const std::array<double, D>& p, double radius) {
        for (int k = 0; k < D; ++k) x[k].push_back(S(p[k]));
        r.push_back(S(radius));
    }
};

/// n particles uniform in a cube of edge `box`, radii uniform in [r_min, ratio r_min].
template <class S, int D>
point_set<S, D> random_set(std::size_t n, double box, double r_min, double ratio, std::uint64_t seed) {
    floe::scene::splitmix64 rng(seed);
    point_set<S, D> out;
    for (std::size_t i = 0; i < n; ++i) {
        std::array<double, D> p;
        for (int k = 0; k < D; ++k) p[k] = box * rng.uniform();
        out.add(p, r_min * (1.0 + (ratio - 1.0) * rng.uniform()));
    }
    return out;
}

/// Touching equal disks on a hexagonal (triangular) lattice, rows d sqrt(3)/2 apart and every
/// other row shifted by d/2, stacked in layers d apart in 3D (a simple hexagonal lattice).
template <class S, int D>
point_set<S, D> hex_lattice(std::size_t per_row, std::size_t rows, std::size_t layers, double r) {
    point_set<S, D> out;
    const double d = 2.0 * r, dy = d * std::sqrt(3.0) / 2.0;
    for (std::size_t l = 0; l < (D == 3 ? layers : 1); ++l)
        for (std::size_t j = 0; j < rows; ++j)
            for (std::size_t i = 0; i < per_row; ++i) {
                std::array<double, D> p;
                p[0] = d * double(i) + (j % 2 ? 0.5 * d : 0.0);
                p[1] = dy * double(j);
                if constexpr (D == 3) p[2] = d * double(l);
                out.add(p, r);
            }
    return out;
}

/// The pairs (i, j), i < j, with |x_j - x_i| < r_i + r_j + skin, sorted; the distance is
/// computed with the same operations as the library so borderline pairs agree bit for bit.
template <class S, int D>
std::vector<std::pair<std::uint32_t, std::uint32_t>> brute_force_pairs(const point_set<S, D>& p, S skin) {
    std::vector<std::pair<std::uint32_t, std::uint32_t>> out;
    const std::size_t n = p.size();
    for (std::size_t i = 0; i < n; ++i)
        for (std::size_t j = i + 1; j < n; ++j) {
            S d2 = S(0);
            for (int k = 0; k < D; ++k) {
                const S d = p.x[k][j] - p.x[k][i];
                d2 += d * d;
            }
            const S cut = p.r[i] + p.r[j] + skin;
            if (d2 < cut * cut) out.emplace_back(std::uint32_t(i), std::uint32_t(j));
        }
    return out;
}

/// The pairs of a CSR half list (offsets into partners), in row order.
template <class List>
std::vector<std::pair<std::uint32_t, std::uint32_t>> listed_pairs(const List& nl) {
    std::vector<std::pair<std::uint32_t, std::uint32_t>> out;
    const auto off = nl.offsets();
    const auto nb = nl.partners();
    for (std::size_t i = 0; i + 1 < off.size(); ++i)
        for (std::uint32_t k = off[i]; k < off[i + 1]; ++k) out.emplace_back(std::uint32_t(i), nb[k]);
    return out;
}

/// Scalar type and dimension of a neighbour-search test.
template <class S, int D>
struct space {
    using scalar = S;
    static constexpr int dim = D;
};

} // namespace floe_test
