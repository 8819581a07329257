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

/// Position, velocity, force, spin and torque of every particle, by stable id.
inline constexpr int state_width = 8;

inline std::vector<double> serial_state(const sim_type& s) {
    const auto& p = s.particles();
    std::vector<double> out(p.size() * state_width);
    for (std::size_t i = 0; i < p.size(); ++i) {
        double* o = out.data() + std::size_t(p.ids()[i]) * state_width;
        for (int c = 0; c < 2; ++c) {
            o[c] = p.x(c)[i];
            o[2 + c] = p.v(c)[i];
            o[4 + c] = p.f(c)[i];
        }
        o[6] = p.omega(0)[i];
        o[7] = p.torque(0)[i];
    }
    return out;
}

inline std::vector<double> distributed_state(const distributed& ds) {
    const auto& p = ds.local().particles();
    return ds.gather_by_id<state_width>([&](std::size_t i, auto& o) {
        for (int c = 0; c < 2; ++c) {
            o[std::size_t(c)] = p.x(c)[i];
            o[std::size_t(2 + c)] = p.v(c)[i];
            o[std::size_t(4 + c)] = p.f(c)[i];
        }
        o[6] = p.omega(0)[i];
        o[7] = p.torque(0)[i];
    });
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
