// SPDX-License-Identifier: MIT
/// @file
/// Set-up shared by the benchmarks: the granular box of scene/granular_box.hpp made dense.
///
/// `scene::add_granular_box` puts particles on a grid of pitch 2 r (1 + gap) with gap >= 0, so
/// no two touch at the start. A benchmark of the contact loop needs every pair it lists to be in
/// contact, so `add_dense_pack` builds the box with gap 0 and equal radii and then scales every
/// position (walls included) by (1 - squeeze) about the origin: grid neighbours then overlap by
/// delta = 2 r squeeze (1 % of r for the default squeeze of 0.005, a usual DEM overlap), the
/// diagonals stay apart.
/// Touching pairs: 2 per particle in 2D, 3 in 3D, less the missing ones on the faces.
///
/// The particles are numbered in grid order, the cache-friendliest order a scene can have;
/// a long run that mixes the particles would read memory less orderly.
#pragma once

#include <floe/floe.hpp>

#include <benchmark/benchmark.h>

#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <span>

namespace floe_bench {

/// Largest radius of the bench scenes, m (granular_box_spec's default).
inline constexpr double radius = 0.005;

/// Particles along one side of a D-dimensional grid of about `n` particles.
template <int D>
[[nodiscard]] std::size_t per_side_for(std::int64_t n) {
    const auto s = static_cast<std::size_t>(std::llround(std::pow(double(n), 1.0 / D)));
    return s > 0 ? s : 1;
}

/// The dimension policy of the benches: disks 0.07 m thick (the paper's ice), or spheres.
template <class Dim>
[[nodiscard]] Dim make_dimension() {
    if constexpr (Dim::dim == 2) return Dim(typename Dim::scalar(0.07));
    else return Dim{};
}

/// Adds a dense pack of about `n` free particles (material 0 must exist; the default
/// `floe::material` is sea ice) and returns how many free particles it added. With `walls`
/// the box is closed by fixed particles, which are added after the free ones.
template <class Sim>
std::size_t add_dense_pack(Sim& sim, std::int64_t n, bool walls, double squeeze = 0.005) {
    using S = typename Sim::scalar;
    floe::scene::granular_box_spec spec;
    spec.per_side = per_side_for<Sim::dim>(n);
    spec.radius = radius;
    spec.size_ratio = 1.0;
    spec.gap = 0.0;
    spec.walls = walls;
    const std::size_t free = floe::scene::add_granular_box(sim, spec);
    auto& p = sim.particles();
    const auto scale = static_cast<S>(1.0 - squeeze);
    for (int k = 0; k < Sim::dim; ++k)
        for (S& c : p.x(k)) c *= scale;
    sim.refresh();
    return free;
}

/// The positions of a store as the neighbour lists take them.
template <class Store>
[[nodiscard]] auto positions(const Store& p) {
    std::array<std::span<const typename Store::scalar>, Store::dim> x;
    for (int k = 0; k < Store::dim; ++k) x[k] = p.x(k);
    return x;
}

/// Counter that reads as a plain number, not a rate.
[[nodiscard]] inline benchmark::Counter count(double v) { return benchmark::Counter(v); }

} // namespace floe_bench
