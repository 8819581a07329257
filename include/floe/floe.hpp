// SPDX-License-Identifier: MIT
/// @file
/// Umbrella header: everything in floe but io/ (which needs fmt).
#pragma once

#include <floe/version.hpp>

#include <floe/core/disk2d.hpp>
#include <floe/core/error.hpp>
#include <floe/core/material.hpp>
#include <floe/core/model.hpp>
#include <floe/core/motion.hpp>
#include <floe/core/sphere3d.hpp>

#include <floe/bond/no_bond.hpp>
#include <floe/bond/parallel_bond.hpp>
#include <floe/contact/hertz.hpp>
#include <floe/contact/hooke.hpp>
#include <floe/contact/linear_rolling.hpp>
#include <floe/contact/no_contact.hpp>
#include <floe/field/walls.hpp>
#include <floe/field/water.hpp>
#include <floe/integrate/symplectic_euler.hpp>
#include <floe/integrate/velocity_verlet.hpp>

#include <floe/measure/energy.hpp>
#include <floe/measure/gauge.hpp>
#include <floe/measure/ice_load.hpp>
#include <floe/measure/ice_sheet.hpp>
#include <floe/measure/load_curve.hpp>
#include <floe/measure/specimen_test.hpp>
#include <floe/scene/bonding.hpp>
#include <floe/scene/granular_box.hpp>
#include <floe/scene/lattice.hpp>
#include <floe/scene/level_ice.hpp>
#include <floe/scene/specimen.hpp>
#include <floe/simulation.hpp>
