// SPDX-License-Identifier: MIT
/// @file
/// Bulk material of a particle: density for its mass, Young's modulus and Poisson ratio for the
/// contact laws. Pairs of materials combine as in Hertz theory (Johnson 1985, LIGGGHTS):
///
///   1/E* = (1 - nu_i^2)/E_i + (1 - nu_j^2)/E_j
///   1/G* = 2 (2 - nu_i)(1 + nu_i)/E_i + 2 (2 - nu_j)(1 + nu_j)/E_j
#pragma once

#include <floe/core/error.hpp>

namespace floe {

/// Material parameters, SI units.
template <class S>
struct material {
    S density = S(920);        ///< rho, kg/m^3 (sea ice, paper Table 1)
    S youngs_modulus = S(1e9); ///< E, Pa
    S poisson = S(0.3);        ///< nu, dimensionless, in [0, 0.5)

    /// Throws `floe::invalid_argument` naming the first field out of its domain.
    void validate() const {
        detail::require_positive("density", density);
        detail::require_positive("youngs_modulus", youngs_modulus);
        detail::require_in_range("poisson", poisson, S(0), S(0.4999));
    }
};

/// Effective moduli of a material pair.
template <class S>
struct pair_moduli {
    S e_eff; ///< E*, Pa
    S g_eff; ///< G*, Pa
};

template <class S>
[[nodiscard]] pair_moduli<S> combine(const material<S>& a, const material<S>& b) noexcept {
    const S inv_e = (S(1) - a.poisson * a.poisson) / a.youngs_modulus +
                    (S(1) - b.poisson * b.poisson) / b.youngs_modulus;
    const S inv_g = S(2) * (S(2) - a.poisson) * (S(1) + a.poisson) / a.youngs_modulus +
                    S(2) * (S(2) - b.poisson) * (S(1) + b.poisson) / b.youngs_modulus;
    return {S(1) / inv_e, S(1) / inv_g};
}

} // namespace floe
