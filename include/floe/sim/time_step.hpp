// SPDX-License-Identifier: MIT
/// @file
/// `sim::time_step_policy`: which time steps a simulation accepts.
///
/// Two tests stand between a time step and a run. Stability: an explicit integrator is stable
/// while dt < 2 / omega_max, and the stable limit is bounded row by row from the stiffness of
/// every interaction (Gershgorin, detail/stability.hpp): the listed contacts at their current
/// overlap (damped), a contact that may still form between a free particle without listed
/// pairs and the lightest free particle of the scene, and the intact bonds. Resolution: the
/// scalar must resolve the motion, at the scene's coordinates, of a step of dt
/// (`check_resolution`). The policy remembers whether the step passed both (`enforce`) or was
/// forced past them (`force`; the guard's messages differ), and whether particles or bonds were
/// added since, so the simulation tests the scene again before its next step.
#pragma once

#include <floe/concepts/contact_law.hpp>
#include <floe/core/error.hpp>
#include <floe/core/motion.hpp>
#include <floe/detail/stability.hpp>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

namespace floe {

/// Whether `set_time_step` refuses a step above the estimated stable limit.
enum class time_step_check { enforce, force };

namespace sim {

/// The stable limit of a scene's time step, the checks of a step against the scene, and how the
/// step in use was set (see the file comment). S: the model's scalar.
template <class S>
class time_step_policy {
public:
    // --- how the step in use was set ---------------------------------------------------
    /// The step was set now, with or without the checks.
    void set(time_step_check check) noexcept {
        check_ = check;
        scene_changed_ = false;
    }
    [[nodiscard]] time_step_check check() const noexcept { return check_; }
    /// Particles or bonds were added: the checks are due again before the next step.
    void scene_edited() noexcept { scene_changed_ = true; }
    /// The scene as it is passed the checks again.
    void scene_checked() noexcept { scene_changed_ = false; }
    /// Whether the step must be checked again before the next one (added to and not forced).
    [[nodiscard]] bool recheck_due() const noexcept { return scene_changed_ && check_ == time_step_check::enforce; }

    // --- the stable limit ----------------------------------------------------------------
    /// Starts an estimate for n particles.
    void begin(std::size_t n) { rows_.reset(n); }
    /// The contacts of the half list (offsets, partners) of the particles `p` under `law` at
    /// their current overlaps, and the contacts that may still form; `props(i, j)` gives the
    /// pair's `contact::pair_props`.
    template <class Store, class Law, class List, class Props>
    void add_contacts(const Store& p, const Law& law, const List& list, Props&& props) {
        const auto off = list.offsets();
        const auto nb = list.partners();
        const auto rad = p.radius();
        const auto im = p.inv_mass();
        const auto ii = p.inv_inertia();
        rows_.begin_damped(contact::damping_ratio_of(law));
        for (std::size_t i = 0; i < p.size(); ++i)
            for (std::uint32_t k = off[i]; k < off[i + 1]; ++k) {
                const std::size_t j = nb[k];
                const S dist = (p.position(j) - p.position(i)).norm();
                const S delta = std::max(S(0), rad[i] + rad[j] - dist);
                const auto kref = law.reference_stiffness(props(i, j), delta);
                rows_.add_normal(i, j, kref.normal, im[i], im[j]);
                if (kref.tangential > S(0))
                    rows_.add_tangential(i, j, kref.tangential, im[i], im[j], rad[i], rad[j], ii[i], ii[j]);
                if (kref.rolling > S(0)) rows_.add_rotational(i, j, kref.rolling, ii[i], ii[j]);
            }
        // contacts that have not formed yet: a free particle with no pair in the list may still
        // meet the lightest free particle of the scene, so its row gets one such contact
        // (charged to it alone); particles with listed pairs are bounded by those
        std::vector<std::uint8_t>& listed = listed_;
        listed.assign(p.size(), 0);
        for (std::size_t i = 0; i < p.size(); ++i)
            for (std::uint32_t k = off[i]; k < off[i + 1]; ++k) listed[i] = listed[nb[k]] = 1;
        std::size_t light = p.size();
        for (std::size_t i = 0; i < p.size(); ++i)
            if (im[i] > S(0) && (light == p.size() || im[i] > im[light])) light = i;
        if (light < p.size())
            for (std::size_t i = 0; i < p.size(); ++i) {
                if (!(im[i] > S(0)) || listed[i] || p.size() < 2) continue;
                const auto kref = law.reference_stiffness(props(i, light), S(0));
                rows_.add_normal(i, light, kref.normal, im[i], im[light], true);
                if (kref.tangential > S(0))
                    rows_.add_tangential(i, light, kref.tangential, im[i], im[light], rad[i], rad[light], ii[i],
                                         ii[light], true);
            }
        rows_.end_damped();
    }
    /// The intact bonds of `bonds` under `law` (its `stiffness` of each bond's constants).
    template <class Store, class Bonds, class Law>
    void add_bonds(const Store& p, const Bonds& bonds, const Law& law) {
        const auto bi = bonds.first();
        const auto bj = bonds.second();
        const auto alive = bonds.alive();
        const auto im = p.inv_mass();
        const auto ii = p.inv_inertia();
        const auto rad = p.radius();
        for (std::size_t b = 0; b < bonds.size(); ++b) {
            if (!alive[b]) continue;
            const std::size_t i = bi[b], j = bj[b];
            const auto c = bonds.constants_of(b);
            const auto k = law.template stiffness<Store::dim>(c.data());
            rows_.add_normal(i, j, k.normal, im[i], im[j]);
            rows_.add_tangential(i, j, k.tangential, im[i], im[j], rad[i], rad[j], ii[i], ii[j]);
            rows_.add_rotational(i, j, k.rotational, ii[i], ii[j]);
        }
    }
    /// The stable limit of what was added since `begin`, s (+infinity: nothing interacts).
    [[nodiscard]] double limit() const noexcept { return rows_.critical_step(); }

    // --- accepting a step -------------------------------------------------------------------
    /// The checks of a step dt for the particles `p` (`limit()` gives their stable limit):
    /// throws `floe::invalid_argument` unless dt is finite and positive, and unless `check` is
    /// `force`, `floe::invalid_argument` when the scalar cannot resolve the motion
    /// (`check_resolution`) and `floe::unstable_time_step` when dt is above the limit.
    template <class Store, class Limit>
    void accept(const Store& p, double dt, time_step_check check, Limit&& limit) {
        detail::require_positive("time step", dt);
        if (check == time_step_check::enforce) check_resolution(p, dt);
        set(check);
        if (check == time_step_check::enforce) require_stable(dt, limit(), "this scene; use a smaller step or force it");
    }
    /// The step `fraction` of the stable limit `limit()` of the particles `p`, checked; throws
    /// `floe::invalid_argument` for a fraction outside [1e-9, 1], a scene without interactions
    /// and a step the scalar cannot resolve.
    template <class Store, class Limit>
    [[nodiscard]] double accept_fraction(const Store& p, double fraction, Limit&& limit) {
        detail::require_in_range("time step fraction", fraction, 1e-9, 1.0);
        const double dt = fraction_of(fraction, limit());
        check_resolution(p, dt);
        set(time_step_check::enforce);
        return dt;
    }
    /// The checks again for the step dt in use, on the particles `p` as they are now (particles
    /// or bonds were added after it was set).
    template <class Store, class Limit>
    void recheck(const Store& p, double dt, Limit&& limit) {
        check_resolution(p, dt);
        require_stable(dt, limit(),
                       "the scene as it is now (particles or bonds were added after set_time_step); set the step "
                       "again or force it");
        scene_checked();
    }

    // --- refusals --------------------------------------------------------------------------
    /// Throws `floe::unstable_time_step` when dt is above `limit`; `what` ends the message
    /// ("... the stable limit L s of <what>").
    static void require_stable(double dt, double limit, const std::string& what) {
        if (dt > limit)
            throw unstable_time_step("time step " + detail::format_value(dt) + " s is above the stable limit " +
                                         detail::format_value(limit) + " s of " + what,
                                     dt, limit);
    }
    /// `fraction` of the stable `limit`, s; throws `floe::invalid_argument` when the limit is
    /// not finite (nothing interacts, so there is nothing to take a fraction of).
    [[nodiscard]] static double fraction_of(double fraction, double limit) {
        if (!std::isfinite(limit))
            throw invalid_argument("the scene has no interaction to derive a time step from; give it in seconds");
        return fraction * limit;
    }

    /// Throws `floe::invalid_argument` when the scalar cannot resolve the particles `p` at time
    /// step dt (float far from the origin, or a slow drive): where neighbouring coordinates at
    /// the scene's largest |x| lie more than 1e-3 of the smallest radius apart (overlaps and
    /// bond stretches would be a few spacings), or where a driven particle's step |v_k| dt is
    /// less than 100 spacings at its position (each step rounds its motion by up to half a
    /// spacing, so the drive would run more than 0.5 % off its speed, or stand still), or more
    /// than half its radius (the guard's limit: the drive is too fast for the step). Double
    /// passes both tests in any scene of a sane size.
    template <class Store>
    static void check_resolution(const Store& p, double dt) {
        if (p.empty()) return;
        const auto spacing = [](S x) {
            const S a = std::abs(x);
            return double(std::nextafter(a, std::numeric_limits<S>::infinity()) - a);
        };
        S far = 0;
        for (int k = 0; k < Store::dim; ++k)
            for (S x : p.x(k)) far = std::max(far, std::abs(x));
        const double r_min = double(p.min_radius());
        if (spacing(far) > 1e-3 * r_min)
            throw invalid_argument("coordinates near " + detail::format_value(double(far)) + " m are " +
                                   detail::format_value(spacing(far)) + " m apart in this scalar, more than 1e-3 of " +
                                   "the smallest radius (" + detail::format_value(r_min) +
                                   " m): move the scene to the origin or use double");
        // the components that carry the drive: a driven particle that barely moves (the
        // centre of an imposed strain, a round-off residue of a direction) is not the drive
        const auto motions = p.motions();
        double fastest = 0.0;
        for (std::size_t i = 0; i < p.size(); ++i)
            if (motions[i] == motion::driven)
                for (int k = 0; k < Store::dim; ++k) fastest = std::max(fastest, std::abs(double(p.v(k)[i])) * dt);
        for (std::size_t i = 0; i < p.size(); ++i) {
            if (motions[i] != motion::driven) continue;
            // the guard's limit: a drive that moves a particle more than half its radius a step
            double v2 = 0.0;
            for (int k = 0; k < Store::dim; ++k) v2 += double(p.v(k)[i]) * double(p.v(k)[i]);
            const double r = double(p.radius()[i]);
            if (std::sqrt(v2) * dt > 0.5 * r)
                throw invalid_argument("driven particle " + std::to_string(p.ids()[i]) + " moves " +
                                       detail::format_value(std::sqrt(v2) * dt / r) + " of its radius a step (" +
                                       detail::format_value(std::sqrt(v2)) + " m/s at a time step of " +
                                       detail::format_value(dt) + " s); the step's guard allows half a radius: " +
                                       "at most " + detail::format_value(0.5 * r / dt) + " m/s at this step");
            for (int k = 0; k < Store::dim; ++k) {
                const double step = std::abs(double(p.v(k)[i])) * dt;
                const double gap = spacing(p.x(k)[i]);
                if (step > 1e-3 * fastest && step < 100.0 * gap)
                    throw invalid_argument(
                        "driven particle " + std::to_string(p.ids()[i]) + " moves " + detail::format_value(step) +
                        " m a step, under 100 coordinate spacings of this scalar at its position (" +
                        detail::format_value(gap) + " m): round-off would distort the drive; use double, a " +
                        "faster drive or a larger time step");
            }
        }
    }

    /// For checkpoints (io/checkpoint.hpp): how the step was set; the estimate's rows are
    /// scratch.
    template <class Archive>
    void serialize(Archive& ar) {
        ar(check_)(scene_changed_);
    }

private:
    detail::stiffness_rows<S> rows_;
    std::vector<std::uint8_t> listed_; // particles with a listed pair (scratch)
    time_step_check check_ = time_step_check::enforce;
    bool scene_changed_ = false; // particles or bonds added since the step was set
};

} // namespace sim
} // namespace floe
