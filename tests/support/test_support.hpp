// SPDX-License-Identifier: MIT
/// @file
/// Small helpers shared by the test sources: the dimension policies of the tests, analytic
/// masses (written out here, not taken from the library, so tests compare against them), and
/// the gathered positions the neighbour lists take.
#pragma once

#include "bond_fields.hpp"

#include <floe/floe.hpp>

#include <array>
#include <cmath>
#include <numbers>
#include <span>

namespace floe_test {

/// Disk thickness h_d of the 2D tests, m (the paper's ice sheet).
inline constexpr double thickness = 0.07;

/// disk2d{0.07} or sphere3d{}.
template <class Dim>
[[nodiscard]] Dim make_dimension() {
    if constexpr (Dim::dim == 2) return Dim(typename Dim::scalar(thickness));
    else return Dim{};
}

/// Sea ice of the paper's Table 1: rho = 920 kg/m^3, E = 1 GPa, nu = 0.3.
template <class S>
[[nodiscard]] floe::material<S> ice() {
    return {S(920), S(1e9), S(0.3)};
}

/// m = rho h pi r^2 (disk) or (4/3) pi r^3 rho (sphere), kg.
template <class Dim>
[[nodiscard]] double analytic_mass(double density, double r) {
    constexpr double pi = std::numbers::pi;
    if constexpr (Dim::dim == 2) return density * thickness * pi * r * r;
    else return 4.0 / 3.0 * pi * r * r * r * density;
}

/// I = m r^2 / 2 (disk) or (2/5) m r^2 (sphere), kg m^2.
template <class Dim>
[[nodiscard]] double analytic_inertia(double m, double r) {
    if constexpr (Dim::dim == 2) return 0.5 * m * r * r;
    else return 0.4 * m * r * r;
}

/// A vector along x (or any axis k) of the dimension's vector type.
template <class Dim>
[[nodiscard]] typename Dim::vector axis_vector(int k, double length) {
    typename Dim::vector v = Dim::vector::Zero();
    v[k] = typename Dim::scalar(length);
    return v;
}

/// The positions of a store as the neighbour lists take them.
template <class Store>
[[nodiscard]] auto positions(const Store& p) {
    std::array<std::span<const typename Store::scalar>, Store::dim> x;
    for (int k = 0; k < Store::dim; ++k) x[k] = p.x(k);
    return x;
}

/// |a - b| / |b|, or |a| when b = 0.
[[nodiscard]] inline double rel_err(double a, double b) {
    return b != 0.0 ? std::abs(a - b) / std::abs(b) : std::abs(a);
}

/// One free particle of radius r at x = x0 between two fixed ones, all pressed together by
/// delta0 at x0 = 0, on the x axis: with Hooke contacts a harmonic oscillator of stiffness 2 k.
/// Returns the free particle's id.
template <class Sim>
floe::particle_id add_pressed_particle(Sim& sim, double r, double delta0, double x0) {
    using Dim = typename Sim::dimension;
    floe::particle_spec<Dim> p;
    p.radius = r;
    p.motion = floe::motion::fixed;
    p.position = Dim::vector::Zero();
    p.position[0] = -(2 * r - delta0);
    sim.add_particle(p);
    p.position[0] = 2 * r - delta0;
    sim.add_particle(p);
    p.motion = floe::motion::free;
    p.position[0] = x0;
    return sim.add_particle(p);
}

/// The paper's specimen of the given kind at particle diameter d (`floe::scene::paper_specimen`),
/// in 3D stacked as `packing`.
[[nodiscard]] inline floe::scene::specimen_spec specimen_of(floe::scene::test_kind kind, double d,
                                                           floe::scene::stacking packing = floe::scene::stacking::hcp) {
    auto spec = floe::scene::paper_specimen(kind, d);
    spec.packing = packing;
    return spec;
}

/// Whether the tests were compiled with OpenMP: without it a simulation runs on one thread, and
/// a test that compares thread counts has nothing to compare (`FLOE_TEST_SKIP_UNLESS`).
#ifdef _OPENMP
inline constexpr bool has_openmp = true;
#else
inline constexpr bool has_openmp = false;
#endif

} // namespace floe_test

/// In a test case: unless `condition` holds, ends the case at once with a MESSAGE that begins
/// "floe_test: skipped:" and says `why` (a string literal). ctest reports such a case as
/// skipped, not passed: tests/CMakeLists.txt gives the discovered cases that text as their
/// SKIP_REGULAR_EXPRESSION. doctest's own `* doctest::skip()` decorator does not serve: doctest
/// 2.4 leaves a case it skips out of `--list-test-cases`, so ctest would never learn of it, and
/// the summary of a one-case run counts every other case as "skipped" too.
#define FLOE_TEST_SKIP_UNLESS(condition, why)                                                     \
    do {                                                                                          \
        if (!(condition)) {                                                                       \
            MESSAGE("floe_test: skipped: " why);                                                  \
            return;                                                                               \
        }                                                                                         \
    } while (false)
