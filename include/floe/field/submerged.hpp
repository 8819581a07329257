// SPDX-License-Identifier: MIT
/// @file
/// The submerged part of a particle cut by a flat water line, exactly.
///
/// A particle of radius r has its centre at height z above the water line; c = clamp(z, -r, r)
/// is the signed distance from the centre to the line, and s = r - c the submerged height.
///
/// Disk of thickness b (2D; DESIGN.md, "Water and structures"): the part of the circle below
/// the chord at distance c is the segment
///   A(c) = r^2 acos(c / r) - c sqrt(r^2 - c^2)      (A(r) = 0, A(0) = pi r^2 / 2, A(-r) = pi r^2)
/// and the submerged volume V = b A. The integral that the buoyancy potential needs,
///   P(z) = integral from z to infinity of A(z') dz' = -(r^2 (c acos(c/r) - sqrt(r^2 - c^2)) + (r^2 - c^2)^(3/2) / 3)
/// for |z| <= r (d/dc of the bracket is A(c)), P = 0 above, and P = pi r^3 + pi r^2 (-r - z) below.
///
/// Sphere (3D): the cap of height s, V = pi s^2 (3 r - s) / 3, and
///   P(z) = integral from 0 to s of V ds' = pi s^3 (4 r - s) / 12,   (4/3) pi r^4 at s = 2r,
/// then growing by the whole volume per metre of depth.
///
/// Areas: the water-plane area (the section at the line, dV/dz: the heave stiffness is rho_w g
/// times it; 0 once the particle is under), the plan area (the submerged part seen from above:
/// the section at the line while the centre is above it, the widest section after; the heave
/// and skin drag act on it), and the frontal area (the submerged part seen along a horizontal
/// flow: the height s times b in 2D, the segment A(c) in 3D; the form drag acts on it).
#pragma once

#include <algorithm>
#include <cmath>
#include <numbers>

namespace floe::field {

/// The submerged part of one particle (see the file comment).
template <class S>
struct submerged_part {
    S volume = S(0);     ///< V, m^3
    S depth = S(0);      ///< s, the submerged height, m
    S waterplane = S(0); ///< the section at the water line, dV/dz, m^2
    S plan = S(0);       ///< the submerged part seen from above, m^2
    S frontal = S(0);    ///< the submerged part seen along a horizontal flow, m^2
    S potential = S(0);  ///< P(z): V integrated over the height from z up, m^4 (times rho_w g: J)
};

/// The circular segment below a chord at signed distance c from the centre of a circle of radius r.
template <class S>
[[nodiscard]] inline S segment_area(S r, S c) noexcept {
    using std::acos;
    using std::sqrt;
    c = std::clamp(c, -r, r);
    return r * r * acos(c / r) - c * sqrt(std::max(S(0), r * r - c * c));
}

/// A disk of radius r and thickness b whose centre is z above the water line.
template <class S>
[[nodiscard]] inline submerged_part<S> submerged_disk(S r, S b, S z) noexcept {
    using std::acos;
    using std::sqrt;
    constexpr S pi = std::numbers::pi_v<S>;
    submerged_part<S> out;
    if (z >= r) return out;
    const S c = std::max(z, -r);
    const S half_chord = sqrt(std::max(S(0), r * r - c * c));
    out.depth = r - c;
    out.volume = b * segment_area(r, c);
    out.waterplane = b * S(2) * half_chord;
    out.plan = z > S(0) ? out.waterplane : b * S(2) * r;
    out.frontal = b * out.depth;
    if (z > -r) {
        const S bracket = r * r * (c * acos(c / r) - half_chord) + half_chord * half_chord * half_chord / S(3);
        out.potential = -b * bracket;
    } else {
        out.potential = b * (pi * r * r * r + pi * r * r * (-r - z));
    }
    return out;
}

/// A sphere of radius r whose centre is z above the water line.
template <class S>
[[nodiscard]] inline submerged_part<S> submerged_sphere(S r, S z) noexcept {
    constexpr S pi = std::numbers::pi_v<S>;
    submerged_part<S> out;
    if (z >= r) return out;
    const S c = std::max(z, -r);
    const S s = r - c;
    out.depth = s;
    out.volume = pi * s * s * (S(3) * r - s) / S(3);
    out.waterplane = pi * (r * r - c * c);
    out.plan = z > S(0) ? out.waterplane : pi * r * r;
    out.frontal = segment_area(r, c);
    if (z > -r) {
        out.potential = pi * s * s * s * (S(4) * r - s) / S(12);
    } else {
        const S whole = S(4) / S(3) * pi * r * r * r;
        out.potential = whole * r + whole * (-r - z);
    }
    return out;
}

} // namespace floe::field
