// SPDX-License-Identifier: MIT
/// @file
/// Regular packings of equal particles of diameter d, every touching pair at distance d.
///
/// 2D hexagonal (triangular) lattice: rows d sqrt(3)/2 apart, odd rows shifted by d/2 and one
/// particle shorter, so every row lies inside [x0, x0 + n d]. A specimen of `rows` rows is
///   h = (rows - 1) d sqrt(3)/2 + d
/// high (DESIGN section 6: d = 10 mm, 8 rows, h = 70.6 mm, h/d = 7.06).
///
/// 3D close packings: the same 2D lattice as layers in the x-y plane, layers d sqrt(2/3) apart
/// along z, each layer's spheres in the hollows of the one below: a B layer is an A layer shifted
/// by (d/2, d sqrt(3)/6), a C layer by (d, d sqrt(3)/3). HCP stacks ABAB, FCC ABCABC. Each bulk
/// sphere touches 12 in both.
#pragma once

#include <floe/core/error.hpp>

#include <cmath>
#include <cstddef>
#include <vector>

namespace floe::scene {

/// A lattice site: position, row (y index) and layer (z index, 0 in 2D).
struct site {
    double x, y, z;
    std::size_t row, layer;
};

/// Number of hexagonal rows whose height (rows - 1) d sqrt(3)/2 + d is nearest to `height`
/// (at least 1).
[[nodiscard]] inline std::size_t rows_for_height(double height, double d) {
    floe::detail::require_positive("height", height);
    floe::detail::require_positive("d", d);
    const double r = std::round((height - d) / (d * std::sqrt(3.0) / 2.0)) + 1.0;
    return r < 1.0 ? 1 : static_cast<std::size_t>(r);
}
/// Height of `rows` hexagonal rows, outer edge to outer edge.
[[nodiscard]] inline double hex_height(std::size_t rows, double d) noexcept {
    return double(rows - 1) * d * std::sqrt(3.0) / 2.0 + d;
}
/// Number of HCP layers whose thickness (layers - 1) d sqrt(2/3) + d is nearest to `thickness`.
[[nodiscard]] inline std::size_t layers_for_thickness(double thickness, double d) {
    floe::detail::require_positive("thickness", thickness);
    const double r = std::round((thickness - d) / (d * std::sqrt(2.0 / 3.0))) + 1.0;
    return r < 1.0 ? 1 : static_cast<std::size_t>(r);
}
[[nodiscard]] inline double hcp_thickness(std::size_t layers, double d) noexcept {
    return double(layers - 1) * d * std::sqrt(2.0 / 3.0) + d;
}

/// Stacking of close-packed layers in 3D.
enum class stacking { hcp, fcc };

/// Whether row `row` of a layer of `kind` (0 = A, 1 = B, 2 = C) is shifted by d/2 and so holds
/// one site less: a B layer's half-d shift makes its row shift alternate the other way (so the
/// layer stays inside); a C layer's whole-d shift leaves the A pattern.
[[nodiscard]] constexpr bool shifted_row(std::size_t row, std::size_t kind) noexcept {
    return (row % 2 == 1) != (kind == 1);
}
/// The kind of layer `layer` (0 = A, 1 = B, 2 = C) in a stacking.
[[nodiscard]] constexpr std::size_t layer_kind(std::size_t layer, stacking stack) noexcept {
    return stack == stacking::hcp ? layer % 2 : layer % 3;
}

/// Sites of `layers` close-packed layers (1 layer = the 2D hexagonal lattice) of `rows` rows,
/// even rows holding `per_row` sites; the lowest-left site's outer edge at (x0, y0, z0).
[[nodiscard]] inline std::vector<site> hex_sites(std::size_t rows, std::size_t per_row, std::size_t layers, double d,
                                                 double x0 = 0.0, double y0 = 0.0, double z0 = 0.0,
                                                 stacking stack = stacking::hcp) {
    floe::detail::require_positive("d", d);
    if (rows == 0 || per_row == 0 || layers == 0)
        throw invalid_argument("a lattice needs at least one row, one site per row and one layer");
    std::vector<site> out;
    const double dy = d * std::sqrt(3.0) / 2.0;
    const double dz = d * std::sqrt(2.0 / 3.0);
    for (std::size_t l = 0; l < layers; ++l) {
        const std::size_t kind = layer_kind(l, stack);
        for (std::size_t r = 0; r < rows; ++r) {
            const bool shifted = shifted_row(r, kind);
            const std::size_t n = shifted ? per_row - 1 : per_row;
            for (std::size_t k = 0; k < n; ++k)
                out.push_back({x0 + d / 2 + (shifted ? d / 2 : 0.0) + double(k) * d,
                               y0 + d / 2 + double(r) * dy + double(kind) * d * std::sqrt(3.0) / 6.0,
                               z0 + d / 2 + double(l) * dz, r, l});
        }
    }
    return out;
}

} // namespace floe::scene
