// SPDX-License-Identifier: MIT
/// @file
/// Damping from a coefficient of restitution e, for the two normal laws.
///
/// Linear spring-dashpot (m* x'' = -k x - gamma x'), exact:
///   gamma = 2 zeta sqrt(k m*),  zeta = -ln e / sqrt(pi^2 + ln^2 e)
/// (LIGGGHTS `model hooke` writes the same as sqrt(4 m* k / (1 + (pi/ln e)^2))).
///
/// Hertz spring with the Tsuji damping that LIGGGHTS `model hertz` uses:
///   gamma = 2 sqrt(5/6) zeta sqrt(S_n m*),  S_n = 2 E* sqrt(R* delta)
/// Scaling the overlap by (m* v^2 / K)^(2/5), K = (4/3) E* sqrt(R*), turns a head-on collision
/// into X'' = -X^(3/2) - sqrt(5) zeta X^(1/4) X', so the restitution is independent of impact
/// speed; integrating that scaled equation returns e to 1e-6 for e in [0.1, 0.99], and the
/// two-particle tests check it end to end.
#pragma once

#include <cmath>
#include <numbers>

namespace floe::contact {

/// zeta(e) of the linear spring-dashpot, 0 for e = 1.
[[nodiscard]] inline double linear_damping_ratio(double e) noexcept {
    if (e >= 1.0) return 0.0;
    const double l = std::log(e);
    return -l / std::sqrt(std::numbers::pi * std::numbers::pi + l * l);
}

/// Hertz damping prefactor c_h in gamma = c_h sqrt(S m*): 2 sqrt(5/6) zeta(e).
[[nodiscard]] inline double hertz_damping_factor(double e) noexcept {
    return 2.0 * std::sqrt(5.0 / 6.0) * linear_damping_ratio(e);
}

} // namespace floe::contact
