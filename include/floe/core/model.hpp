// SPDX-License-Identifier: MIT
/// @file
/// `floe::model`: the compile-time bundle of the four policies a simulation is made of.
///
///   using ice = floe::model<floe::disk2d<double>, floe::contact::hertz,
///                           floe::bond::no_bond, floe::integrate::velocity_verlet>;
///
/// A wrong policy fails here, with the concept it breaks named in the error.
#pragma once

#include <floe/concepts/bond_law.hpp>
#include <floe/concepts/contact_law.hpp>
#include <floe/concepts/dimension.hpp>
#include <floe/concepts/integrator.hpp>
#include <floe/integrate/velocity_verlet.hpp>

namespace floe {

template <Dimension Dim, class Contact, class Bond, class Integ = integrate::velocity_verlet>
    requires ContactLaw<Contact, Dim> && BondLaw<Bond, Dim> && Integrator<Integ, Dim>
struct model {
    using dimension = Dim;
    using contact_law = Contact;
    using bond_law = Bond;
    using integrator = Integ;
    using scalar = typename Dim::scalar;
};

} // namespace floe
