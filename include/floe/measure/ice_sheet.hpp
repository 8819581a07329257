// SPDX-License-Identifier: MIT
/// @file
/// What a breaking ice sheet shows: its pieces (the connected components of the graph of intact
/// bonds, by union-find with path halving), the through-thickness cracks (each time the piece
/// holding the sheet's far end loses particles to a new piece), and the dominant period of a
/// load record (the largest peak of its discrete Fourier transform, the mean taken out), and the
/// ice that has ridden up a sloping structure.
#pragma once

#include <floe/core/error.hpp>
#include <floe/field/walls.hpp>
#include <floe/store/bond_store.hpp>
#include <floe/store/particle_store.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <numbers>
#include <span>
#include <vector>

namespace floe::measure {

/// The pieces of a bonded scene: piece[i] of each particle (store index), numbered 0, 1, ... in
/// the order of their lowest index, and their sizes.
struct pieces {
    std::vector<std::uint32_t> piece; ///< per particle
    std::vector<std::size_t> size;    ///< per piece
    [[nodiscard]] std::size_t count() const noexcept { return size.size(); }
};

/// The connected components of the intact bonds between `n` particles (bond b joins first[b]
/// and second[b] while alive[b]).
[[nodiscard]] inline pieces find_pieces(std::size_t n, std::span<const std::uint32_t> first,
                                        std::span<const std::uint32_t> second, std::span<const std::uint8_t> alive) {
    std::vector<std::uint32_t> parent(n);
    for (std::size_t i = 0; i < n; ++i) parent[i] = std::uint32_t(i);
    const auto root = [&](std::uint32_t i) {
        while (parent[i] != i) i = parent[i] = parent[parent[i]];
        return i;
    };
    for (std::size_t b = 0; b < first.size(); ++b) {
        if (!alive[b]) continue;
        const std::uint32_t a = root(first[b]), c = root(second[b]);
        if (a != c) parent[std::max(a, c)] = std::min(a, c);
    }
    pieces out;
    out.piece.assign(n, 0);
    std::vector<std::uint32_t> label(n, UINT32_MAX);
    for (std::size_t i = 0; i < n; ++i) {
        const std::uint32_t r = root(std::uint32_t(i));
        if (label[r] == UINT32_MAX) {
            label[r] = std::uint32_t(out.size.size());
            out.size.push_back(0);
        }
        out.piece[i] = label[r];
        ++out.size[label[r]];
    }
    return out;
}

/// The pieces of the particles and bonds of a simulation.
template <class Sim>
[[nodiscard]] pieces find_pieces(const Sim& sim) {
    const auto& bs = sim.bonds();
    return find_pieces(sim.particles().size(), bs.first(), bs.second(), bs.alive());
}

/// The period of the largest peak of the spectrum of samples `f` taken every `dt` seconds, s
/// (frequencies k / (n dt), k = 1 .. n/2, so to a resolution of period^2 / (n dt); the mean
/// taken out first). 0 for fewer than 4 samples or a record constant to round-off. The
/// transform costs n^2 / 2 products: thin a long record first.
[[nodiscard]] inline double dominant_period(std::span<const double> f, double dt) {
    detail::require_positive("sample interval", dt);
    const std::size_t n = f.size();
    if (n < 4) return 0.0;
    double mean = 0.0;
    for (double v : f) mean += v / double(n);
    double spread = 0.0;
    for (double v : f) spread = std::max(spread, std::abs(v - mean));
    if (!(spread > 1e-12 * std::max(1.0, std::abs(mean)))) return 0.0; // constant to round-off
    double best = 0.0;
    std::size_t best_k = 0;
    for (std::size_t k = 1; k <= n / 2; ++k) {
        double re = 0.0, im = 0.0;
        const double w = 2.0 * std::numbers::pi * double(k) / double(n);
        for (std::size_t j = 0; j < n; ++j) {
            re += (f[j] - mean) * std::cos(w * double(j));
            im -= (f[j] - mean) * std::sin(w * double(j));
        }
        const double p = re * re + im * im;
        if (p > best) best = p, best_k = k;
    }
    return best_k ? double(n) * dt / double(best_k) : 0.0;
}

/// The ice that has ridden up a sloping wall: the mass of the particles whose centres lie above
/// the still water line at height `waterline`, within `band` of the wall's surface (0 <= signed
/// distance <= band: the layer resting on the face, not the ice piled on it) and over the face
/// above the water line (their foot on the face, x - dist N, higher than the water line: not the
/// edge of the sheet still in the water in front of it), kg. Its
/// weight pushed up the face is the ride-up term of the sloping-structure model,
/// H_R = xi g m (measure/ice_load.hpp, with rho_i h z the mass per width of a layer z long).
/// `wall_point` is the wall's point now (field::walls::point_at). Only a face that lifts the
/// ice counts (its normal points up; a vertical or downward-breaking face gives 0).
template <class Dim>
[[nodiscard]] double ride_up_mass(const particle_store<Dim>& p, const field::rigid_wall& wall,
                                  const std::array<double, 3>& wall_point, double band, double waterline = 0.0) {
    constexpr int D = Dim::dim, up = D - 1;
    detail::require_non_negative("band", band);
    double m = 0.0;
    for (std::size_t i = 0; i < p.size(); ++i) {
        double x[3] = {0.0, 0.0, 0.0}, n[3] = {0.0, 0.0, 0.0};
        for (int k = 0; k < D; ++k) x[k] = double(p.x(k)[i]);
        if (!(x[up] > waterline)) continue;
        const double dist = field::wall_distance(wall, x, wall_point, D, n);
        if (!(dist >= 0.0 && dist <= band)) continue;
        if (!(n[up] > 0.0) || !(n[up] < 1.0)) continue; // a face that does not lift the ice up a slope
        if (!(x[up] - dist * n[up] > waterline)) continue; // over the face below the water: the sheet's own edge
        m += double(p.mass()[i]);
    }
    return m;
}

} // namespace floe::measure
