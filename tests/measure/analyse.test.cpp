// SPDX-License-Identifier: MIT
/// @file
/// `floe::measure::analyse` (measure/load_curve.hpp) on synthetic load curves whose answers are
/// known in closed form, so that the measures every validation and calibration run reports
/// (P_max, sigma_f, sigma_c, E_s) are checked apart from the simulation that feeds them.
///
/// The expected values are written out here from the paper's formulas, not taken from the
/// library: for a bending curve P = k U, sigma = 3 P l / (2 b h^2) and E_s = l^2 / (6 h)
/// d sigma / d U give E_s = k l^3 / (4 b h^3), the three-point bending modulus; for a
/// compression curve, sigma = P / (b h) and epsilon = U / L give E_s = k L / (b h). The
/// specimens have b != h so that a swapped width and height shows. The fit window (A and B at
/// 20 % and 60 % of P_max), the choice of the deformation (tool travel or gauge), noise and a
/// post-peak drop, and the inputs that measure nothing (no curve, no load, NaN) are each a case.
#include <floe/measure/load_curve.hpp>

#include <doctest/doctest.h>

#include <cmath>
#include <cstddef>
#include <limits>
#include <vector>

namespace {

using floe::measure::curve_point;
using floe::measure::deformation;
using floe::measure::test_result;
using floe::scene::test_kind;

/// Least squares over samples that lie exactly on a line: only round-off separates the slope
/// from the line's (a few ulp of the sums over ~100 samples).
constexpr double exact_fit_tol = 1e-9;
/// Closed-form stresses against the library's: the same formula evaluated in another order.
constexpr double formula_tol = 1e-12;
/// A least-squares slope over ~20 samples with +-0.5 % (of P_max) alternating noise on a load
/// that rises 2 % per sample: the noise moves the slope by about 6 (0.5 %) / 20^2 / 2 % = 0.4 %;
/// the paper's two-point slope from A to B alone would be up to 2.5 % off.
constexpr double noisy_fit_tol = 1e-2;

/// Beam geometry of the bending cases, m: span l, section height h, thickness b.
constexpr double span = 0.5, beam_h = 0.07, beam_b = 0.05;
/// Block geometry of the compression cases, m: width h, thickness b, height L, gauge length.
constexpr double block_h = 0.1, block_b = 0.08, block_height = 0.25, gauge_length = 0.125;

/// A specimen of the given geometry, without particles: all `analyse` reads.
floe::scene::specimen specimen_of(test_kind kind) {
    floe::scene::specimen s;
    s.spec.kind = kind;
    s.spec.span = span;
    const bool bending = kind == test_kind::bending;
    s.h = bending ? beam_h : block_h;
    s.b = bending ? beam_b : block_b;
    s.gauge = bending ? span : block_height;
    return s;
}

/// E_s of P = k U in three-point bending: E_s = k l^3 / (4 b h^3).
double bending_modulus(double k) { return k * span * span * span / (4.0 * beam_b * beam_h * beam_h * beam_h); }
/// E_s of P = k U in compression over the length L: E_s = k L / (b h).
double compression_modulus(double k, double length) { return k * length / (block_b * block_h); }

/// A curve sampled every `du` of tool travel: load(U), the gauge reading U / 2 (the gauge sees
/// half the tool's travel, so a modulus from the wrong column is off by two), time U / speed.
template <class Load>
std::vector<curve_point> sampled(std::size_t samples, double du, Load&& load) {
    constexpr double speed = 0.02; // m/s
    std::vector<curve_point> c;
    for (std::size_t n = 1; n <= samples; ++n) {
        const double u = double(n) * du;
        c.push_back({u / speed, u, 0.5 * u, load(u, n), 0});
    }
    return c;
}

/// The curve rises at `k` up to `p_max`, reached at sample `peak`, and then falls to a third of
/// it over the samples after; `noise` (a fraction of P_max, alternating in sign) rides on
/// every sample but the peak.
std::vector<curve_point> peaked(double k, double p_max, std::size_t peak, std::size_t after, double noise = 0.0) {
    const double du = p_max / k / double(peak);
    return sampled(peak + after, du, [&](double u, std::size_t n) {
        const double clean = n <= peak ? k * u : p_max * (1.0 - 2.0 / 3.0 * double(n - peak) / double(after));
        return n == peak ? p_max : clean + (n % 2 == 0 ? noise : -noise) * p_max;
    });
}

/// What `analyse` returns when it measured nothing.
void check_not_measured(const test_result& r) {
    CHECK(r.p_max == 0.0);
    CHECK(r.strength == 0.0);
    CHECK(std::isnan(r.modulus));
    CHECK(r.fit_points == 0);
}

} // namespace

TEST_SUITE("measure") {

TEST_CASE("analyse: a linear bending curve gives E_s = k l^3 over 4 b h^3 from the tool travel") {
    const auto s = specimen_of(test_kind::bending);
    const double k = 2.5e5; // N/m
    const auto c = sampled(97, 1e-5, [&](double u, std::size_t) { return k * u; });
    const auto r = floe::measure::analyse(s, c, deformation::tool);
    // the last sample is the peak; A and B, at 19.4 and 58.2 of its 97 load steps, fall between
    // samples, so the fit takes samples 20 to 58
    CHECK(r.p_max == c.back().load);
    CHECK(r.fit_points == 39);
    CHECK(r.point_a == 0.2);
    CHECK(r.point_b == 0.6);
    CHECK(r.modulus == doctest::Approx(bending_modulus(k)).epsilon(exact_fit_tol));
}

TEST_CASE("analyse: E_s of a bending curve comes from the gauge column when asked for it") {
    const auto s = specimen_of(test_kind::bending);
    const double k = 2.5e5;
    const auto c = sampled(100, 1e-5, [&](double u, std::size_t) { return k * u; });
    // the gauge reads half the travel: the load rises at 2 k per metre of gauge reading
    const auto r = floe::measure::analyse(s, c, deformation::gauge);
    CHECK(r.modulus == doctest::Approx(bending_modulus(2.0 * k)).epsilon(exact_fit_tol));
}

TEST_CASE("analyse: a linear compression curve gives E_s = k L over b h with L the height or the gauge length") {
    const auto s = specimen_of(test_kind::compression);
    const double k = 4e7; // N/m
    const auto c = sampled(100, 1e-7, [&](double u, std::size_t) { return k * u; });
    // tool: strain U / specimen height
    const auto tool = floe::measure::analyse(s, c, deformation::tool);
    CHECK(tool.modulus == doctest::Approx(compression_modulus(k, block_height)).epsilon(exact_fit_tol));
    // gauge: strain gauge / gauge length, the gauge reading U / 2
    const auto gauge = floe::measure::analyse(s, c, deformation::gauge, gauge_length);
    CHECK(gauge.modulus == doctest::Approx(compression_modulus(2.0 * k, gauge_length)).epsilon(exact_fit_tol));
}

TEST_CASE("analyse: the peak gives sigma_f = 3 P l over 2 b h^2 in bending and sigma_c = P over b h in compression") {
    const double k = 1e6, p_max = 800.0;
    const auto c = peaked(k, p_max, 50, 30);
    const auto& top = c[49];
    const auto bend = floe::measure::analyse(specimen_of(test_kind::bending), c, deformation::tool);
    CHECK(bend.p_max == p_max);
    CHECK(bend.u_at_p_max == top.deflection);
    CHECK(bend.t_at_p_max == top.time);
    CHECK(bend.strength == doctest::Approx(3.0 * p_max * span / (2.0 * beam_b * beam_h * beam_h)).epsilon(formula_tol));
    CHECK(bend.modulus == doctest::Approx(bending_modulus(k)).epsilon(exact_fit_tol));
    const auto comp = floe::measure::analyse(specimen_of(test_kind::compression), c, deformation::tool);
    CHECK(comp.p_max == p_max);
    CHECK(comp.strength == doctest::Approx(p_max / (block_b * block_h)).epsilon(formula_tol));
    CHECK(comp.modulus == doctest::Approx(compression_modulus(k, block_height)).epsilon(exact_fit_tol));
}

TEST_CASE("analyse: samples after the peak change neither the peak nor E_s") {
    const auto s = specimen_of(test_kind::bending);
    const double k = 1e6, p_max = 800.0;
    const auto rising = peaked(k, p_max, 50, 0);
    auto tail = peaked(k, p_max, 50, 40);
    // a post-peak rebound that stays below P_max, and a sample within one ulp under it
    tail[70].load = 0.95 * p_max;
    tail[60].load = std::nextafter(p_max, 0.0);
    const auto r0 = floe::measure::analyse(s, rising, deformation::tool);
    const auto r1 = floe::measure::analyse(s, tail, deformation::tool);
    CHECK(r1.p_max == r0.p_max);
    CHECK(r1.u_at_p_max == r0.u_at_p_max);
    CHECK(r1.strength == r0.strength);
    CHECK(r1.modulus == r0.modulus); // the fit never looks past the peak: same bits
    CHECK(r1.fit_points == r0.fit_points);
}

TEST_CASE("analyse: noise on the rising branch leaves the peak where it is and E_s within the fit's error") {
    const auto s = specimen_of(test_kind::bending);
    const double k = 1e6, p_max = 800.0;
    // +-0.5 % of P_max: less than half the load step between samples (2 %), so the peak sample
    // stays the largest
    const auto c = peaked(k, p_max, 50, 30, 0.005);
    const auto r = floe::measure::analyse(s, c, deformation::tool);
    CHECK(r.p_max == p_max);
    CHECK(r.u_at_p_max == c[49].deflection);
    CHECK(r.fit_points >= 15);
    CHECK(r.modulus == doctest::Approx(bending_modulus(k)).epsilon(noisy_fit_tol));
}

TEST_CASE("analyse: E_s is the slope between A and B and not the seating toe or the softening before the peak") {
    const auto s = specimen_of(test_kind::bending);
    const double k = 1e6, p_max = 1000.0;
    // the loads at A and B of P_max, and the travel at which the curve reaches each
    const double p_a = 0.2 * p_max, p_b = 0.6 * p_max;
    const double u_a = 3.0 * p_a / k;            // a toe of slope k / 3 up to A
    const double u_b = u_a + (p_b - p_a) / k;    // slope k from A to B
    const double u_peak = u_b + 4.0 * (p_max - p_b) / k; // slope k / 4 from B to the peak
    const std::size_t samples = 400;
    const auto c = sampled(samples, u_peak / double(samples), [&](double u, std::size_t n) {
        if (n == samples) return p_max;
        if (u <= u_a) return k / 3.0 * u;
        if (u <= u_b) return p_a + k * (u - u_a);
        return p_b + k / 4.0 * (u - u_b);
    });
    const auto r = floe::measure::analyse(s, c, deformation::tool);
    REQUIRE(r.p_max == p_max);
    CHECK(r.fit_points > 10);
    CHECK(r.modulus == doctest::Approx(bending_modulus(k)).epsilon(exact_fit_tol));
    // the fractions are the caller's: from 5 % to 15 % the fit sees the toe alone
    const auto toe = floe::measure::analyse(s, c, deformation::tool, 0.0, 0.05, 0.15);
    CHECK(toe.point_a == 0.05);
    CHECK(toe.point_b == 0.15);
    CHECK(toe.modulus == doctest::Approx(bending_modulus(k / 3.0)).epsilon(exact_fit_tol));
}

TEST_CASE("analyse: no curve or a curve that never carries a load measures nothing") {
    const auto bend = specimen_of(test_kind::bending);
    const auto comp = specimen_of(test_kind::compression);
    check_not_measured(floe::measure::analyse(bend, std::vector<curve_point>{}));
    check_not_measured(floe::measure::analyse(comp, std::vector<curve_point>{}, deformation::gauge, gauge_length));
    const auto zero = sampled(50, 1e-5, [](double, std::size_t) { return 0.0; });
    check_not_measured(floe::measure::analyse(bend, zero, deformation::tool));
    check_not_measured(floe::measure::analyse(comp, zero, deformation::gauge, gauge_length));
    // a tool that only ever pulls on the specimen
    const auto pulled = sampled(50, 1e-5, [](double u, std::size_t) { return -1e6 * u; });
    check_not_measured(floe::measure::analyse(bend, pulled, deformation::tool));
}

TEST_CASE("analyse: NaN loads measure nothing and a NaN deformation gives no modulus") {
    const auto s = specimen_of(test_kind::bending);
    const double nan = std::numeric_limits<double>::quiet_NaN();
    const auto all_nan = sampled(50, 1e-5, [&](double, std::size_t) { return nan; });
    check_not_measured(floe::measure::analyse(s, all_nan, deformation::tool));
    // the loads are fine but the gauge failed: the peak and strength stand, E_s is not a number
    auto c = peaked(1e6, 800.0, 50, 10);
    for (auto& p : c) p.gauge = nan;
    const auto r = floe::measure::analyse(s, c, deformation::gauge);
    CHECK(r.p_max == 800.0);
    CHECK(r.strength > 0.0);
    CHECK(std::isnan(r.modulus));
}

TEST_CASE("analyse: a curve that starts above A or has one sample in the window gives a strength and no modulus") {
    const auto s = specimen_of(test_kind::bending);
    // loaded faster than sampled: the first sample is already at over a third of the peak
    const auto fast = sampled(10, 1e-5, [](double u, std::size_t) { return 400.0 + 1e7 * u; });
    const auto r = floe::measure::analyse(s, fast, deformation::tool);
    CHECK(r.p_max == fast.back().load);
    CHECK(r.strength == doctest::Approx(3.0 * r.p_max * span / (2.0 * beam_b * beam_h * beam_h)).epsilon(formula_tol));
    CHECK(std::isnan(r.modulus));
    CHECK(r.fit_points == 0);
    // 0, 0.1, 0.5, 1 of P_max: only the sample at 0.5 lies between A and B
    const double loads[] = {0.0, 100.0, 500.0, 1000.0};
    const auto sparse = sampled(4, 1e-4, [&](double, std::size_t n) { return loads[n - 1]; });
    const auto one = floe::measure::analyse(s, sparse, deformation::tool);
    CHECK(one.p_max == 1000.0);
    CHECK(one.fit_points == 1);
    CHECK(std::isnan(one.modulus));
}

} // TEST_SUITE
