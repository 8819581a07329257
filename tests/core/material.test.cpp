// SPDX-License-Identifier: MIT
/// @file
/// Materials (core/material.hpp): the pair moduli E* and G* that every contact law's stiffness
/// is made of, against the header's Hertz-theory formulas written out here for two materials
/// that differ in every parameter (so a swapped E, a missing factor 2 or a nu_i in place of a
/// nu_j shows), in the limit they reduce to for nu = 0 (two springs in series), symmetric in
/// the pair; and the check of a material's fields, which names the field it refuses.
#include <floe/core/material.hpp>

#include <doctest/doctest.h>

#include <limits>

namespace {

/// `expected` within `tol` relative.
[[nodiscard]] doctest::Approx near(double expected, double tol) {
    return doctest::Approx(expected).epsilon(tol).scale(0.0);
}
/// The same formula evaluated in another order: a few roundings of S.
template <class S>
constexpr double formula_tol = 16 * std::numeric_limits<S>::epsilon();

} // namespace

TEST_SUITE("core") {

TEST_CASE_TEMPLATE("material: combine gives the header's E-star and G-star for two unlike materials", S, float,
                   double) {
    const floe::material<S> ice{S(920), S(1e9), S(0.3)}, steel{S(7800), S(2e11), S(0.25)};
    const auto m = floe::combine(ice, steel);
    // 1/E* = (1 - nu_i^2)/E_i + (1 - nu_j^2)/E_j
    const double inv_e = (1.0 - 0.09) / 1e9 + (1.0 - 0.0625) / 2e11;
    // 1/G* = 2 (2 - nu_i)(1 + nu_i)/E_i + 2 (2 - nu_j)(1 + nu_j)/E_j
    const double inv_g = 2.0 * 1.7 * 1.3 / 1e9 + 2.0 * 1.75 * 1.25 / 2e11;
    CHECK(double(m.e_eff) == near(1.0 / inv_e, formula_tol<S>));
    CHECK(double(m.g_eff) == near(1.0 / inv_g, formula_tol<S>));
    // the pair has no order
    const auto swapped = floe::combine(steel, ice);
    CHECK(swapped.e_eff == m.e_eff);
    CHECK(swapped.g_eff == m.g_eff);
    // the softer material dominates: E* lies below the softer E / (1 - nu^2)
    CHECK(double(m.e_eff) < 1e9 / (1.0 - 0.09));
}

TEST_CASE("material: with nu = 0 the pair moduli are springs in series") {
    const floe::material<double> a{1000.0, 3e9, 0.0}, b{1000.0, 6e9, 0.0};
    const auto m = floe::combine(a, b);
    // E* = E_a E_b / (E_a + E_b); G* = that over 4 (2 (2 - 0)(1 + 0) = 4 per side)
    CHECK(m.e_eff == near(2e9, formula_tol<double>));
    CHECK(m.g_eff == near(0.5e9, formula_tol<double>));
    // a rigid partner leaves the other's own modulus
    const floe::material<double> rigid{1000.0, std::numeric_limits<double>::infinity(), 0.0};
    CHECK(floe::combine(a, rigid).e_eff == near(3e9, formula_tol<double>));
}

TEST_CASE("material: validate refuses each field out of its domain by name") {
    const double nan = std::numeric_limits<double>::quiet_NaN(), inf = std::numeric_limits<double>::infinity();
    CHECK_NOTHROW(floe::material<double>{}.validate());
    CHECK_NOTHROW((floe::material<double>{920.0, 1e9, 0.0}.validate()));
    CHECK_NOTHROW((floe::material<double>{920.0, 1e9, 0.4999}.validate()));
    for (const double bad : {0.0, -920.0, nan, inf}) {
        CAPTURE(bad);
        CHECK_THROWS_WITH_AS((floe::material<double>{bad, 1e9, 0.3}.validate()), doctest::Contains("density"),
                             floe::invalid_argument);
        CHECK_THROWS_WITH_AS((floe::material<double>{920.0, bad, 0.3}.validate()), doctest::Contains("youngs_modulus"),
                             floe::invalid_argument);
    }
    for (const double bad : {-0.1, 0.5, 0.6, nan}) {
        CAPTURE(bad);
        CHECK_THROWS_WITH_AS((floe::material<double>{920.0, 1e9, bad}.validate()), doctest::Contains("poisson"),
                             floe::invalid_argument);
    }
    // the first field out of its domain is the one named
    CHECK_THROWS_WITH_AS((floe::material<double>{0.0, -1.0, 0.3}.validate()), doctest::Contains("density"),
                         floe::invalid_argument);
}

} // TEST_SUITE
