// SPDX-License-Identifier: MIT
/// @file
/// `BondLaw<B, Dim>`: what a bond law must provide. `no_bond` is a disabled policy: the bond
/// store and loop are compiled out. An active law derives each bond's constants once, when the
/// bond is made, and turns stored forces into the stresses its breakage criterion compares
/// with the strengths; the incremental update and the breakage loop live in floe::detail.
#pragma once

#include <floe/concepts/contact_law.hpp>
#include <floe/concepts/dimension.hpp>
#include <floe/store/bond_store.hpp>

#include <concepts>

namespace floe {

template <class B, class Dim>
concept active_bond_law =
    Dimension<Dim> && B::enabled && std::copy_constructible<B> &&
    requires(const B& law, const Dim& dim, typename Dim::scalar s) {
        // stiffness, section and strength of a bond between radii r_i and r_j
        { law.constants(dim, s, s) } noexcept -> std::same_as<bond_constants<typename Dim::scalar>>;
        // (sigma_max, tau_max) from F_n, |F_t|, |M_bend|, |M_twist| and the section moduli
        { B::stress(s, s, s, s, s, s, s) } noexcept;
    };

template <class B, class Dim>
concept BondLaw = Dimension<Dim> && (disabled_policy<B> || active_bond_law<B, Dim>);

} // namespace floe
