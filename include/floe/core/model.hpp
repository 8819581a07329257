// SPDX-License-Identifier: MIT
/// @file
/// `floe::model`: the compile-time bundle of the policies a simulation is made of.
///
///   using ice = floe::model<floe::disk2d<double>, floe::contact::hertz,
///                           floe::bond::no_bond, floe::integrate::velocity_verlet>;
///
/// After the integrator come options, in any order: `floe::track_energy` switches the energy
/// ledger on (core/energy.hpp; without it the ledger's code is compiled out of the step), and
/// each external field (water, rigid walls: concepts/field.hpp) adds its forces. A model
/// without fields compiles none of their code.
///
/// A wrong policy fails here, with the concept it breaks named in the error.
#pragma once

#include <floe/concepts/bond_law.hpp>
#include <floe/concepts/contact_law.hpp>
#include <floe/concepts/dimension.hpp>
#include <floe/concepts/field.hpp>
#include <floe/concepts/integrator.hpp>
#include <floe/integrate/velocity_verlet.hpp>

#include <concepts>
#include <tuple>
#include <type_traits>

namespace floe {

/// The energy ledger on: the step tallies the work of driven particles and the energy
/// dissipated by damping, friction, broken bonds and local damping (`simulation::energy()`).
struct track_energy {
    static constexpr bool enabled = true;
};
/// The default: no ledger, none of its code in the step.
struct no_energy_tracking {
    static constexpr bool enabled = false;
};

namespace detail {

template <class T>
inline constexpr bool is_energy_option = std::same_as<T, track_energy> || std::same_as<T, no_energy_tracking>;

/// The options that are fields, in their order, as a std::tuple type.
template <class... Options>
struct fields_of {
    using type = decltype(std::tuple_cat(
        std::declval<std::conditional_t<is_energy_option<Options>, std::tuple<>, std::tuple<Options>>>()...));
};

} // namespace detail

/// A model option: the energy switch, or a field of dimension Dim with contact law Contact.
template <class T, class Dim, class Contact>
concept ModelOption = detail::is_energy_option<T> || Field<T, Dim, Contact>;

template <Dimension Dim, class Contact, class Bond, class Integ = integrate::velocity_verlet, class... Options>
    requires ContactLaw<Contact, Dim> && BondLaw<Bond, Dim> && Integrator<Integ, Dim> &&
             (ModelOption<Options, Dim, Contact> && ...) &&
             (((std::same_as<Options, track_energy> ? 1 : 0) + ... + 0) <= 1)
struct model {
    using dimension = Dim;
    using contact_law = Contact;
    using bond_law = Bond;
    using integrator = Integ;
    using energy_tracking =
        std::conditional_t<(std::same_as<Options, track_energy> || ...), track_energy, no_energy_tracking>;
    /// The fields, in the order the model lists them (a std::tuple type).
    using fields = typename detail::fields_of<Options...>::type;
    using scalar = typename Dim::scalar;
};

} // namespace floe
