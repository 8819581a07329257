// SPDX-License-Identifier: MIT
/// @file
/// `BondLaw<B, Dim>`: what a bond law must provide. `no_bond` is a disabled policy: the bond
/// store and loop are compiled out.
#pragma once

#include <floe/concepts/contact_law.hpp>
#include <floe/concepts/dimension.hpp>

namespace floe {

template <class B, class Dim>
concept BondLaw = Dimension<Dim> && disabled_policy<B>;

} // namespace floe
