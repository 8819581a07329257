// SPDX-License-Identifier: MIT
/// @file
/// The ice-beam paper's two lab tests as scenes (paper section 3.1, Fig. 2, Table 1; DESIGN
/// section 6), written once: `paper_specimen` (scene/specimen_spec.hpp) gives the geometry and
/// loading of either test at a particle diameter d, `paper_time_step` the time step they run
/// at, and `build_specimen` and `bond_specimen` build a spec in a simulation. The examples, benchmarks, tools and tests all
/// start from these.
///
/// A spec's sizes are along the axes, the same in both tests: `width` along x (the lattice
/// rows), `height` along y (the loading direction), `thickness` along z. In the paper's symbols
/// the bending beam is L = width long and h = height high; the compression block is h = width
/// wide and l = height between its plates; b = thickness in both.
///
/// Three-point bending: a beam of hexagonal rows (length 700 mm, nominal height 70 mm,
/// thickness b = h_d = 70 mm) on two supports 500 mm apart, loaded at mid-span from the top by
/// a pin moving down at constant speed. Supports and pin are particles of radius
/// `tool_radius` (2D disks; in 3D one sphere per close-packed layer, i.e. a row of spheres across
/// the thickness, each at its layer's z). Each tool sits at its nominal x (mid-span, or half the
/// span either side of it), so the span is exact, and is brought along the loading direction
/// (down for the pin, up for a support) until it touches the specimen: it touches at least one
/// specimen particle and overlaps none, so the load builds from the first step without an
/// initial gap or impact. In 2D that particle is the one of the top (bottom) row nearest to the
/// tool. In 3D a tool sphere wider than the layer spacing also reaches over the neighbouring
/// layers, whose edge rows can stand higher (HCP B layers sit d sqrt(3)/6 higher, FCC C layers
/// d sqrt(3)/3): touching only the nearest particle of its own layer, it would start pressed
/// up to 0.4 d into them (FCC, d = 5 mm) and break bonds in the first steps.
///
/// Uniaxial compression: a block of hexagonal rows (width 100 mm, nominal height 250 mm,
/// thickness 100 mm) between two plates. A plate is one particle of the specimen's diameter
/// directly below (above) each particle of the bottom (top) row of each layer, placed by the
/// same rule as the bending tools: at that particle's x and z, brought along y until it touches
/// the specimen with zero overlap. In 2D and HCP it touches its own particle, d away; in FCC a
/// plate particle under a C layer, or over an A layer next to a C layer, would start 0.08 d deep
/// in the neighbouring layers' edge rows and touches those instead, 0.15 d off its own particle.
/// The bottom plate is fixed, the top plate driven down at constant speed. Plate particles are
/// not bonded.
///
/// Compression with `plate_kind::platens`: the plates are instead two rigid planes of
/// `field::walls` (a lab press's platens), of the material `tool_material` names, the bottom one
/// fixed at the lowest particle's underside (y_min - d/2, facing up), the top one at the
/// highest particle's top (y_max + d/2, facing down) moving down at `speed` (an adaptive drive
/// changes that speed as the test goes: measure/quasi_static_drive.hpp). Each touches the end
/// particles through the walls' own contact law (R* = r, E* of ice on the platen's material;
/// its friction is the walls' law's). In 2D and in FCC every end particle touches its platen
/// with zero overlap at the start; in HCP the B layers stand d sqrt(3)/6 higher, so the top
/// platen first touches their top rows and the A layers' as it comes down (and the bottom one
/// the A layers' bottom rows), as an uneven end face does in a press. The model must list
/// `field::walls<Contact>` with the model's contact law; no particle is added.
///
/// `bond_specimen` then bonds every touching pair of specimen particles (never a tool).
#pragma once

#include <floe/scene/specimen_spec.hpp>

#include <floe/core/error.hpp>
#include <floe/core/motion.hpp>
#include <floe/field/walls.hpp>
#include <floe/neighbor/verlet_list.hpp>
#include <floe/scene/lattice.hpp>
#include <floe/store/particle_store.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <span>
#include <string>
#include <tuple>
#include <type_traits>
#include <utility>
#include <vector>

namespace floe::scene {

/// Whether the model of `Sim` lists `field::walls` with its own contact law, which platens need.
template <class Sim>
inline constexpr bool has_platen_field = []<class... F>(std::tuple<F...>*) {
    return (std::is_same_v<F, field::walls<typename Sim::contact_law>> || ...);
}(static_cast<typename Sim::model_type::fields*>(nullptr));

/// What was built: ids, counts and the actual geometry.
struct specimen {
    specimen_spec spec;
    std::vector<particle_id> loaded;   ///< pin (bending) or top plate (compression), driven; none with platens
    std::vector<particle_id> fixed;    ///< supports or bottom plate; none with platens
    /// Platens: the indices of the bottom (fixed) and top (driven) platen in the model's
    /// `field::walls`; unused with particle plates.
    std::size_t bottom_platen = 0, top_platen = 0;
    particle_id first_specimen = 0;    ///< specimen particles have ids [first, first + count)
    std::size_t specimen_particles = 0;
    std::size_t rows = 0, per_row = 0, layers = 1;
    double h = 0.0;         ///< actual section height (bending) or width (compression), m
    double b = 0.0;         ///< actual thickness, m
    double gauge = 0.0;     ///< compression: actual specimen height (strain = U / gauge); bending: span
    double h_over_d = 0.0;  ///< h / d
    /// Specimen particles whose mean height the gauge compares (see measure/gauge.hpp):
    /// bending: the central rows at mid-span (`gauge_near`) and over both supports
    /// (`gauge_far`); compression: the rows at 1/4 and 3/4 of the height.
    std::vector<particle_id> gauge_near, gauge_far;
};

/// The lattice sites bucketed into columns along y over the x-z plane, `reach` wide, so that a
/// tool placement looks only at the sites it can touch (a 3D block at d = 2.5 mm has 2e5 sites
/// and 4e3 plate particles).
class site_columns {
public:
    /// `reach`: the largest centre distance at which a tool touches a site (tool radius + d/2).
    site_columns(const std::vector<site>& sites, double reach) : reach_(reach) {
        double x1 = -std::numeric_limits<double>::infinity(), z1 = x1;
        for (const auto& s : sites) {
            x0_ = std::min(x0_, s.x);
            z0_ = std::min(z0_, s.z);
            x1 = std::max(x1, s.x);
            z1 = std::max(z1, s.z);
        }
        nx_ = static_cast<std::size_t>((x1 - x0_) / reach_) + 1;
        nz_ = static_cast<std::size_t>((z1 - z0_) / reach_) + 1;
        start_.assign(nx_ * nz_ + 1, 0);
        for (const auto& s : sites) ++start_[column(s.x, s.z) + 1];
        for (std::size_t c = 0; c < nx_ * nz_; ++c) start_[c + 1] += start_[c];
        index_.resize(sites.size());
        auto fill = start_;
        for (std::size_t k = 0; k < sites.size(); ++k) index_[fill[column(sites[k].x, sites[k].z)]++] = k;
    }

    /// The centre height y at which a tool centred at (x, ., z), brought along y from above
    /// (side = +1) or below (side = -1), first touches a site: the lowest (highest) y at which it
    /// overlaps none. Each site within `reach` in the x-z plane at horizontal distance r_h stops
    /// it at y_s + side sqrt(reach^2 - r_h^2); the tool stops at the first of these. NaN when no
    /// site is within reach.
    [[nodiscard]] double touching_height(const std::vector<site>& sites, double x, double z, double side) const {
        double best = std::numeric_limits<double>::quiet_NaN();
        const double reach2 = reach_ * reach_;
        const auto [cx, cz] = cell(x, z);
        for (long ix = cx - 1; ix <= cx + 1; ++ix)
            for (long iz = cz - 1; iz <= cz + 1; ++iz) {
                if (ix < 0 || iz < 0 || ix >= long(nx_) || iz >= long(nz_)) continue;
                const std::size_t c = std::size_t(ix) * nz_ + std::size_t(iz);
                for (std::size_t k = start_[c]; k < start_[c + 1]; ++k) {
                    const site& s = sites[index_[k]];
                    const double dx = x - s.x, dz = z - s.z;
                    const double h2 = dx * dx + dz * dz;
                    if (h2 >= reach2) continue;
                    const double y = s.y + side * std::sqrt(reach2 - h2);
                    if (std::isnan(best) || side * (y - best) > 0) best = y;
                }
            }
        return best;
    }

private:
    [[nodiscard]] std::pair<long, long> cell(double x, double z) const noexcept {
        return {static_cast<long>(std::floor((x - x0_) / reach_)), static_cast<long>(std::floor((z - z0_) / reach_))};
    }
    [[nodiscard]] std::size_t column(double x, double z) const noexcept {
        const auto [ix, iz] = cell(x, z);
        return std::size_t(std::clamp(ix, 0L, long(nx_) - 1)) * nz_ + std::size_t(std::clamp(iz, 0L, long(nz_) - 1));
    }

    double reach_;
    double x0_ = std::numeric_limits<double>::infinity(), z0_ = x0_;
    std::size_t nx_ = 1, nz_ = 1;
    std::vector<std::size_t> start_, index_;
};

/// Builds the specimen and its tools in `sim`. Dimension 2 builds disks (the disk thickness
/// of the simulation's `disk2d` is used as b); dimension 3 fills the thickness with HCP layers.
template <class Sim>
specimen build_specimen(Sim& sim, const specimen_spec& spec) {
    using dim_t = typename Sim::dimension;
    using S = typename dim_t::scalar;
    constexpr int D = dim_t::dim;
    specimen out;
    out.spec = spec;
    const double d = spec.d;
    const bool bending = spec.kind == test_kind::bending;

    // lattice: rows along x (width), stacked along y (height)
    const specimen_shape shape = shape_of(spec, D);
    if (shape.per_row == 0)
        throw invalid_argument("the specimen would hold ~" + floe::detail::format_value(shape.particles) +
                               " particles, more than any memory holds");
    out.per_row = shape.per_row;
    out.rows = shape.rows;
    out.layers = shape.layers;
    auto sites = hex_sites(out.rows, out.per_row, out.layers, d, 0.0, 0.0, 0.0, spec.packing);

    double ymin = std::numeric_limits<double>::infinity(), ymax = -ymin, zmax = -ymin, zmin = ymin;
    for (const auto& s : sites) {
        ymin = std::min(ymin, s.y);
        ymax = std::max(ymax, s.y);
        zmin = std::min(zmin, s.z);
        zmax = std::max(zmax, s.z);
    }
    const double extent_y = ymax - ymin + d; // outer edge to outer edge
    const double width_x = double(out.per_row) * d;
    if constexpr (D == 2) out.b = double(sim.particles().dimension().thickness);
    else out.b = zmax - zmin + d;
    if (bending) {
        out.h = extent_y;
        out.gauge = spec.span;
    } else {
        out.h = width_x;
        out.gauge = extent_y;
    }
    out.h_over_d = out.h / d;

    auto add = [&](double x, double y, double z, double r, std::uint16_t mat, motion m, double vy) {
        particle_spec<dim_t> p;
        p.position[0] = S(x);
        p.position[1] = S(y);
        if constexpr (D == 3) p.position[2] = S(z);
        p.radius = S(r);
        p.material = mat;
        p.motion = m;
        p.velocity[1] = S(vy);
        return sim.add_particle(p);
    };

    bool first = true;
    for (const auto& s : sites) {
        const auto id = add(s.x, s.y, s.z, d / 2, spec.material, motion::free, 0.0);
        if (first) out.first_specimen = id;
        first = false;
    }
    out.specimen_particles = sites.size();

    // gauge rows: the particles whose mean height measures the specimen's own deformation
    for (std::size_t k = 0; k < sites.size(); ++k) {
        const auto& st = sites[k];
        const auto id = static_cast<particle_id>(out.first_specimen + k);
        if (bending) {
            const bool central = 2 * st.row + 1 == out.rows || 2 * st.row + 1 == out.rows + 1 || 2 * st.row + 1 == out.rows - 1;
            if (!central) continue;
            const double mid = spec.width / 2;
            if (std::abs(st.x - mid) < 0.75 * d) out.gauge_near.push_back(id);
            if (std::abs(std::abs(st.x - mid) - spec.span / 2) < 0.75 * d) out.gauge_far.push_back(id);
        } else {
            const auto ra = static_cast<std::size_t>(std::lround(double(out.rows - 1) / 4.0));
            const auto rb = static_cast<std::size_t>(std::lround(3.0 * double(out.rows - 1) / 4.0));
            if (st.row == ra) out.gauge_near.push_back(id);
            if (st.row == rb) out.gauge_far.push_back(id);
        }
    }

    // every tool particle: nominal x and z, y where it touches the specimen without overlap
    const double reach = bending ? spec.tool_radius + d / 2 : d;
    const site_columns columns(sites, reach);
    // the centre height of a tool brought from above (+1) or below (-1) onto the specimen
    auto touching = [&](double x, double z, double side) {
        const double y = columns.touching_height(sites, x, z, side);
        // cannot happen for a valid spec (every x inside the beam is within d/2 of a site)
        if (std::isnan(y)) throw invalid_argument("a tool has no specimen particle within reach");
        return y;
    };

    // top and bottom row of each layer (B layers of HCP sit d sqrt(3)/6 higher)
    std::vector<double> lay_lo(out.layers, std::numeric_limits<double>::infinity()), lay_hi(out.layers, -lay_lo[0]);
    std::vector<double> lay_z(out.layers, 0.0);
    for (const auto& s : sites) {
        lay_lo[s.layer] = std::min(lay_lo[s.layer], s.y);
        lay_hi[s.layer] = std::max(lay_hi[s.layer], s.y);
        lay_z[s.layer] = s.z;
    }
    auto in_edge_row = [&](const site& s, bool top) {
        return top ? s.y >= lay_hi[s.layer] - 1e-6 * d : s.y <= lay_lo[s.layer] + 1e-6 * d;
    };

    for (std::size_t layer = 0; layer < out.layers; ++layer) {
        const double z = lay_z[layer];
        if (bending) {
            const double rt = spec.tool_radius, mid = spec.width / 2;
            out.loaded.push_back(add(mid, touching(mid, z, +1), z, rt, spec.tool_material, motion::driven, -spec.speed));
            for (double x : {mid - spec.span / 2, mid + spec.span / 2})
                out.fixed.push_back(add(x, touching(x, z, -1), z, rt, spec.tool_material, motion::fixed, 0.0));
        } else if (spec.plates == plate_kind::particles) {
            for (const auto& s : sites) {
                if (s.layer != layer) continue;
                if (in_edge_row(s, false))
                    out.fixed.push_back(add(s.x, touching(s.x, s.z, -1), s.z, d / 2, spec.tool_material, motion::fixed, 0.0));
                if (in_edge_row(s, true))
                    out.loaded.push_back(
                        add(s.x, touching(s.x, s.z, +1), s.z, d / 2, spec.tool_material, motion::driven, -spec.speed));
            }
        }
    }
    if (!bending && spec.plates == plate_kind::platens) {
        if constexpr (has_platen_field<Sim>) {
            auto& walls = sim.template field<field::walls<typename Sim::contact_law>>();
            const auto& m = sim.particles().materials().at(spec.tool_material);
            field::rigid_wall w;
            w.material = {double(m.density), double(m.youngs_modulus), double(m.poisson)};
            w.normal[1] = 1.0; // the bottom platen, fixed, facing up
            w.point[1] = ymin - d / 2;
            out.bottom_platen = walls.add(w);
            w.normal[1] = -1.0; // the top one, facing down, at y_max + d/2 now (point_at: point + v t)
            w.velocity[1] = -spec.speed;
            w.point[1] = ymax + d / 2 + spec.speed * double(sim.time());
            out.top_platen = walls.add(w);
        } else {
            throw invalid_argument("platens need a model that lists floe::field::walls with the model's contact law");
        }
    }
    return out;
}

/// Bonds every touching pair of specimen particles (not the tools). Returns the bond count.
/// `tolerance` is the gap, relative to the radius sum, that still counts as touching; it is
/// raised to `roundoff_tolerance` of the specimen's extent where S is too coarse for it
/// (float: the default 1e-6 lost 11 % of the bonds of the 2D beam at d = 10 mm, 16 % at 2.5 mm),
/// so float and double scenes get the same bonds.
template <class Sim>
std::size_t bond_specimen(Sim& sim, const specimen& sp, double tolerance = 1e-6) {
    using S = typename Sim::scalar;
    const auto& p = sim.particles();
    const particle_id lo = sp.first_specimen;
    std::size_t made = 0;
    // the specimen is the contiguous id range [lo, hi): a neighbour search over it alone
    std::array<std::span<const S>, Sim::dim> x;
    for (int k = 0; k < Sim::dim; ++k) x[k] = p.x(k).subspan(p.index_of(lo), sp.specimen_particles);
    double extent = 0.0;
    for (int k = 0; k < Sim::dim; ++k)
        for (const S v : x[k]) extent = std::max(extent, std::abs(double(v)));
    tolerance = std::max(tolerance, floe::detail::roundoff_tolerance<S>(extent, sp.spec.d));
    neighbor::verlet_list<S, Sim::dim> nl(S(2 * tolerance) * S(sp.spec.d));
    nl.build(x, p.radius().subspan(p.index_of(lo), sp.specimen_particles));
    const auto off = nl.offsets();
    const auto nb = nl.partners();
    const std::size_t base = p.index_of(lo);
    for (std::size_t i = 0; i < sp.specimen_particles; ++i)
        for (std::uint32_t k = off[i]; k < off[i + 1]; ++k) {
            const std::size_t j = nb[k];
            const S dist = (p.position(base + j) - p.position(base + i)).norm();
            const S rsum = p.radius()[base + i] + p.radius()[base + j];
            if (dist <= rsum * (S(1) + S(tolerance))) {
                sim.add_bond(p.ids()[base + i], p.ids()[base + j]);
                ++made;
            }
        }
    return made;
}

} // namespace floe::scene
