// SPDX-License-Identifier: MIT
/// @file
/// Vector aliases over Eigen and the few constants floe needs. Everything that is not io/ needs
/// Eigen only.
#pragma once

#include <Eigen/Core>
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

} // namespace floe
