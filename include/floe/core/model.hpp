// SPDX-License-Identifier: MIT
/// @file
/// `floe::model`: the compile-time bundle of the policies a simulation is made of.
///
///   using ice = floe::model<floe::disk2d<double>, floe::contact::hertz,
///                           floe::bond::no_bond, floe::integrate::velocity_verlet>;
///
/// A fifth, optional policy switches the energy ledger on (`floe::track_energy`; see
/// core/energy.hpp); without it the ledger's code is compiled out of the step.
///
/// A wrong policy fails here, with the concept it breaks named in the error.
#pragma once

#include <floe/concepts/bond_law.hpp>
#include <floe/concepts/contact_law.hpp>
#include <floe/concepts/dimension.hpp>
#include <floe/concepts/integrator.hpp>
#include <floe/integrate/velocity_verlet.hpp>

#include <concepts>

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

template <Dimension Dim, class Contact, class Bond, class Integ = integrate::velocity_verlet,
          class Energy = no_energy_tracking>
    requires ContactLaw<Contact, Dim> && BondLaw<Bond, Dim> && Integrator<Integ, Dim> &&
             (std::same_as<Energy, track_energy> || std::same_as<Energy, no_energy_tracking>)
struct model {
    using dimension = Dim;
    using contact_law = Contact;
    using bond_law = Bond;
    using integrator = Integ;
    using energy_tracking = Energy;
    using scalar = typename Dim::scalar;
};

} // namespace floe
