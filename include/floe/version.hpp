// SPDX-License-Identifier: MIT
/// @file
/// Library version.
#pragma once

namespace floe {

inline constexpr int version_major = 0;
inline constexpr int version_minor = 1;
inline constexpr int version_patch = 0;
/// "major.minor.patch"
inline constexpr const char* version_string = "0.1.0";

} // namespace floe
