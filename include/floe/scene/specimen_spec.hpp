// SPDX-License-Identifier: MIT
/// @file
/// What a specimen test is, before it is built (scene/specimen.hpp builds it): the test kind,
/// the compression test's plates, the spec with its checks, the paper's specimen and time step,
/// and the lattice a spec builds with its size (`shape_of`), which a caller checks before it
/// commits memory to a scene.
#pragma once

#include <floe/core/error.hpp>
#include <floe/scene/lattice.hpp>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string>

namespace floe::scene {

enum class test_kind { bending, compression };

/// The compression test's plates: rows of particles (the paper's) or two flat rigid platens.
enum class plate_kind : std::uint8_t {
    particles, ///< one unbonded particle under (over) each end particle, fixed (driven)
    platens,   ///< two rigid planes of `field::walls` (see the file comment)
};

/// Geometry and loading of a specimen test, SI units. Each field means the same in both tests;
/// `span` and `tool_radius` are the bending test's only (compression ignores them). The
/// defaults are the paper's beam at d = 10 mm: `paper_specimen(test_kind::bending, 0.01)`.
struct specimen_spec {
    test_kind kind = test_kind::bending;
    double d = 0.01;            ///< particle diameter
    double width = 0.7;         ///< along x, the rows: beam length L; block width h
    double height = 0.07;       ///< along y, the loading direction (nominal): beam height h; block height l
    double thickness = 0.07;    ///< along z, b (2D: the disk thickness h_d; 3D: filled with HCP layers)
    double span = 0.5;          ///< bending: support distance l
    double tool_radius = 0.01;  ///< bending: pin and support radius
    double speed = 0.002;       ///< pin / top plate speed, m/s
    std::uint16_t material = 0; ///< specimen material
    std::uint16_t tool_material = 0;
    stacking packing = stacking::hcp; ///< 3D only
    plate_kind plates = plate_kind::particles; ///< compression only

    bool operator==(const specimen_spec&) const = default;

    /// Throws `floe::invalid_argument` naming the field, for a size that is not a finite
    /// positive number and for a geometry the test cannot be run on: a specimen under 2
    /// particles across or 4 along; in bending, supports less than d inside the beam's ends, a
    /// span under twice the beam height (the test would measure shear and indentation, not
    /// bending; the paper's l/h is 7.1), a tool radius under d/4 (the pin would sink between
    /// two particles and press them with a contact of almost no radius) or over a quarter of the
    /// span (a distributed load).
    void validate() const {
        floe::detail::require_positive("d", d);
        floe::detail::require_positive("width", width);
        floe::detail::require_positive("height", height);
        floe::detail::require_positive("thickness", thickness);
        floe::detail::require_positive("tool radius", tool_radius);
        floe::detail::require_non_negative("speed", speed);
        const auto m = [](double v) { return floe::detail::format_value(v) + " m"; };
        const bool bending = kind == test_kind::bending;
        // the section h (bending: height; compression: width) and the long side
        const double across = bending ? height : width, along = bending ? width : height;
        const char* across_name = bending ? "beam height" : "specimen width";
        const char* along_name = bending ? "beam length" : "specimen height";
        if (across < 2 * d)
            throw invalid_argument(std::string(across_name) + " " + m(across) + " is under 2 particle diameters (d = " +
                                   m(d) + "): at least " + m(2 * d));
        if (along < 4 * d)
            throw invalid_argument(std::string(along_name) + " " + m(along) + " is under 4 particle diameters (d = " +
                                   m(d) + "): at least " + m(4 * d));
        if (!bending) return;
        if (plates != plate_kind::particles)
            throw invalid_argument("platens are the compression test's plates; bending has a pin and supports");
        floe::detail::require_positive("span", span);
        if (span > width - 2 * d + 1e-9 * width) // a tolerance for round-off in width - 2 d
            throw invalid_argument("span " + m(span) + " puts the supports less than d = " + m(d) +
                                   " inside the ends of the " + m(width) + " beam: at most " + m(width - 2 * d));
        if (span < 2 * height)
            throw invalid_argument("span " + m(span) + " is under twice the beam height " + m(height) +
                                   ": a bending test needs at least " + m(2 * height));
        if (tool_radius < d / 4)
            throw invalid_argument("tool radius " + m(tool_radius) + " is under a quarter of d = " + m(d) +
                                   ": the pin would sink between two particles; at least " + m(d / 4));
        if (tool_radius > span / 4)
            throw invalid_argument("tool radius " + m(tool_radius) + " is over a quarter of the span " + m(span) +
                                   ": at most " + m(span / 4));
    }
};

/// The paper's specimen for the test `kind` at particle diameter `d` (section 3.1, Fig. 2):
///  - bending: a beam L = 700 mm long, h = 70 mm high, b = 70 mm thick on supports l = 500 mm
///    apart; pin and supports of radius 10 mm (the paper models them as disks without giving
///    their size);
///  - compression: a block h = 100 mm wide, l = 250 mm high between its plates, b = 100 mm thick.
/// Both are loaded at 2 mm/s; in 3D the layers are stacked HCP. The materials are left at 0: the
/// caller adds its materials to the simulation and sets `material` and `tool_material`, and may
/// change any other field (a faster drive, another span) before `build_specimen` checks the
/// whole spec.
[[nodiscard]] constexpr specimen_spec paper_specimen(test_kind kind, double d) noexcept {
    specimen_spec s; // its defaults are the paper's beam
    s.kind = kind;
    s.d = d;
    if (kind == test_kind::compression) {
        s.width = 0.1;
        s.height = 0.25;
        s.thickness = 0.1;
    }
    return s;
}

/// The paper's time step, s (Table 1).
inline constexpr double paper_dt = 2e-6;

/// The time step of the paper's tests: the paper's 2e-6 s, or `fraction` of the stable step
/// `critical` (s) where that is smaller. The paper's step is above the stable limit of the bonded
/// lattice at d = 2.5 mm (every bond breaks within a few thousand steps with no load) and
/// marginal at 5 mm (DESIGN section 5). Throws `floe::invalid_argument` unless 0 < fraction <= 1
/// and critical > 0 (+infinity, a scene with nothing stiff in it, gives the paper's step).
[[nodiscard]] inline double paper_time_step(double critical, double fraction = 0.5) {
    if (!(fraction > 0.0 && fraction <= 1.0))
        throw invalid_argument("the fraction of the stable time step must lie in (0, 1], got " +
                               floe::detail::format_value(fraction));
    if (!(critical > 0.0))
        throw invalid_argument("the stable time step must be positive, got " + floe::detail::format_value(critical));
    return std::min(paper_dt, fraction * critical);
}

/// `paper_time_step` at the stable step of the built scene `sim` (`critical_time_step()`, which
/// looks at its bonds and contacts: call it once the specimen is built and bonded).
template <class Sim>
    requires requires(Sim& s) { s.critical_time_step(); }
[[nodiscard]] double paper_time_step(Sim& sim, double fraction = 0.5) {
    return paper_time_step(double(sim.critical_time_step()), fraction);
}

/// The lattice a spec builds and its size, found without building it: what a caller checks
/// before it commits memory to a scene. `build_specimen` builds exactly this lattice.
struct specimen_shape {
    std::size_t per_row = 0, rows = 0, layers = 1;
    double particles = 0.0;      ///< specimen particles (a double: a mistyped size can exceed any integer)
    double tool_particles = 0.0; ///< pin and supports, or the two plates
    double bonds_bound = 0.0;    ///< at most this many bonds: 3 per particle in 2D, 6 in 3D (touching neighbours)
};

/// The shape of the specimen `spec` describes in dimension `dim` (2 or 3), after `validate`.
[[nodiscard]] inline specimen_shape shape_of(const specimen_spec& spec, int dim) {
    spec.validate();
    const bool bending = spec.kind == test_kind::bending;
    const double along = spec.width, across = spec.height; // along the rows, across them
    const double thick = dim == 3 ? spec.thickness : spec.d;
    specimen_shape s;
    // a mistyped size: the order of magnitude is all a caller needs to refuse it
    if (std::max({along, across, thick}) / spec.d > 1e9) {
        s.particles = along / spec.d * (across / spec.d) * (thick / spec.d);
        s.bonds_bound = (dim == 3 ? 6.0 : 3.0) * s.particles;
        s.tool_particles = bending ? 3.0 : 2.0 * along / spec.d;
        return s;
    }
    s.per_row = static_cast<std::size_t>(std::floor(along / spec.d + 1e-9));
    s.rows = rows_for_height(across, spec.d);
    s.layers = dim == 3 ? layers_for_thickness(spec.thickness, spec.d) : 1;
    // hex_sites' rows, the plates on the bottom and top row of each layer
    // layers of each kind (A, B, C) come in turn: count them, not loop over them
    const std::size_t period = spec.packing == stacking::hcp ? 2 : 3;
    for (std::size_t first = 0; first < std::min(period, s.layers); ++first) {
        const std::size_t kind = layer_kind(first, spec.packing);
        const double of_kind = double((s.layers - first + period - 1) / period);
        const auto sites = [&](std::size_t r) { return double(s.per_row - (shifted_row(r, kind) ? 1 : 0)); };
        const double shifted = double(kind == 1 ? (s.rows + 1) / 2 : s.rows / 2); // rows holding one site less
        s.particles += of_kind * (double(s.rows) * double(s.per_row) - shifted);
        s.tool_particles += of_kind * (bending ? 3.0 : sites(0) + sites(s.rows - 1));
    }
    if (spec.plates == plate_kind::platens) s.tool_particles = 0.0; // walls, not particles
    s.bonds_bound = (dim == 3 ? 6.0 : 3.0) * s.particles;
    return s;
}

} // namespace floe::scene
