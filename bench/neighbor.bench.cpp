// SPDX-License-Identifier: MIT
/// @file
/// Neighbour search: `verlet_list::build` (cell list, candidate pairs, sort, history remap)
/// and, to split its cost, `cell_list::build` alone. Items are particles, so the rate reads as
/// particles per second.
///
/// Scene: `add_dense_pack` (dense_pack.hpp) without walls, double, skin 0.2 r (the simulation's
/// default): pitch 1.99 r against a cut-off of 2.2 r, so each particle lists its grid
/// neighbours, 2 per particle in 2D and 3 in 3D. Each timed build after the first also remaps
/// the history against the previous (identical) list, as a rebuild inside `simulation` does.
#include "dense_pack.hpp"

#include <floe/floe.hpp>

#include <benchmark/benchmark.h>

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <utility>

namespace {

/// A store holding the dense pack of about `n` particles.
template <class Dim>
floe::particle_store<Dim> dense_store(std::int64_t n) {
    floe::simulation<floe::model<Dim, floe::contact::no_contact, floe::bond::no_bond>> sim(
        floe_bench::make_dimension<Dim>());
    sim.add_material({});
    floe_bench::add_dense_pack(sim, n, false);
    return std::move(sim.particles());
}

template <class Dim>
void verlet_build(benchmark::State& state) {
    using S = typename Dim::scalar;
    const auto p = dense_store<Dim>(state.range(0));
    const auto x = floe_bench::positions(p);
    floe::neighbor::verlet_list<S, Dim::dim> nl(S(0.2) * p.max_radius());
    nl.build(x, p.radius());
    for (auto _ : state) {
        nl.build(x, p.radius());
        benchmark::DoNotOptimize(nl.partners().data());
        benchmark::ClobberMemory();
    }
    state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(p.size()));
    state.counters["particles"] = floe_bench::count(double(p.size()));
    state.counters["listed"] = floe_bench::count(double(nl.pair_count()));
    state.counters["cells"] = floe_bench::count(double(nl.cells().cell_count()));
}

template <class Dim>
void cell_list_build(benchmark::State& state) {
    using S = typename Dim::scalar;
    const auto p = dense_store<Dim>(state.range(0));
    const auto x = floe_bench::positions(p);
    // the cell edge verlet_list uses: 2 r_max + skin
    const S edge = S(2.2) * p.max_radius();
    floe::neighbor::cell_list<S, Dim::dim> cells;
    cells.build(x, p.size(), edge); // allocate outside the timing, as verlet_build does
    for (auto _ : state) {
        cells.build(x, p.size(), edge);
        benchmark::DoNotOptimize(cells.cell_particles().data());
        benchmark::ClobberMemory();
    }
    state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(p.size()));
    state.counters["particles"] = floe_bench::count(double(p.size()));
    state.counters["cells"] = floe_bench::count(double(cells.cell_count()));
}

using disk_d = floe::disk2d<double>;
using sphere_d = floe::sphere3d<double>;

BENCHMARK_TEMPLATE(verlet_build, disk_d)->RangeMultiplier(10)->Range(1000, 1000000)->Unit(benchmark::kMicrosecond);
BENCHMARK_TEMPLATE(verlet_build, sphere_d)->RangeMultiplier(10)->Range(1000, 1000000)->Unit(benchmark::kMicrosecond);
BENCHMARK_TEMPLATE(cell_list_build, disk_d)->RangeMultiplier(10)->Range(1000, 1000000)->Unit(benchmark::kMicrosecond);
BENCHMARK_TEMPLATE(cell_list_build, sphere_d)->RangeMultiplier(10)->Range(1000, 1000000)->Unit(benchmark::kMicrosecond);

} // namespace
