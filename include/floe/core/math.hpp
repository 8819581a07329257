// SPDX-License-Identifier: MIT
/// @file
/// Vector aliases over Eigen and the few constants floe needs. Everything that is not io/ needs
/// Eigen only.
#pragma once

#include <Eigen/Core>
#include <limits>
#include <numbers>

namespace floe {

/// A fixed-size column vector of dimension D (2 or 3) over scalar S.
template <class S, int D>
using vec = Eigen::Matrix<S, D, 1>;

template <class S>
using vec2 = vec<S, 2>;
template <class S>
using vec3 = vec<S, 3>;

template <class S>
inline constexpr S pi = std::numbers::pi_v<S>;

namespace detail {
/// The smallest relative touching tolerance that positions stored as S can honour: a coordinate
/// of magnitude `extent` is exact only to about extent eps, so two particles of diameter d that
/// touch in the lattice are d apart only to within about sqrt(D) (extent / d) eps relative, plus
/// a few eps from the norm. 8 eps (1 + extent / d) bounds that with a margin of 2. For double it
/// is 5e-13 at extent / d = 280 (a 0.7 m beam of 2.5 mm particles), for float 3e-4: far below
/// the next-nearest lattice distance (sqrt(2) d in 3D, sqrt(3) d in 2D) either way.
template <class S>
[[nodiscard]] constexpr double roundoff_tolerance(double extent, double d) noexcept {
    return 8.0 * double(std::numeric_limits<S>::epsilon()) * (1.0 + extent / d);
}
} // namespace detail

} // namespace floe
