// SPDX-License-Identifier: MIT
/// @file
/// A dense granular box: particles on a square (2D) or cubic (3D) grid with random radii and
/// random velocities, optionally closed by walls of fixed particles; and a granular column, loose
/// particles at rest on a grid in a corner, the start of a dam break. Written once and shared by
/// the tests, the benchmarks and the examples. The random numbers come from splitmix64, so
/// a seed gives the same scene on every platform.
#pragma once

#include <floe/core/error.hpp>
#include <floe/core/motion.hpp>
#include <floe/store/particle_store.hpp>

#include <cmath>
#include <cstddef>
#include <cstdint>

namespace floe::scene {

/// Deterministic uniform numbers in [0, 1) (splitmix64, Steele et al. 2014).
class splitmix64 {
public:
    explicit splitmix64(std::uint64_t seed) : s_(seed) {}
    std::uint64_t next() noexcept {
        std::uint64_t z = (s_ += 0x9e3779b97f4a7c15ULL);
        z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
        z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
        return z ^ (z >> 31);
    }
    double uniform() noexcept { return double(next() >> 11) * 0x1.0p-53; }

private:
    std::uint64_t s_;
};

struct granular_box_spec {
    std::size_t per_side = 10;  ///< particles along each axis (per_side^D in all)
    double radius = 0.005;      ///< largest radius, m
    double size_ratio = 1.0;    ///< smallest / largest radius, in (0, 1]
    double gap = 0.05;          ///< grid spacing = 2 radius (1 + gap)
    double speed = 0.1;         ///< each particle starts with this speed in a random direction, m/s
    bool walls = true;          ///< close the box with fixed particles of the largest radius
    std::uint64_t seed = 1;
    std::uint16_t material = 0;
};

/// Adds the box to `sim` (anything with `add_particle(particle_spec)`); returns the number of
/// free particles added. Throws `floe::invalid_argument` for a bad spec.
template <class Sim>
std::size_t add_granular_box(Sim& sim, const granular_box_spec& spec) {
    using dim_t = typename Sim::dimension;
    using S = typename dim_t::scalar;
    using V = typename dim_t::vector;
    constexpr int D = dim_t::dim;
    if (spec.per_side == 0) throw invalid_argument("granular box: per_side must be at least 1");
    detail::require_positive("radius", spec.radius);
    detail::require_in_range("size_ratio", spec.size_ratio, 1e-6, 1.0);
    detail::require_non_negative("gap", spec.gap);
    detail::require_non_negative("speed", spec.speed);

    splitmix64 rng(spec.seed);
    const double pitch = 2.0 * spec.radius * (1.0 + spec.gap);
    std::size_t total = 1;
    for (int k = 0; k < D; ++k) total *= spec.per_side;
    for (std::size_t n = 0; n < total; ++n) {
        particle_spec<dim_t> p;
        std::size_t rest = n;
        for (int k = 0; k < D; ++k) {
            p.position[k] = S(pitch * (double(rest % spec.per_side) + 0.5));
            rest /= spec.per_side;
        }
        p.radius = S(spec.radius * (spec.size_ratio + (1.0 - spec.size_ratio) * rng.uniform()));
        // random direction: normalised Gaussian-free draw by rejection from the unit ball
        V dir;
        for (;;) {
            for (int k = 0; k < D; ++k) dir[k] = S(2.0 * rng.uniform() - 1.0);
            const S l2 = dir.squaredNorm();
            if (l2 > S(1e-4) && l2 <= S(1)) {
                dir /= std::sqrt(l2);
                break;
            }
        }
        p.velocity = S(spec.speed) * dir;
        p.material = spec.material;
        sim.add_particle(p);
    }
    if (spec.walls) {
        // fixed particles every 1.5 radii along each face, one radius outside the grid
        const double lo = -spec.radius, hi = pitch * double(spec.per_side) + spec.radius;
        const auto steps = static_cast<std::size_t>(std::ceil((hi - lo) / (1.5 * spec.radius)));
        const double h = (hi - lo) / double(steps);
        std::size_t face_points = 1;
        for (int k = 0; k < D - 1; ++k) face_points *= steps + 1;
        for (int axis = 0; axis < D; ++axis)
            for (int side = 0; side < 2; ++side)
                for (std::size_t n = 0; n < face_points; ++n) {
                    particle_spec<dim_t> p;
                    std::size_t rest = n;
                    for (int k = 0; k < D; ++k) {
                        if (k == axis) {
                            p.position[k] = S(side ? hi : lo);
                        } else {
                            p.position[k] = S(lo + h * double(rest % (steps + 1)));
                            rest /= steps + 1;
                        }
                    }
                    p.radius = S(spec.radius);
                    p.material = spec.material;
                    p.motion = motion::fixed;
                    sim.add_particle(p);
                }
    }
    return total;
}

/// A column of loose particles at rest in the corner x, y >= 0 (3D: x, y, z >= 0) of a box
/// whose floor is the plane of the last coordinate = 0: `across` particles along x, `deep` along
/// y in 3D, `up` along the vertical, on a grid of pitch `pitch`, every other layer shifted by a
/// tenth of the pitch so that the column does not stand as a stack. Radii from splitmix64.
struct granular_column_spec {
    std::size_t across = 8;  ///< particles along x
    std::size_t up = 30;     ///< layers along the vertical
    std::size_t deep = 1;    ///< particles along y (3D only)
    double radius = 0.005;   ///< largest radius, m
    double size_ratio = 0.8; ///< smallest / largest radius, in (0, 1]
    double pitch = 0.0102;   ///< grid spacing, m: at least 2 radius, so no two particles overlap
    std::uint64_t seed = 7;
    std::uint16_t material = 0;
};

/// Adds the column to `sim`; returns the number of particles added. Throws
/// `floe::invalid_argument` for a bad spec.
template <class Sim>
std::size_t add_granular_column(Sim& sim, const granular_column_spec& spec) {
    using dim_t = typename Sim::dimension;
    using S = typename dim_t::scalar;
    constexpr int D = dim_t::dim;
    if (spec.across == 0 || spec.up == 0 || spec.deep == 0)
        throw invalid_argument("granular column: across, up and deep must be at least 1");
    detail::require_positive("radius", spec.radius);
    detail::require_in_range("size_ratio", spec.size_ratio, 1e-6, 1.0);
    detail::require_finite("pitch", spec.pitch);
    if (!(spec.pitch >= 2.0 * spec.radius))
        throw invalid_argument("granular column: the pitch must be at least a diameter (" +
                               detail::format_value(2.0 * spec.radius) + " m), got " + detail::format_value(spec.pitch));
    splitmix64 rng(spec.seed);
    const std::size_t deep = D == 3 ? spec.deep : 1;
    std::size_t added = 0;
    for (std::size_t j = 0; j < spec.up; ++j) {
        const double shift = j % 2 ? 0.1 : 0.0;
        for (std::size_t k = 0; k < deep; ++k)
            for (std::size_t i = 0; i < spec.across; ++i) {
                particle_spec<dim_t> p;
                p.radius = S(spec.radius * (spec.size_ratio + (1.0 - spec.size_ratio) * rng.uniform()));
                p.position[0] = S(spec.pitch * (double(i) + 0.5 + shift));
                if constexpr (D == 3) p.position[1] = S(spec.pitch * (double(k) + 0.5 + shift));
                p.position[D - 1] = S(spec.pitch * (double(j) + 0.5));
                p.material = spec.material;
                sim.add_particle(p);
                ++added;
            }
    }
    return added;
}

} // namespace floe::scene
