// SPDX-License-Identifier: MIT
// The examples' memory estimate (examples/common/scene_size.hpp) against the heap that built and
// stepping scenes of the examples' model hold (glibc's mallinfo2: bytes in use, arena and mmap):
// the estimate must not be below it, nor so far above that it refuses scenes that would fit.
// Under AddressSanitizer the heap is the sanitizer's, so the test is skipped there.
#include "../../examples/common/scene_size.hpp"
#include "../support/test_support.hpp"

#include <floe/floe.hpp>

#include <doctest/doctest.h>

#include <malloc.h>

#include <string>

namespace {

#if defined(__SANITIZE_ADDRESS__)
constexpr bool sanitized = true;
#else
constexpr bool sanitized = false;
#endif

// the estimate holds the peak of building too; at most this much over what a running scene holds
constexpr double loose = 2.5;

[[nodiscard]] double heap_in_use() {
    const auto m = mallinfo2();
    return double(m.uordblks) + double(m.hblkhd);
}

/// The heap of the examples' model with the specimen `spec` built, bonded and stepped, bytes.
template <class Dim>
double heap_of(Dim dim, const floe::scene::specimen_spec& spec_in) {
    using model = floe::model<Dim, floe::contact::hertz, floe::bond::parallel_bond, floe::integrate::velocity_verlet,
                              floe::track_energy>;
    const double before = heap_in_use();
    floe::simulation<model> sim{dim, floe::contact::hertz{{.restitution = 0.3, .friction = 0.015}},
                                floe::bond::parallel_bond{{.youngs_modulus = 1e9, .tensile_strength = 1e6}}};
    auto spec = spec_in;
    spec.material = sim.add_material({920.0, 1e9, 0.3});
    spec.tool_material = spec.material;
    const auto sp = floe::scene::build_specimen(sim, spec);
    floe::scene::bond_specimen(sim, sp);
    sim.set_time_step(0.5 * sim.critical_time_step());
    sim.step(200);
    return heap_in_use() - before;
}

template <class Dim>
void check_estimate(Dim dim, floe::scene::test_kind kind, double d) {
    const auto spec = floe_test::specimen_of(kind, d);
    const double heap = heap_of(dim, spec);
    const auto size = run::estimate_size(spec, Dim::dim);
    MESSAGE(Dim::dim << "D, d = " << d << ": " << size.particles << " particles, heap " << heap / 1e6
                     << " MB, estimate " << size.bytes / 1e6 << " MB");
    CHECK(size.bytes >= heap);
    CHECK(size.bytes <= loose * heap);
}

} // namespace

TEST_SUITE("examples") {
    TEST_CASE("scene size: the memory estimate covers the heap of 2D and 3D specimen scenes" *
              doctest::skip(sanitized)) {
        check_estimate(floe::disk2d<double>{0.07}, floe::scene::test_kind::bending, 0.0025);
        check_estimate(floe::disk2d<double>{0.1}, floe::scene::test_kind::compression, 0.0025);
        check_estimate(floe::sphere3d<double>{}, floe::scene::test_kind::bending, 0.01);
        check_estimate(floe::sphere3d<double>{}, floe::scene::test_kind::compression, 0.01);
    }

    TEST_CASE("scene size: a scene far beyond the machine is refused with its numbers") {
        floe::scene::specimen_spec spec;
        spec.d = 1e-5;
        const auto size = run::estimate_size(spec, 2);
        CHECK(size.particles == doctest::Approx(5.66e8).epsilon(0.01)); // 70000 per row x 8083 rows
        try {
            run::require_fits(size, 24e9, "--d 1e-05");
            FAIL("a 1e3 GB scene fits 24 GB");
        } catch (const std::invalid_argument& e) {
            const std::string what = e.what();
            CHECK(what.find("--d 1e-05 gives ~5.7e+08 particles") != std::string::npos);
            CHECK(what.find("this machine has 24 GB") != std::string::npos);
            CHECK(what.find("--force-size") != std::string::npos);
        }
        CHECK_NOTHROW(run::require_fits(run::estimate_size(floe::scene::specimen_spec{}, 2), 24e9, "--d 0.01"));
        CHECK(run::machine_memory() > 0.0);
    }
}
