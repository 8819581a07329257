// SPDX-License-Identifier: MIT
// measure/ice_load.hpp: the slope factor against the force balance of a block pushed up a
// face, Croasdale's breaking load against its scaling and a hand value, the 3D and beam lengths
// against each other, and the refusals.
#include <floe/core/error.hpp>
#include <floe/measure/ice_load.hpp>

#include <doctest/doctest.h>

#include <cmath>
#include <limits>
#include <numbers>

TEST_SUITE("measure") {

namespace {
constexpr double deg = std::numbers::pi / 180.0;

/// The horizontal push H on a block of weight W that slides up a face at alpha with friction mu
/// at constant speed, from the two balances solved by Cramer's rule:
///   along the face:   H cos a - mu N = W sin a
///   across the face: -H sin a +    N = W cos a
double push_from_balance(double alpha, double mu, double w) {
    const double a11 = std::cos(alpha), a12 = -mu, a21 = -std::sin(alpha), a22 = 1.0;
    const double b1 = w * std::sin(alpha), b2 = w * std::cos(alpha);
    return (b1 * a22 - a12 * b2) / (a11 * a22 - a12 * a21);
}
} // namespace

TEST_CASE("ice load: the slope factor is the push over the weight of a block sliding up the face") {
    for (double a : {10.0, 30.0, 45.0, 60.0, 75.0})
        for (double mu : {0.0, 0.1, 0.25}) { // mu tan(75 deg) = 0.93 < 1
            CAPTURE(a);
            CAPTURE(mu);
            CHECK(floe::measure::slope_factor(a * deg, mu) == doctest::Approx(push_from_balance(a * deg, mu, 1.0)).epsilon(1e-12));
        }
    CHECK(floe::measure::slope_factor(45 * deg, 0.0) == doctest::Approx(1.0).epsilon(1e-12));
    // the ride-up term is that factor times the weight of the ice on the face
    const double w = 900.0 * 9.81 * 0.5 * 3.0;
    CHECK(floe::measure::ride_up_load(60 * deg, 0.1, 900.0, 0.5, 3.0) ==
          doctest::Approx(push_from_balance(60 * deg, 0.1, w)).epsilon(1e-12));
    CHECK(floe::measure::ride_up_load(60 * deg, 0.1, 900.0, 0.5, 0.0) == 0.0);
}

TEST_CASE("ice load: Croasdale's breaking load by hand and by its scaling in h and E") {
    // 45 degrees, mu 0.1: xi = (0.70711 + 0.070711) / (0.70711 - 0.070711) = 1.22222;
    // (1025 * 9.81 * 0.5^5 / 2e9)^(1/4) = 0.0199093; 0.68 * 1.22222 * 0.6e6 * 0.0199093 = 9928 N/m
    const double hb = floe::measure::croasdale_breaking(45 * deg, 0.1, 0.6e6, 1025.0, 0.5, 2e9);
    CHECK(hb == doctest::Approx(9928.0).epsilon(5e-4));
    CHECK(floe::measure::croasdale_breaking(45 * deg, 0.1, 0.6e6, 1025.0, 1.0, 2e9) / hb ==
          doctest::Approx(std::pow(2.0, 1.25)).epsilon(1e-12));
    CHECK(floe::measure::croasdale_breaking(45 * deg, 0.1, 0.6e6, 1025.0, 0.5, 32e9) / hb ==
          doctest::Approx(0.5).epsilon(1e-12));
    CHECK(floe::measure::croasdale_breaking(45 * deg, 0.1, 1.2e6, 1025.0, 0.5, 2e9) / hb ==
          doctest::Approx(2.0).epsilon(1e-12));
}

TEST_CASE("ice load: the plate's characteristic length and the beam's breaking length agree at nu = 0") {
    // beta = (k / (4 E I))^(1/4) and L_c = (E I / k)^(1/4) at nu = 0: beta L_c = 4^(-1/4)
    const double beta = floe::measure::beam_beta(1025.0, 0.5, 2e9);
    const double lc = floe::measure::characteristic_length(1025.0, 0.5, 2e9, 0.0);
    CHECK(beta * lc == doctest::Approx(1.0 / std::sqrt(2.0)).epsilon(1e-12));
    CHECK(floe::measure::beam_breaking_length(1025.0, 0.5, 2e9) * beta == doctest::Approx(std::numbers::pi / 4).epsilon(1e-12));
    // the plate is stiffer by 1 / (1 - nu^2)
    CHECK(floe::measure::characteristic_length(1025.0, 0.5, 2e9, 0.3) / lc ==
          doctest::Approx(std::pow(1.0 / (1.0 - 0.09), 0.25)).epsilon(1e-12));
    // the 3D load: the 2D one across the width plus pi^2 L_c / 4 of the circumferential cracks
    const double lc3 = floe::measure::characteristic_length(1025.0, 0.5, 2e9, 0.3);
    const double h2 = floe::measure::croasdale_breaking(45 * deg, 0.1, 0.6e6, 1025.0, 0.5, 2e9);
    CHECK(floe::measure::croasdale_breaking_3d(45 * deg, 0.1, 0.6e6, 1025.0, 0.5, 2e9, 0.3, 4.0) ==
          doctest::Approx(h2 * (4.0 + std::numbers::pi * std::numbers::pi * lc3 / 4.0)).epsilon(1e-12));
}

TEST_CASE("ice load: a face that locks, and nonsense sizes, are refused with their names") {
    // mu tan(a) >= 1: at 80 degrees tan = 5.67, so mu = 0.2 locks
    CHECK_THROWS_WITH_AS((void)floe::measure::slope_factor(80 * deg, 0.2), doctest::Contains("locks"), floe::invalid_argument);
    CHECK_THROWS_WITH_AS((void)floe::measure::croasdale_breaking(45 * deg, 0.1, 0.6e6, 1025.0, -0.5, 2e9),
                         doctest::Contains("h must be"), floe::invalid_argument);
    CHECK_THROWS_WITH_AS((void)floe::measure::ride_up_load(45 * deg, 0.1, 900.0, 0.5, -1.0),
                         doctest::Contains("ride-up length"), floe::invalid_argument);
    CHECK_THROWS_AS((void)floe::measure::beam_beta(std::numeric_limits<double>::quiet_NaN(), 0.5, 2e9), floe::invalid_argument);
    CHECK_THROWS_WITH_AS((void)floe::measure::characteristic_length(1025.0, 0.5, 2e9, 0.7), doctest::Contains("nu"),
                         floe::invalid_argument);
}

} // TEST_SUITE
