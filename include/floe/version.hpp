// SPDX-License-Identifier: MIT
/// @file
/// Library version. The top-level CMakeLists.txt reads these lines and stops at configure time
/// when they disagree with `project(floe VERSION ...)`.
#pragma once

#include <string_view>

namespace floe {

inline constexpr int version_major = 0; ///< incompatible API changes
inline constexpr int version_minor = 1; ///< additions that keep the API
inline constexpr int version_patch = 0; ///< fixes
/// "major.minor.patch"
inline constexpr const char* version_string = "0.1.0";

/// The version as "major.minor.patch", the same text as `version_string`.
[[nodiscard]] constexpr std::string_view version() noexcept { return version_string; }

} // namespace floe
