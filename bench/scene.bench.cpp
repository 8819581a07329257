// SPDX-License-Identifier: MIT
/// @file
/// Whole steps. `scene_step`: one `simulation::step` of a dense granular box (Hertz, velocity
/// Verlet, double, dt = 0.2 of the critical step); items are free particle-steps. `integrate`:
/// velocity Verlet's `before_force` + `after_force` alone on a store; items are particles.
///
/// Scene of `scene_step`: `add_dense_pack` (dense_pack.hpp) with walls ON at every size, so the
/// pack stays jammed however long the benchmark runs: every grid neighbour overlaps by 1 % of r
/// at the start and the box is closed by fixed particles (added after the free ones, 1.5 r
/// apart). The fixed particles are counted in `walls` but not in the items. Time starts after
/// two steps, so the first force evaluation and neighbour build are not in it; the rebuilds
/// that the motion triggers are (`rebuilds`, per step).
#include "dense_pack.hpp"

#include <floe/floe.hpp>

#include <benchmark/benchmark.h>

#include <cstddef>
#include <cstdint>

namespace {

template <class Dim>
void scene_step(benchmark::State& state) {
    using model = floe::model<Dim, floe::contact::hertz, floe::bond::no_bond, floe::integrate::velocity_verlet>;
    floe::simulation<model> sim(floe_bench::make_dimension<Dim>());
    sim.add_material({});
    const std::size_t free = floe_bench::add_dense_pack(sim, state.range(0), true);
    sim.set_time_step_fraction(0.2);
    sim.step(2);
    const auto builds = sim.neighbors().builds();

    for (auto _ : state) {
        sim.step();
        benchmark::ClobberMemory();
    }
    state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(free));
    state.counters["particles"] = floe_bench::count(double(free));
    state.counters["walls"] = floe_bench::count(double(sim.particles().size() - free));
    state.counters["contacts"] = floe_bench::count(double(sim.contact_count()));
    state.counters["rebuilds"] =
        benchmark::Counter(double(sim.neighbors().builds() - builds), benchmark::Counter::kAvgIterations);
}

template <class Dim>
void integrate(benchmark::State& state) {
    using S = typename Dim::scalar;
    floe::particle_store<Dim> p(floe_bench::make_dimension<Dim>());
    p.add_material({});
    floe::scene::splitmix64 rng(7);
    const auto draw = [&rng] { return S(2.0 * rng.uniform() - 1.0); };
    const auto n = static_cast<std::size_t>(state.range(0));
    for (std::size_t i = 0; i < n; ++i) {
        floe::particle_spec<Dim> s;
        for (int k = 0; k < Dim::dim; ++k) {
            s.position[k] = draw();
            s.velocity[k] = S(0.1) * draw();
        }
        for (int k = 0; k < Dim::rot_dim; ++k) s.angular_velocity[k] = S(10) * draw();
        s.radius = S(floe_bench::radius);
        p.add(s);
    }
    // forces of the size that contacts give, so the kicks change something
    for (int k = 0; k < Dim::dim; ++k)
        for (S& f : p.f(k)) f = S(1e-2) * draw();
    for (int k = 0; k < Dim::rot_dim; ++k)
        for (S& t : p.torque(k)) t = S(1e-5) * draw();
    const auto dt = S(1e-6);

    for (auto _ : state) {
        floe::integrate::velocity_verlet::before_force(p, dt);
        benchmark::ClobberMemory();
        floe::integrate::velocity_verlet::after_force(p, dt);
        benchmark::ClobberMemory();
    }
    state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(n));
    state.counters["particles"] = floe_bench::count(double(n));
}

using disk_d = floe::disk2d<double>;
using sphere_d = floe::sphere3d<double>;
using disk_f = floe::disk2d<float>;
using sphere_f = floe::sphere3d<float>;

BENCHMARK_TEMPLATE(scene_step, disk_d)->RangeMultiplier(10)->Range(1000, 100000)->Unit(benchmark::kMicrosecond);
BENCHMARK_TEMPLATE(scene_step, sphere_d)->RangeMultiplier(10)->Range(1000, 100000)->Unit(benchmark::kMicrosecond);

BENCHMARK_TEMPLATE(integrate, disk_f)->RangeMultiplier(10)->Range(10000, 1000000)->Unit(benchmark::kMicrosecond);
BENCHMARK_TEMPLATE(integrate, disk_d)->RangeMultiplier(10)->Range(10000, 1000000)->Unit(benchmark::kMicrosecond);
BENCHMARK_TEMPLATE(integrate, sphere_f)->RangeMultiplier(10)->Range(10000, 1000000)->Unit(benchmark::kMicrosecond);
BENCHMARK_TEMPLATE(integrate, sphere_d)->RangeMultiplier(10)->Range(10000, 1000000)->Unit(benchmark::kMicrosecond);

} // namespace
