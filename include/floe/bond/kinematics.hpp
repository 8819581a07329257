// SPDX-License-Identifier: MIT
/// @file
/// What a bond law sees of a bond at one step, and what it gives back.
///
/// The loop (floe::detail) takes the axis n from i to j at the end of the step, the bond centre
/// at a_i = r_i s and a_j = r_j s from the centres (s = |d| / (r_i + r_j)), and the relative
/// motion at the centre, V = (v_j - v_i) - (a_i w_i + a_j w_j) x n, in the forms the law's
/// increments use:
///   u_n  the rate at which the bond's length changed over the step (detail::stretch_rate: V . n
///        corrected for the turn of the axis, so that a rigid turn builds no tension),
///   v_t  the tangential part of V less u_n n (3D: a vector; 2D: its component along
///        t = (-n_y, n_x)),
///   w_rel = w_j - w_i and w_sum = w_i + w_j (the spin of the bond about its axis is
///        w_sum . n / 2).
/// The law keeps its own state per bond: constants derived when the bond is made, and a
/// history its increments update; the store holds both in SoA form. From them the law says
/// what the bond applies, `bond_force`: the loop puts -F_n n + F_t on j and the opposite on i,
/// each at its arm, and the moment M on j (-M on i):
///   T_j = M - a_j (n x F_t),   T_i = -M - a_i (n x F_t),
/// so momentum and angular momentum are conserved.
#pragma once

#include <floe/bond/break_record.hpp>
#include <floe/core/lanes.hpp>

namespace floe::bond {

/// Shear components a bond stores in D dimensions: the component along t in 2D, a vector in 3D.
template <int D>
inline constexpr int shear_dim = D == 2 ? 1 : 3;

/// The kinematics of a bond at one step, in the lane type V, for dimension D with R rotational
/// components.
template <class V, int D, int R>
struct kinematics {
    V n[D];              ///< unit axis from i to j
    V u_n;               ///< stretch rate, m/s (> 0 lengthening)
    V v_t[shear_dim<D>]; ///< tangential velocity at the bond centre, m/s
    V w_rel[R];          ///< w_j - w_i, rad/s
    V w_sum[R];          ///< w_i + w_j, rad/s
    V dt;                ///< the step, s
};

/// What a bond applies, read off its state.
template <class V, int D, int R>
struct bond_force {
    V normal;              ///< F_n, N, tension positive: the force on j is -F_n n + F_t
    V shear[shear_dim<D>]; ///< F_t on j, N (2D: along t = (-n_y, n_x))
    V moment[R];           ///< M on j, N m (-M on i)
};

/// The verdict of a bond's break test, for one bond.
template <class S>
struct failure {
    bool broken = false;
    break_mode mode = break_mode::tension; ///< the criterion exceeded (the larger ratio if both)
    S sigma = S(0);                        ///< the tensile stress the test compared, Pa
    S tau = S(0);                          ///< the shear stress, Pa
    S utilisation = S(0);                  ///< the larger of sigma / sigma_b and tau / tau_b
};

/// A bond's springs for the time-step estimate.
template <class S>
struct bond_stiffness {
    S normal;     ///< N/m
    S tangential; ///< N/m
    S rotational; ///< N m/rad
};

} // namespace floe::bond
