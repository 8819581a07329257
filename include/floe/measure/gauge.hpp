// SPDX-License-Identifier: MIT
/// @file
/// A gauge on the specimen itself, as a lab test measures strain with an LVDT or an
/// extensometer rather than from the crosshead: it excludes the local indentation at the pin,
/// supports and plates, which with sphere-Hertz contacts at E = 1 GPa is as large as the
/// specimen's own deformation (DESIGN section 5, pitfalls).
///
/// Bending: deflection = mean height of the neutral-axis particles over the supports minus that
/// at mid-span, relative to the start. Compression: shortening of the distance between the rows
/// at 1/4 and 3/4 of the height; the strain is shortening / initial distance.
#pragma once

#include <floe/scene/specimen.hpp>
#include <floe/store/particle_store.hpp>

#include <span>

namespace floe::measure {

template <class Dim>
[[nodiscard]] double mean_height(const particle_store<Dim>& p, std::span<const particle_id> ids) {
    double y = 0.0;
    for (auto id : ids) y += double(p.x(1)[p.index_of(id)]);
    return ids.empty() ? 0.0 : y / double(ids.size());
}

class specimen_gauge {
public:
    template <class Dim>
    specimen_gauge(const particle_store<Dim>& p, const scene::specimen& s)
        : bending_(s.spec.kind == scene::test_kind::bending), near_(s.gauge_near), far_(s.gauge_far) {
        if (near_.empty() || far_.empty()) throw invalid_argument("specimen has no gauge particles");
        initial_ = mean_height(p, far_) - mean_height(p, near_);
    }
    /// Bending: mid-span deflection, m (positive down). Compression: shortening, m.
    template <class Dim>
    [[nodiscard]] double reading(const particle_store<Dim>& p) const {
        const double now = mean_height(p, far_) - mean_height(p, near_);
        return bending_ ? now - initial_ : initial_ - now;
    }
    /// A gauge whose start was read earlier (`initial()`), for a resumed run.
    specimen_gauge(const scene::specimen& s, double initial)
        : bending_(s.spec.kind == scene::test_kind::bending), near_(s.gauge_near), far_(s.gauge_far), initial_(initial) {
        if (near_.empty() || far_.empty()) throw invalid_argument("specimen has no gauge particles");
    }
    /// The start's reading: far minus near mean height, m.
    [[nodiscard]] double initial() const noexcept { return initial_; }
    /// Initial gauge length, m (compression: distance of the gauge rows).
    [[nodiscard]] double length() const noexcept { return initial_ < 0 ? -initial_ : initial_; }

private:
    bool bending_;
    std::vector<particle_id> near_, far_;
    double initial_ = 0.0;
};

} // namespace floe::measure
