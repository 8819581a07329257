// SPDX-License-Identifier: MIT
/// @file
/// The record of one broken bond: when, which particles (stable ids), where, why, at what stress.
#pragma once

#include <floe/store/particle_store.hpp>

#include <array>
#include <cstdint>

namespace floe::bond {

/// Why a bond broke.
enum class break_mode : std::uint8_t { tension = 0, shear = 1 };

[[nodiscard]] inline const char* to_string(break_mode m) noexcept {
    return m == break_mode::tension ? "tension" : "shear";
}

struct break_record {
    double time;                    ///< s
    std::uint64_t step;             ///< step in which it broke
    particle_id first, second;      ///< stable ids of the two particles
    break_mode mode;                ///< the criterion that was exceeded (the larger ratio if both)
    double sigma;                   ///< sigma_max at break, Pa
    double tau;                     ///< tau_max at break, Pa
    std::array<double, 3> position; ///< bond centre, m (z = 0 in 2D)

    /// Field by field, for checkpoints (io/checkpoint.hpp): the padding after `mode` is not
    /// state, and its bytes are not kept.
    template <class Archive>
    void serialize(Archive& ar) {
        ar(time)(step)(first)(second)(mode)(sigma)(tau)(position);
    }
};

} // namespace floe::bond
