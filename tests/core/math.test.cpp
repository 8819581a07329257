// SPDX-License-Identifier: MIT
/// @file
/// The vector aliases and constants (core/math.hpp), and the round-off tolerance with which
/// scenes decide that two lattice particles touch: the tolerance must hold every
/// nearest-neighbour distance of a lattice whose positions are stored as S, or a lattice built
/// in float would lose bonds at its far end, and must stay far below the next-nearest distance,
/// or it would bond particles that do not touch. Both are checked on 2D hexagonal and 3D
/// close-packed neighbours up to extent / d = 2800, float and double.
#include <floe/core/math.hpp>

#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <type_traits>

namespace {

static_assert(std::is_same_v<floe::vec2<float>, Eigen::Matrix<float, 2, 1>>);
static_assert(std::is_same_v<floe::vec3<double>, Eigen::Matrix<double, 3, 1>>);
static_assert(std::is_same_v<floe::vec<double, 2>, floe::vec2<double>>);
static_assert(floe::pi<double> == std::numbers::pi);
static_assert(floe::pi<float> == std::numbers::pi_v<float>);

/// The largest |distance / d - 1| over the nearest neighbours of the lattice sites near x = n d,
/// for n up to `per_row`, with the positions and the distance computed in S as a scene stores
/// and measures them. The neighbour offsets are those of the 2D hexagonal lattice (along the
/// row, and to the next row) and, in 3D, to the next close-packed layer.
template <class S>
double worst_neighbour_error(double d, int per_row, int dim) {
    const double r3 = std::sqrt(3.0);
    const double offsets[][3] = {{d, 0.0, 0.0},
                                 {0.5 * d, 0.5 * r3 * d, 0.0},
                                 {-0.5 * d, 0.5 * r3 * d, 0.0},
                                 {0.5 * d, r3 / 6.0 * d, std::sqrt(2.0 / 3.0) * d}};
    double worst = 0.0;
    for (int n = 0; n < per_row; ++n)
        for (int row = 0; row < 3; ++row) {
            const double x = (n + 0.5 * (row % 2)) * d, y = row * 0.5 * r3 * d, z = 0.0;
            for (int k = 0; k < (dim == 3 ? 4 : 3); ++k) {
                const S a[3] = {S(x), S(y), S(z)};
                const S b[3] = {S(x + offsets[k][0]), S(y + offsets[k][1]), S(z + offsets[k][2])};
                S s2 = 0;
                for (int c = 0; c < dim; ++c) s2 += (b[c] - a[c]) * (b[c] - a[c]);
                worst = std::max(worst, std::abs(double(std::sqrt(s2)) / d - 1.0));
            }
        }
    return worst;
}

} // namespace

TEST_SUITE("core") {

TEST_CASE("math: the round-off tolerance is 8 eps times 1 plus extent over d") {
    constexpr double eps_d = std::numeric_limits<double>::epsilon(), eps_f = std::numeric_limits<float>::epsilon();
    static_assert(floe::detail::roundoff_tolerance<double>(0.0, 1.0) == 8.0 * eps_d);
    CHECK(floe::detail::roundoff_tolerance<double>(0.7, 0.0025) == doctest::Approx(8.0 * eps_d * 281.0).scale(0.0));
    CHECK(floe::detail::roundoff_tolerance<float>(0.7, 0.0025) == doctest::Approx(8.0 * eps_f * 281.0).scale(0.0));
    // the header's figures: 5e-13 for double and 3e-4 for float at extent / d = 280
    CHECK(floe::detail::roundoff_tolerance<double>(0.7, 0.0025) == doctest::Approx(5e-13).epsilon(0.01).scale(0.0));
    CHECK(floe::detail::roundoff_tolerance<float>(0.7, 0.0025) == doctest::Approx(3e-4).epsilon(0.15).scale(0.0));
}

TEST_CASE_TEMPLATE("math: lattice neighbours stored as S lie within the round-off tolerance far below the next shell",
                   S, float, double) {
    const double d = 0.0025;
    for (const int per_row : {28, 280, 2800}) {
        const double extent = per_row * d;
        const double tol = floe::detail::roundoff_tolerance<S>(extent, d);
        for (const int dim : {2, 3}) {
            CAPTURE(per_row);
            CAPTURE(dim);
            const double worst = worst_neighbour_error<S>(d, per_row, dim);
            MESSAGE("extent / d = " << per_row << ", " << dim << "D: worst neighbour error " << worst
                                    << ", tolerance " << tol);
            CHECK(worst <= tol);
        }
        // the next-nearest neighbours sit sqrt(2) d away (3D; sqrt(3) d in 2D): the tolerance
        // must stay far below that gap
        CHECK(tol < 0.01 * (std::sqrt(2.0) - 1.0));
    }
}

} // TEST_SUITE
