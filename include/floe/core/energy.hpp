// SPDX-License-Identifier: MIT
/// @file
/// The energy ledger of a simulation (model policy `floe::track_energy`).
///
/// Stored energies are read off the state; the others are tallied step by step from the start
/// of the ledger (the first step, or `simulation::reset_energy()`):
///
///   kinetic           sum over free particles of m v^2 / 2 + I w^2 / 2
///   bond_strain       the intact bonds' F_n^2/(2 k_n A) + |F_t|^2/(2 k_t A) + M_b^2/(2 k_n I)
///                     (+ M_tw^2/(2 k_t J) in 3D)
///   contact_elastic   the normal springs' elastic energy (Hertz: 8/15 E* sqrt(R*) delta^5/2)
///                     plus k_t |xi|^2 / 2 of the tangential springs
///   gravity_potential -sum over free particles of m g . x
///   work_in           work done on the scene by the driven particles (pins, plates):
///                     -integral of sum F . v + T . w over them, trapezoidal in time
///   damping           the contact dashpots: integral of gamma_n v_n^2 + gamma_t |v_t|^2
///   friction          Coulomb slip: k_t (|xi_trial|^2 - |xi_capped|^2) / 2 each time the cap
///                     cuts a tangential spring back
///   breakage          the strain energy a bond held when it broke
///   local_damping     Cundall's local damping: integral of alpha sum |F_c| |v_c|
///   field_stored      what the model's fields store (concepts/field.hpp): the buoyancy
///                     potential, the springs of the contacts with rigid walls
///   field_dissipated  what the fields take out of the motion: water drag, the wall contacts'
///                     dashpots and slip (a moving wall's work is in work_in)
///
/// The balance `start + work_in = stored + dissipated` holds up to the time discretisation
/// (second order in dt for velocity Verlet), the change of the Mindlin tangential stiffness
/// with the overlap (k_t |xi|^2 / 2 is not a potential when k_t varies), and the energy of a
/// tangential spring when its contact opens. `residual()` is what is left over.
#pragma once

#include <algorithm>
#include <cmath>

namespace floe {

struct energy_balance {
    double kinetic = 0.0;           ///< J, free particles
    double bond_strain = 0.0;       ///< J, intact bonds
    double contact_elastic = 0.0;   ///< J
    double gravity_potential = 0.0; ///< J, relative to the origin
    double work_in = 0.0;           ///< J, by driven particles since the start
    double damping = 0.0;           ///< J dissipated by the contact dashpots
    double friction = 0.0;          ///< J dissipated by sliding
    double breakage = 0.0;          ///< J released by broken bonds
    double local_damping = 0.0;     ///< J dissipated by local damping
    double field_stored = 0.0;      ///< J stored by the fields (buoyancy potential, wall springs)
    double field_dissipated = 0.0;  ///< J dissipated by the fields (drag, wall dashpots and slip)
    double start = 0.0;             ///< J stored at the start of the ledger

    [[nodiscard]] double stored() const noexcept {
        return kinetic + bond_strain + contact_elastic + gravity_potential + field_stored;
    }
    [[nodiscard]] double dissipated() const noexcept {
        return damping + friction + breakage + local_damping + field_dissipated;
    }
    /// start + work_in - stored - dissipated, J: zero for an exact integration.
    [[nodiscard]] double residual() const noexcept { return start + work_in - stored() - dissipated(); }
    /// |residual| over the energy that went through the ledger (the larger of the work done,
    /// the starting energy and the energy now stored plus dissipated); 0 when nothing moved.
    [[nodiscard]] double relative_residual() const noexcept {
        const double scale = std::max({std::abs(work_in), std::abs(start), std::abs(stored()) + dissipated()});
        return scale > 0.0 ? std::abs(residual()) / scale : 0.0;
    }
};

} // namespace floe
