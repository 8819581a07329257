// SPDX-License-Identifier: MIT
/// @file
/// Cross-section properties of a bond beam, given by the dimension policy (a cuboid of the disk's
/// thickness in 2D, a cylinder in 3D) and used by bond laws for stiffness and beam-theory stress.
#pragma once

namespace floe {

/// Section properties of a bond cross-section, m^2 and m^4.
template <class S>
struct bond_section {
    S area;      ///< S_b
    S i_bend;    ///< second moment for the bending that a 2D model resolves (I_z), or I in 3D
    S i_out;     ///< second moment about the other axis (I_x = I_y in 2D), I in 3D
    S j_polar;   ///< polar moment J
    S half_width; ///< distance of the outer fibre from the axis for bending (R_b)
};

} // namespace floe
