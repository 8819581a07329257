// SPDX-License-Identifier: MIT
/// @file
/// Sizes and alignments of the simulation and its threaded part in the translation unit that
/// includes this file (sim/layout.test.cpp, sim/no_openmp.cpp).
#pragma once

#include <floe/floe.hpp>

#include <array>
#include <cstddef>

namespace floe_test {

/// sizeof and alignof of each type, and whether the translation unit had OpenMP.
struct layout_sizes {
    std::array<std::size_t, 10> size_align{};
    bool openmp = false;
};

using layout_beam = floe::model<floe::disk2d<double>, floe::contact::hertz, floe::bond::parallel_bond,
                                floe::integrate::velocity_verlet, floe::track_energy>;
using layout_box = floe::model<floe::sphere3d<float>, floe::contact::hooke, floe::bond::no_bond>;

namespace {
/// The layouts as this translation unit sees them (`openmp` left false). One copy per
/// translation unit (internal linkage): an inline function would be merged into one by the
/// linker, and two layouts could not show.
layout_sizes layout_here() noexcept {
    return {{sizeof(floe::sim::contact_split), alignof(floe::sim::contact_split),
             sizeof(floe::sim::thread_scheduler<floe::disk2d<double>>),
             alignof(floe::sim::thread_scheduler<floe::disk2d<double>>),
             sizeof(floe::sim::thread_scheduler<floe::sphere3d<float>>),
             alignof(floe::sim::thread_scheduler<floe::sphere3d<float>>), sizeof(floe::simulation<layout_beam>),
             alignof(floe::simulation<layout_beam>), sizeof(floe::simulation<layout_box>),
             alignof(floe::simulation<layout_box>)},
            false};
}
} // namespace

/// `layout_here` in sim/no_openmp.cpp, with `openmp` telling whether it had OpenMP.
layout_sizes layout_without_openmp() noexcept;

} // namespace floe_test
