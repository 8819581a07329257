// SPDX-License-Identifier: MIT
/// @file
/// Load curve of a specimen test and the paper's strength and stiffness measures.
///
/// The load P is the total force the specimen exerts on the driven tool (pin or top plate)
/// against its motion (paper section 3.1: "the total contact force acting on the loading
/// particle"); the deflection U is the tool's displacement since the start, which includes the
/// local indentation under the pin and over the supports, as in the paper. The curve also
/// carries the reading of a gauge on the specimen (measure/gauge.hpp), which does not.
///
/// Bending (eqs. 19, 21):   sigma = 3 P l / (2 b h^2),   E_s = l^2 / (6 h) d sigma / d U
/// Compression (eq. 20):    sigma = P / (b h),           E_s = d sigma / d epsilon, epsilon = U / L
/// The slope d sigma / d U is the least-squares slope of the curve's rising branch between
/// the points A and B where P first reaches `lo` and `hi` of P_max (default 20 % and 60 %):
/// the paper's two-point formula applied to every sample between A and B, which removes the
/// noise of single samples.
#pragma once

#include <floe/scene/specimen.hpp>
#include <floe/store/particle_store.hpp>

#include <cmath>
#include <cstddef>
#include <limits>
#include <span>
#include <vector>

namespace floe::measure {

/// Sum of component `axis` of the forces on the particles `ids`, N.
template <class Dim>
[[nodiscard]] double group_force(const particle_store<Dim>& p, std::span<const particle_id> ids, int axis) {
    double f = 0.0;
    for (auto id : ids) f += double(p.f(axis)[p.index_of(id)]);
    return f;
}

struct curve_point {
    double time;        ///< s
    double deflection;  ///< U: displacement of the driven tool, m
    double gauge;       ///< the specimen gauge's reading (measure/gauge.hpp), m
    double load;        ///< P, N
    std::size_t broken; ///< broken bonds so far
};

/// Which deformation E_s is computed from.
enum class deformation { tool, gauge };

struct test_result {
    double p_max = 0.0;      ///< N
    double u_at_p_max = 0.0; ///< m
    double t_at_p_max = 0.0; ///< s
    double strength = 0.0;   ///< sigma_f (bending) or sigma_c (compression), Pa
    double modulus = std::numeric_limits<double>::quiet_NaN(); ///< E_s, Pa
    double point_a = 0.0, point_b = 0.0; ///< fraction of P_max at A and B
    std::size_t fit_points = 0;
};

/// Stress of the specimen at load P, Pa.
[[nodiscard]] inline double stress(const scene::specimen& s, double load) noexcept {
    if (s.spec.kind == scene::test_kind::bending) return 1.5 * load * s.spec.span / (s.b * s.h * s.h);
    return load / (s.b * s.h);
}

/// P_max, strength and E_s of a recorded curve. With `deformation::gauge` the compression
/// strain is gauge / `gauge_length`; with `deformation::tool` it is U / specimen height.
[[nodiscard]] inline test_result analyse(const scene::specimen& s, std::span<const curve_point> c,
                                         deformation which = deformation::gauge, double gauge_length = 0.0,
                                         double lo = 0.2, double hi = 0.6) {
    test_result r;
    r.point_a = lo;
    r.point_b = hi;
    std::size_t peak = 0;
    for (std::size_t k = 0; k < c.size(); ++k)
        if (c[k].load > c[peak].load) peak = k;
    if (c.empty() || !(c[peak].load > 0.0)) return r;
    r.p_max = c[peak].load;
    r.u_at_p_max = c[peak].deflection;
    r.t_at_p_max = c[peak].time;
    r.strength = stress(s, r.p_max);
    // rising branch: from the last sample below A before the peak, to the first above B
    std::size_t a = 0;
    for (std::size_t k = 0; k < peak; ++k)
        if (c[k].load < lo * r.p_max) a = k + 1;
    // no sample below A before the peak: the curve starts above it (a load applied faster
    // than the sampling resolves), so there is no rising branch to fit
    if (a == 0) return r;
    double su = 0, ss = 0, suu = 0, sus = 0;
    std::size_t n = 0;
    for (std::size_t k = a; k <= peak && c[k].load <= hi * r.p_max; ++k) {
        const double u = which == deformation::gauge ? c[k].gauge : c[k].deflection, sg = stress(s, c[k].load);
        su += u;
        ss += sg;
        suu += u * u;
        sus += u * sg;
        ++n;
    }
    r.fit_points = n;
    if (n < 2) return r;
    const double slope = (double(n) * sus - su * ss) / (double(n) * suu - su * su);
    if (!(slope > 0.0) || !std::isfinite(slope)) return r; // a branch that does not rise: no modulus
    if (s.spec.kind == scene::test_kind::bending) r.modulus = s.spec.span * s.spec.span / (6.0 * s.h) * slope;
    else r.modulus = slope * (which == deformation::gauge ? gauge_length : s.gauge);
    return r;
}

} // namespace floe::measure
