// SPDX-License-Identifier: MIT
// What the specimen examples say about a run (examples/common/specimen_report.hpp): a run that
// ended at its limit reports no strength, only a lower bound; a run that failed but gave no E_s
// names the cause its curve shows; error lines stay valid UTF-8 whatever they quote.
#include "../../examples/common/specimen_report.hpp"

#include <doctest/doctest.h>

#include <string>
#include <vector>

namespace {

using floe::measure::curve_point;

/// A report of the paper's beam (l = 0.5 m, h = b = 0.07 m) with the curve `loads` sampled at
/// 1e-4 s and 0.2 um of travel each.
run::report report_of(const std::vector<double>& loads, bool failed, std::size_t broken_at_start = 0) {
    run::report r;
    r.in.kind = floe::scene::test_kind::bending;
    r.in.test.sample_interval = 1e-4;
    r.specimen.spec.span = 0.5;
    r.specimen.h = 0.07;
    r.specimen.b = 0.07;
    r.dt = 1e-6;
    r.dt_critical = 2e-6;
    for (std::size_t k = 0; k < loads.size(); ++k)
        r.outcome.curve.push_back({1e-4 * double(k + 1), 2e-7 * double(k + 1), 1e-7 * double(k + 1), loads[k],
                                   k == 0 ? broken_at_start : broken_at_start + k});
    r.outcome.failed = failed;
    r.outcome.end = failed ? floe::measure::test_end::failed : floe::measure::test_end::travel_limit;
    r.outcome.result = floe::measure::analyse(r.specimen, r.outcome.curve);
    return r;
}

bool has(const std::string& s, const std::string& part) { return s.find(part) != std::string::npos; }

} // namespace

TEST_SUITE("examples") {
    TEST_CASE("report: a run without failure has a null strength and E_s and a lower bound") {
        auto r = report_of({10, 20, 30, 40, 50, 60, 70, 80}, false);
        const std::string j = cli::to_json(r);
        CHECK(has(j, "\"failed\": false"));
        CHECK(has(j, "\"end\": \"travel_limit\""));
        CHECK(has(j, "\"sigma_f\": null"));
        CHECK(has(j, "\"E_s\": null"));
        CHECK(has(j, "\"first_break_time\": null"));
        // the lower bound is the stress at the largest load, 3 P l / (2 b h^2)
        const double bound = 1.5 * 80 * 0.5 / (0.07 * 0.07 * 0.07);
        CHECK(cli::strength_lower_bound(r) == doctest::Approx(bound));
        CHECK(has(j, fmt::format("\"sigma_f_lower_bound\": {:.9g}", bound)));
    }

    TEST_CASE("report: a failed run's JSON has its strength and no lower bound") {
        const auto r = report_of({5, 10, 20, 30, 40, 50, 60, 70, 80, 90, 100, 30}, true);
        REQUIRE(r.outcome.result.modulus > 0.0);
        const std::string j = cli::to_json(r);
        CHECK(has(j, fmt::format("\"sigma_f\": {:.9g}", r.outcome.result.strength)));
        CHECK(has(j, "\"sigma_f_lower_bound\": null"));
    }

    TEST_CASE("report: a failed run without E_s names what its curve shows") {
        // the first sample already above A: the sampling is too coarse
        CHECK(has(cli::no_modulus_reason(report_of({90, 100, 20}, true)), "--sample 0.0001 s is too coarse"));
        // nothing between A and B
        CHECK(has(cli::no_modulus_reason(report_of({1, 100, 20}, true)), "only 0 samples between 20% and 60%"));
        // no load at all
        CHECK(has(cli::no_modulus_reason(report_of({0, 0, 0}, true)), "the tool never pressed on the specimen"));
        // bonds broken before the first sample are said; the step is not blamed when it is stable
        const auto broken = cli::no_modulus_reason(report_of({90, 100, 20}, true, 12));
        CHECK(has(broken, "12 bonds broke before the first sample"));
        CHECK_FALSE(has(broken, "stable limit"));
        auto forced = report_of({90, 100, 20}, true);
        forced.dt = 4e-6;
        CHECK(has(cli::no_modulus_reason(forced), "above the stable limit 2e-06 s"));
    }

    TEST_CASE("report: printable escapes bytes outside valid UTF-8 and control characters") {
        CHECK(cli::printable("plain text") == "plain text");
        CHECK(cli::printable("\xFF\xFE{") == "\\xFF\\xFE{");
        CHECK(cli::printable("tab\there") == "tab\\x09here");
        CHECK(cli::printable("caf\xC3\xA9 \xE2\x82\xAC") == "caf\xC3\xA9 \xE2\x82\xAC"); // é and € pass
        CHECK(cli::printable("\xC3") == "\\xC3");                                    // a cut sequence
        CHECK(cli::printable("\xC0\xAF") == "\\xC0\\xAF");                            // an overlong '/'
        CHECK(cli::printable("\xED\xA0\x80") == "\\xED\\xA0\\x80");                   // a surrogate
    }
}
