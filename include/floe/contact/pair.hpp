// SPDX-License-Identifier: MIT
/// @file
/// What a contact law sees of a pair, and what it returns. The loop in floe::detail does the
/// vector work (normal, relative velocity at the contact point, tangential spring history,
/// Coulomb cap, torques); a law only turns the overlap and the pair's properties into spring
/// and damping coefficients:
///
///   F_n = f_elastic(delta) - gamma_n v_n            (v_n > 0: separating; F_n > 0: repulsive)
///   F_t = -k_t xi - gamma_t v_t  while k_t |xi| <= mu max(F_n, 0); else mu F_n along -xi
///
/// where xi is the tangential displacement accumulated since the contact began, kept in the
/// current tangent plane.
#pragma once

namespace floe::contact {

/// Properties of a pair in contact.
template <class S>
struct pair_props {
    S r_eff; ///< R* = r_i r_j / (r_i + r_j), m
    S m_eff; ///< m* = m_i m_j / (m_i + m_j), kg (a fixed or driven partner counts as infinitely heavy)
    S e_eff; ///< E*, Pa
    S g_eff; ///< G*, Pa
};

/// Spring and damping coefficients of a contact at a given overlap.
template <class S>
struct contact_coeffs {
    S f_elastic; ///< elastic normal force, N (>= 0)
    S gamma_n;   ///< normal damping coefficient, N s/m
    S k_t;       ///< tangential stiffness, N/m
    S gamma_t;   ///< tangential damping coefficient, N s/m
};

/// The stiffest a pair's normal and tangential springs may get soon, for the time-step
/// estimate, N/m.
template <class S>
struct stiffness_bound {
    S normal;
    S tangential;
};

} // namespace floe::contact
