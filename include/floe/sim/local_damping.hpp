// SPDX-License-Identifier: MIT
/// @file
/// `sim::local_damping`: Cundall's local (non-viscous) damping, as PFC and Yade's
/// NewtonIntegrator apply it.
///
/// Each force and torque component on a free particle becomes
///
///   F_c - alpha |F_c| sign(v_c)
///
/// at the velocity the force is evaluated with, alpha in [0, 1). It takes energy out of every
/// motion, at the rate alpha sum |F_c| |v_c|, bounded by the forces, so quasi-static loading
/// reaches equilibrium sooner; it is not a physical dissipation (Cundall, "Distinct element
/// models of rock and soil structure", 1987).
#pragma once

#include <floe/core/error.hpp>
#include <floe/store/particle_store.hpp>

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <span>

namespace floe::sim {

/// The damping factor alpha and its application (see the file comment).
class local_damping {
public:
    /// alpha in [0, 1); 0 (the default) switches it off. Throws `floe::invalid_argument` out
    /// of range.
    void set(double alpha) {
        detail::require_in_range("local damping", alpha, 0.0, 0.999999);
        alpha_ = alpha;
    }
    [[nodiscard]] double alpha() const noexcept { return alpha_; }
    [[nodiscard]] bool on() const noexcept { return alpha_ > 0.0; }

    /// Damps the forces and torques of the free particles [lo, hi) of `p`; returns the power
    /// it takes out, W (when `Tally`; 0 otherwise), of the rows where `counted` is nonzero
    /// (empty: all).
    template <bool Tally, class Dim>
    double apply(particle_store<Dim>& p, std::size_t lo, std::size_t hi,
                 std::span<const std::uint8_t> counted = {}) const noexcept {
        using S = typename Dim::scalar;
        const auto im = p.inv_mass();
        const auto alpha = static_cast<S>(alpha_);
        const bool all = counted.empty();
        double lost = 0.0;
        const auto damp = [&](S& f, S v, std::size_t i) {
            const S fa = std::abs(f);
            const S sv = v > S(0) ? S(1) : v < S(0) ? S(-1) : S(0);
            f -= alpha * fa * sv;
            if constexpr (Tally)
                if (all || counted[i] != 0) lost += double(alpha * fa * std::abs(v));
        };
        for (int c = 0; c < Dim::dim; ++c) {
            auto f = p.f(c);
            const auto v = p.v(c);
            for (std::size_t i = lo; i < hi; ++i)
                if (im[i] > S(0)) damp(f[i], v[i], i);
        }
        const auto ii = p.inv_inertia();
        for (int c = 0; c < Dim::rot_dim; ++c) {
            auto t = p.torque(c);
            const auto w = p.omega(c);
            for (std::size_t i = lo; i < hi; ++i)
                if (ii[i] > S(0)) damp(t[i], w[i], i);
        }
        return lost;
    }

    /// For checkpoints (io/checkpoint.hpp).
    template <class Archive>
    void serialize(Archive& ar) {
        ar(alpha_);
    }

private:
    double alpha_ = 0.0;
};

} // namespace floe::sim
