// SPDX-License-Identifier: MIT
/// @file
/// `field::water`: still water below a flat water line, acting on each free particle through
/// the exact submerged part of it (field/submerged.hpp). The water line is normal to the last
/// axis (2D: y up; 3D: z up) at height `level`; gravity (`simulation::set_gravity`) should point
/// down that axis.
///
/// Buoyancy (Archimedes), through the centre (the pressure on a circle or sphere has no moment
/// about it):
///   F_b = -rho_w V_sub g
/// Drag, relative to the current u_c (u = v - u_c split into its horizontal part u_h and its
/// vertical part u_v), on the submerged part only:
///   F_h = -rho_w [lambda_h V_sub + (C_f A_front / 2 + C_w A_wp) |u_h|] u_h
///   F_v = -rho_w [lambda_v V_sub + C_v A_wp |u_v| / 2] u_v
///   T   = -rho_w [lambda_r V_sub r^2 + C_r A_front r^3 |w| / 2] w
/// with A_front the submerged part seen along a horizontal flow and A_wp its plan area (seen from
/// above; field/submerged.hpp).
/// The quadratic terms are the bulk forms of sea-ice models: C_w the ice-ocean skin drag on the
/// base (5.5e-3: McPhee 1979, Hibler 1979; reported 1e-3 to 35e-3, Steiner 2001), C_f the form
/// drag of the submerged edge (0.5, a bluff-body value of the order that floe-edge form-drag
/// parametrisations use), C_v the heave drag of a flat face moving normal to itself (1.0,
/// order one as for a plate), C_r a rotational drag of the same order (0.5). The linear rates
/// lambda (1/s) are off by default: a user may add them to damp a settling sheet faster.
/// Added mass (off by default): the translational force on a particle is scaled by
/// m / (m + C_a rho_w V_sub), so it accelerates as a body of mass m + C_a rho_w V_sub (C_a = 1
/// for a circular cylinder, 0.5 for a sphere in an unbounded fluid).
///
/// Energy ledger: the buoyancy potential rho_w g P(z) is stored (field/submerged.hpp); the
/// drag's work is dissipated, by the trapezoidal rule over the step (its force at the last and
/// at this evaluation against the velocity this evaluation sees, as the contact dashpots). The
/// added mass's kinetic energy is not booked: with C_a > 0 the ledger does not close.
#pragma once

#include <floe/concepts/field.hpp>
#include <floe/core/error.hpp>
#include <floe/field/submerged.hpp>
#include <floe/store/particle_store.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

namespace floe::field {

class water {
public:
    static constexpr bool is_field = true;

    struct parameters {
        double density = 1025.0;                  ///< rho_w, kg/m^3 (sea water)
        double level = 0.0;                       ///< height of the water line, m
        std::array<double, 3> current{};          ///< u_c, m/s (its last component: vertical; 2D uses x, y)
        double form_drag = 0.5;                   ///< C_f, on the submerged frontal area
        double skin_drag = 5.5e-3;                ///< C_w, on the water-plane area, horizontal motion
        double heave_drag = 1.0;                  ///< C_v, on the water-plane area, vertical motion
        double rotational_drag = 0.5;             ///< C_r
        double linear_drag = 0.0;                 ///< lambda_h, 1/s
        double linear_heave = 0.0;                ///< lambda_v, 1/s
        double linear_rotational = 0.0;           ///< lambda_r, 1/s
        double added_mass = 0.0;                  ///< C_a (0: off)
    };

    water() : water(parameters{}) {}
    explicit water(const parameters& p) : p_(p) {
        detail::require_positive("water density", p.density);
        detail::require_finite("water level", p.level);
        for (double u : p.current) detail::require_finite("water current", u);
        detail::require_non_negative("form drag", p.form_drag);
        detail::require_non_negative("skin drag", p.skin_drag);
        detail::require_non_negative("heave drag", p.heave_drag);
        detail::require_non_negative("rotational drag", p.rotational_drag);
        detail::require_non_negative("linear drag", p.linear_drag);
        detail::require_non_negative("linear heave drag", p.linear_heave);
        detail::require_non_negative("linear rotational drag", p.linear_rotational);
        detail::require_non_negative("added mass coefficient", p.added_mass);
    }

    [[nodiscard]] const parameters& params() const noexcept { return p_; }

    /// The submerged part of particle i of `p`.
    template <class Dim>
    [[nodiscard]] static submerged_part<typename Dim::scalar> part_of(const particle_store<Dim>& p, std::size_t i,
                                                                     typename Dim::scalar level) noexcept {
        using S = typename Dim::scalar;
        const S z = p.x(Dim::dim - 1)[i] - level;
        if constexpr (Dim::dim == 2) return submerged_disk(p.radius()[i], S(p.dimension().thickness), z);
        else return submerged_sphere(p.radius()[i], z);
    }

    template <class Dim>
    void prepare(const particle_store<Dim>& p, double) {
        n_ = p.size();
        const std::size_t n = p.size() * std::size_t(Dim::dim + Dim::rot_dim);
        if (last_.size() != n) last_.assign(n, 0.0);
        if (p_.added_mass > 0.0 && volume_.size() != p.size()) volume_.assign(p.size(), 0.0);
    }

    /// Buoyancy and drag on the free particles of the range (see the file comment).
    template <class Ctx>
    void apply(Ctx& ctx) {
        auto& p = ctx.particles;
        using Dim = typename std::remove_cvref_t<decltype(p)>::dimension_type;
        using S = typename Dim::scalar;
        constexpr int D = Dim::dim, R = Dim::rot_dim, W = D + R;
        const auto im = p.inv_mass();
        const auto rad = p.radius();
        const S rho = S(p_.density), level = S(p_.level);
        const S half(0.5);
        for (std::size_t i = ctx.lo; i < ctx.hi; ++i) {
            double* const last = last_.data() + i * std::size_t(W);
            if (!(im[i] > S(0))) continue;
            const submerged_part<S> part = part_of(p, i, level);
            if (p_.added_mass > 0.0) volume_[i] = double(part.volume);
            S f[W] = {};
            if (part.volume > S(0)) {
                for (int k = 0; k < D; ++k) f[k] = -rho * part.volume * S(ctx.gravity[k]);
                S u[D], uh2 = S(0);
                for (int k = 0; k < D; ++k) u[k] = p.v(k)[i] - S(p_.current[std::size_t(k == D - 1 ? 2 : k)]);
                for (int k = 0; k < D - 1; ++k) uh2 += u[k] * u[k];
                const S uh = std::sqrt(uh2), uv = u[D - 1];
                const S ch = rho * (S(p_.linear_drag) * part.volume +
                                    (half * S(p_.form_drag) * part.frontal + S(p_.skin_drag) * part.plan) * uh);
                const S cv = rho * (S(p_.linear_heave) * part.volume + half * S(p_.heave_drag) * part.plan * std::abs(uv));
                for (int k = 0; k < D - 1; ++k) f[k] -= ch * u[k];
                f[D - 1] -= cv * uv;
                S w2 = S(0);
                for (int k = 0; k < R; ++k) w2 += p.omega(k)[i] * p.omega(k)[i];
                const S r = rad[i];
                const S cr = rho * (S(p_.linear_rotational) * part.volume * r * r +
                                    half * S(p_.rotational_drag) * part.frontal * r * r * r * std::sqrt(w2));
                for (int k = 0; k < R; ++k) f[D + k] = -cr * p.omega(k)[i];
                for (int k = 0; k < D; ++k) p.f(k)[i] += f[k];
                for (int k = 0; k < R; ++k) p.torque(k)[i] += f[D + k];
            }
            if (ctx.tally) { // the drag's work, trapezoidal over the step (buoyancy is a potential)
                double power = 0.0;
                for (int k = 0; k < D; ++k) {
                    const double drag = double(f[k]) + double(rho) * double(part.volume) * double(ctx.gravity[k]);
                    power += 0.5 * (last[k] + drag) * double(p.v(k)[i]);
                    last[k] = drag;
                }
                for (int k = 0; k < R; ++k) {
                    power += 0.5 * (last[D + k] + double(f[D + k])) * double(p.omega(k)[i]);
                    last[D + k] = double(f[D + k]);
                }
                if (ctx.counts(i)) ctx.tally->dissipated -= power * double(ctx.dt);
            }
        }
    }

    /// Added mass: the translational force over m + C_a rho_w V_sub instead of m.
    template <class Ctx>
    void finish(Ctx& ctx) {
        if (!(p_.added_mass > 0.0)) return;
        auto& p = ctx.particles;
        using Dim = typename std::remove_cvref_t<decltype(p)>::dimension_type;
        using S = typename Dim::scalar;
        const auto m = p.mass();
        const auto im = p.inv_mass();
        for (std::size_t i = ctx.lo; i < ctx.hi; ++i) {
            if (!(im[i] > S(0)) || volume_[i] == 0.0) continue;
            const S scale = S(double(m[i]) / (double(m[i]) + p_.added_mass * p_.density * volume_[i]));
            for (int k = 0; k < Dim::dim; ++k) p.f(k)[i] *= scale;
        }
    }

    /// The buoyancy potential of the free particles under gravity g, J (of the rows `counted`
    /// where it is not empty).
    template <class Dim>
    [[nodiscard]] double energy(const particle_store<Dim>& p, const typename Dim::vector& g,
                                std::span<const std::uint8_t> counted = {}) const noexcept {
        const double g_up = -double(g[Dim::dim - 1]);
        const auto im = p.inv_mass();
        double e = 0.0;
        for (std::size_t i = 0; i < p.size(); ++i)
            if (im[i] > 0 && (counted.empty() || counted[i] != 0)) e += double(part_of(p, i, typename Dim::scalar(p_.level)).potential);
        return p_.density * g_up * e;
    }

    /// After the particles were reordered (order[new] = old).
    void permute(std::span<const std::uint32_t> order) {
        if (!last_.empty()) {
            const std::size_t w = last_.size() / order.size();
            const std::vector<double> old = last_;
            for (std::size_t n = 0; n < order.size(); ++n)
                for (std::size_t k = 0; k < w; ++k) last_[n * w + k] = old[std::size_t(order[n]) * w + k];
        }
        if (!volume_.empty()) {
            const std::vector<double> old = volume_;
            for (std::size_t n = 0; n < order.size(); ++n) volume_[n] = old[order[n]];
        }
    }

    /// Keeps the particles' rows keep[new] = old (concepts/field.hpp, "Parts of a scene").
    template <class Dim>
    void select(std::span<const std::uint32_t> keep) {
        constexpr std::size_t w = std::size_t(Dim::dim + Dim::rot_dim);
        const std::size_t n = rows_of<Dim>();
        for (const std::uint32_t i : keep)
            if (i >= n && (!last_.empty() || !volume_.empty()))
                throw invalid_argument("water: particle row " + std::to_string(i) + " is out of range");
        if (!last_.empty()) {
            std::vector<double> out(keep.size() * w);
            for (std::size_t m = 0; m < keep.size(); ++m) std::copy_n(last_.data() + keep[m] * w, w, out.data() + m * w);
            last_ = std::move(out);
        }
        if (!volume_.empty()) {
            std::vector<double> out(keep.size());
            for (std::size_t m = 0; m < keep.size(); ++m) out[m] = volume_[keep[m]];
            volume_ = std::move(out);
        }
        n_ = keep.size();
    }
    /// Appends the rows `rows` of `from`, the water over other particles; an empty state is all
    /// zeros. Throws `floe::invalid_argument` for a row out of `from`'s range.
    template <class Dim>
    void append(const water& from, std::span<const std::uint32_t> rows) {
        constexpr std::size_t w = std::size_t(Dim::dim + Dim::rot_dim);
        const std::size_t n = rows_of<Dim>(), nf = from.rows_of<Dim>();
        for (const std::uint32_t i : rows)
            if (i >= nf && (!from.last_.empty() || !from.volume_.empty()))
                throw invalid_argument("water: particle row " + std::to_string(i) + " is out of range");
        if (!last_.empty() || !from.last_.empty()) {
            last_.resize(n * w, 0.0);
            for (const std::uint32_t i : rows)
                for (std::size_t k = 0; k < w; ++k) last_.push_back(from.last_.empty() ? 0.0 : from.last_[i * w + k]);
        }
        if (!volume_.empty() || !from.volume_.empty()) {
            volume_.resize(n, 0.0);
            for (const std::uint32_t i : rows) volume_.push_back(from.volume_.empty() ? 0.0 : from.volume_[i]);
        }
        n_ = n + rows.size();
    }

    /// For checkpoints (io/checkpoint.hpp), in this order.
    template <class Archive>
    void serialize(Archive& ar) {
        ar(p_)(last_)(volume_);
    }

private:
    parameters p_;
    std::vector<double> last_;   // per particle: the drag force and torque of the last evaluation
    std::vector<double> volume_; // per particle: V_sub of the last evaluation (added mass)
    std::size_t n_ = 0;          // particles at the last prepare, select or append

    /// The particles the state is for (an empty state: the last count kept).
    template <class Dim>
    [[nodiscard]] std::size_t rows_of() const noexcept {
        if (!last_.empty()) return last_.size() / std::size_t(Dim::dim + Dim::rot_dim);
        return volume_.empty() ? n_ : volume_.size();
    }
};

} // namespace floe::field
