// SPDX-License-Identifier: MIT
/// @file
/// Whole steps of the paper's specimen tests and of a dense granular box, and the bond loop
/// alone on a loaded beam.
///
/// `bending_step` / `compression_step`: one `simulation::step` of the three-point bending beam
/// (`scene::paper_specimen`, `build_specimen` + `bond_specimen`, as the examples build it:
/// rho 920, E = E_b = 1 GPa, nu 0.3, Hertz with e = 0.3 and mu = 0.015, parallel bonds with
/// lambda_n/s = 2, lambda_r = 1, sigma_b = 1 MPa, tau_b = 0, `scene::paper_time_step`: min(2e-6,
/// 0.5 of the critical step)) or of the compression block. The tool moves at 0.02 m/s. 2D: disks 0.07 m (bending)
/// or 0.1 m (compression) thick; 3D: HCP spheres filling that thickness. Arguments: the
/// particle diameter in micrometres (`d_um`) and the thread count handed to
/// `simulation::set_threads` (`nthreads`; skipped above `available_threads()`). The scene is
/// built and stepped `warm_up` steps untimed (the first neighbour build and force evaluation,
/// the tool pressing in) once per scene; each call of the benchmark then steps a copy of that
/// state, one step per iteration. Items are particle-steps (tools included);
/// `bond_steps_per_s` is bonds times steps per second (broken bonds included: the loop visits
/// them); `broken` counts the bonds broken since the scene was built. Real time, so that one
/// and two threads compare.
///
/// `bending_step<..., no_contact>` is the same beam without the contact law: a bonded lattice
/// needs none until bonds break, and the difference is what contacts cost (the tools then do
/// not touch the beam, so the bonds carry only the beam's own small vibration; the work of the
/// bond loop does not depend on the load).
///
/// `bending_step_fields`: the 2D beam of `bending_step<disk_d, hertz>` in a model that also lists
/// `field::water` (its line far below the beam) and `field::walls<hertz>` (holding no wall): the
/// fields run every step and add nothing, so the difference from `bending_step` is what an
/// unused field costs. A model without fields compiles their code out altogether.
///
/// `box_step`: a dense granular box (dense_pack.hpp, walls on, Hertz, dt = 0.2 of the critical
/// step, as scene.bench.cpp's `scene_step`) with `no_bond` against `parallel_bond` holding no
/// bond, gravity off against on, velocity Verlet against symplectic Euler. Items are free
/// particle-steps. Nothing but the policy differs, so equal rates show that an unused policy
/// costs nothing. The 10^6-particle boxes take seconds to set up; the `bench.smoke` test can
/// leave them out with FLOE_BENCH_SMOKE_FILTER=-box_step.*/n:1000000/.
///
/// `bond_kernel`: `floe::detail::bond_forces` alone on the stores of a loaded beam (the scene of
/// `bending_step<..., hertz>`), items are bonds. The bond history is incremental, so the stored
/// forces and moments (and the 3D axes) are copied before timing and put back, and the
/// particle forces cleared, every `restore_every` calls with the timer paused; positions and
/// velocities stay as they are. A break would change the work, so one ends the benchmark with
/// an error (hence no 3D beam at d = 5 mm, whose bonds next to the tools are breaking).
#include "dense_pack.hpp"

#include <floe/floe.hpp>
#include <floe/scene/specimen.hpp>

#include <benchmark/benchmark.h>

#include <algorithm>
#include <array>
#include <cstddef>
#include <cstdint>
#include <initializer_list>
#include <memory>
#include <span>
#include <type_traits>
#include <typeindex>
#include <typeinfo>
#include <utility>
#include <vector>

namespace {

using disk_d = floe::disk2d<double>;
using disk_f = floe::disk2d<float>;
using sphere_d = floe::sphere3d<double>;
using sphere_f = floe::sphere3d<float>;
using hertz = floe::contact::hertz;
using no_contact = floe::contact::no_contact;
using pbond = floe::bond::parallel_bond;
using no_bond = floe::bond::no_bond;
using verlet = floe::integrate::velocity_verlet;
using euler = floe::integrate::symplectic_euler;

using kind = floe::scene::test_kind;

/// Untimed steps before timing: a few hundred in 2D; fewer for the larger 3D beams, whose steps
/// cost up to tens of ms, so that each benchmark's set-up stays within a few seconds.
[[nodiscard]] std::size_t warm_up(int dim, std::size_t particles) {
    if (dim == 2) return 300;
    return particles > 20000 ? 60 : 200;
}

/// Tool speed, m/s.
inline constexpr double tool_speed = 0.02;

template <class Dim>
[[nodiscard]] Dim specimen_dimension(kind k) {
    using S = typename Dim::scalar;
    if constexpr (Dim::dim == 2) return Dim(S(floe::scene::paper_specimen(k, 0.01).thickness));
    else return Dim{};
}

template <class Contact>
[[nodiscard]] Contact make_contact() {
    if constexpr (std::is_same_v<Contact, hertz>) return hertz{{.restitution = 0.3, .friction = 0.015}};
    else return Contact{};
}

template <class Bond>
[[nodiscard]] Bond make_bond() {
    if constexpr (std::is_same_v<Bond, pbond>)
        return pbond{{.youngs_modulus = 1e9,
                      .stiffness_ratio = 2.0,
                      .radius_factor = 1.0,
                      .tensile_strength = 1e6,
                      .shear_strength = 0.0}};
    else return Bond{};
}

/// Builds and bonds the specimen of kind `k` at diameter `d` in `sim` and sets the time step.
/// Returns the bond count.
template <class Sim>
std::size_t build_test(Sim& sim, kind k, double d) {
    using S = typename Sim::scalar;
    auto spec = floe::scene::paper_specimen(k, d);
    spec.speed = tool_speed;
    spec.material = sim.add_material({S(920), S(1e9), S(0.3)});
    spec.tool_material = spec.material;
    const auto sp = floe::scene::build_specimen(sim, spec);
    const std::size_t bonds = floe::scene::bond_specimen(sim, sp);
    // forced: float cannot resolve the pin's slow step (simulation::check_resolution); the
    // benchmark times the kernels, not the physics
    sim.set_time_step(floe::scene::paper_time_step(sim), floe::time_step_check::force);
    return bonds;
}

/// The threads argument; false (and the benchmark skipped) when there are not that many.
template <class Sim>
[[nodiscard]] bool threads_available(benchmark::State& state, std::int64_t n) {
    if (n < 1 || static_cast<std::uint64_t>(n) > Sim::available_threads()) {
        state.SkipWithError("fewer threads available than asked for");
        return false;
    }
    return true;
}

/// A built and warmed-up scene, kept for the next call that asks for the same one. Google
/// Benchmark calls a benchmark function several times (to size the iteration count, once per
/// repetition) and the thread counts of one scene follow each other, so the set-up runs once
/// per scene and every call starts from a copy of the same state. One scene is kept at a time.
template <class Sim>
struct cached_scene {
    const Sim* sim = nullptr;
    std::size_t bonds = 0;
};

/// The cached scene of simulation type `Sim` and `key`, made by `build(sim)` (which returns the
/// bond count) on a miss; `make` constructs the empty simulation.
template <class Sim, class Make, class Build>
cached_scene<Sim> scene_for(const std::array<std::int64_t, 3>& key, Make&& make, Build&& build) {
    static_assert(std::is_copy_constructible_v<Sim>, "the benchmarks copy a built scene");
    struct slot {
        std::type_index type = typeid(void);
        std::array<std::int64_t, 3> key{};
        std::shared_ptr<void> sim;
        std::size_t bonds = 0;
    };
    static slot cache;
    if (!cache.sim || cache.type != std::type_index(typeid(Sim)) || cache.key != key) {
        cache.sim.reset(); // free the old scene before building the new one
        std::shared_ptr<Sim> sim = make();
        cache.bonds = build(*sim);
        cache.sim = std::move(sim);
        cache.type = typeid(Sim);
        cache.key = key;
    }
    return {static_cast<const Sim*>(cache.sim.get()), cache.bonds};
}

/// The loaded specimen of kind `k` at d = `d_um` micrometres; a model with `field::water` has its
/// water line 1 km below.
template <class Dim, class Contact, class... Options>
auto loaded_specimen(kind k, std::int64_t d_um) {
    using sim_t = floe::simulation<floe::model<Dim, Contact, pbond, verlet, Options...>>;
    return scene_for<sim_t>(
        {std::int64_t(k), d_um, 0},
        [k] { return std::make_unique<sim_t>(specimen_dimension<Dim>(k), make_contact<Contact>(), make_bond<pbond>()); },
        [k, d_um](sim_t& sim) {
            if constexpr ((std::is_same_v<Options, floe::field::water> || ...))
                sim.template field<floe::field::water>() = floe::field::water({.level = -1e3});
            const std::size_t bonds = build_test(sim, k, double(d_um) * 1e-6);
            sim.step(warm_up(Dim::dim, sim.particles().size()));
            return bonds;
        });
}

template <class Dim, class Contact, class... Options>
void specimen_step(benchmark::State& state, kind k) {
    using sim_t = floe::simulation<floe::model<Dim, Contact, pbond, verlet, Options...>>;
    if (!threads_available<sim_t>(state, state.range(1))) return;
    const auto scene = loaded_specimen<Dim, Contact, Options...>(k, state.range(0));
    sim_t sim = *scene.sim;
    const std::size_t bonds = scene.bonds;
    const std::size_t n = sim.particles().size();
    sim.set_threads(static_cast<unsigned>(state.range(1)));

    for (auto _ : state) {
        sim.step();
        benchmark::ClobberMemory();
    }
    const auto it = static_cast<double>(state.iterations());
    state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(n));
    state.counters["bond_steps_per_s"] = benchmark::Counter(it * double(bonds), benchmark::Counter::kIsRate);
    state.counters["particles"] = floe_bench::count(double(n));
    state.counters["bonds"] = floe_bench::count(double(bonds));
    state.counters["contacts"] = floe_bench::count(double(sim.contact_count()));
    state.counters["broken"] = floe_bench::count(double(sim.breaks().size()));
}

template <class Dim, class Contact>
void bending_step(benchmark::State& state) {
    specimen_step<Dim, Contact>(state, kind::bending);
}

template <class Dim>
void bending_step_fields(benchmark::State& state) {
    specimen_step<Dim, hertz, floe::field::water, floe::field::walls<hertz>>(state, kind::bending);
}

template <class Dim>
void compression_step(benchmark::State& state) {
    specimen_step<Dim, hertz>(state, kind::compression);
}

template <class Dim, class Bond, class Integrator>
void box_step(benchmark::State& state) {
    using sim_t = floe::simulation<floe::model<Dim, hertz, Bond, Integrator>>;
    const auto scene = scene_for<sim_t>(
        {state.range(0), state.range(1), 0},
        [] { return std::make_unique<sim_t>(floe_bench::make_dimension<Dim>(), make_contact<hertz>(), make_bond<Bond>()); },
        [&state](sim_t& s) {
            s.add_material({});
            const std::size_t free = floe_bench::add_dense_pack(s, state.range(0), true);
            if (state.range(1) != 0) {
                typename sim_t::vector g = sim_t::vector::Zero();
                g[1] = typename Dim::scalar(-9.81);
                s.set_gravity(g);
            }
            s.set_time_step_fraction(0.2);
            s.step(2);
            return free; // held in `bonds`: the box has none
        });
    sim_t sim = *scene.sim;
    const std::size_t free = scene.bonds;

    for (auto _ : state) {
        sim.step();
        benchmark::ClobberMemory();
    }
    state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(free));
    state.counters["particles"] = floe_bench::count(double(free));
    state.counters["contacts"] = floe_bench::count(double(sim.contact_count()));
}

/// Calls between two restores of the bond history in `bond_kernel`.
inline constexpr std::int64_t restore_every = 16;

template <class Dim>
void bond_kernel(benchmark::State& state) {
    using S = typename Dim::scalar;
    const auto scene = loaded_specimen<Dim, hertz>(kind::bending, state.range(0));
    auto sim = *scene.sim;
    const std::size_t bonds = scene.bonds;

    auto& p = sim.particles();
    auto& bs = sim.bonds();
    using store_t = std::remove_reference_t<decltype(bs)>;
    // the law's history (normal force, shear force and moment components, 3D axis)
    std::vector<std::span<S>> history;
    for (int k = 0; k < store_t::history_count; ++k) history.push_back(bs.history(k));
    std::vector<std::vector<S>> saved;
    for (const auto& h : history) saved.emplace_back(h.begin(), h.end());
    const auto restore = [&] {
        for (std::size_t c = 0; c < history.size(); ++c) std::copy(saved[c].begin(), saved[c].end(), history[c].begin());
        p.clear_forces();
    };

    const auto dt = static_cast<S>(sim.time_step());
    std::size_t broken = 0;
    const auto on_break = [&broken](std::size_t, floe::bond::break_mode, S, S) { ++broken; };
    std::int64_t since = 0;
    for (auto _ : state) {
        if (since == restore_every) {
            state.PauseTiming();
            restore();
            since = 0;
            state.ResumeTiming();
        }
        floe::detail::bond_forces(p, bs, sim.bond(), dt, on_break);
        benchmark::ClobberMemory();
        ++since;
    }
    if (broken != 0) state.SkipWithError("a bond broke during timing");
    state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(bonds));
    state.counters["bonds"] = floe_bench::count(double(bonds));
    state.counters["particles"] = floe_bench::count(double(p.size()));
}

/// d in micrometres and threads, for the specimen steps.
void specimen_args(benchmark::internal::Benchmark* b, std::initializer_list<std::int64_t> d_um) {
    b->ArgNames({"d_um", "nthreads"});
    for (const auto d : d_um)
        for (const std::int64_t t : {1, 2}) b->Args({d, t});
    b->Unit(benchmark::kMicrosecond)->UseRealTime();
}

void bending_2d(benchmark::internal::Benchmark* b) { specimen_args(b, {10000, 5000, 2500}); }
void bending_3d(benchmark::internal::Benchmark* b) { specimen_args(b, {10000, 5000}); }
void compression_2d(benchmark::internal::Benchmark* b) { specimen_args(b, {2500}); }
void fields_2d(benchmark::internal::Benchmark* b) { specimen_args(b, {5000, 2500}); }

/// Box sizes and gravity; `largest` is the biggest n.
void box_args(benchmark::internal::Benchmark* b, std::int64_t largest) {
    b->ArgNames({"n", "gravity"});
    for (std::int64_t n = 10000; n <= largest; n *= 10)
        for (const std::int64_t g : {0, 1}) b->Args({n, g});
    b->Unit(benchmark::kMicrosecond);
}

void box_2d(benchmark::internal::Benchmark* b) { box_args(b, 1000000); }
void box_3d(benchmark::internal::Benchmark* b) { box_args(b, 100000); }
/// Integrator comparison: gravity off, up to 10^5.
void box_integrator(benchmark::internal::Benchmark* b) {
    b->ArgNames({"n", "gravity"});
    for (const std::int64_t n : {10000, 100000}) b->Args({n, 0});
    b->Unit(benchmark::kMicrosecond);
}

BENCHMARK_TEMPLATE(bending_step, disk_d, hertz)->Apply(bending_2d);
BENCHMARK_TEMPLATE(bending_step, disk_f, hertz)->Apply(bending_2d);
BENCHMARK_TEMPLATE(bending_step, sphere_d, hertz)->Apply(bending_3d);
BENCHMARK_TEMPLATE(bending_step, sphere_f, hertz)->Apply(bending_3d);
BENCHMARK_TEMPLATE(compression_step, disk_d)->Apply(compression_2d);
BENCHMARK_TEMPLATE(compression_step, disk_f)->Apply(compression_2d);

BENCHMARK_TEMPLATE(bending_step_fields, disk_d)->Apply(fields_2d);
BENCHMARK_TEMPLATE(bending_step, disk_d, no_contact)->Apply(bending_2d);
BENCHMARK_TEMPLATE(bending_step, sphere_d, no_contact)->Apply(bending_3d);

BENCHMARK_TEMPLATE(box_step, disk_d, no_bond, verlet)->Apply(box_2d);
BENCHMARK_TEMPLATE(box_step, disk_d, pbond, verlet)->Apply(box_2d);
BENCHMARK_TEMPLATE(box_step, sphere_d, no_bond, verlet)->Apply(box_3d);
BENCHMARK_TEMPLATE(box_step, sphere_d, pbond, verlet)->Apply(box_3d);
BENCHMARK_TEMPLATE(box_step, disk_d, no_bond, euler)->Apply(box_integrator);
BENCHMARK_TEMPLATE(box_step, sphere_d, no_bond, euler)->Apply(box_integrator);

BENCHMARK_TEMPLATE(bond_kernel, disk_d)->ArgName("d_um")->Arg(5000)->Arg(2500)->Unit(benchmark::kMicrosecond);
BENCHMARK_TEMPLATE(bond_kernel, disk_f)->ArgName("d_um")->Arg(5000)->Arg(2500)->Unit(benchmark::kMicrosecond);
BENCHMARK_TEMPLATE(bond_kernel, sphere_d)->ArgName("d_um")->Arg(10000)->Unit(benchmark::kMicrosecond);
BENCHMARK_TEMPLATE(bond_kernel, sphere_f)->ArgName("d_um")->Arg(10000)->Unit(benchmark::kMicrosecond);

} // namespace
