// SPDX-License-Identifier: MIT
/// @file
/// `quasi_static_drive`: a servo on the speed of a specimen test's tool (the bending pin, the
/// compression test's top plate or top platen), as servo-controlled DEM lab tests run (PFC's
/// and Yade's servos on the unbalanced force or on the proximity to failure): fast while no
/// bond is near its strength, at the base speed v0 (the paper's) before and through each break.
///
/// The criterion is the utilisation of the most loaded intact bond,
///
///   r = max over intact bonds of max(sigma_max / sigma_b, tau_max / tau_b)
///
/// (the bond law's own break test, `check(...).utilisation`: r = 1 is the first break), measured
/// each load-curve sample, with the tool travel u at which it was measured, and the count of
/// broken bonds.
///
/// The speed law. The speed moves between v0 and the top speed F v0 (F = `max_factor`) only by
/// raised-cosine transitions,
///
///   v(t) = v_a + (v_b - v_a) (1 - cos(pi s)) / 2,   s = (t - t_a) / T,   T = T_r |v_b - v_a| / ((F - 1) v0),
///
/// whose acceleration rises from zero and falls back to zero (no jerk at either end, so a
/// change of speed does not ring the specimen); the largest acceleration is
/// pi (F - 1) v0 / (2 T_r) whatever the change (T_r = `ramp_time`). The drive
///  1. starts at v0 (as the constant drive does) and goes up to F v0 at once, over T_r;
///  2. slows down to v0 while the most loaded bond still has a margin: after each sample it
///     predicts the utilisation at the end of a slow-down begun now,
///        r_end = r + m (dr/du) (v + v0) T / 2     (the travel of that slow-down, m = `margin`),
///     and begins it once r_end reaches r_s (`slow_at`), so that the tool is back at v0 before
///     the most loaded bond reaches r_s. dr/du is the larger of the secant r / u and the slope
///     over the last stretch of travel (between 20 % and 44 % of the travel back, see `observe`),
///     since contacts that stiffen as they are pressed make r(u) convex;
///  3. goes to v0 at once on any break, from whatever speed (a break the prediction missed is
///     not waited for), and holds v0 once it is there;
///  4. speeds up again after a break once the specimen has settled and is far from failure: no
///     new break for T_q (`settle_time`) and r below r_q (`resume_below`). It then ramps up to
///     F v0 and plans the slow-down as in 2, but to be back at v0 by r_q, with dr/du measured
///     from the travel and r of the resume (the secant and the slope marks start there) and at
///     least the slope planned with before the break (just after a resume there is no travel to
///     measure a slope over). It resumes once per break or burst of breaks: back at v0 by r_q,
///     it waits at v0 for the next break. r_q = 0 holds v0 from the first break on.
/// The tool's travel is the integral of v, summed step by step by the caller (`advance`).
///
/// Why 4, and why back at v0 by r_q: in compression the first bonds break at about a third of
/// P_max, r falls back well below r_q as the load spreads, and no bond breaks again until close
/// to the peak, so a drive held at v0 from the first break spends most of the run at v0. But past
/// the first breaks r is not always a proxy for the proximity to failure: at d = 2.5 mm the block
/// fails all at once from a state whose most loaded bond is near r = 0.7-0.8, so a resumed drive
/// must be at v0 well below r_s. In bending the first break is the peak: the bonds at the crack
/// tip stay above r_q until the beam has failed, and the drive runs as without 4. T_q = 0.01 s
/// spans several periods of either specimen's lowest mode, so the waves a break sends out have
/// passed before r is read for a resume.
///
/// The defaults (F = 20, T_r = 0.01 s, r_s = 0.99, m = 1.2, r_q = 0.6, T_q = 0.01 s) keep E_s
/// and the strength within 1 % of the constant drive on the paper's bending beam and
/// compression block at d = 20 to 2.5 mm (docs/model.md, "The adaptive drive"): T_r spans two
/// periods of the beam's lowest bending mode (about 5 ms), so the ramps leave little ringing, and the tool is at v0 before the most loaded bond passes
/// 0.99 of its strength. A faster top speed (F = 30) moved E_s by 2-3 %: the specimen has to
/// pass the 20-60 % window of E_s at a speed it follows.
#pragma once

#include <floe/core/error.hpp>
#include <floe/field/walls.hpp>
#include <floe/scene/specimen.hpp>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <numbers>
#include <string>

namespace floe::measure {

/// How the tool of a specimen test moves.
enum class drive_mode : std::uint8_t {
    constant, ///< at the spec's speed throughout (the paper's)
    adaptive, ///< `quasi_static_drive`: fast far from failure, the spec's speed near it
};

/// The parameters of the adaptive drive (see the file comment).
struct drive_options {
    drive_mode mode = drive_mode::constant;
    double max_factor = 20.0; ///< F: the top speed over the base speed, >= 1
    double ramp_time = 0.01;  ///< T_r, s: a change between v0 and F v0 takes this long (shorter ones less)
    double slow_at = 0.99;    ///< r_s: the utilisation at which the tool is back at the base speed, in (0, 1]
    double margin = 1.2;      ///< m: safety factor on the predicted rise of r during a slow-down, >= 1
    /// r_q: after a break the drive speeds up again once r is below this and no bond broke for
    /// `settle_time`, and is back at v0 before r reaches it again, in [0, slow_at); 0: at v0
    /// from the first break on
    double resume_below = 0.6;
    double settle_time = 0.01; ///< T_q, s: the time without a new break before a resume, > 0

    /// Throws `floe::invalid_argument` naming the bad parameter.
    void validate() const {
        if (mode != drive_mode::constant && mode != drive_mode::adaptive)
            throw invalid_argument("drive mode must be constant or adaptive");
        if (!std::isfinite(max_factor) || !(max_factor >= 1.0))
            throw invalid_argument("drive max factor must be a finite number >= 1, got " +
                                   floe::detail::format_value(max_factor));
        floe::detail::require_positive("drive ramp time", ramp_time);
        if (!std::isfinite(slow_at) || !(slow_at > 0.0) || slow_at > 1.0)
            throw invalid_argument("drive slow-at utilisation must lie in (0, 1], got " +
                                   floe::detail::format_value(slow_at));
        if (!std::isfinite(margin) || !(margin >= 1.0))
            throw invalid_argument("drive margin must be a finite number >= 1, got " +
                                   floe::detail::format_value(margin));
        if (!std::isfinite(resume_below) || !(resume_below >= 0.0) || !(resume_below < slow_at))
            throw invalid_argument("drive resume-below utilisation must lie in [0, slow-at), got " +
                                   floe::detail::format_value(resume_below));
        floe::detail::require_positive("drive settle time", settle_time);
    }
};

/// The servo's state: all a resumed run needs (kept in `test_state`, so in checkpoints).
struct drive_state {
    double base = 0.0;       ///< v0, m/s
    double from = 0.0;       ///< v_a of the transition, m/s
    double to = 0.0;         ///< v_b, m/s
    double start = 0.0;      ///< t_a, s since the test's start
    double duration = 0.0;   ///< T, s (0: at `to` since `start`)
    double travelled = 0.0;  ///< the tool's travel so far, m
    double utilisation = 0.0; ///< r at the last sample
    double mark_u[2] = {0.0, 0.0}, mark_r[2] = {0.0, 0.0}; ///< the older [0] and newer [1] slope marks
    double base_since = -1.0; ///< s since the start from which the drive stays at v0 (-1: not yet)
    double top_reached = 0.0; ///< the largest speed so far, m/s
    double base_utilisation = 0.0; ///< r when the drive first came back to v0
    double origin_u = 0.0, origin_r = 0.0; ///< the travel and r the slope is measured from (the last resume)
    double slope = 0.0;       ///< dr/du of the last slow-down plan, 1/m
    double slope_floor = 0.0; ///< dr/du before the last break: the least slope assumed after a resume, 1/m
    double last_break = -1.0; ///< s since the start of the last sample with a new break (-1: none)
    std::uint64_t breaks = 0; ///< broken bonds at the last sample
    std::uint64_t resumed_at = 0; ///< broken bonds at the last resume: one resume per new break or breaks
    std::uint32_t resumes = 0; ///< times the drive sped up again after a break
    std::uint8_t locked = 0;  ///< 1: held at v0 (slowed down, or a bond broke) until a resume

    template <class Archive>
    void serialize(Archive& ar) {
        ar(base)(from)(to)(start)(duration)(travelled)(utilisation)(mark_u[0])(mark_u[1])(mark_r[0])(mark_r[1])(
            base_since)(top_reached)(base_utilisation)(origin_u)(origin_r)(slope)(slope_floor)(last_break)(breaks)(
            resumed_at)(resumes)(locked);
    }
};

/// The speed law of the adaptive drive (see the file comment), on a `drive_state`.
class quasi_static_drive {
public:
    /// A drive of `opt` on `state`; a fresh state (base 0) is started at `base_speed` (> 0).
    quasi_static_drive(const drive_options& opt, drive_state& state, double base_speed) : o_(opt), s_(state) {
        o_.validate();
        floe::detail::require_positive("drive base speed", base_speed);
        if (s_.base == 0.0) {
            s_ = {};
            s_.base = base_speed;
            s_.from = s_.to = s_.top_reached = base_speed;
            if (o_.max_factor > 1.0) begin(0.0, o_.max_factor * base_speed);
        }
    }

    /// The speed at time t since the test's start, m/s.
    [[nodiscard]] double speed(double t) const noexcept {
        if (!(s_.duration > 0.0) || t >= s_.start + s_.duration) return s_.to;
        if (t <= s_.start) return s_.from;
        const double x = (t - s_.start) / s_.duration;
        return s_.from + (s_.to - s_.from) * 0.5 * (1.0 - std::cos(std::numbers::pi * x));
    }
    /// The top speed F v0, m/s.
    [[nodiscard]] double top_speed() const noexcept { return o_.max_factor * s_.base; }
    /// The largest acceleration of any transition, m/s^2.
    [[nodiscard]] double max_acceleration() const noexcept {
        return std::numbers::pi * (o_.max_factor - 1.0) * s_.base / (2.0 * o_.ramp_time);
    }
    /// The tool moved at `v` for `dt` seconds (the caller's steps).
    void advance(double v, double dt) noexcept {
        s_.travelled += v * dt;
        s_.top_reached = std::max(s_.top_reached, v);
    }
    [[nodiscard]] double travelled() const noexcept { return s_.travelled; }
    /// Whether the drive is held at the base speed (until the end, or until a break settled).
    [[nodiscard]] bool locked() const noexcept { return s_.locked != 0; }

    /// A sample at time t since the start: the most loaded bond's utilisation r at the tool
    /// travel `travelled()`, and the count of broken bonds. Plans the slow-down, and the resume
    /// after a break.
    void observe(double t, double r, std::uint64_t broken) {
        s_.utilisation = r;
        const double u = s_.travelled;
        if (broken > s_.breaks) { // at once: a break runs at the base speed
            s_.breaks = broken;
            s_.last_break = t;
            s_.slope_floor = s_.slope; // the plan's slope when the drive last ran faster than v0
            s_.from = s_.to = s_.base;
            s_.start = t;
            s_.duration = 0.0;
            lock(t);
            return;
        }
        if (s_.locked != 0) {
            // held at v0: until a break has settled (no new one for T_q) and left r below r_q
            if (!(o_.resume_below > 0.0) || s_.breaks == s_.resumed_at || t - s_.last_break < o_.settle_time ||
                !(r < o_.resume_below) || !(o_.max_factor > 1.0))
                return;
            s_.locked = 0;
            ++s_.resumes;
            s_.resumed_at = s_.breaks;
            s_.origin_u = s_.mark_u[0] = s_.mark_u[1] = u;
            s_.origin_r = s_.mark_r[0] = s_.mark_r[1] = r;
            begin(t, o_.max_factor * s_.base);
            return;
        }
        // the slope marks: the newer one moves up once the travel since the origin has grown by
        // a fifth past it, so the older one lies between 20 % and 44 % of that travel back
        if (u - s_.origin_u > 1.2 * (s_.mark_u[1] - s_.origin_u)) {
            s_.mark_u[0] = s_.mark_u[1];
            s_.mark_r[0] = s_.mark_r[1];
            s_.mark_u[1] = u;
            s_.mark_r[1] = r;
        }
        if (s_.to == s_.base && (s_.duration == 0.0 || t >= s_.start + s_.duration)) { // already back at v0
            lock(t);
            return;
        }
        const double v = speed(t);
        const double slope = rise_per_travel(u, r);
        s_.slope = slope;
        const double stop = slow_down_time(v);
        const double r_end = r + o_.margin * slope * 0.5 * (v + s_.base) * stop;
        // after a resume the tool is back at v0 by r_q: past the first breaks r is a proxy for
        // the proximity to failure only below it (see the file comment)
        const double back_by = s_.resumes > 0 ? o_.resume_below : o_.slow_at;
        if (r_end >= back_by && s_.to != s_.base) {
            s_.from = v;
            s_.to = s_.base;
            s_.start = t;
            s_.duration = stop;
            if (!(stop > 0.0)) lock(t);
        }
    }

    /// dr/du at travel u and utilisation r: the largest of the secant from the origin, the
    /// recent slope and (after a resume) the slope before the last break.
    [[nodiscard]] double rise_per_travel(double u, double r) const noexcept {
        const double du = u - s_.origin_u;
        double slope = du > 0.0 ? (r - s_.origin_r) / du : 0.0;
        if (u > s_.mark_u[0]) slope = std::max(slope, (r - s_.mark_r[0]) / (u - s_.mark_u[0]));
        if (s_.resumes > 0) slope = std::max(slope, s_.slope_floor);
        return slope;
    }
    /// The duration of a slow-down from `v` to v0, s.
    [[nodiscard]] double slow_down_time(double v) const noexcept { return transition_time(v, s_.base); }
    [[nodiscard]] const drive_options& options() const noexcept { return o_; }

private:
    [[nodiscard]] double transition_time(double a, double b) const noexcept {
        if (!(o_.max_factor > 1.0)) return 0.0;
        return o_.ramp_time * std::abs(b - a) / ((o_.max_factor - 1.0) * s_.base);
    }
    void begin(double t, double to) {
        s_.from = speed(t);
        s_.to = to;
        s_.start = t;
        s_.duration = transition_time(s_.from, to);
    }
    void lock(double t) noexcept {
        s_.locked = 1;
        if (s_.base_since < 0.0) {
            s_.base_since = t;
            s_.base_utilisation = s_.utilisation;
        }
    }

    drive_options o_;
    drive_state& s_;
};

/// The utilisation of the most loaded intact bond of `sim`, max(sigma / sigma_b, tau / tau_b)
/// from the bond law's break test along each bond's current axis (0 without bonds).
template <class Sim>
[[nodiscard]] double max_bond_utilisation(const Sim& sim) {
    if constexpr (!Sim::has_bonds) {
        return 0.0;
    } else {
        using S = typename Sim::scalar;
        const auto& p = sim.particles();
        const auto& bs = sim.bonds();
        const auto alive = bs.alive();
        const auto first = bs.first(), second = bs.second();
        double r = 0.0;
        for (std::size_t b = 0; b < bs.size(); ++b) {
            if (!alive[b]) continue;
            const typename Sim::vector d = p.position(second[b]) - p.position(first[b]);
            const S len = d.norm();
            S n[Sim::dim];
            for (int c = 0; c < Sim::dim; ++c) n[c] = d[c] / len;
            const auto c = bs.constants_of(b);
            const auto h = bs.history_of(b);
            r = std::max(r, double(sim.bond().check(n, c.data(), h.data()).utilisation));
        }
        return r;
    }
}

/// Sets the speed of the driven tool of `s` to `speed`, moving down, at the simulation's time:
/// the pin's or the top plate's particles, or with platens the top platen (its position stays
/// continuous: `field::walls::set_velocity`). The same speed again changes no bit.
template <class Sim>
void set_tool_speed(Sim& sim, const scene::specimen& s, double speed) {
    if (s.spec.plates == scene::plate_kind::platens && s.spec.kind == scene::test_kind::compression) {
        if constexpr (scene::has_platen_field<Sim>)
            sim.template field<field::walls<typename Sim::contact_law>>().set_velocity(s.top_platen, {0.0, -speed, 0.0},
                                                                                       sim.time());
        else
            throw invalid_argument("a specimen with platens needs a model that lists floe::field::walls");
        return;
    }
    auto& p = sim.particles();
    for (const auto id : s.loaded) {
        const std::size_t i = p.index_of(id);
        auto v = p.velocity(i);
        v[1] = static_cast<typename Sim::scalar>(-speed);
        p.set_velocity(i, v);
    }
}

} // namespace floe::measure
