// SPDX-License-Identifier: MIT
/// @file
/// Lane types: a law's formulas are function templates over `V`, the scalar `S` of the
/// dimension policy or the SIMD pack of S the loops use (detail/pack.hpp: `floe::simd_lanes<S>` lanes, set by the
/// compile target). Both spell the maths
/// alike: + - * /, comparisons giving a mask (`lane_mask<V>`: bool for a scalar), and the free
/// functions sqrt, abs, copysign, pow (std:: for a scalar, lane-wise for a pack: write
/// `using std::sqrt;` before the call), `select(mask, a, b)` (a where the mask is set) and
/// `any(mask)`. Every pack operation is the lane-wise IEEE operation, so a lane gives bit for
/// bit what the scalar code gives.
#pragma once

#include <floe/detail/pack.hpp>

#include <concepts>

/// Marks a law's per-pair formula for inlining into the loop that calls it: a law function is
/// small per call but runs once per pair and step, and a call through memory costs more than its
/// body (GCC leaves the 3D bond turn out of line otherwise).
#if defined(__GNUC__) || defined(__clang__)
#define FLOE_LANE_INLINE [[gnu::always_inline]] inline
#else
#define FLOE_LANE_INLINE inline
#endif

namespace floe {

template <class V>
struct lane_traits;

template <std::floating_point S>
struct lane_traits<S> {
    using scalar = S;
    using mask = bool;
};

template <class S, int N>
struct lane_traits<detail::pack<S, N>> {
    using scalar = S;
    using mask = detail::pack_mask<S, N>;
};

/// The scalar of a lane type.
template <class V>
using lane_scalar = typename lane_traits<V>::scalar;
/// What a comparison of two V gives.
template <class V>
using lane_mask = typename lane_traits<V>::mask;

/// a where m is set, else b (the scalar form of the packs' `select`).
template <std::floating_point S>
[[nodiscard]] constexpr S select(bool m, S a, S b) noexcept {
    return m ? a : b;
}

/// Whether any lane of m is set (the scalar form).
[[nodiscard]] constexpr bool any(bool m) noexcept { return m; }

} // namespace floe
