// SPDX-License-Identifier: MIT
/// @file
/// CSV output of a specimen test's load curve: time, tool displacement U, gauge reading, load
/// P, stress, broken bonds. SI units, one header line.
#pragma once

#include <floe/core/error.hpp>
#include <floe/measure/load_curve.hpp>

#include <fmt/format.h>

#include <cstdio>
#include <memory>
#include <span>
#include <string>

namespace floe::io {

/// Writes the curve to `path`; throws `std::runtime_error` when the file cannot be written.
inline void write_curve_csv(const std::string& path, const scene::specimen& s,
                            std::span<const measure::curve_point> curve) {
    std::unique_ptr<std::FILE, int (*)(std::FILE*)> f(std::fopen(path.c_str(), "w"), &std::fclose);
    if (!f) throw std::runtime_error("cannot write " + path);
    fmt::print(f.get(), "time_s,U_m,gauge_m,P_N,stress_Pa,broken_bonds\n");
    for (const auto& c : curve)
        fmt::print(f.get(), "{:.9g},{:.9g},{:.9g},{:.9g},{:.9g},{}\n", c.time, c.deflection, c.gauge, c.load,
                   measure::stress(s, c.load), c.broken);
    if (std::ferror(f.get())) throw std::runtime_error("error writing " + path);
}

} // namespace floe::io
