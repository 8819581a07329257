// SPDX-License-Identifier: MIT
/// @file
/// CSV log of broken bonds, one row per `bond::break_record`: when (time, step), which
/// particles (stable ids), where (bond centre), why (tension or shear) and at what stresses.
/// SI units, one header line; doubles are written with 17 significant digits so that they read
/// back to the same bits.
#pragma once

#include <floe/bond/break_record.hpp>

#include <fmt/format.h>

#include <cstddef>
#include <cstdio>
#include <memory>
#include <span>
#include <stdexcept>
#include <string>

namespace floe::io {

/// The header line of `write_break_log_csv`, without the newline.
inline constexpr const char* break_log_header = "time_s,step,first_id,second_id,x_m,y_m,z_m,mode,sigma_Pa,tau_Pa";

/// Writes one row per broken bond to `path`; throws `std::runtime_error` when the file cannot be
/// opened or written.
inline void write_break_log_csv(const std::string& path, std::span<const bond::break_record> breaks) {
    std::unique_ptr<std::FILE, int (*)(std::FILE*)> f(std::fopen(path.c_str(), "w"), &std::fclose);
    if (!f) throw std::runtime_error("cannot write " + path);
    fmt::print(f.get(), "{}\n", break_log_header);
    for (const auto& b : breaks)
        fmt::print(f.get(), "{:.17g},{},{},{},{:.17g},{:.17g},{:.17g},{},{:.17g},{:.17g}\n", b.time, b.step, b.first,
                   b.second, b.position[0], b.position[1], b.position[2], bond::to_string(b.mode), b.sigma, b.tau);
    if (std::ferror(f.get())) throw std::runtime_error("error writing " + path);
    // fclose flushes: a full disk shows up here, not in the rows above
    if (std::fclose(f.release()) != 0) throw std::runtime_error("error writing " + path);
}

/// How many bonds broke in each mode: `io::break_counts n(sim.breaks());`.
struct break_counts {
    std::size_t tension = 0; ///< bonds whose tensile criterion was exceeded
    std::size_t shear = 0;   ///< bonds whose shear criterion was exceeded

    break_counts() = default;
    /// Counts the records by `bond::break_mode`.
    explicit break_counts(std::span<const bond::break_record> breaks) noexcept {
        for (const auto& b : breaks) (b.mode == bond::break_mode::tension ? tension : shear) += 1;
    }
    /// All broken bonds.
    [[nodiscard]] std::size_t total() const noexcept { return tension + shear; }
};

} // namespace floe::io
