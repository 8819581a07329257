// SPDX-License-Identifier: MIT
// The examples' runs end when the specimen fails, for any sensible bond modulus and strength: a
// sweep over sigma_b = 0.5-3 MPa and E_b = 0.5-3 GPa at the paper's defaults otherwise, with the
// automatic tool travel limit (measure/specimen_test.hpp, examples/common/specimen_run.hpp),
// fails every run within the limit, and the normalised strength sigma/sigma_b is the same as at
// the paper's point (1 MPa, 1 GPa) within 2 % (paper Figs. 6-8: strengths proportional to
// sigma_b and independent of E_b). In compression that holds for sigma_b / E_b up to 2e-3 (the
// paper's own range); at 3 MPa on 0.5 GPa (6e-3) the Hertz contacts at the plates and between
// bonded particles are pressed a third of a diameter deep, and the load collapses when the end
// rows slide against the plates, with no bond breaking (docs/model.md, "Where the strength ratio
// holds"): that run must still end within the limit, and the examples must report it as no
// fracture rather than as a strength. Loading at 0.02 m/s keeps the sweep short; it is
// quasi-static there (docs/validation.md, rate check).
#include "../../examples/common/specimen_report.hpp"

#include <doctest/doctest.h>

#include <cmath>
#include <vector>

namespace {

using floe::scene::test_kind;

// the acceptance band for a ratio that the model holds constant
constexpr double ratio_tol = 0.02;

struct point {
    double sigma_b, e_b;
};

/// sigma / sigma_b of one run with the examples' automatic limits; the run must fail, by
/// fracture unless `slides`, by sliding against the tools if it does.
double normalised_strength(test_kind kind, point at, bool slides = false) {
    run::params p;
    p.kind = kind;
    p.sigma_b = at.sigma_b;
    p.e_b = at.e_b;
    p.speed = 0.02;
    p.test.sample_interval = 1e-5;
    const auto r = run::run_specimen(p);
    INFO("sigma_b = " << at.sigma_b << " Pa, E_b = " << at.e_b << " Pa");
    REQUIRE(r.outcome.error.empty());
    CHECK(r.outcome.end == floe::measure::test_end::failed);
    CHECK(r.outcome.curve.back().deflection < r.outcome.travel_limit);
    CHECK(std::isfinite(r.outcome.result.modulus));
    CHECK(cli::slip_reason(r).empty() != slides);
    const double ratio = r.outcome.result.strength / at.sigma_b;
    MESSAGE((kind == test_kind::bending ? "sigma_f" : "sigma_c")
            << " / sigma_b = " << ratio << " at sigma_b = " << at.sigma_b / 1e6 << " MPa, E_b = " << at.e_b / 1e9
            << " GPa; travel " << 1e3 * r.outcome.curve.back().deflection << " of " << 1e3 * r.outcome.travel_limit
            << " mm");
    return ratio;
}

void sweep(test_kind kind, const std::vector<point>& constant, const std::vector<point>& beyond) {
    const double reference = normalised_strength(kind, {1e6, 1e9});
    for (const auto& at : constant)
        CHECK(std::abs(normalised_strength(kind, at) / reference - 1.0) < ratio_tol);
    for (const auto& at : beyond) (void)normalised_strength(kind, at, true);
}

} // namespace

TEST_SUITE("validation") {
    TEST_CASE("strength sweep: bending fails within the limit with sigma_f / sigma_b constant over sigma_b and E_b") {
        sweep(test_kind::bending, {{0.5e6, 0.5e9}, {0.5e6, 3e9}, {3e6, 0.5e9}, {3e6, 3e9}}, {});
    }

    TEST_CASE("strength sweep: compression fails within the limit with sigma_c / sigma_b constant up to 2e-3") {
        sweep(test_kind::compression, {{0.5e6, 0.5e9}, {0.5e6, 3e9}, {3e6, 3e9}, {2e6, 1e9}}, {{3e6, 0.5e9}});
    }
}
