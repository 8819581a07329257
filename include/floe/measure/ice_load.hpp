// SPDX-License-Identifier: MIT
/// @file
/// Closed-form ice loads on sloping structures, the references the level-ice runs are measured
/// against (docs/ice-structure.md). SI units; g = 9.81 m/s^2 unless given.
///
/// The slope factor of a sloping face at alpha to the horizontal with ice-structure friction mu,
///
///   xi = (sin a + mu cos a) / (cos a - mu sin a),
///
/// is the horizontal push that moves a weight W up the face at constant speed, over W: along the
/// face H cos a - W sin a - mu N = 0, across it N = W cos a + H sin a, so H = xi W. It is finite
/// while mu < 1 / tan a.
///
/// Croasdale's breaking load (Croasdale 1980; Croasdale, Cammaert and Metge 1994, the sloping-
/// structure model of ISO 19906:2019, A.8.2.4.4.2): a semi-infinite elastic beam on the water's
/// foundation, its edge pushed up the face, breaks at the horizontal load per unit width
///
///   H_B = 0.68 xi sigma_f (rho_w g h^5 / E)^(1/4),
///
/// and in 3D across a waterline width w with the circumferential cracks of a plate,
/// H_B (w + pi^2 L_c / 4), with the characteristic length L_c = (E h^3 / (12 (1 - nu^2) rho_w
/// g))^(1/4). The ride-up term of the same model without rubble: the ice sheet that has broken
/// and lies on the face, over a length z along it above the waterline, pushed up by the sheet,
///
///   H_R = xi rho_i g h z   per unit width.
///
/// (ISO 19906's model adds the rubble's terms, which need a rubble height; a clean slope has
/// none.) The beam breaks where its moment peaks, pi / (4 beta) from the load, with
/// beta = (rho_w g / (4 E I))^(1/4) and I = h^3 / 12 per unit width (Hetenyi 1946).
#pragma once

#include <floe/core/error.hpp>

#include <cmath>
#include <numbers>

namespace floe::measure {

inline constexpr double standard_gravity = 9.81;

/// xi = (sin a + mu cos a) / (cos a - mu sin a); alpha in radians, in (0, pi/2), and
/// mu tan a < 1 (else no horizontal push moves ice up the face).
[[nodiscard]] inline double slope_factor(double alpha, double mu) {
    detail::require_in_range("slope angle", alpha, 0.0, std::numbers::pi / 2);
    detail::require_non_negative("friction", mu);
    const double den = std::cos(alpha) - mu * std::sin(alpha);
    if (!(den > 0.0))
        throw invalid_argument("slope_factor: the face locks (mu tan(alpha) >= 1): no horizontal load moves ice up it");
    return (std::sin(alpha) + mu * std::cos(alpha)) / den;
}

/// beta = (rho_w g / (4 E h^3 / 12))^(1/4) of a floating beam of unit width, 1/m.
[[nodiscard]] inline double beam_beta(double rho_w, double h, double youngs, double g = standard_gravity) {
    detail::require_positive("rho_w", rho_w);
    detail::require_positive("h", h);
    detail::require_positive("E", youngs);
    return std::pow(rho_w * g / (4.0 * youngs * h * h * h / 12.0), 0.25);
}

/// pi / (4 beta): where an end-loaded floating beam's moment peaks, m.
[[nodiscard]] inline double beam_breaking_length(double rho_w, double h, double youngs, double g = standard_gravity) {
    return std::numbers::pi / (4.0 * beam_beta(rho_w, h, youngs, g));
}

/// L_c = (E h^3 / (12 (1 - nu^2) rho_w g))^(1/4) of a floating plate, m.
[[nodiscard]] inline double characteristic_length(double rho_w, double h, double youngs, double nu,
                                                  double g = standard_gravity) {
    detail::require_in_range("nu", nu, 0.0, 0.5);
    detail::require_positive("rho_w", rho_w);
    detail::require_positive("h", h);
    detail::require_positive("E", youngs);
    return std::pow(youngs * h * h * h / (12.0 * (1.0 - nu * nu) * rho_w * g), 0.25);
}

/// Croasdale's 2D breaking load per unit width, H_B = 0.68 xi sigma_f (rho_w g h^5 / E)^(1/4), N/m.
[[nodiscard]] inline double croasdale_breaking(double alpha, double mu, double sigma_f, double rho_w, double h,
                                               double youngs, double g = standard_gravity) {
    detail::require_positive("sigma_f", sigma_f);
    detail::require_positive("rho_w", rho_w);
    detail::require_positive("h", h);
    detail::require_positive("E", youngs);
    return 0.68 * slope_factor(alpha, mu) * sigma_f * std::pow(rho_w * g * std::pow(h, 5) / youngs, 0.25);
}

/// The 3D breaking load on a face of waterline width w (a cone: its waterline diameter),
/// H_B (w + pi^2 L_c / 4), N.
[[nodiscard]] inline double croasdale_breaking_3d(double alpha, double mu, double sigma_f, double rho_w, double h,
                                                  double youngs, double nu, double width,
                                                  double g = standard_gravity) {
    detail::require_positive("width", width);
    const double lc = characteristic_length(rho_w, h, youngs, nu, g);
    return croasdale_breaking(alpha, mu, sigma_f, rho_w, h, youngs, g) *
           (width + std::numbers::pi * std::numbers::pi * lc / 4.0);
}

/// The ride-up term per unit width, H_R = xi rho_i g h z, for broken ice of thickness h lying
/// over a length z (m, >= 0) along the face above the waterline, N/m.
[[nodiscard]] inline double ride_up_load(double alpha, double mu, double rho_i, double h, double z,
                                         double g = standard_gravity) {
    detail::require_positive("rho_i", rho_i);
    detail::require_positive("h", h);
    detail::require_non_negative("ride-up length", z);
    return slope_factor(alpha, mu) * rho_i * g * h * z;
}

} // namespace floe::measure
