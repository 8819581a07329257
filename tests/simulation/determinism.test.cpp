// SPDX-License-Identifier: MIT
/// @file
/// Determinism of one fixed scene, the paper's bending beam at d = 20 mm broken by a fast pin:
/// a 64-bit FNV-1a hash of the simulation's whole state (every field its checkpoint holds:
/// particles, bonds and their histories, the break log, the neighbour list with the contacts'
/// tangential springs, the energy ledger, time and step) is the same on 1, 2 and 3 threads all
/// the way through the fracture, and a run written to a checkpoint at half way, read into a
/// fresh simulation and finished there (on the same or on another thread count) ends with the
/// hash of the run that never stopped. The runs are compared with each other only, never with
/// a stored hash, which any legitimate change of summation order would change; the hash is
/// shown to notice a single step and one ulp of the pin speed, so equal hashes mean equal bits.
#include "../support/test_support.hpp"

#include <floe/floe.hpp>
#include <floe/io/archive.hpp>
#include <floe/io/checkpoint.hpp>

#include <doctest/doctest.h>

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <random>
#include <string>
#include <vector>

namespace {

using Dim = floe::disk2d<double>;
template <class Energy>
using beam_model = floe::model<Dim, floe::contact::hertz, floe::bond::parallel_bond, floe::integrate::velocity_verlet,
                               Energy>;

/// Steps of each run: the pin at 0.5 m/s loads the beam for about 900 steps, a crack runs
/// through it over the next 300 (16 bonds), and the halves then move apart on the supports;
/// half way is in the middle of the fracture.
constexpr std::size_t run_steps = 2000;
/// The hashes are compared this many times along a run, not only at its end.
constexpr int legs = 8;
/// Bonds a run must have broken: the comparisons went through the fracture.
constexpr std::size_t fracture_breaks = 10;

/// The paper's beam at d = 20 mm, friction at the tools, pin at `speed`, on `threads` threads.
template <class Energy = floe::no_energy_tracking>
struct beam {
    floe::simulation<beam_model<Energy>> sim{
        Dim{floe_test::thickness}, floe::contact::hertz{{.restitution = 0.3, .friction = 0.3}},
        floe::bond::parallel_bond{{.youngs_modulus = 1e9, .tensile_strength = 1e6}}};
    explicit beam(unsigned threads = 1, double speed = 0.5) {
        auto spec = floe_test::specimen_of(floe::scene::test_kind::bending, 0.02);
        spec.speed = speed;
        spec.material = sim.add_material(floe_test::ice<double>());
        spec.tool_material = spec.material;
        const auto sp = floe::scene::build_specimen(sim, spec);
        floe::scene::bond_specimen(sim, sp);
        sim.set_time_step(0.5 * sim.critical_time_step());
        sim.set_threads(threads);
    }
};

/// FNV-1a, 64 bit, over the bytes of the simulation's checkpoint record.
template <class Sim>
std::uint64_t state_hash(const Sim& sim) {
    floe::io::byte_writer w;
    w(sim);
    std::uint64_t h = 14695981039346656037ull;
    for (const unsigned char b : w.bytes()) {
        h ^= b;
        h *= 1099511628211ull;
    }
    return h;
}

/// A checkpoint file of this process alone (ctest runs cases in parallel, builds side by side).
std::filesystem::path temp_file(const std::string& name) {
    return std::filesystem::temp_directory_path() /
           ("floe-determinism-" + std::to_string(std::random_device{}()) + "-" + name + ".ckpt");
}

/// The hash after `run_steps` of the beam on one thread, and after each leg.
template <class Energy = floe::no_energy_tracking>
std::vector<std::uint64_t> reference_hashes(std::size_t* broken = nullptr) {
    beam<Energy> b;
    std::vector<std::uint64_t> out;
    for (int leg = 0; leg < legs; ++leg) {
        b.sim.step(run_steps / legs);
        out.push_back(state_hash(b.sim));
    }
    if (broken) *broken = b.sim.breaks().size();
    return out;
}

/// What a restarted run ends with.
struct restart {
    std::uint64_t hash;
    std::size_t broken_at_checkpoint, broken;
};

/// Runs a beam from a checkpoint written after half the steps on `first` threads, read into a
/// fresh simulation (other laws' parameters, nothing in it) and finished on `second` threads.
template <class Energy>
restart restarted(unsigned first, unsigned second, const std::string& name) {
    const auto path = temp_file(name);
    beam<Energy> b(first);
    b.sim.step(run_steps / 2);
    floe::io::save_checkpoint(path, b.sim);
    floe::simulation<beam_model<Energy>> fresh{
        Dim{0.05}, floe::contact::hertz{{.restitution = 0.9, .friction = 0.0}},
        floe::bond::parallel_bond{{.youngs_modulus = 5e9, .tensile_strength = 3e6}}};
    floe::io::load_checkpoint(path, fresh);
    std::filesystem::remove(path);
    CHECK(state_hash(fresh) == state_hash(b.sim));
    fresh.set_threads(second); // not part of the state: a setting of the machine
    fresh.step(run_steps - run_steps / 2);
    CHECK(fresh.step_count() == run_steps);
    return {state_hash(fresh), b.sim.breaks().size(), fresh.breaks().size()};
}

} // namespace

TEST_SUITE("simulation") {

TEST_CASE("determinism: the beam's state hash is the same on 1 and 2 and 3 threads through fracture") {
    FLOE_TEST_SKIP_UNLESS(floe_test::has_openmp, "needs OpenMP (without it every run is on one thread)");
    std::size_t broken = 0;
    const auto one = reference_hashes(&broken);
    beam two(2), three(3);
    REQUIRE(two.sim.threads() == 2);
    REQUIRE(three.sim.threads() == 3);
    for (int leg = 0; leg < legs; ++leg) {
        CAPTURE(leg);
        two.sim.step(run_steps / legs);
        three.sim.step(run_steps / legs);
        CHECK(state_hash(two.sim) == one[std::size_t(leg)]);
        CHECK(state_hash(three.sim) == one[std::size_t(leg)]);
    }
    MESSAGE("bonds broken: " << broken);
    CHECK(broken > fracture_breaks);
    CHECK(two.sim.breaks().size() == broken);
}

TEST_CASE_TEMPLATE("determinism: a run restarted from a checkpoint at half way ends with the uninterrupted run's hash",
                   Energy, floe::no_energy_tracking, floe::track_energy) {
    std::size_t broken = 0;
    const auto whole = reference_hashes<Energy>(&broken);
    const auto r = restarted<Energy>(1, 1, "one");
    CHECK(r.hash == whole.back());
    CHECK(r.broken == broken);
    CHECK(broken > fracture_breaks);
    CHECK(r.broken_at_checkpoint > 0);      // the checkpoint holds a beam breaking ...
    CHECK(r.broken_at_checkpoint < broken); // ... and the resumed half broke bonds too
}

TEST_CASE("determinism: a checkpoint written on one thread and finished on three ends with the one-thread hash") {
    FLOE_TEST_SKIP_UNLESS(floe_test::has_openmp, "needs OpenMP (without it every run is on one thread)");
    const auto whole = reference_hashes();
    CHECK(restarted<floe::no_energy_tracking>(1, 3, "one-three").hash == whole.back());
    CHECK(restarted<floe::no_energy_tracking>(2, 1, "two-one").hash == whole.back());
}

TEST_CASE("determinism: the state hash notices one step and one ulp of the pin speed") {
    beam a, b, c(1, std::nextafter(0.5, 1.0));
    const auto start = state_hash(a.sim);
    CHECK(state_hash(b.sim) == start);
    CHECK(state_hash(c.sim) != start); // the pin's velocity is part of the state
    a.sim.step(1000);
    b.sim.step(1001);
    c.sim.step(1000);
    CHECK(state_hash(a.sim) != start);
    CHECK(state_hash(b.sim) != state_hash(a.sim));
    CHECK(state_hash(c.sim) != state_hash(a.sim));
}

} // TEST_SUITE
