// SPDX-License-Identifier: MIT
/// @file
/// No bonds: the bond store and the bond loop are compiled out of `simulation<Model>`.
#pragma once

#include <floe/concepts/bond_law.hpp>
#include <floe/core/disk2d.hpp>
#include <floe/core/sphere3d.hpp>

namespace floe::bond {

struct no_bond {
    static constexpr bool enabled = false;
};

static_assert(BondLaw<no_bond, disk2d<double>>);
static_assert(BondLaw<no_bond, sphere3d<float>>);

} // namespace floe::bond
