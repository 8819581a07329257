// SPDX-License-Identifier: MIT
/// @file
/// Helpers of the bond tests: the bonded model without contacts, particles by position and
/// motion, and the parallel-bond constants written out from the paper's formulas (not taken from
/// the library, so the tests compare against them).
#pragma once

#include "../support/test_support.hpp"

#include <floe/floe.hpp>

#include <Eigen/Geometry> // cross products of the torque checks
#include <doctest/doctest.h>

#include <cmath>
#include <cstddef>
#include <limits>
#include <numbers>

namespace floe_bond_test {

constexpr double pi = std::numbers::pi;

/// Bond Young's modulus E_b, Pa (paper Table 1).
constexpr double bond_modulus = 1e9;
/// lambda_ns = k_bn / k_bt (paper).
constexpr double stiffness_ratio = 2.0;
/// A tensile strength no stiffness test reaches, Pa.
constexpr double unbreakable = 1e15;

template <class Dim>
using bonded_model = floe::model<Dim, floe::contact::no_contact, floe::bond::parallel_bond,
                                 floe::integrate::velocity_verlet>;
template <class Dim>
using bonded_sim = floe::simulation<bonded_model<Dim>>;

/// A simulation of bonded ice particles (Table 1 density) without contacts.
template <class Dim>
[[nodiscard]] bonded_sim<Dim> make_sim(double tensile_strength = unbreakable, double shear_strength = 0.0,
                                       double ratio = stiffness_ratio) {
    floe::bond::parallel_bond law(floe::bond::parallel_bond::parameters{.youngs_modulus = bond_modulus,
                                                                        .stiffness_ratio = ratio,
                                                                        .radius_factor = 1.0,
                                                                        .tensile_strength = tensile_strength,
                                                                        .shear_strength = shear_strength});
    bonded_sim<Dim> sim(floe_test::make_dimension<Dim>(), {}, law);
    sim.add_material(floe_test::ice<typename Dim::scalar>());
    return sim;
}

/// `simulation::bond_energy() const` reads the stored bond axis from a const store: tested
/// here, so a store without the const accessor fails a check instead of the whole test build.
template <class Sim>
inline constexpr bool bond_energy_compiles = requires(const Sim& sim) { sim.bond_energy(); };

/// sim.bond_energy(), or NaN (failing every comparison) with a failed check while it does not compile.
template <class Sim>
[[nodiscard]] double bond_energy(const Sim& sim) {
    if constexpr (bond_energy_compiles<Sim>) {
        return sim.bond_energy();
    } else {
        FAIL_CHECK("simulation::bond_energy() does not compile in 3D: bond_store has no const axis(int)");
        return std::numeric_limits<double>::quiet_NaN();
    }
}

/// (x, y) in 2D, (x, y, z) in 3D.
template <class Dim>
[[nodiscard]] typename Dim::vector vec(double x, double y, double z = 0.0) {
    typename Dim::vector v;
    v[0] = typename Dim::scalar(x);
    v[1] = typename Dim::scalar(y);
    if constexpr (Dim::dim == 3) v[2] = typename Dim::scalar(z);
    return v;
}

/// An angular velocity: 2D keeps only the z component.
template <class Dim>
[[nodiscard]] typename Dim::angular ang(double x, double y, double z) {
    typename Dim::angular w;
    if constexpr (Dim::dim == 2) {
        w[0] = typename Dim::scalar(z);
    } else {
        w[0] = typename Dim::scalar(x);
        w[1] = typename Dim::scalar(y);
        w[2] = typename Dim::scalar(z);
    }
    return w;
}

/// Adds a particle; returns its stable id.
template <class Sim, class V, class W>
floe::particle_id add(Sim& sim, const V& x, double r, floe::motion m, const V& v, const W& w) {
    using Dim = typename Sim::dimension;
    floe::particle_spec<Dim> s;
    s.position = x;
    s.velocity = v;
    s.angular_velocity = w;
    s.radius = typename Dim::scalar(r);
    s.motion = m;
    return sim.add_particle(s);
}
template <class Sim, class V>
floe::particle_id add(Sim& sim, const V& x, double r, floe::motion m = floe::motion::free) {
    using Dim = typename Sim::dimension;
    return add(sim, x, r, m, V(V::Zero()), typename Dim::angular(Dim::angular::Zero()));
}

/// The 3D moment r x f, or its z component in 2D, as a 3-vector.
template <class V>
[[nodiscard]] Eigen::Vector3d moment3(const V& r, const V& f) {
    Eigen::Vector3d a = Eigen::Vector3d::Zero(), b = Eigen::Vector3d::Zero();
    for (int k = 0; k < V::RowsAtCompileTime; ++k) {
        a[k] = double(r[k]);
        b[k] = double(f[k]);
    }
    return a.cross(b);
}
/// An angular quantity (torque, angular velocity) as a 3-vector (2D: along z).
template <class A>
[[nodiscard]] Eigen::Vector3d angular3(const A& w) {
    if constexpr (A::RowsAtCompileTime == 1) return {0.0, 0.0, double(w[0])};
    else return {double(w[0]), double(w[1]), double(w[2])};
}
/// A vector of the dimension as a 3-vector (z = 0 in 2D).
template <class V>
[[nodiscard]] Eigen::Vector3d vector3(const V& x) {
    Eigen::Vector3d a = Eigen::Vector3d::Zero();
    for (int k = 0; k < V::RowsAtCompileTime; ++k) a[k] = double(x[k]);
    return a;
}

/// The parallel bond between radii ri and rj from the paper's formulas (eqs. 5-14):
/// R_b = min(ri, rj), l_b = ri + rj, k_bn = E_b / l_b, k_bt = k_bn / lambda_ns (`ratio`); section 2D the
/// cuboid of the disk thickness h (S_b = 2 R_b h, I_z = (2/3) h R_b^3), 3D the cylinder
/// (pi R_b^2, pi R_b^4 / 4, J = pi R_b^4 / 2).
struct analytic_bond {
    double rb, lb, kn, kt;        ///< m, m, Pa/m, Pa/m
    double area, inertia, polar;  ///< S_b, I (bending), J
    [[nodiscard]] double kn_area() const { return kn * area; }
    [[nodiscard]] double kt_area() const { return kt * area; }
    [[nodiscard]] double kn_inertia() const { return kn * inertia; }
    [[nodiscard]] double kt_polar() const { return kt * polar; }
};

template <class Dim>
[[nodiscard]] analytic_bond bond_of(double ri, double rj, double ratio = stiffness_ratio) {
    analytic_bond b{};
    b.rb = std::min(ri, rj);
    b.lb = ri + rj;
    b.kn = bond_modulus / b.lb;
    b.kt = b.kn / ratio;
    if constexpr (Dim::dim == 2) {
        const double h = floe_test::thickness;
        b.area = 2.0 * b.rb * h;
        b.inertia = 2.0 / 3.0 * h * b.rb * b.rb * b.rb;
        b.polar = b.inertia + h * h * h * b.rb / 6.0;
    } else {
        b.area = pi * b.rb * b.rb;
        b.inertia = pi * std::pow(b.rb, 4) / 4.0;
        b.polar = pi * std::pow(b.rb, 4) / 2.0;
    }
    return b;
}

/// A unit bond axis off the coordinate axes, and a unit vector perpendicular to it, so a
/// component mix-up shows: 2D (1, 2)/sqrt 5 and (-2, 1)/sqrt 5; 3D (1, 2, 2)/3 and (2, -1, 0)/sqrt 5.
template <class Dim>
[[nodiscard]] Eigen::Vector3d bond_axis() {
    if constexpr (Dim::dim == 2) return Eigen::Vector3d(1.0, 2.0, 0.0) / std::sqrt(5.0);
    else return Eigen::Vector3d(1.0, 2.0, 2.0) / 3.0;
}
template <class Dim>
[[nodiscard]] Eigen::Vector3d bond_normal() {
    if constexpr (Dim::dim == 2) return Eigen::Vector3d(-2.0, 1.0, 0.0) / std::sqrt(5.0);
    else return Eigen::Vector3d(2.0, -1.0, 0.0) / std::sqrt(5.0);
}
/// The dimension's vector of a 3-vector (drops z in 2D).
template <class Dim>
[[nodiscard]] typename Dim::vector from3(const Eigen::Vector3d& a) {
    return vec<Dim>(a[0], a[1], a[2]);
}
template <class Dim>
[[nodiscard]] typename Dim::angular ang_from3(const Eigen::Vector3d& a) {
    return ang<Dim>(a[0], a[1], a[2]);
}

} // namespace floe_bond_test
