// SPDX-License-Identifier: MIT
// Scenes with fields that the MPI tests compare, each small and loaded fast so that it touches
// its walls and (where it has bonds) breaks within a short run: level ice floating in water,
// pushed by a sloping structure against a back wall; a bonded block pressed between two rigid
// platens; a column of loose disks that collapses under gravity in a box of three walls; in 3D,
// a level-ice sheet of spheres in water pushed by an upward-breaking cone against a back wall.
// With them the state of every particle by stable id, from one process or gathered from the
// ranks, and the walls' loads and statistics compared bit for bit.
#pragma once

#include "beam_state.hpp"

#include <floe/field/walls.hpp>
#include <floe/field/water.hpp>
#include <floe/floe.hpp>
#include <floe/mpi/decomposition.hpp>
#include <floe/scene/granular_box.hpp>
#include <floe/scene/level_ice.hpp>
#include <floe/scene/specimen.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <numbers>
#include <vector>

namespace floe_mpi_test {

using walls = floe::field::walls<floe::contact::hertz>;

/// Ice, water and a structure (examples/ice_structure.cpp).
using ice_model = floe::model<floe::disk2d<double>, floe::contact::hertz, floe::bond::parallel_bond,
                              floe::integrate::velocity_verlet, floe::field::water, walls>;
using ice_sim = floe::simulation<ice_model>;
/// 3D ice, water and a cone (examples/ice_structure.cpp, --dim 3 --structure cone).
using ice3_model = floe::model<floe::sphere3d<double>, floe::contact::hertz, floe::bond::parallel_bond,
                               floe::integrate::velocity_verlet, floe::field::water, walls>;
using ice3_sim = floe::simulation<ice3_model>;
/// A bonded block between platens.
using press_model = floe::model<floe::disk2d<double>, floe::contact::hertz, floe::bond::parallel_bond,
                                floe::integrate::velocity_verlet, walls>;
using press_sim = floe::simulation<press_model>;
/// Loose disks in a box of walls.
using box_model =
    floe::model<floe::disk2d<double>, floe::contact::hertz, floe::bond::no_bond, floe::integrate::velocity_verlet, walls>;
using box_sim = floe::simulation<box_model>;

/// A 2D section (disks 1 m thick) through level ice h_i = 0.1 m thick (4 rows at d = 25 mm,
/// h = 90 mm) and 1.5 m long, 238 disks bonded to give E = 2 GPa and sigma_f = 0.6 MPa
/// (scene::calibrated_bond), floating at its draft under gravity in still water. Wall 0: a
/// steel slope at 45 degrees rising away from the ice, at the height of the sheet's underside
/// `gap` ahead of its front edge, moving into the ice at `speed`; wall 1: a fixed vertical wall
/// against the sheet's far end. At 0.4 of the critical time step.
/// `Sim`: a simulation of ice_model, or of a model with the same laws and fields and more (the
/// energy ledger).
template <class Sim = ice_sim>
Sim ice_sheet(double speed = 2.0, double gap = 0.0) {
    const double h_ice = 0.1, d = 0.025, angle = std::numbers::pi / 4;
    const std::size_t rows = floe::scene::rows_for_height(h_ice, d);
    const auto bond = floe::scene::calibrated_bond(2, 2e9, 0.6e6, floe::scene::hex_height(rows, d) / d);
    Sim sim{floe::disk2d<double>{1.0}, floe::contact::hertz{{.restitution = 0.3, .friction = 0.1}},
            floe::bond::parallel_bond{bond}};
    floe::scene::level_ice_spec spec;
    spec.thickness = h_ice;
    spec.length = 1.5;
    spec.d = d;
    spec.material = sim.add_material({900.0, 2e9, 0.3});
    spec.hold_far_end = false; // the back wall holds it
    const auto sheet = floe::scene::build_level_ice(sim, spec);
    sim.set_gravity({0.0, -9.81});
    sim.template field<floe::field::water>() = floe::field::water(floe::field::water::parameters{});
    auto& w = sim.template field<walls>();
    w.set_law(floe::contact::hertz{{.restitution = 0.3, .friction = 0.1}});
    floe::field::rigid_wall face;
    face.point = {sheet.front + gap - sheet.bottom / std::tan(angle), 0.0, 0.0}; // the face at y = 0
    face.normal = {-std::sin(angle), std::cos(angle), 0.0};
    face.velocity = {-speed, 0.0, 0.0};
    face.material = {7850.0, 200e9, 0.3};
    w.add(face);
    floe::field::rigid_wall back;
    back.point = {sheet.back, 0.0, 0.0};
    back.normal = {1.0, 0.0, 0.0};
    back.material = face.material;
    w.add(back);
    sim.set_time_step(0.4 * sim.critical_time_step());
    return sim;
}

/// A 3D sheet of level ice h_i = 0.1 m thick (2 close-packed layers at d = 50 mm, h = 91 mm),
/// 0.5 m long (x) and 0.6 m wide (y, 14 rows), 266 spheres bonded to give E = 2 GPa and sigma_f =
/// 0.6 MPa (scene::calibrated_bond at the lattice's h/d), floating at its draft under gravity in
/// still water. Wall 0: a steel upward-breaking cone at 45 degrees, 0.3 m across at the water
/// line, its axis on the sheet's centre line, its surface at the height of the sheet's underside
/// `gap` ahead of the sheet's front edge, moving into the ice at `speed`. The nearest sphere lies
/// some 16 mm (along x) behind a surface through that lowest front corner, so the default gap of
/// -12 mm leaves it 3 mm from the cone. Wall 1: a fixed vertical wall against the sheet's far
/// end. At 0.4 of the critical time step.
inline ice3_sim ice_cone(double speed = 2.0, double gap = -0.012) {
    const double h_ice = 0.1, d = 0.05, angle = std::numbers::pi / 4, cone_radius = 0.15;
    const std::size_t layers = floe::scene::layers_for_thickness(h_ice, d);
    const auto bond = floe::scene::calibrated_bond(3, 2e9, 0.6e6, floe::scene::hcp_thickness(layers, d) / d);
    ice3_sim sim{floe::sphere3d<double>{}, floe::contact::hertz{{.restitution = 0.3, .friction = 0.1}},
                 floe::bond::parallel_bond{bond}};
    floe::scene::level_ice_spec spec;
    spec.thickness = h_ice;
    spec.length = 0.5;
    spec.width = 0.6;
    spec.d = d;
    spec.material = sim.add_material({900.0, 2e9, 0.3});
    spec.hold_far_end = false; // the back wall holds it
    const auto sheet = floe::scene::build_level_ice(sim, spec);
    sim.set_gravity({0.0, 0.0, -9.81});
    sim.field<floe::field::water>() = floe::field::water(floe::field::water::parameters{});
    auto& w = sim.field<walls>();
    w.set_law(floe::contact::hertz{{.restitution = 0.3, .friction = 0.1}});
    const auto& p = sim.particles();
    double y_lo = 1e300, y_hi = -1e300;
    for (std::size_t i = 0; i < p.size(); ++i) {
        y_lo = std::min(y_lo, double(p.x(1)[i]));
        y_hi = std::max(y_hi, double(p.x(1)[i]));
    }
    floe::field::rigid_wall cone;
    cone.shape = floe::field::wall_shape::cone;
    cone.radius = cone_radius;
    cone.angle = angle;
    // the surface's x at the water line (z = 0) on the centre line; the axis is a radius behind it
    const double waterline = sheet.front + gap - sheet.bottom / std::tan(angle);
    cone.point = {waterline + cone_radius, 0.5 * (y_lo + y_hi), 0.0};
    cone.velocity = {-speed, 0.0, 0.0};
    cone.material = {7850.0, 200e9, 0.3};
    w.add(cone);
    floe::field::rigid_wall back;
    back.point = {sheet.back, 0.0, 0.0};
    back.normal = {1.0, 0.0, 0.0};
    back.material = cone.material;
    w.add(back);
    sim.set_time_step(0.4 * sim.critical_time_step());
    return sim;
}

/// A compression block of the paper's lattice and bonds, squat: 200 mm wide, 120 mm high and
/// 100 mm thick at d = 10 mm, E = 1 GPa, sigma_b = 1 MPa, bonded, between two steel platens of
/// `field::walls` (scene::plate_kind::platens) with friction 0.1: wall 0 the bottom one, fixed;
/// wall 1 the top one, moving down at `speed`. At half the critical time step. `Sim`: as for
/// `ice_sheet`.
template <class Sim = press_sim>
Sim press(double speed = 2.0) {
    Sim sim{floe::disk2d<double>{0.1}, floe::contact::hertz{{.restitution = 0.3, .friction = 0.015}},
            floe::bond::parallel_bond{{.youngs_modulus = 1e9, .tensile_strength = 1e6}}};
    sim.template field<walls>().set_law(floe::contact::hertz{{.restitution = 0.3, .friction = 0.1}});
    auto spec = floe::scene::paper_specimen(floe::scene::test_kind::compression, 0.01);
    spec.width = 0.2; // wider than high: the parts are cut across the platens
    spec.height = 0.12;
    spec.speed = speed;
    spec.plates = floe::scene::plate_kind::platens;
    spec.material = sim.add_material({920.0, 1e9, 0.3});
    spec.tool_material = sim.add_material({7850.0, 200e9, 0.3});
    const auto sp = floe::scene::build_specimen(sim, spec);
    floe::scene::bond_specimen(sim, sp);
    sim.set_time_step(0.5 * sim.critical_time_step());
    return sim;
}

/// A dam break: `across` x `up` soft disks (E = 1 MPa, radii 4 to 5 mm from a fixed sequence,
/// disks 10 mm thick) at rest on a grid of pitch 10.2 mm in the left corner of a box 0.2 m
/// wide, released under gravity: the column settles, collapses, spreads along the floor and
/// reaches the right wall. Wall 0: the floor (y = 0), wall 1: the left wall (x = 0), wall 2: the
/// right wall (x = 0.2 m), all of the disks' material, with friction 0.3. At 0.3 of the
/// critical time step for impacts at 2 m/s.
inline box_sim dam_break(int across = 8, int up = 30) {
    const floe::contact::hertz law{{.restitution = 0.5, .friction = 0.3, .impact_velocity = 2.0}};
    box_sim sim{floe::disk2d<double>{0.01}, law, floe::bond::no_bond{}};
    floe::scene::granular_column_spec column; // radii 4 to 5 mm on a pitch of 10.2 mm
    column.across = std::size_t(across);
    column.up = std::size_t(up);
    column.material = sim.add_material({920.0, 1e6, 0.3});
    floe::scene::add_granular_column(sim, column);
    const double width = 0.2;
    sim.set_gravity({0.0, -9.81});
    auto& w = sim.field<walls>();
    w.set_law(law);
    floe::field::rigid_wall wall;
    wall.material = {920.0, 1e6, 0.3};
    wall.normal = {0.0, 1.0, 0.0}; // the floor
    w.add(wall);
    wall.normal = {1.0, 0.0, 0.0}; // the left wall
    w.add(wall);
    wall.point = {width, 0.0, 0.0}; // the right wall
    wall.normal = {-1.0, 0.0, 0.0};
    w.add(wall);
    sim.set_time_step(0.3 * sim.critical_time_step());
    return sim;
}

/// Doubles of the walls' loads (force, moment) and statistics (peak, lowest, sum) that differ in
/// any bit between `a` and `b`, and the contact counts and evaluation counts that differ (a
/// different number of walls counts every wall).
inline std::size_t differing_wall_bits(const walls& a, const walls& b) {
    if (a.size() != b.size()) return a.size() + b.size();
    const auto differ = [](const std::array<double, 3>& u, const std::array<double, 3>& v) {
        std::size_t n = 0;
        for (std::size_t k = 0; k < 3; ++k) n += std::memcmp(&u[k], &v[k], sizeof(double)) != 0;
        return n;
    };
    std::size_t n = 0;
    for (std::size_t w = 0; w < a.size(); ++w) {
        const auto &la = a.load(w), &lb = b.load(w);
        n += differ(la.force, lb.force) + differ(la.moment, lb.moment) + (la.contacts != lb.contacts);
        const auto &sa = a.statistics(w), &sb = b.statistics(w);
        n += differ(sa.peak, sb.peak) + differ(sa.lowest, sb.lowest) + differ(sa.sum, sb.sum) +
             (sa.evaluations != sb.evaluations);
    }
    return n;
}

/// Wall contacts over all walls at the last evaluation.
inline std::size_t wall_contacts(const walls& w) {
    std::size_t n = 0;
    for (std::size_t k = 0; k < w.size(); ++k) n += w.load(k).contacts;
    return n;
}

} // namespace floe_mpi_test
