// SPDX-License-Identifier: MIT
// The step loop allocates nothing once the scene is built and the neighbour list is warm: a
// counting global operator new watches 1000 steps of the loaded bending beam and of a granular
// box (which rebuilds its neighbour list as it flows). The lists are double-buffered and grow
// with headroom, so the counting starts after a warm-up with forced rebuilds. The 2-thread
// cases need OpenMP and are reported skipped without it.
#include "../support/test_support.hpp"

#include <floe/floe.hpp>

#include <doctest/doctest.h>

#include <atomic>
#include <cstdlib>
#include <new>

namespace {
std::atomic<bool> counting{false};
std::atomic<long> allocations{0};
} // namespace

void* operator new(std::size_t n) {
    if (counting.load(std::memory_order_relaxed)) allocations.fetch_add(1, std::memory_order_relaxed);
    if (void* p = std::malloc(n ? n : 1)) return p;
    throw std::bad_alloc();
}
// new and delete are replaced together (malloc/free), which GCC cannot see from here
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"
#endif
// the nothrow forms too (std::stable_sort's temporary buffer uses them), so every operator
// new that memory can come from pairs with the free below
void* operator new(std::size_t n, const std::nothrow_t&) noexcept {
    if (counting.load(std::memory_order_relaxed)) allocations.fetch_add(1, std::memory_order_relaxed);
    return std::malloc(n ? n : 1);
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete(void* p, const std::nothrow_t&) noexcept { std::free(p); }
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic pop
#endif

namespace {
/// Steps with two forced neighbour rebuilds, so both of the list's double buffers are sized.
template <class Sim>
void warm_up(Sim& sim, std::size_t steps) {
    for (int k = 0; k < 3; ++k) {
        sim.step(steps);
        sim.refresh();
    }
    sim.step(steps);
}

template <class Sim>
long allocations_during(Sim& sim, std::size_t steps) {
    allocations = 0;
    counting = true;
    sim.step(steps);
    counting = false;
    return allocations.load();
}
} // namespace

namespace {
void loaded_beam_allocations(unsigned threads) {
    using model = floe::model<floe::disk2d<double>, floe::contact::hertz, floe::bond::parallel_bond>;
    floe::simulation<model> sim{floe::disk2d<double>{0.07}};
    sim.add_material({});
    floe::scene::specimen_spec spec;
    spec.d = 0.02;
    spec.speed = 0.05; // loaded, but no bond breaks yet (a break record allocates)
    const auto sp = floe::scene::build_specimen(sim, spec);
    floe::scene::bond_specimen(sim, sp);
    sim.set_time_step(0.5 * sim.critical_time_step());
    sim.set_threads(threads);
    warm_up(sim, 200);
    const long n = allocations_during(sim, 1000);
    REQUIRE(sim.breaks().empty());
    CHECK(n == 0);
}

void flowing_box_allocations(unsigned threads) {
    using model = floe::model<floe::disk2d<double>, floe::contact::hertz, floe::bond::no_bond>;
    floe::simulation<model> sim{floe::disk2d<double>{0.01}};
    sim.add_material({});
    floe::scene::granular_box_spec box;
    box.per_side = 12;
    box.speed = 2.0;
    floe::scene::add_granular_box(sim, box);
    sim.set_time_step(0.2 * sim.critical_time_step());
    sim.set_threads(threads);
    warm_up(sim, 2000);
    const auto builds = sim.neighbors().builds();
    const long n = allocations_during(sim, 1000);
    MESSAGE("neighbour rebuilds during the counted steps: " << sim.neighbors().builds() - builds);
    CHECK(sim.neighbors().builds() > builds);
    CHECK(n == 0);
}
} // namespace

TEST_CASE("allocation: no heap allocation in 1000 steps of the loaded bending beam") { loaded_beam_allocations(1); }

TEST_CASE("allocation: no heap allocation in 1000 steps of the loaded bending beam on 2 threads") {
    FLOE_TEST_SKIP_UNLESS(floe_test::has_openmp, "needs OpenMP (without it every run is on one thread)");
    loaded_beam_allocations(2);
}

TEST_CASE("allocation: no heap allocation in 1000 steps of a flowing granular box") { flowing_box_allocations(1); }

TEST_CASE("allocation: no heap allocation in 1000 steps of a flowing granular box on 2 threads") {
    FLOE_TEST_SKIP_UNLESS(floe_test::has_openmp, "needs OpenMP (without it every run is on one thread)");
    flowing_box_allocations(2);
}
