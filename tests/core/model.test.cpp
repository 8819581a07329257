// SPDX-License-Identifier: MIT
/// @file
/// `floe::model` (core/model.hpp): the bundle hands each policy back under its name, the scalar
/// is the dimension's (so a float build stays float), the integrator and the energy ledger
/// default to velocity Verlet and off, and the two ledger policies say what they are. The
/// concept checks that refuse a wrong policy are compile-only and live in tests/static/.
#include <floe/bond/no_bond.hpp>
#include <floe/bond/parallel_bond.hpp>
#include <floe/contact/hertz.hpp>
#include <floe/contact/hooke.hpp>
#include <floe/core/disk2d.hpp>
#include <floe/core/model.hpp>
#include <floe/core/sphere3d.hpp>
#include <floe/integrate/symplectic_euler.hpp>
#include <floe/integrate/velocity_verlet.hpp>

#include <doctest/doctest.h>

#include <type_traits>

namespace {

using defaulted = floe::model<floe::disk2d<float>, floe::contact::hertz, floe::bond::no_bond>;
static_assert(std::is_same_v<defaulted::dimension, floe::disk2d<float>>);
static_assert(std::is_same_v<defaulted::contact_law, floe::contact::hertz>);
static_assert(std::is_same_v<defaulted::bond_law, floe::bond::no_bond>);
static_assert(std::is_same_v<defaulted::integrator, floe::integrate::velocity_verlet>);
static_assert(std::is_same_v<defaulted::energy_tracking, floe::no_energy_tracking>);
static_assert(std::is_same_v<defaulted::scalar, float>);

using spelled = floe::model<floe::sphere3d<double>, floe::contact::hooke, floe::bond::parallel_bond,
                            floe::integrate::symplectic_euler, floe::track_energy>;
static_assert(std::is_same_v<spelled::dimension, floe::sphere3d<double>>);
static_assert(std::is_same_v<spelled::contact_law, floe::contact::hooke>);
static_assert(std::is_same_v<spelled::bond_law, floe::bond::parallel_bond>);
static_assert(std::is_same_v<spelled::integrator, floe::integrate::symplectic_euler>);
static_assert(std::is_same_v<spelled::energy_tracking, floe::track_energy>);
static_assert(std::is_same_v<spelled::scalar, double>);

static_assert(floe::track_energy::enabled);
static_assert(!floe::no_energy_tracking::enabled);

} // namespace

TEST_SUITE("core") {

TEST_CASE("model: the bundle names its policies and takes the dimension's scalar") {
    // the checks are the static_asserts above; this case puts them on the ctest list
    CHECK(std::is_same_v<defaulted::scalar, float>);
    CHECK(std::is_same_v<spelled::integrator, floe::integrate::symplectic_euler>);
}

} // TEST_SUITE
