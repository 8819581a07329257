// SPDX-License-Identifier: MIT
/// @file
/// `ContactLaw<L, Dim>`: what a contact law must provide. See contact/pair.hpp for the sign
/// conventions. A law is a small struct with `const noexcept` members; it never loops.
#pragma once

#include <floe/concepts/dimension.hpp>
#include <floe/contact/pair.hpp>

#include <concepts>

namespace floe {

/// A policy that is switched off (`no_contact`, `no_bond`): its loop is compiled out.
template <class P>
concept disabled_policy = requires {
    requires !P::enabled;
};

template <class L, class Dim>
concept active_contact_law =
    Dimension<Dim> && L::enabled && std::copy_constructible<L> &&
    requires(const L& law, typename Dim::scalar delta, const contact::pair_props<typename Dim::scalar>& p) {
        // spring and damping coefficients at overlap delta > 0
        { law.coefficients(delta, p) } noexcept -> std::same_as<contact::contact_coeffs<typename Dim::scalar>>;
        // Coulomb coefficient mu
        { law.template friction<typename Dim::scalar>() } noexcept -> std::same_as<typename Dim::scalar>;
        // the stiffest the pair may get soon (time-step estimate), at least the current one
        { law.reference_stiffness(p, delta) } noexcept -> std::same_as<contact::stiffness_bound<typename Dim::scalar>>;
        // damping ratio of the linearised contact (it lowers the stable time step)
        { law.damping_ratio() } noexcept -> std::convertible_to<double>;
    };

template <class L, class Dim>
concept ContactLaw = Dimension<Dim> && (disabled_policy<L> || active_contact_law<L, Dim>);

} // namespace floe
