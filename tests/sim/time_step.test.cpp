// SPDX-License-Identifier: MIT
/// @file
/// The time-step policy (sim/time_step.hpp) on its own: the refusals and their messages (a step
/// above the stable limit, a fraction of no limit, coordinates or drives the scalar cannot
/// resolve), that a forced step skips the checks and is remembered as forced, when the checks
/// are due again, and the stable limit of one bond between two equal particles against the
/// Gershgorin rows written out: translation k_n 2/m + k_t (2/m + 2 r / sqrt(m I)), rotation
/// k_t (2 r / sqrt(m I) + 2 r^2 / I) + k_r 2 / I, the limit 2 / sqrt of the larger.
#include <floe/bond/parallel_bond.hpp>
#include <floe/core/disk2d.hpp>
#include <floe/core/error.hpp>
#include <floe/sim/bond_state.hpp>
#include <floe/sim/time_step.hpp>
#include <floe/store/particle_store.hpp>

#include <doctest/doctest.h>

#include <cmath>
#include <limits>
#include <string>

namespace {

template <class S>
using dim = floe::disk2d<S>;
using policy = floe::sim::time_step_policy<double>;

/// One particle of radius r at x, moving (driven) at v along x when v is not zero.
template <class S>
floe::particle_store<dim<S>> one_particle(S x, S r, S v = S(0)) {
    floe::particle_store<dim<S>> p(dim<S>{S(0.07)});
    p.add_material({});
    floe::particle_spec<dim<S>> s;
    s.position = {x, S(0)};
    s.radius = r;
    if (v != S(0)) {
        s.motion = floe::motion::driven;
        s.velocity = {v, S(0)};
    }
    p.add(s);
    return p;
}

/// What `fn` throws as E, or "" when it does not throw.
template <class E, class Fn>
std::string refusal(Fn&& fn) {
    try {
        fn();
    } catch (const E& e) {
        return e.what();
    }
    return "";
}

} // namespace

TEST_SUITE("sim") {

TEST_CASE("sim time step: a step above the limit is refused with both numbers") {
    CHECK_NOTHROW(policy::require_stable(1e-6, 2e-6, "this scene"));
    CHECK_NOTHROW(policy::require_stable(2e-6, 2e-6, "this scene"));
    try {
        policy::require_stable(3e-6, 2e-6, "this scene; use a smaller step");
        FAIL("not refused");
    } catch (const floe::unstable_time_step& e) {
        CHECK(std::string(e.what()) == "time step 3e-06 s is above the stable limit 2e-06 s of this scene; use a smaller step");
        CHECK(e.requested() == 3e-6);
        CHECK(e.limit() == 2e-6);
    }
}

TEST_CASE("sim time step: a fraction needs a finite limit") {
    CHECK(policy::fraction_of(0.5, 4e-6) == 2e-6);
    CHECK(refusal<floe::invalid_argument>([] { (void)policy::fraction_of(0.5, std::numeric_limits<double>::infinity()); }) ==
          "the scene has no interaction to derive a time step from; give it in seconds");
}

TEST_CASE("sim time step: float far from the origin is refused with the spacing it has there") {
    const auto far = one_particle<float>(1e4f, 1e-3f);
    CHECK(refusal<floe::invalid_argument>([&] { floe::sim::time_step_policy<float>::check_resolution(far, 1e-6); }) ==
          "coordinates near 10000 m are 0.000976562 m apart in this scalar, more than 1e-3 of the smallest radius "
          "(0.001 m): move the scene to the origin or use double");
    const auto near = one_particle<float>(1.0f, 1e-3f);
    CHECK_NOTHROW(floe::sim::time_step_policy<float>::check_resolution(near, 1e-6));
}

TEST_CASE("sim time step: a drive must move more than 100 spacings and less than half a radius a step") {
    const auto slow = one_particle<float>(0.5f, 1e-3f, 1e-6f);
    const auto slow_msg =
        refusal<floe::invalid_argument>([&] { floe::sim::time_step_policy<float>::check_resolution(slow, 1e-6); });
    CHECK(slow_msg.find("driven particle 0 moves 1e-12 m a step, under 100 coordinate spacings") == 0);
    const auto fast = one_particle<double>(0.5, 1e-3, 1.0);
    CHECK(refusal<floe::invalid_argument>([&] { policy::check_resolution(fast, 1e-3); }) ==
          "driven particle 0 moves 1 of its radius a step (1 m/s at a time step of 0.001 s); the step's guard allows "
          "half a radius: at most 0.5 m/s at this step");
    CHECK_NOTHROW(policy::check_resolution(fast, 1e-4)); // a tenth of a radius, in double
}

TEST_CASE("sim time step: a forced step skips the checks and is remembered as forced") {
    const auto fast = one_particle<double>(0.5, 1e-3, 1.0);
    policy p;
    int limits = 0;
    const auto limit = [&] {
        ++limits;
        return 1e-6;
    };
    CHECK_THROWS_AS(p.accept(fast, 1e-3, floe::time_step_check::enforce, limit), floe::invalid_argument);
    CHECK_THROWS_AS(p.accept(fast, -1.0, floe::time_step_check::force, limit), floe::invalid_argument);
    CHECK_NOTHROW(p.accept(fast, 1e-3, floe::time_step_check::force, limit));
    CHECK(limits == 0); // no estimate for a forced step
    CHECK(p.check() == floe::time_step_check::force);
    CHECK_THROWS_AS(p.accept(fast, 1e-5, floe::time_step_check::enforce, limit), floe::unstable_time_step);
    CHECK(limits == 1);
    CHECK(p.accept_fraction(fast, 0.5, limit) == 0.5e-6);
    CHECK(p.check() == floe::time_step_check::enforce);
    CHECK_THROWS_AS((void)p.accept_fraction(fast, 1.5, limit), floe::invalid_argument);
}

TEST_CASE("sim time step: the checks are due again after the scene grew under a checked step") {
    const auto still = one_particle<double>(0.5, 1e-3);
    policy p;
    p.set(floe::time_step_check::enforce);
    CHECK_FALSE(p.recheck_due());
    p.scene_edited();
    CHECK(p.recheck_due());
    const auto message = refusal<floe::unstable_time_step>([&] { p.recheck(still, 2e-6, [] { return 1e-6; }); });
    CHECK(message.find("of the scene as it is now (particles or bonds were added after set_time_step)") !=
          std::string::npos);
    CHECK(p.recheck_due()); // still due: it was refused
    p.recheck(still, 1e-6, [] { return 1e-6; });
    CHECK_FALSE(p.recheck_due());
    p.set(floe::time_step_check::force);
    p.scene_edited();
    CHECK_FALSE(p.recheck_due()); // a forced step is not checked again
}

TEST_CASE("sim time step: nothing coupled has no limit and one bond has its closed form") {
    floe::particle_store<dim<double>> p(dim<double>{0.07});
    p.add_material({920.0, 1e9, 0.3});
    floe::particle_spec<dim<double>> s;
    s.radius = 0.005;
    p.add(s);
    s.position = {0.01, 0.0};
    p.add(s);
    policy t;
    t.begin(p.size());
    CHECK(t.limit() == std::numeric_limits<double>::infinity());

    const floe::bond::parallel_bond law{{.youngs_modulus = 1e9, .tensile_strength = 1e6}};
    floe::sim::bond_state<dim<double>, floe::bond::parallel_bond> bonds;
    bonds.add(p, law, 0, 1);
    t.begin(p.size());
    t.add_bonds(p, bonds.store, law);
    const auto k = law.stiffness<2>(bonds.store.constants_of(0).data());
    const double m = p.mass()[0], inertia = p.inertia()[0], r = 0.005;
    // translation: the normal and the tangential spring; rotation: the tangential spring's arms
    // and the bending spring (Gershgorin rows of the two-particle system)
    const double g = 1.0 / std::sqrt(m), h = r / std::sqrt(inertia);
    const double trans = k.normal * g * 2.0 * g + k.tangential * g * 2.0 * (g + h);
    const double rot = k.tangential * h * 2.0 * (g + h) + k.rotational * 2.0 / inertia;
    const double expected = std::min(2.0 / std::sqrt(trans), 2.0 / std::sqrt(rot));
    CHECK(t.limit() == doctest::Approx(expected).epsilon(1e-12));
}

} // TEST_SUITE
