// SPDX-License-Identifier: MIT
// What the MPI tests compare: the paper's 2D bending beam loaded fast (so that it breaks within a
// short run), a granular cloud that flows apart, and the whole state of every particle by stable
// id, from one process or gathered from the ranks.
#pragma once

#include <floe/floe.hpp>
#include <floe/mpi/decomposition.hpp>

#include "../support/fast_specimen.hpp"

#include <cstddef>
#include <cstdint>
#include <cstring>
#include <vector>

namespace floe_mpi_test {

using model = floe::model<floe::disk2d<double>, floe::contact::hertz, floe::bond::parallel_bond>;
using sim_type = floe::simulation<model>;
using distributed = floe::mpi::distributed_simulation<model>;

/// The bending beam at diameter d, the pin at 2 m/s, half the critical time step.
inline sim_type beam(double d) {
    return floe_test::fast_specimen(
        sim_type{floe::disk2d<double>{0.07}, floe::contact::hertz{{.restitution = 0.3, .friction = 0.015}},
                 floe::bond::parallel_bond{{.youngs_modulus = 1e9, .tensile_strength = 1e6}}},
        floe::scene::test_kind::bending, d);
}

/// n x n soft disks (E = 1 MPa) of radius 5 mm on a square lattice, just touching, all moving towards the centre
/// at up to 1 m/s, each with its own extra velocity of up to 0.3 m/s (a fixed sequence): the
/// cloud packs, with friction, and flows sideways and back out, so particles cross the parts'
/// boxes while their contacts hold springs.
inline sim_type cloud(int n) {
    sim_type sim{floe::disk2d<double>{0.07}, floe::contact::hertz{{.restitution = 0.5, .friction = 0.3}},
                 floe::bond::parallel_bond{{.youngs_modulus = 1e9, .tensile_strength = 1e6}}};
    const auto m = sim.add_material({920.0, 1e6, 0.3});
    const double r = 0.005, a = 2.0 * r, centre = 0.5 * a * (n - 1);
    std::uint64_t s = 12345;
    const auto next = [&s] { // a linear congruential sequence in [-1, 1)
        s = s * 6364136223846793005ull + 1442695040888963407ull;
        return double(s >> 11) / double(1ull << 52) - 1.0;
    };
    for (int i = 0; i < n; ++i)
        for (int j = 0; j < n; ++j) {
            const double x = a * i, y = a * j;
            const double vx = -(x - centre) / centre + 0.3 * next(), vy = -(y - centre) / centre + 0.3 * next();
            sim.add_particle({.position = {x, y}, .velocity = {vx, vy}, .radius = r, .material = m});
        }
    sim.set_time_step(0.3 * sim.critical_time_step());
    return sim;
}

/// Position, velocity, force, spin, torque and orientation of a particle of dimension Dim: the
/// numbers the tests compare, and where they go.
template <class Dim>
inline constexpr int state_width = 3 * Dim::dim + 2 * Dim::rot_dim + Dim::orient_dim;
template <class Store>
void state_of(const Store& p, std::size_t i, double* o) {
    using Dim = typename Store::dimension_type;
    constexpr int D = Dim::dim, R = Dim::rot_dim, Q = Dim::orient_dim;
    for (int c = 0; c < D; ++c) {
        o[c] = double(p.x(c)[i]);
        o[D + c] = double(p.v(c)[i]);
        o[2 * D + c] = double(p.f(c)[i]);
    }
    for (int c = 0; c < R; ++c) {
        o[3 * D + c] = double(p.omega(c)[i]);
        o[3 * D + R + c] = double(p.torque(c)[i]);
    }
    for (int c = 0; c < Q; ++c) o[3 * D + 2 * R + c] = double(p.orientation(c)[i]);
}

/// The state of every particle of one process, by stable id.
template <class Model>
std::vector<double> serial_state(const floe::simulation<Model>& s) {
    const auto& p = s.particles();
    constexpr int K = state_width<typename floe::simulation<Model>::dimension>;
    std::vector<double> out(p.size() * K);
    for (std::size_t i = 0; i < p.size(); ++i) state_of(p, i, out.data() + std::size_t(p.ids()[i]) * K);
    return out;
}

/// The same gathered from the owners on the ranks.
template <class Model>
std::vector<double> distributed_state(const floe::mpi::distributed_simulation<Model>& ds) {
    const auto& p = ds.local().particles();
    constexpr int K = state_width<typename floe::simulation<Model>::dimension>;
    return ds.template gather_by_id<K>([&](std::size_t i, auto& o) { state_of(p, i, o.data()); });
}

/// Numbers that differ in any bit (a length mismatch counts every number).
inline std::size_t differing_bits(const std::vector<double>& a, const std::vector<double>& b) {
    if (a.size() != b.size()) return a.size() + b.size();
    std::size_t n = 0;
    for (std::size_t k = 0; k < a.size(); ++k) n += std::memcmp(&a[k], &b[k], sizeof(double)) != 0;
    return n;
}

/// Breaks that differ in step, pair or stress between two logs (a length mismatch counts all).
inline std::size_t differing_breaks(const std::vector<floe::bond::break_record>& a,
                                    const std::vector<floe::bond::break_record>& b) {
    if (a.size() != b.size()) return a.size() + b.size();
    std::size_t n = 0;
    for (std::size_t k = 0; k < a.size(); ++k)
        n += a[k].step != b[k].step || a[k].first != b[k].first || a[k].second != b[k].second ||
             std::memcmp(&a[k].sigma, &b[k].sigma, sizeof(double)) != 0;
    return n;
}

} // namespace floe_mpi_test
