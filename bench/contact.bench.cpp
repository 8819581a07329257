// SPDX-License-Identifier: MIT
/// @file
/// The contact loop `floe::detail::contact_forces` over a fixed half Verlet list, Hooke against
/// Hertz, disks against spheres, float against double. Items are touching pairs, so the rate
/// reads as pairs per second. `hooke` takes k_n from the materials (its default, a std::pow per
/// pair); `hooke_kn` is the same law with that k_n given (`hooke/stiffness`), to show what the
/// pow costs.
///
/// Scene: `add_dense_pack` (dense_pack.hpp) without walls, every grid neighbour overlapping by
/// 1 % of r, the granular box's random velocities (0.1 m/s), no spin; dt = 0.2 of the critical
/// step. The list is built once and every listed pair touches, so the loop does the full work
/// for each (normal, relative velocity, tangential history, Coulomb cap, torques). Forces add
/// up over the iterations as they would over the contacts of one step; they are not cleared.
/// With mu = 0.015 most tangential springs reach the Coulomb cap in the four warm-up calls
/// (about 90 % in 2D, 85 % in 3D); the rest reach it during the run, so the share of pairs that
/// take the capped branch (one more sqrt and division) creeps up a little while timing.
#include "dense_pack.hpp"

#include <floe/floe.hpp>

#include <benchmark/benchmark.h>

#include <array>
#include <cstddef>
#include <span>
#include <type_traits>
#include <vector>

namespace {

/// Hooke with k_n given instead of derived from the materials per pair.
struct hooke_kn : floe::contact::hooke {
    hooke_kn() = default;
    explicit hooke_kn(double kn) : hooke(with_stiffness(kn)) {}

private:
    static parameters with_stiffness(double kn) {
        parameters p;
        p.stiffness = kn;
        return p;
    }
};

/// The law of the bench; `hooke_kn` gets the k_n that `hooke` derives for the pack's pairs
/// (equal radii, so one R* and one m*), which keeps forces and time step the same.
template <class Law, class Dim>
Law make_law(const Dim& dim) {
    if constexpr (std::is_same_v<Law, hooke_kn>) {
        using S = typename Dim::scalar;
        const floe::material<S> m;
        const auto mod = floe::combine(m, m);
        const auto r = S(floe_bench::radius);
        const floe::contact::pair_props<S> props{r / 2, dim.mass(m.density, r) / 2, mod.e_eff, mod.g_eff};
        return hooke_kn(double(floe::contact::hooke{}.normal_stiffness(props)));
    } else {
        return Law{};
    }
}

template <class Dim, class Law>
void contact_loop(benchmark::State& state) {
    using S = typename Dim::scalar;
    constexpr int D = Dim::dim;
    using model = floe::model<Dim, Law, floe::bond::no_bond>;

    const auto dim = floe_bench::make_dimension<Dim>();
    floe::simulation<model> sim(dim, make_law<Law>(dim));
    sim.add_material({});
    floe_bench::add_dense_pack(sim, state.range(0), false);
    const auto dt = static_cast<S>(0.2 * sim.critical_time_step());

    auto& p = sim.particles();
    floe::neighbor::verlet_list<S, D> nl(S(0.2) * p.max_radius());
    nl.build(floe_bench::positions(p), p.radius());
    std::array<std::vector<S>, D> xi;
    for (auto& c : xi) c.assign(nl.pair_count(), S(0));
    const std::vector<floe::pair_moduli<S>> moduli{floe::combine(p.materials()[0], p.materials()[0])};
    const Law law = sim.contact();

    std::size_t touching = 0;
    for (int w = 0; w < 4; ++w) touching = floe::detail::contact_forces(p, law, nl, xi, std::span(moduli), 1, dt);

    for (auto _ : state) {
        std::size_t t = floe::detail::contact_forces(p, law, nl, xi, std::span(moduli), 1, dt);
        benchmark::DoNotOptimize(t);
        benchmark::ClobberMemory();
    }
    state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(touching));
    state.counters["pairs"] = floe_bench::count(double(touching));
    state.counters["listed"] = floe_bench::count(double(nl.pair_count()));
    state.counters["particles"] = floe_bench::count(double(p.size()));
}

using disk_f = floe::disk2d<float>;
using disk_d = floe::disk2d<double>;
using sphere_f = floe::sphere3d<float>;
using sphere_d = floe::sphere3d<double>;
using floe::contact::hertz;
using floe::contact::hooke;

#define FLOE_CONTACT_BENCH(Dim, Law)                                                                  \
    BENCHMARK_TEMPLATE(contact_loop, Dim, Law)->RangeMultiplier(10)->Range(1000, 100000)->Unit(benchmark::kMicrosecond)

FLOE_CONTACT_BENCH(disk_f, hooke);
FLOE_CONTACT_BENCH(disk_f, hooke_kn);
FLOE_CONTACT_BENCH(disk_f, hertz);
FLOE_CONTACT_BENCH(disk_d, hooke);
FLOE_CONTACT_BENCH(disk_d, hooke_kn);
FLOE_CONTACT_BENCH(disk_d, hertz);
FLOE_CONTACT_BENCH(sphere_f, hooke);
FLOE_CONTACT_BENCH(sphere_f, hooke_kn);
FLOE_CONTACT_BENCH(sphere_f, hertz);
FLOE_CONTACT_BENCH(sphere_d, hooke);
FLOE_CONTACT_BENCH(sphere_d, hooke_kn);
FLOE_CONTACT_BENCH(sphere_d, hertz);

} // namespace
