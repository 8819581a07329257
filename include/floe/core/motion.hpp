// SPDX-License-Identifier: MIT
/// @file
/// How a particle moves: integrated from its forces, held in place, or driven at a prescribed
/// velocity (loading pins, plates). Fixed and driven particles still collect the forces acting
/// on them, so a probe can read the load on a pin.
#pragma once

#include <cstdint>

namespace floe {

/// Motion state of one particle.
enum class motion : std::uint8_t {
    free = 0,   ///< integrated from forces and torques
    fixed = 1,  ///< never moves; velocity and angular velocity are zero
    driven = 2, ///< moves at its prescribed velocity and angular velocity, whatever the forces
};

} // namespace floe
