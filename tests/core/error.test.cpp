// SPDX-License-Identifier: MIT
/// @file
/// The parameter checks (core/error.hpp) that every law, scene and setter calls where a value
/// enters: each refuses NaN, infinities and the values outside its domain with a
/// `floe::invalid_argument` whose message names the parameter and shows the value, and lets the
/// edge of its domain through (0 for non-negative, both bounds of a range). And the error types
/// carry what they say they carry.
#include <floe/core/error.hpp>

#include <doctest/doctest.h>

#include <cstdint>
#include <limits>
#include <stdexcept>
#include <string>

namespace {

constexpr double not_a_number = std::numeric_limits<double>::quiet_NaN();
constexpr double infinity = std::numeric_limits<double>::infinity();

/// The message of the `floe::invalid_argument` that `f` throws; fails the test if it throws
/// nothing or something else.
template <class F>
std::string refusal(F&& f) {
    try {
        f();
    } catch (const floe::invalid_argument& e) {
        return e.what();
    } catch (...) {
        FAIL("threw something other than floe::invalid_argument");
    }
    FAIL("threw nothing");
    return {};
}

} // namespace

TEST_SUITE("core") {

TEST_CASE("error: require_positive refuses zero and negative and non-finite values naming the field") {
    for (const double bad : {0.0, -0.0, -1.5, -infinity, infinity, not_a_number}) {
        CAPTURE(bad);
        const std::string what = refusal([&] { floe::detail::require_positive("particle radius", bad); });
        CHECK(what.find("particle radius") != std::string::npos);
        CHECK(what.find("positive") != std::string::npos);
        CHECK(what.find("got " + floe::detail::format_value(bad)) != std::string::npos);
    }
    CHECK_NOTHROW(floe::detail::require_positive("radius", std::numeric_limits<double>::denorm_min()));
    CHECK_NOTHROW(floe::detail::require_positive("radius", 1e300));
    // integers and floats go through the same check
    CHECK_THROWS_WITH_AS(floe::detail::require_positive("steps", 0), doctest::Contains("steps"),
                         floe::invalid_argument);
    CHECK_THROWS_AS(floe::detail::require_positive("d", std::numeric_limits<float>::quiet_NaN()),
                    floe::invalid_argument);
}

TEST_CASE("error: require_non_negative lets zero through and refuses negative and non-finite values") {
    CHECK_NOTHROW(floe::detail::require_non_negative("speed", 0.0));
    CHECK_NOTHROW(floe::detail::require_non_negative("speed", -0.0));
    CHECK_NOTHROW(floe::detail::require_non_negative("speed", 2.0));
    for (const double bad : {-1e-300, -3.0, infinity, -infinity, not_a_number}) {
        CAPTURE(bad);
        const std::string what = refusal([&] { floe::detail::require_non_negative("max travel", bad); });
        CHECK(what.find("max travel") != std::string::npos);
        CHECK(what.find("non-negative") != std::string::npos);
    }
}

TEST_CASE("error: require_finite refuses NaN and both infinities only") {
    for (const double ok : {0.0, -5.0, 1e308}) CHECK_NOTHROW(floe::detail::require_finite("gravity", ok));
    for (const double bad : {infinity, -infinity, not_a_number}) {
        CAPTURE(bad);
        const std::string what = refusal([&] { floe::detail::require_finite("gravity", bad); });
        CHECK(what.find("gravity must be finite") != std::string::npos);
    }
}

TEST_CASE("error: require_in_range takes both bounds and refuses outside them and NaN with the bounds shown") {
    CHECK_NOTHROW(floe::detail::require_in_range("stop fraction", 0.0, 0.0, 1.0));
    CHECK_NOTHROW(floe::detail::require_in_range("stop fraction", 1.0, 0.0, 1.0));
    CHECK_NOTHROW(floe::detail::require_in_range("stop fraction", 0.5, 0.0, 1.0));
    for (const double bad : {-1e-12, 1.0 + 1e-12, not_a_number, infinity}) {
        CAPTURE(bad);
        const std::string what = refusal([&] { floe::detail::require_in_range("stop fraction", bad, 0.0, 1.0); });
        CHECK(what.find("stop fraction") != std::string::npos);
        CHECK(what.find("[0, 1]") != std::string::npos);
    }
}

TEST_CASE("error: values are shown to six significant digits") {
    CHECK(floe::detail::format_value(1.0 / 3.0) == "0.333333");
    CHECK(floe::detail::format_value(2.5e-7) == "2.5e-07");
    CHECK(floe::detail::format_value(not_a_number).find("nan") != std::string::npos);
}

TEST_CASE("error: the error types carry their step and particle and limits") {
    // an invalid_argument is a std::invalid_argument, caught by code that knows nothing of floe
    CHECK_THROWS_AS(throw floe::invalid_argument("x"), std::invalid_argument);
    const floe::unstable_time_step u("too large", 2e-6, 1e-6);
    CHECK(u.requested() == 2e-6);
    CHECK(u.limit() == 1e-6);
    CHECK(std::string(u.what()) == "too large");
    const floe::simulation_error s("non-finite", std::uint64_t(1) << 40, 77u);
    CHECK(s.step() == std::uint64_t(1) << 40);
    CHECK(s.particle() == 77u);
    CHECK_THROWS_AS(throw s, std::runtime_error);
}

} // TEST_SUITE
