// SPDX-License-Identifier: MIT
/// @file
/// Weighted points for the partition tests (parallel/rcb.hpp, parallel/ghosts.hpp, mpi/rcb.hpp):
/// coordinates one array per axis, as the partition takes them, and an integer weight each.
#pragma once

#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

namespace floe_test {

template <int D>
struct weighted_points {
    std::array<std::vector<double>, std::size_t(D)> x;
    std::vector<std::uint64_t> w;

    [[nodiscard]] std::array<std::span<const double>, std::size_t(D)> coords() const {
        std::array<std::span<const double>, std::size_t(D)> s;
        for (std::size_t c = 0; c < std::size_t(D); ++c) s[c] = x[c];
        return s;
    }
    [[nodiscard]] std::size_t size() const noexcept { return w.size(); }
    [[nodiscard]] std::array<double, std::size_t(D)> at(std::size_t k) const {
        std::array<double, std::size_t(D)> p;
        for (std::size_t c = 0; c < std::size_t(D); ++c) p[c] = x[c][k];
        return p;
    }
    [[nodiscard]] double dist(std::size_t a, std::size_t b) const {
        double d2 = 0.0;
        for (std::size_t c = 0; c < std::size_t(D); ++c) d2 += (x[c][a] - x[c][b]) * (x[c][a] - x[c][b]);
        return std::sqrt(d2);
    }
    /// Appends a point (the first D of p) of weight `weight`.
    void add(const std::array<double, 3>& p, std::uint64_t weight = 1) {
        for (std::size_t c = 0; c < std::size_t(D); ++c) x[c].push_back(p[c]);
        w.push_back(weight);
    }
};

} // namespace floe_test
