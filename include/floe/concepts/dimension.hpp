// SPDX-License-Identifier: MIT
/// @file
/// `Dimension`: what a dimension policy (disk2d, sphere3d) must provide.
#pragma once

#include <floe/core/bond_section.hpp>

#include <concepts>
#include <cstddef>

namespace floe {

template <class D>
concept Dimension =
    // the scalar type of every field, so float builds stay float
    std::floating_point<typename D::scalar> &&
    // translational, rotational and orientation components: they size the SoA store
    (D::dim == 2 || D::dim == 3) && (D::rot_dim == 1 || D::rot_dim == 3) &&
    (D::orient_dim == 1 || D::orient_dim == 4) &&
    // a policy is a small value the store keeps (the 2D thickness)
    std::copy_constructible<D> &&
    requires(const D& d, typename D::scalar s, const typename D::vector& r,
             const typename D::angular& w, typename D::scalar* q[D::orient_dim],
             const typename D::scalar* wp[D::rot_dim], std::size_t i) {
        // position-like and angular-velocity-like small vectors
        typename D::vector;
        typename D::angular;
        // particle mass from density and radius (2D uses the thickness)
        { d.mass(s, s) } -> std::same_as<typename D::scalar>;
        // moment of inertia from mass and radius
        { D::inertia(s, s) } -> std::same_as<typename D::scalar>;
        // omega x r: velocity of a point on a rotating particle
        { D::cross(w, r) } -> std::same_as<typename D::vector>;
        // r x f: the torque of a force
        { D::moment(r, r) } -> std::same_as<typename D::angular>;
        // orientation update by omega dt in place, for particle i of the SoA arrays
        { D::rotate(q, i, wp, s) } -> std::same_as<void>;
        // cross-section of a bond of half-width r_b
        { d.section(s) } -> std::same_as<bond_section<typename D::scalar>>;
    };

} // namespace floe
