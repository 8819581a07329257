// SPDX-License-Identifier: MIT
/// @file
/// `sim::gravity`: the body force m g on the free particles.
///
/// Fixed and driven particles move as they are told, so gravity acts on free particles only;
/// its potential, -m g . x relative to the origin, is the energy ledger's
/// `gravity_potential`. A zero g is off, and costs nothing in the step.
#pragma once

#include <floe/core/error.hpp>
#include <floe/store/particle_store.hpp>

#include <cstddef>

namespace floe::sim {

/// The acceleration g, m/s^2, and its force (see the file comment).
template <class Dim>
class gravity {
public:
    using scalar = typename Dim::scalar;
    using vector = typename Dim::vector;

    /// Throws `floe::invalid_argument` for a non-finite component.
    void set(const vector& g) {
        for (int k = 0; k < Dim::dim; ++k) detail::require_finite("gravity", g[k]);
        g_ = g;
        on_ = !g.isZero();
    }
    [[nodiscard]] const vector& value() const noexcept { return g_; }
    [[nodiscard]] bool on() const noexcept { return on_; }
    /// g's components, or nullptr when it is off (what `detail::gather_forces` takes).
    [[nodiscard]] const scalar* data() const noexcept { return on_ ? g_.data() : nullptr; }

    /// Adds m g to the forces on the free particles of `p` (when on).
    void apply(particle_store<Dim>& p) const noexcept {
        if (!on_) return;
        const auto im = p.inv_mass();
        const auto m = p.mass();
        for (int k = 0; k < Dim::dim; ++k) {
            auto f = p.f(k);
            const scalar g = g_[k];
            for (std::size_t i = 0; i < p.size(); ++i)
                if (im[i] > scalar(0)) f[i] += m[i] * g;
        }
    }

    /// For checkpoints (io/checkpoint.hpp), in this order.
    template <class Archive>
    void serialize(Archive& ar) {
        ar(g_)(on_);
    }

private:
    vector g_ = vector::Zero();
    bool on_ = false;
};

} // namespace floe::sim
