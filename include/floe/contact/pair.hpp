// SPDX-License-Identifier: MIT
/// @file
/// What a contact law sees of a pair, and what it gives back.
///
/// The loop (floe::detail) finds the touching pairs and their kinematics: the unit normal n
/// from i to j, the overlap delta = r_i + r_j - |x_j - x_i| > 0, the contact arms
/// a_i = r_i - delta/2 and a_j = r_j - delta/2 (the contact point sits at x_i + a_i n =
/// x_j - a_j n), and the velocity of j's contact point against i's,
///
///   v_rel = (v_j - v_i) - (a_i w_i + a_j w_j) x n,   v_n = v_rel . n,   v_t = v_rel - v_n n,
///
/// with the relative spin w_rel = w_j - w_i. It hands them, with the pair's properties and its
/// history, to the law's `force`, and applies what comes back: the force F = F_n n + F_t on j
/// and -F on i, each at its contact point, and the law's couple C on j (-C on i):
///
///   T_i = -a_i (n x F) - C,   T_j = -a_j (n x F) + C,
///
/// so momentum and angular momentum are conserved to round-off. Sign conventions: v_n > 0
/// separating, F_n > 0 repulsive.
///
/// History: the numbers a pair keeps from step to step (the tangential spring, a rolling
/// spring), `Law::history_size<D, R>` of them, stored by the loop per neighbour-list slot and
/// cleared when the pair stops touching. They are measured from i to j, so they change sign when
/// the two particles swap places in a pair (the store relies on that when it reorders).
#pragma once

#include <floe/core/lanes.hpp>

namespace floe::contact {

/// Properties of a pair in contact.
template <class S>
struct pair_props {
    S r_eff; ///< R* = r_i r_j / (r_i + r_j), m
    S m_eff; ///< m* = m_i m_j / (m_i + m_j), kg (a fixed or driven partner counts as infinitely heavy)
    S e_eff; ///< E*, Pa
    S g_eff; ///< G*, Pa
};

/// The kinematics of a touching pair at one evaluation, in the lane type V (a scalar or a pack),
/// for dimension D with R rotational components (1 in 2D, 3 in 3D).
template <class V, int D, int R>
struct kinematics {
    V n[D];             ///< unit normal from i to j
    V delta;            ///< overlap, m (> 0)
    V v_n;              ///< normal relative velocity, m/s (> 0 separating)
    V v_t[D];           ///< tangential relative velocity of the contact points, m/s
    V w_rel[R];         ///< w_j - w_i, rad/s
    V a_i, a_j;         ///< contact arms, m
    pair_props<V> props; ///< R*, m*, E*, G*
    /// The step, s. 0 asks for the force of the stored state: a history must not move (the
    /// stress probe and the ledger re-evaluate a pair this way after a step).
    V dt;
};

/// What a law returns for a touching pair.
template <class V, int D, int R>
struct contact_force {
    V normal;             ///< F_n along n on j, N (> 0 repulsive)
    V tangential[D];      ///< F_t on j, N (in the tangent plane)
    V couple[R];          ///< pure couple on j, N m (-couple on i); read only when the law has couples
    V damping;            ///< the dissipative part of F_n, N (the energy ledger's dashpot tally)
    lane_mask<V> sliding; ///< a spring at its cap: the ledger books the pair's tangential loss as friction
};

/// Spring and damping coefficients of a spring-dashpot contact at a given overlap.
template <class S>
struct contact_coeffs {
    S f_elastic; ///< elastic normal force, N (>= 0)
    S gamma_n;   ///< normal damping coefficient, N s/m
    S k_t;       ///< tangential stiffness, N/m
    S gamma_t;   ///< tangential damping coefficient, N s/m
};

/// The stiffest a pair's springs may get soon, for the time-step estimate.
template <class S>
struct stiffness_bound {
    S normal;         ///< N/m
    S tangential;     ///< N/m
    S rolling = S(0); ///< N m/rad, a spring on the relative rotation (0: none)
};

} // namespace floe::contact
