// SPDX-License-Identifier: MIT
/// @file
/// Parallel bond with brittle breakage (Potyondy & Cundall 2004; the ice-beam paper, eqs. 5-18).
///
/// Geometry of the bond between particles i and j:
///   R_b = lambda_R min(r_i, r_j),  l_b = r_i + r_j   (eq. 5; eq. 6 read as l_b = r_i + r_j)
///   section from the dimension policy: 2D the cuboid S_b = 2 R_b h_b, I_z = (2/3) h_b R_b^3,
///   I_x = I_y = (1/6) h_b^3 R_b, J = I_y + I_z; 3D the cylinder pi R_b^2, pi R_b^4/4, pi R_b^4/2.
/// Stiffness per unit area: k_bn = E_b / l_b, k_bt = k_bn / lambda_ns (eqs. 7-8).
///
/// Forces and moments start at zero and grow by increments from the relative motion at the
/// bond centre, V = v_j + w_j x (-a_j n) - v_i - w_i x (a_i n) (eqs. 11-14):
///   dF_n = k_bn S_b (V.n) dt                (tension positive)
///   dF_t = -k_bt S_b V_t dt                 (on j)
///   dM_b = -k_bn I (w_j - w_i)_bend dt,  dM_tw = -k_bt J (w_j - w_i)_twist dt
/// The stored shear force and moment turn with the bond axis (3D: the rotation taking the old
/// axis to the new one, then the mean spin about it; 2D: they live in the bond frame).
///
/// Failure (eqs. 16-18), beam theory on the outer fibre:
///   sigma_max = F_n / S_b + |M_bend| R_b / I     (2D: I = I_z; compression lowers it)
///   tau_max   = |F_t| / S_b + |M_tw| R_b / J     (no twist in 2D)
/// The bond breaks when sigma_max > sigma_b (tension) or tau_max > tau_b (shear), for good.
#pragma once

#include <floe/bond/break_record.hpp>
#include <floe/concepts/bond_law.hpp>
#include <floe/core/disk2d.hpp>
#include <floe/core/error.hpp>
#include <floe/core/sphere3d.hpp>
#include <floe/store/bond_store.hpp>

#include <algorithm>
#include <cstdint>

namespace floe::bond {

/// Stress state of a bond, Pa.
template <class S>
struct bond_stress {
    S sigma; ///< sigma_max, tensile outer-fibre stress
    S tau;   ///< tau_max, shear stress
};

struct parallel_bond {
    static constexpr bool enabled = true;

    struct parameters {
        double youngs_modulus = 1e9;  ///< E_b, Pa (paper Table 1)
        double stiffness_ratio = 2.0; ///< lambda_ns = k_bn / k_bt
        double radius_factor = 1.0;   ///< lambda_R in (0, 1]
        double tensile_strength = 1e6; ///< sigma_b, Pa
        double shear_strength = 0.0;  ///< tau_b, Pa; 0 = same as sigma_b (paper section 2.3)
    };

    parallel_bond() : parallel_bond(parameters{}) {}
    explicit parallel_bond(const parameters& p) : p_(p) {
        floe::detail::require_positive("bond youngs_modulus", p.youngs_modulus);
        floe::detail::require_positive("bond stiffness_ratio", p.stiffness_ratio);
        floe::detail::require_in_range("bond radius_factor", p.radius_factor, 1e-6, 1.0);
        floe::detail::require_positive("bond tensile_strength", p.tensile_strength);
        floe::detail::require_non_negative("bond shear_strength", p.shear_strength);
        if (p_.shear_strength == 0.0) p_.shear_strength = p_.tensile_strength;
    }

    [[nodiscard]] const parameters& params() const noexcept { return p_; }

    /// Constants of a bond between particles of radii ri and rj.
    template <class Dim>
    [[nodiscard]] bond_constants<typename Dim::scalar> constants(const Dim& dim, typename Dim::scalar ri,
                                                                 typename Dim::scalar rj) const noexcept {
        using S = typename Dim::scalar;
        const S rb = static_cast<S>(p_.radius_factor) * std::min(ri, rj);
        const S lb = ri + rj;
        const auto sec = dim.section(rb);
        const S kn = static_cast<S>(p_.youngs_modulus) / lb;
        const S kt = kn / static_cast<S>(p_.stiffness_ratio);
        return {kn * sec.area, kt * sec.area, kn * sec.i_bend, kt * sec.j_polar, sec.area,
                sec.i_bend / sec.half_width, sec.j_polar / sec.half_width,
                static_cast<S>(p_.tensile_strength), static_cast<S>(p_.shear_strength)};
    }

    /// Beam-theory stresses from the stored forces (bending and twisting magnitudes given).
    template <class S>
    [[nodiscard]] static bond_stress<S> stress(S fn, S ft_abs, S m_bend_abs, S m_twist_abs, S area, S bend_modulus,
                                               S polar_modulus) noexcept {
        return {fn / area + m_bend_abs / bend_modulus, ft_abs / area + m_twist_abs / polar_modulus};
    }

private:
    parameters p_;
};

static_assert(BondLaw<parallel_bond, disk2d<double>>);
static_assert(BondLaw<parallel_bond, disk2d<float>>);
static_assert(BondLaw<parallel_bond, sphere3d<double>>);

} // namespace floe::bond
