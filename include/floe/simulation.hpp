// SPDX-License-Identifier: MIT
/// @file
/// `simulation<Model>`: particles, the policies of `Model`, and the step loop
///
///   before_force (integrator: kick, drift)
///   neighbour list update (only when a particle moved more than skin/2)
///   zero forces -> contacts -> bonds -> external forces (gravity on free particles)
///   after_force (integrator: kick)
///
/// A policy that is switched off (`no_contact`, `no_bond`) is compiled out with `if constexpr`.
/// Time is kept in double whatever the scalar, so float builds do not lose the clock.
#pragma once

#include <floe/core/error.hpp>
#include <floe/core/material.hpp>
#include <floe/core/model.hpp>
#include <floe/detail/contact_loop.hpp>
#include <floe/detail/stability.hpp>
#include <floe/neighbor/verlet_list.hpp>
#include <floe/store/particle_store.hpp>

#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <span>
#include <string>
#include <vector>

namespace floe {

/// Whether `set_time_step` refuses a step above the estimated stable limit.
enum class time_step_check { enforce, force };

template <class Model>
class simulation {
public:
    using model_type = Model;
    using dimension = typename Model::dimension;
    using contact_law = typename Model::contact_law;
    using bond_law = typename Model::bond_law;
    using integrator = typename Model::integrator;
    using scalar = typename dimension::scalar;
    using vector = typename dimension::vector;
    using store_type = particle_store<dimension>;
    using neighbor_list = neighbor::verlet_list<scalar, dimension::dim>;
    static constexpr int D = dimension::dim;
    static constexpr bool has_contacts = contact_law::enabled;
    static constexpr bool has_bonds = bond_law::enabled;

    explicit simulation(dimension dim, contact_law contact = {}, bond_law bond = {})
        : store_(dim), contact_(contact), bond_(bond) {}

    // --- building the scene ------------------------------------------------------------
    /// Adds a material; returns its index for `particle_spec::material`.
    std::uint16_t add_material(const material<scalar>& m) {
        const auto id = store_.add_material(m);
        const auto& mats = store_.materials();
        const std::size_t n = mats.size();
        moduli_.assign(n * n, {});
        for (std::size_t a = 0; a < n; ++a)
            for (std::size_t b = 0; b < n; ++b) moduli_[a * n + b] = combine(mats[a], mats[b]);
        return id;
    }
    /// Adds a particle; returns its stable id.
    particle_id add_particle(const particle_spec<dimension>& spec) {
        const auto id = store_.add(spec);
        refresh();
        return id;
    }
    /// Gravity, m/s^2 (default none). Acts on free particles only.
    void set_gravity(const vector& g) {
        for (int k = 0; k < D; ++k) detail::require_finite("gravity", g[k]);
        gravity_ = g;
        has_gravity_ = !g.isZero();
        refresh();
    }
    /// Verlet skin, m. Default: 0.1 of the largest diameter at the first neighbour build.
    void set_skin(scalar skin) {
        detail::require_non_negative("skin", skin);
        skin_ = skin;
        skin_set_ = true;
        nl_.set_skin(skin);
    }
    /// Call after editing positions or velocities in `particles()` by hand: forces are
    /// recomputed and the neighbour list rebuilt before the next step.
    void refresh() noexcept {
        forces_valid_ = false;
        nl_.invalidate();
    }

    // --- time step ---------------------------------------------------------------------
    /// Stable limit of the time step for the current scene, s (+infinity when nothing
    /// interacts). See detail/stability.hpp.
    [[nodiscard]] double critical_time_step() {
        rows_.reset(store_.size());
        if constexpr (has_contacts) {
            prepare_neighbors();
            add_contact_stiffness();
        }
        return rows_.critical_step();
    }
    /// Sets the time step, s. Throws `floe::invalid_argument` unless finite and positive, and
    /// `floe::unstable_time_step` when above `critical_time_step()` unless `check` is `force`.
    void set_time_step(double dt, time_step_check check = time_step_check::enforce) {
        detail::require_positive("time step", dt);
        if (check == time_step_check::enforce) {
            const double limit = critical_time_step();
            if (dt > limit)
                throw unstable_time_step("time step " + detail::format_value(dt) +
                                             " s is above the stable limit " + detail::format_value(limit) +
                                             " s of this scene; use a smaller step or force it",
                                         dt, limit);
        }
        dt_ = dt;
    }
    /// Sets the time step to `fraction` of the critical one; returns it.
    double set_time_step_fraction(double fraction) {
        detail::require_in_range("time step fraction", fraction, 1e-9, 1.0);
        const double limit = critical_time_step();
        if (!std::isfinite(limit))
            throw invalid_argument("the scene has no interaction to derive a time step from; give it in seconds");
        dt_ = fraction * limit;
        return dt_;
    }
    [[nodiscard]] double time_step() const noexcept { return dt_; }

    // --- running -------------------------------------------------------------------------
    /// Advances `n` steps.
    void step(std::size_t n = 1) {
        if (!(dt_ > 0.0)) throw invalid_argument("time step is not set (call set_time_step first)");
        if (store_.empty()) throw invalid_argument("the scene is empty: add particles before stepping");
        const auto h = static_cast<scalar>(dt_);
        if (!forces_valid_) compute_forces(scalar(0));
        for (std::size_t s = 0; s < n; ++s) {
            integrator::before_force(store_, h);
            compute_forces(h);
            integrator::after_force(store_, h);
            ++steps_;
            time_ = double(steps_) * dt_ + time_offset_;
        }
    }
    /// Simulated time, s.
    [[nodiscard]] double time() const noexcept { return time_; }
    [[nodiscard]] std::uint64_t step_count() const noexcept { return steps_; }

    // --- state ---------------------------------------------------------------------------
    [[nodiscard]] store_type& particles() noexcept { return store_; }
    [[nodiscard]] const store_type& particles() const noexcept { return store_; }
    [[nodiscard]] const contact_law& contact() const noexcept { return contact_; }
    [[nodiscard]] const bond_law& bond() const noexcept { return bond_; }
    [[nodiscard]] const neighbor_list& neighbors() const noexcept { return nl_; }
    /// Number of touching pairs at the last force evaluation.
    [[nodiscard]] std::size_t contact_count() const noexcept { return touching_; }
    /// Tangential spring displacement of the pair in neighbour-list slot k, m.
    [[nodiscard]] vector tangential_displacement(std::size_t k) const noexcept {
        vector s;
        for (int c = 0; c < D; ++c) s[c] = xi_[c][k];
        return s;
    }

    /// Elastic energy stored in the contacts, J: normal springs plus k_t |xi|^2 / 2.
    [[nodiscard]] double contact_energy() const
        requires(has_contacts)
    {
        double e = 0.0;
        for_each_touching([&](std::size_t, std::size_t, std::uint32_t k, scalar delta, const auto& props, const vector&) {
            const auto c = contact_.coefficients(delta, props);
            double s2 = 0.0;
            for (int q = 0; q < D; ++q) s2 += double(xi_[q][k]) * double(xi_[q][k]);
            e += double(contact_.normal_energy(delta, props)) + 0.5 * double(c.k_t) * s2;
        });
        return e;
    }

private:
    void prepare_neighbors() {
        if (!skin_set_) {
            skin_ = scalar(0.2) * store_.max_radius();
            nl_.set_skin(skin_);
            skin_set_ = true;
        }
        std::array<std::span<const scalar>, D> x;
        for (int k = 0; k < D; ++k) x[k] = store_.x(k);
        if (nl_.update(x, store_.radius())) remap_history();
    }

    void remap_history() {
        const auto prev = nl_.previous_slot();
        for (int c = 0; c < D; ++c) {
            xi_old_[c].swap(xi_[c]);
            xi_[c].assign(prev.size(), scalar(0));
            for (std::size_t k = 0; k < prev.size(); ++k)
                if (prev[k] != neighbor_list::npos) xi_[c][k] = xi_old_[c][prev[k]];
        }
    }

    void compute_forces(scalar h) {
        store_.clear_forces();
        if constexpr (has_contacts) {
            prepare_neighbors();
            touching_ = detail::contact_forces(store_, contact_, nl_, xi_, std::span(moduli_),
                                               store_.materials().size(), h);
        }
        if (has_gravity_) {
            const auto im = store_.inv_mass();
            const auto m = store_.mass();
            for (int k = 0; k < D; ++k) {
                auto f = store_.f(k);
                const scalar g = gravity_[k];
                for (std::size_t i = 0; i < store_.size(); ++i)
                    if (im[i] > scalar(0)) f[i] += m[i] * g;
            }
        }
        forces_valid_ = true;
    }

    [[nodiscard]] contact::pair_props<scalar> props(std::size_t i, std::size_t j) const noexcept {
        const auto rad = store_.radius();
        const auto mat = store_.material_index();
        const auto& mod = moduli_[std::size_t(mat[i]) * store_.materials().size() + mat[j]];
        return {rad[i] * rad[j] / (rad[i] + rad[j]),
                detail::effective_mass(store_.inv_mass()[i], store_.inv_mass()[j], store_.mass()[i], store_.mass()[j]),
                mod.e_eff, mod.g_eff};
    }

    template <class Fn>
    void for_each_touching(Fn&& fn) const {
        const auto off = nl_.offsets();
        const auto nb = nl_.partners();
        const auto rad = store_.radius();
        for (std::size_t i = 0; i + 1 < off.size() && i < store_.size(); ++i)
            for (std::uint32_t k = off[i]; k < off[i + 1]; ++k) {
                const std::size_t j = nb[k];
                const vector d = store_.position(j) - store_.position(i);
                const scalar dist = d.norm();
                const scalar delta = rad[i] + rad[j] - dist;
                if (delta > scalar(0) && dist > scalar(0)) fn(i, j, k, delta, props(i, j), vector(d / dist));
            }
    }

    void add_contact_stiffness() {
        const auto off = nl_.offsets();
        const auto nb = nl_.partners();
        const auto rad = store_.radius();
        const auto im = store_.inv_mass();
        const auto ii = store_.inv_inertia();
        for (std::size_t i = 0; i < store_.size(); ++i)
            for (std::uint32_t k = off[i]; k < off[i + 1]; ++k) {
                const std::size_t j = nb[k];
                const scalar dist = (store_.position(j) - store_.position(i)).norm();
                const scalar delta = std::max(scalar(0), rad[i] + rad[j] - dist);
                const scalar kref = contact_.reference_stiffness(props(i, j), delta);
                rows_.add_normal(i, j, kref, im[i], im[j]);
                rows_.add_tangential(i, j, kref, im[i], im[j], rad[i], rad[j], ii[i], ii[j]);
            }
        rows_.add_damping(contact_.damping_ratio());
    }

    store_type store_;
    contact_law contact_;
    bond_law bond_;
    neighbor_list nl_;
    std::vector<pair_moduli<scalar>> moduli_;
    std::array<std::vector<scalar>, D> xi_, xi_old_;
    detail::stiffness_rows<scalar> rows_;
    vector gravity_ = vector::Zero();
    bool has_gravity_ = false;
    scalar skin_ = scalar(0);
    bool skin_set_ = false;
    bool forces_valid_ = false;
    double dt_ = 0.0;
    double time_ = 0.0;
    double time_offset_ = 0.0;
    std::uint64_t steps_ = 0;
    std::size_t touching_ = 0;
};

} // namespace floe
