// SPDX-License-Identifier: MIT
/// @file
/// The SIMD level a translation unit is compiled for, and the lane count of the packs the bond
/// and contact loops use (detail/pack.hpp) at that level. The level follows the compiler's
/// target flags alone: floe's CMake option FLOE_SIMD (auto, sse2, avx2, avx512) sets them for
/// floe's own programs and the opt-in target floe::native; floe::floe adds none, so a consumer
/// gets whatever its own flags select.
#pragma once

#include <experimental/simd>

namespace floe {

/// The instruction set of the lanes: "avx512", "avx2", "sse2" or "generic" (no x86 SIMD).
inline constexpr const char* simd_level =
#if defined(__AVX512F__)
    "avx512";
#elif defined(__AVX2__)
    "avx2";
#elif defined(__SSE2__) || defined(_M_X64)
    "sse2";
#else
    "generic";
#endif

/// Lanes of S in one native SIMD register at this level (2 doubles with SSE2, 4 with AVX2,
/// 8 with AVX-512; twice as many floats).
template <class S>
inline constexpr int simd_lanes = int(std::experimental::native_simd<S>::size());

} // namespace floe
