// SPDX-License-Identifier: MIT
// The specimen examples' --drive options (examples/common/specimen_cli.hpp): constant by default,
// adaptive with its tuning knobs (with particle plates or platens), each refused with a one-line
// message naming it when it is not a number or below its bound; the drive's check of the step
// uses the top speed; the report's JSON says which drive ran.
#include "specimen_params.hpp"

#include <doctest/doctest.h>

#include <string>
#include <vector>

namespace {

using floe::measure::drive_mode;
using floe::scene::test_kind;

using floe_example_test::params_of;

/// The message of the usage error the options give, or "" when they are accepted.
std::string refusal(test_kind kind, std::vector<std::string> args) {
    try {
        (void)params_of(kind, std::move(args));
    } catch (const cli::usage_error& e) {
        return e.what();
    }
    return "";
}

} // namespace

TEST_SUITE("examples") {
    TEST_CASE("specimen options: --drive is constant by default and adaptive with its parameters") {
        const auto p = params_of(test_kind::bending, {});
        CHECK(p.test.drive.mode == drive_mode::constant);
        CHECK_FALSE(p.adaptive());
        CHECK(p.top_speed() == p.speed);
        const auto a = params_of(test_kind::bending, {"--drive", "adaptive", "--drive-max-factor", "8", "--drive-ramp",
                                                      "0.02", "--drive-slow-at", "0.9", "--drive-margin", "1.5",
                                                      "--drive-resume-below", "0.5", "--drive-settle", "0.02"});
        CHECK(a.adaptive());
        CHECK(a.test.drive.max_factor == 8.0);
        CHECK(a.test.drive.ramp_time == 0.02);
        CHECK(a.test.drive.slow_at == 0.9);
        CHECK(a.test.drive.margin == 1.5);
        CHECK(a.test.drive.resume_below == 0.5);
        CHECK(a.test.drive.settle_time == 0.02);
        CHECK(a.top_speed() == doctest::Approx(8 * a.speed));
        // the defaults are the library's
        const auto d = params_of(test_kind::compression, {"--drive", "adaptive"});
        CHECK(d.test.drive.max_factor == floe::measure::drive_options{}.max_factor);
        CHECK(d.test.drive.slow_at == floe::measure::drive_options{}.slow_at);
        CHECK(d.test.drive.resume_below == floe::measure::drive_options{}.resume_below);
        CHECK(d.test.drive.settle_time == floe::measure::drive_options{}.settle_time);
    }

    TEST_CASE("specimen options: bad --drive values are refused with a message naming the option") {
        const auto k = test_kind::bending;
        CHECK(refusal(k, {"--drive", "fast"}).find("--drive must be 'constant' or 'adaptive'") != std::string::npos);
        CHECK(refusal(k, {"--drive-max-factor", "nan"}).find("--drive-max-factor must be a finite number") !=
              std::string::npos);
        CHECK(refusal(k, {"--drive-max-factor", "-3"}).find("--drive-max-factor must be positive") != std::string::npos);
        CHECK(refusal(k, {"--drive-max-factor", "0.5"}).find("--drive-max-factor must be at least 1") !=
              std::string::npos);
        CHECK(refusal(k, {"--drive-ramp", "0"}).find("--drive-ramp must be positive") != std::string::npos);
        CHECK(refusal(k, {"--drive-slow-at", "1.2"}).find("--drive-slow-at must lie in (0, 1]") != std::string::npos);
        CHECK(refusal(k, {"--drive-margin", "0.8"}).find("--drive-margin must be at least 1") != std::string::npos);
        CHECK(refusal(k, {"--drive-resume-below", "0.99"}).find("--drive-resume-below must lie in [0, --drive-slow-at)") !=
              std::string::npos);
        CHECK(refusal(k, {"--drive-resume-below", "-0.1"}).find("--drive-resume-below must not be negative") !=
              std::string::npos);
        CHECK(refusal(k, {"--drive-resume-below", "0"}).empty());
        CHECK(refusal(k, {"--drive-settle", "0"}).find("--drive-settle must be positive") != std::string::npos);
        CHECK(refusal(test_kind::compression, {"--plates", "platen", "--drive", "adaptive"}).empty());
        CHECK(refusal(test_kind::compression, {"--plates", "platen"}).empty());
        CHECK(refusal(k, {"--drive", "adaptive", "--drive-max-factor", "1"}).empty());
    }

    TEST_CASE("specimen options: the drive's check of the time step uses the adaptive drive's top speed") {
        auto p = params_of(test_kind::bending, {"--drive", "adaptive", "--drive-max-factor", "100"});
        const double tool_r = p.spec().tool_radius;
        const double dt = 0.4 * tool_r / (100 * p.speed); // the top speed moves 0.4 of a radius a step
        CHECK_NOTHROW(run::check_drive(p, dt));
        CHECK_THROWS_WITH_AS(run::check_drive(p, 2 * dt), doctest::Contains("--drive-max-factor 100"),
                             floe::invalid_argument);
        p.test.drive.mode = drive_mode::constant;
        CHECK_NOTHROW(run::check_drive(p, 2 * dt)); // at the base speed alone it is resolved
    }

    TEST_CASE("specimen report: the JSON says which drive ran and its speeds") {
        run::report r;
        r.in = params_of(test_kind::bending, {"--drive", "adaptive"});
        r.outcome.drive.top_reached = 0.04;
        r.outcome.drive.base_since = 0.05;
        r.outcome.drive.base_utilisation = 0.97;
        r.outcome.speed_at_first_break = 0.002;
        const std::string j = cli::to_json(r);
        CHECK(j.find("\"drive\": \"adaptive\"") != std::string::npos);
        CHECK(j.find("\"drive_max_factor\": 20") != std::string::npos);
        CHECK(j.find("\"drive_top_speed\": 0.04") != std::string::npos);
        CHECK(j.find("\"drive_base_from\": 0.05") != std::string::npos);
        CHECK(j.find("\"speed_at_first_break\": 0.002") != std::string::npos);
        CHECK(j.find("\"simd\"") != std::string::npos);
        r.in = params_of(test_kind::bending, {});
        r.outcome = {};
        const std::string c = cli::to_json(r);
        CHECK(c.find("\"drive\": \"constant\"") != std::string::npos);
        CHECK(c.find("\"drive_base_from\": null") != std::string::npos);
    }
}
