// SPDX-License-Identifier: MIT
// How big a specimen scene is before it is built, and whether this machine holds it: a mistyped
// size (--d 1e-5, --length 1e6) is refused with its numbers at once, instead of spending minutes
// in allocation and ending in std::bad_alloc or taking the machine down.
#pragma once

#include <floe/scene/specimen.hpp>

#include <fmt/format.h>

#include <cstdint>
#include <fstream>
#include <stdexcept>
#include <string>
#include <unistd.h>

namespace run {

/// Heap bytes a built and running specimen scene of the examples' model (double, Hertz, parallel
/// bonds, the energy ledger) takes per particle, tools included: the stores, the neighbour list
/// with its contacts' springs, the bonds (3 per particle in 2D, 6 in 3D) and the loops' scratch.
/// Measured at about 1.3 kB (2D) and 3.6 kB (3D) once the scene is stepping, plus half of that
/// again for what building it holds at once (a store grows by doubling); the test
/// examples.scene_size compares the estimate with the heap of built scenes.
inline constexpr double bytes_per_particle_2d = 2000.0;
inline constexpr double bytes_per_particle_3d = 5000.0;

/// The largest scene (particles) that one GB of memory holds, for --help.
[[nodiscard]] inline double particles_per_gb(int dim) {
    return 1e9 / (dim == 3 ? bytes_per_particle_3d : bytes_per_particle_2d);
}

struct scene_size {
    double particles = 0.0; ///< specimen and tools
    double bonds = 0.0;     ///< at most
    double bytes = 0.0;     ///< the estimated heap of the running scene
};

[[nodiscard]] inline scene_size estimate_size(const floe::scene::specimen_spec& spec, int dim) {
    const auto shape = floe::scene::shape_of(spec, dim);
    scene_size s;
    s.particles = shape.particles + shape.tool_particles;
    s.bonds = shape.bonds_bound;
    s.bytes = s.particles * (dim == 3 ? bytes_per_particle_3d : bytes_per_particle_2d);
    return s;
}

/// This machine's memory, bytes: the physical memory, or the control group's limit where that is
/// lower (a container); 0 when neither can be read.
[[nodiscard]] inline double machine_memory() {
    const long pages = sysconf(_SC_PHYS_PAGES), page = sysconf(_SC_PAGE_SIZE);
    double bytes = pages > 0 && page > 0 ? double(pages) * double(page) : 0.0;
    for (const char* path : {"/sys/fs/cgroup/memory.max", "/sys/fs/cgroup/memory/memory.limit_in_bytes"}) {
        std::ifstream in(path);
        std::uint64_t limit = 0;
        if (in >> limit && limit > 0 && (bytes == 0.0 || double(limit) < bytes)) bytes = double(limit); // "max": none
    }
    return bytes;
}

/// A number of bytes as "70 GB" or "350 MB".
[[nodiscard]] inline std::string format_bytes(double b) {
    return b >= 1e9 ? fmt::format("{:.3g} GB", b / 1e9) : fmt::format("{:.3g} MB", b / 1e6);
}

/// Throws std::invalid_argument with the counts when the scene would take more than 80 % of
/// `memory` bytes (the rest is the system's and the outputs'). `what` names the size options.
inline void require_fits(const scene_size& s, double memory, const std::string& what) {
    if (memory > 0.0 && s.bytes > 0.8 * memory)
        throw std::invalid_argument(fmt::format("{} gives ~{:.2g} particles and ~{:.2g} bonds, ~{} of memory; this "
                                                "machine has {} ({:.2g} particles per GB): a larger d or a smaller "
                                                "specimen, or --force-size to try anyway",
                                                what, s.particles, s.bonds, format_bytes(s.bytes),
                                                format_bytes(memory), s.particles / (s.bytes / 1e9)));
}

} // namespace run
