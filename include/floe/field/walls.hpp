// SPDX-License-Identifier: MIT
/// @file
/// `field::walls<Law>`: rigid walls, fixed or moving at a velocity that changes only when the
/// caller sets it (`set_velocity`, between steps): planes (2D: lines)
/// and, in 3D, vertical cylinders and cones (upward- or downward-breaking), that touch the
/// particles through the contact law `Law` with the wall as a body of infinite radius and
/// infinite mass, of its own material. The wall's law is an instance of its
/// own, so its friction (mu_s, the structure's) and damping are the structure's, not the ice's.
///
/// A plane wall is the half-space behind the plane through `point + velocity t` with unit normal
/// `normal` pointing to the particles' side; a cylinder or cone is the solid inside its surface
/// (`wall_distance` gives the signed distance and the normal N for each shape). Particle i,
/// centre x_i and radius r_i, at signed distance dist from the surface, touches the wall when
/// delta = r_i - dist > 0 and dist > -r_i (a particle past the surface is behind the wall, not
/// in it). The pair, with the particle as i and the wall as j:
///   n = -N,  a_i = r_i - delta/2 (the contact point x_i + a_i n),  R* = r_i,
///   m* = m_i (the wall infinitely heavy; a fixed or driven particle counts its own mass),
///   E*, G* from the particle's and the wall's materials (core/material.hpp),
///   v_rel = v_wall - v_i - a_i w_i x n,  w_rel = -w_i
/// (a_j is set to a_i; with the wall's spin zero it enters nothing). The law's force F on the
/// wall acts as -F on the particle at the contact point, with the law's couple: T_i = -a_i
/// (n x F) - C, as between two particles (contact/pair.hpp). Each (wall, particle) pair keeps the
/// law's history, cleared when they part.
///
/// Loads: each evaluation the force and moment on each wall are summed over its contacts in
/// particle order (the same bits for any thread count; over a distributed scene's ranks in
/// stable-id order, concepts/field.hpp): F_w = sum of F, M_w = sum of (x_c - p_w) x F + C about
/// the wall's current point p_w (2D: the z moment). Running statistics from
/// the last `reset_statistics`: the peak and the mean of each component.
///
/// Energy ledger: the law's normal and history-spring energy of the wall contacts is stored;
/// what the contact takes out of the relative motion over the step, -(F_prev + F) / 2 . v_rel
/// dt (and the couple's share) less the change of that energy, is dissipated (the wall's
/// dashpots and slip together); a moving wall puts in -F . v_wall.
///
/// The stable time step of a wall contact is close to that of a particle pair (R* = r, m* = m
/// against r/2, m/2); `simulation::critical_time_step` does not see walls, so keep the usual
/// fraction of it.
#pragma once

#include <floe/concepts/contact_law.hpp>
#include <floe/concepts/field.hpp>
#include <floe/contact/pair.hpp>
#include <floe/core/error.hpp>
#include <floe/core/material.hpp>
#include <floe/store/particle_store.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <span>
#include <string>
#include <type_traits>
#include <vector>

namespace floe::field {

/// The shape of a rigid wall.
enum class wall_shape : std::uint8_t {
    plane,    ///< the half-space behind a plane (2D: a line)
    cylinder, ///< 3D: a vertical cylinder of `radius` about the vertical axis through `point`
    cone,     ///< 3D: a cone about that axis, `radius` at the height of `point`, its surface at `angle`
};

/// A rigid wall (see the file comment); 2D uses the first two components.
struct rigid_wall {
    std::array<double, 3> point{};    ///< plane: a point of it; cylinder, cone: on the axis (at t = 0), m
    std::array<double, 3> normal{};   ///< plane: towards the particles' side (normalised when added)
    std::array<double, 3> velocity{}; ///< m/s
    floe::material<double> material{}; ///< the wall's material (E, nu; its density is not used)
    wall_shape shape = wall_shape::plane;
    double radius = 0.0;   ///< cylinder: its radius; cone: at the height of `point` (the waterline), m
    double angle = 0.0;    ///< cone: the surface's slope to the horizontal, rad, in (0, pi/2)
    bool downward = false; ///< cone: widening upwards, so that it bends the ice down (false: up)
};

/// Where a particle centre x lies against a wall whose point is now at p: its signed distance
/// from the surface (positive on the particles' side) and the surface's unit normal there,
/// pointing to that side. Cylinder: rho = |x - p| across the axis, e = (x - p) / rho across it,
/// dist = rho - radius, N = e. Cone (upward-breaking: widening downwards): N = sin(a) e +
/// cos(a) z, dist = (rho - radius) sin(a) + (x - p) . z cos(a); downward-breaking flips the
/// vertical parts. A centre on the axis has no normal there: dist = +infinity (no contact).
[[nodiscard]] inline double wall_distance(const rigid_wall& w, const double (&x)[3], const std::array<double, 3>& p,
                                          int dim, double (&normal)[3]) noexcept {
    double d[3] = {x[0] - p[0], x[1] - p[1], x[2] - p[2]};
    if (w.shape == wall_shape::plane) {
        double dist = 0.0;
        for (int k = 0; k < dim; ++k) {
            normal[k] = w.normal[std::size_t(k)];
            dist += d[k] * normal[k];
        }
        return dist;
    }
    const double rho = std::sqrt(d[0] * d[0] + d[1] * d[1]);
    if (!(rho > 0.0)) return std::numeric_limits<double>::infinity();
    const double ex = d[0] / rho, ey = d[1] / rho;
    if (w.shape == wall_shape::cylinder) {
        normal[0] = ex, normal[1] = ey, normal[2] = 0.0;
        return rho - w.radius;
    }
    const double s = std::sin(w.angle), c = w.downward ? -std::cos(w.angle) : std::cos(w.angle);
    normal[0] = s * ex, normal[1] = s * ey, normal[2] = c;
    return (rho - w.radius) * s + d[2] * c;
}

/// The load on one wall, N and N m.
struct wall_load {
    std::array<double, 3> force{};  ///< on the wall, by the particles
    std::array<double, 3> moment{}; ///< about the wall's current point (2D: the z component, [2])
    std::size_t contacts = 0;       ///< touching particles
};

/// Running statistics of a wall's load since `reset_statistics`.
struct wall_statistics {
    std::array<double, 3> peak{};    ///< the largest value of each force component
    std::array<double, 3> lowest{};  ///< the smallest value of each force component
    std::array<double, 3> sum{};     ///< of each force component over the evaluations
    std::uint64_t evaluations = 0;
    [[nodiscard]] double mean(int k) const noexcept { return evaluations ? sum[std::size_t(k)] / double(evaluations) : 0.0; }
};

template <class Law>
class walls {
public:
    static constexpr bool is_field = true;

    walls() = default;
    /// Walls whose contacts follow `law` (its friction is the structure's mu_s).
    explicit walls(const Law& law) : law_(law) {}

    [[nodiscard]] const Law& law() const noexcept { return law_; }
    void set_law(const Law& law) { law_ = law; }

    /// Adds a wall; returns its index. Throws `floe::invalid_argument` for a zero or non-finite
    /// normal of a plane, a cylinder or cone without a positive radius, a cone's angle outside
    /// (0, pi/2), a non-finite point or velocity, or a bad material. (A cylinder or cone in a 2D
    /// model is refused at its first step.)
    std::size_t add(rigid_wall w) {
        double len2 = 0.0;
        for (int k = 0; k < 3; ++k) {
            detail::require_finite("wall point", w.point[std::size_t(k)]);
            detail::require_finite("wall normal", w.normal[std::size_t(k)]);
            detail::require_finite("wall velocity", w.velocity[std::size_t(k)]);
            len2 += w.normal[std::size_t(k)] * w.normal[std::size_t(k)];
        }
        if (w.shape == wall_shape::plane) {
            if (!(len2 > 0.0)) throw invalid_argument("wall normal must not be zero");
            for (auto& c : w.normal) c /= std::sqrt(len2);
        } else {
            detail::require_positive("wall radius", w.radius);
            if (w.shape == wall_shape::cone) detail::require_in_range("cone angle", w.angle, 1e-6, 1.5707953);
        }
        w.material.validate();
        walls_.push_back(w);
        loads_.emplace_back();
        stats_.emplace_back();
        state_.clear(); // resized by the next prepare
        return walls_.size() - 1;
    }
    [[nodiscard]] std::size_t size() const noexcept { return walls_.size(); }
    [[nodiscard]] const rigid_wall& wall(std::size_t w) const noexcept { return walls_[w]; }
    /// The point of wall w at time t.
    [[nodiscard]] std::array<double, 3> point_at(std::size_t w, double t) const noexcept {
        std::array<double, 3> x{};
        for (std::size_t k = 0; k < 3; ++k) x[k] = walls_[w].point[k] + walls_[w].velocity[k] * t;
        return x;
    }
    /// Sets wall w's velocity to `v` (m/s) from time t (s) on, its position continuous: the
    /// point is re-based, point += (velocity - v) t, so that point_at(w, t) stays where it was
    /// and point + v t holds from t on (a servo's tool, measure/quasi_static_drive.hpp). The same
    /// velocity again leaves every bit as it was. Throws `floe::invalid_argument` for a
    /// non-finite component or a wall index past the end.
    void set_velocity(std::size_t w, const std::array<double, 3>& v, double t) {
        if (w >= walls_.size())
            throw invalid_argument("wall index " + std::to_string(w) + " past the " + std::to_string(walls_.size()) +
                                   " walls");
        for (const double c : v) detail::require_finite("wall velocity", c);
        detail::require_finite("wall velocity change time", t);
        auto& wall = walls_[w];
        for (std::size_t k = 0; k < 3; ++k) {
            wall.point[k] += (wall.velocity[k] - v[k]) * t;
            wall.velocity[k] = v[k];
        }
    }
    /// The load on wall w at the last force evaluation.
    [[nodiscard]] const wall_load& load(std::size_t w) const noexcept { return loads_[w]; }
    [[nodiscard]] const wall_statistics& statistics(std::size_t w) const noexcept { return stats_[w]; }
    void reset_statistics() noexcept {
        for (auto& s : stats_) s = {};
    }

    // --- the field (concepts/field.hpp) --------------------------------------------------
    template <class Dim>
    void prepare(const particle_store<Dim>& p, double time) {
        constexpr int D = Dim::dim, R = Dim::rot_dim;
        constexpr int H = contact::history_size_of<Law, D, R>;
        stride_ = std::size_t(H + D + R + 1 + (D == 2 ? 1 : 3) + 1);
        n_ = p.size();
        if constexpr (D == 2)
            for (const auto& w : walls_)
                if (w.shape != wall_shape::plane) throw invalid_argument("a cylinder or cone wall needs a 3D model");
        const std::size_t want = walls_.size() * n_ * stride_;
        if (state_.size() != want) state_.assign(want, 0.0);
        now_.resize(walls_.size());
        for (std::size_t w = 0; w < walls_.size(); ++w) now_[w] = point_at(w, time);
        const auto& mats = p.materials();
        moduli_.resize(walls_.size() * mats.size());
        for (std::size_t w = 0; w < walls_.size(); ++w)
            for (std::size_t m = 0; m < mats.size(); ++m) {
                const material<double> pm{double(mats[m].density), double(mats[m].youngs_modulus), double(mats[m].poisson)};
                moduli_[w * mats.size() + m] = combine(pm, walls_[w].material);
            }
        materials_ = mats.size();
    }

    /// The wall contacts of the particles of the range (see the file comment).
    template <class Ctx>
    void apply(Ctx& ctx) {
        auto& p = ctx.particles;
        using Dim = typename std::remove_cvref_t<decltype(p)>::dimension_type;
        using S = typename Dim::scalar;
        constexpr int D = Dim::dim, R = Dim::rot_dim, M = D == 2 ? 1 : 3;
        constexpr int H = contact::history_size_of<Law, D, R>;
        constexpr bool couples = contact::has_couples<Law>;
        const auto rad = p.radius();
        const auto mass = p.mass();
        const auto mat = p.material_index();
        for (std::size_t w = 0; w < walls_.size(); ++w) {
            const auto& wall = walls_[w];
            for (std::size_t i = ctx.lo; i < ctx.hi; ++i) {
                double* const st = state_.data() + (w * n_ + i) * stride_;
                double* const hist = st;
                double* const f_last = st + H;
                double* const c_last = f_last + D;
                double* const u_last = c_last + R;
                double* const moment = u_last + 1;
                double* const touching = moment + M;
                double xi[3] = {0.0, 0.0, 0.0}, normal[3] = {0.0, 0.0, 0.0};
                for (int k = 0; k < D; ++k) xi[k] = double(p.x(k)[i]);
                const double dist = wall_distance(wall, xi, now_[w], D, normal);
                const double r = double(rad[i]);
                const double delta = r - dist;
                if (!(delta > 0.0) || !(dist > -r)) {
                    if (*touching != 0.0) {
                        if (ctx.tally && ctx.counts(i)) ctx.tally->dissipated += *u_last; // a parting contact's springs: lost
                        for (std::size_t k = 0; k < stride_; ++k) st[k] = 0.0;
                    }
                    continue;
                }
                contact::kinematics<S, D, R> kin;
                for (int k = 0; k < D; ++k) kin.n[k] = S(-normal[k]);
                kin.delta = S(delta);
                kin.a_i = S(r - 0.5 * delta);
                kin.a_j = kin.a_i;
                const auto& mod = moduli_[w * materials_ + mat[i]];
                kin.props = {S(r), mass[i], S(mod.e_eff), S(mod.g_eff)};
                kin.dt = ctx.dt;
                S vrel[D];
                for (int k = 0; k < D; ++k) vrel[k] = S(wall.velocity[std::size_t(k)]) - p.v(k)[i];
                S wi[R];
                for (int k = 0; k < R; ++k) {
                    wi[k] = p.omega(k)[i];
                    kin.w_rel[k] = -wi[k];
                }
                if constexpr (D == 2) { // - (a_i w_i) x n, w along z
                    const S u = kin.a_i * wi[0];
                    vrel[0] += u * kin.n[1];
                    vrel[1] -= u * kin.n[0];
                } else {
                    S u[3];
                    for (int k = 0; k < 3; ++k) u[k] = kin.a_i * wi[k];
                    vrel[0] -= u[1] * kin.n[2] - u[2] * kin.n[1];
                    vrel[1] -= u[2] * kin.n[0] - u[0] * kin.n[2];
                    vrel[2] -= u[0] * kin.n[1] - u[1] * kin.n[0];
                }
                S vn = S(0);
                for (int k = 0; k < D; ++k) vn += vrel[k] * kin.n[k];
                kin.v_n = vn;
                for (int k = 0; k < D; ++k) kin.v_t[k] = vrel[k] - vn * kin.n[k];
                S h[H > 0 ? H : 1];
                for (int k = 0; k < H; ++k) h[k] = S(hist[k]);
                const contact::contact_force<S, D, R> f = law_.force(kin, h);
                for (int k = 0; k < H; ++k) hist[k] = double(h[k]);
                S fw[D];
                for (int k = 0; k < D; ++k) fw[k] = f.normal * kin.n[k] + f.tangential[k];
                S ti[R];
                if constexpr (D == 2) {
                    ti[0] = kin.a_i * (kin.n[0] * fw[1] - kin.n[1] * fw[0]);
                } else {
                    ti[0] = kin.a_i * (kin.n[1] * fw[2] - kin.n[2] * fw[1]);
                    ti[1] = kin.a_i * (kin.n[2] * fw[0] - kin.n[0] * fw[2]);
                    ti[2] = kin.a_i * (kin.n[0] * fw[1] - kin.n[1] * fw[0]);
                }
                if constexpr (couples)
                    for (int k = 0; k < R; ++k) ti[k] += f.couple[k];
                for (int k = 0; k < D; ++k) p.f(k)[i] -= fw[k];
                for (int k = 0; k < R; ++k) p.torque(k)[i] -= ti[k];
                // the moment about the wall's point: (x_c - p_w) x F (+ C)
                double xc[3] = {0.0, 0.0, 0.0}, fv[3] = {0.0, 0.0, 0.0};
                for (int k = 0; k < D; ++k) {
                    xc[k] = double(p.x(k)[i]) + double(kin.a_i) * double(kin.n[k]) - now_[w][std::size_t(k)];
                    fv[k] = double(fw[k]);
                }
                if constexpr (D == 2) {
                    moment[0] = xc[0] * fv[1] - xc[1] * fv[0] + (couples ? double(f.couple[0]) : 0.0);
                } else {
                    moment[0] = xc[1] * fv[2] - xc[2] * fv[1] + (couples ? double(f.couple[0]) : 0.0);
                    moment[1] = xc[2] * fv[0] - xc[0] * fv[2] + (couples ? double(f.couple[1]) : 0.0);
                    moment[2] = xc[0] * fv[1] - xc[1] * fv[0] + (couples ? double(f.couple[2]) : 0.0);
                }
                const double u_now = double(law_.normal_energy(kin.delta, kin.props)) +
                                     double(contact::spring_energy_of(law_, kin, static_cast<const S*>(h)));
                if (ctx.tally && ctx.counts(i)) {
                    double work = 0.0, in = 0.0;
                    for (int k = 0; k < D; ++k) {
                        work += 0.5 * (f_last[k] + double(fw[k])) * double(vrel[k]);
                        in -= double(fw[k]) * wall.velocity[std::size_t(k)];
                    }
                    if constexpr (couples)
                        for (int k = 0; k < R; ++k) work += 0.5 * (c_last[k] + double(f.couple[k])) * double(kin.w_rel[k]);
                    ctx.tally->dissipated += -work * double(ctx.dt) - (u_now - *u_last);
                    ctx.tally->power_in += in;
                }
                for (int k = 0; k < D; ++k) f_last[k] = double(fw[k]);
                if constexpr (couples)
                    for (int k = 0; k < R; ++k) c_last[k] = double(f.couple[k]);
                *u_last = u_now;
                *touching = 1.0;
            }
        }
    }

    /// The loads on the walls, summed by `sum` (concepts/field.hpp: in particle order in one
    /// process, in stable-id order over a distributed scene's ranks), and their statistics.
    template <class Dim, class Sum>
    void commit(const particle_store<Dim>& p, Sum& sum) {
        constexpr int D = Dim::dim, R = Dim::rot_dim, M = D == 2 ? 1 : 3;
        constexpr int H = contact::history_size_of<Law, D, R>;
        constexpr std::size_t K = std::size_t(D + M);
        const std::size_t nw = walls_.size();
        // one process: added up as the rows are read (what particle_order_sum does with them)
        constexpr bool here = std::is_same_v<std::remove_cvref_t<Sum>, particle_order_sum>;
        std::vector<double> rows, totals; // over the ranks: the contacts' rows, each wall's totals
        std::vector<std::uint64_t> counts;
        if constexpr (!here) {
            for (std::size_t w = 0; w < nw; ++w)
                for (std::size_t i = 0; i < n_; ++i) {
                    const double* st = state_.data() + (w * n_ + i) * stride_;
                    if (st[stride_ - 1] == 0.0 || !sum.counts(i)) continue;
                    rows.push_back(double(w));
                    rows.push_back(double(p.ids()[i]));
                    rows.insert(rows.end(), st + H, st + H + D);                        // the force
                    rows.insert(rows.end(), st + H + D + R + 1, st + H + D + R + 1 + M); // the moment
                }
            totals.resize(nw * K);
            counts.resize(nw);
            sum.total(nw, K, rows, totals, counts);
        }
        for (std::size_t w = 0; w < nw; ++w) {
            wall_load l;
            if constexpr (here) {
                for (std::size_t i = 0; i < n_; ++i) {
                    const double* st = state_.data() + (w * n_ + i) * stride_;
                    if (st[stride_ - 1] == 0.0) continue;
                    ++l.contacts;
                    for (int k = 0; k < D; ++k) l.force[std::size_t(k)] += st[H + k];
                    const double* moment = st + H + D + R + 1;
                    if constexpr (M == 1) l.moment[2] += moment[0];
                    else
                        for (int k = 0; k < 3; ++k) l.moment[std::size_t(k)] += moment[k];
                }
            } else {
                l.contacts = std::size_t(counts[w]);
                for (int k = 0; k < D; ++k) l.force[std::size_t(k)] = totals[w * K + std::size_t(k)];
                if constexpr (M == 1) l.moment[2] = totals[w * K + std::size_t(D)];
                else
                    for (int k = 0; k < 3; ++k) l.moment[std::size_t(k)] = totals[w * K + std::size_t(D + k)];
            }
            loads_[w] = l;
            auto& s = stats_[w];
            for (std::size_t k = 0; k < 3; ++k) {
                s.peak[k] = s.evaluations ? std::max(s.peak[k], l.force[k]) : l.force[k];
                s.lowest[k] = s.evaluations ? std::min(s.lowest[k], l.force[k]) : l.force[k];
                s.sum[k] += l.force[k];
            }
            ++s.evaluations;
        }
    }

    /// The same in one process (`particle_order_sum`).
    template <class Dim>
    void commit(const particle_store<Dim>& p) {
        particle_order_sum sum;
        commit(p, sum);
    }

    /// The energy stored in the wall contacts at the last evaluation, J (of the rows `counted`
    /// where it is not empty).
    template <class Dim>
    [[nodiscard]] double energy(const particle_store<Dim>&, const typename Dim::vector&,
                                std::span<const std::uint8_t> counted = {}) const noexcept {
        constexpr int D = Dim::dim, R = Dim::rot_dim;
        constexpr int H = contact::history_size_of<Law, D, R>;
        double e = 0.0;
        for (std::size_t b = 0, row = 0; b + stride_ <= state_.size(); b += stride_, ++row)
            if (counted.empty() || n_ == 0 || counted[row % n_] != 0) e += state_[b + std::size_t(H + D + R)];
        return e;
    }

    /// After the particles were reordered (order[new] = old).
    void permute(std::span<const std::uint32_t> order) {
        if (state_.empty() || order.size() != n_) return;
        const std::vector<double> old = state_;
        for (std::size_t w = 0; w < walls_.size(); ++w)
            for (std::size_t i = 0; i < n_; ++i)
                std::copy_n(old.data() + (w * n_ + order[i]) * stride_, stride_, state_.data() + (w * n_ + i) * stride_);
    }

    /// Keeps the particles' rows keep[new] = old (concepts/field.hpp, "Parts of a scene").
    template <class Dim>
    void select(std::span<const std::uint32_t> keep) {
        if (!state_.empty()) {
            for (const std::uint32_t i : keep)
                if (i >= n_) throw invalid_argument("walls: particle row " + std::to_string(i) + " is out of range");
            std::vector<double> out(walls_.size() * keep.size() * stride_);
            for (std::size_t w = 0; w < walls_.size(); ++w)
                for (std::size_t m = 0; m < keep.size(); ++m)
                    std::copy_n(state_.data() + (w * n_ + keep[m]) * stride_, stride_,
                                out.data() + (w * keep.size() + m) * stride_);
            state_ = std::move(out);
        }
        n_ = keep.size();
    }
    /// Appends the rows `rows` of `from`, the same walls over other particles. An empty state
    /// (before the first evaluation) is all zeros. Throws `floe::invalid_argument` when `from`
    /// has other walls or a row is out of its range.
    template <class Dim>
    void append(const walls& from, std::span<const std::uint32_t> rows) {
        constexpr int D = Dim::dim, R = Dim::rot_dim;
        const std::size_t stride = std::size_t(contact::history_size_of<Law, D, R> + D + R + 1 + (D == 2 ? 1 : 3) + 1);
        const std::size_t nw = walls_.size();
        if (from.walls_.size() != nw) throw invalid_argument("walls: append from a field with other walls");
        if (!from.state_.empty() && from.stride_ != stride) throw invalid_argument("walls: append from another model's walls");
        if (!from.state_.empty())
            for (const std::uint32_t i : rows)
                if (i >= from.n_) throw invalid_argument("walls: particle row " + std::to_string(i) + " is out of range");
        if (state_.empty() && from.state_.empty()) {
            n_ += rows.size();
            return;
        }
        if (state_.empty()) state_.assign(nw * n_ * stride, 0.0);
        const std::size_t n = n_ + rows.size();
        std::vector<double> out(nw * n * stride, 0.0);
        for (std::size_t w = 0; w < nw; ++w) {
            std::copy_n(state_.data() + w * n_ * stride, n_ * stride, out.data() + w * n * stride);
            if (from.state_.empty()) continue;
            for (std::size_t m = 0; m < rows.size(); ++m)
                std::copy_n(from.state_.data() + (w * from.n_ + rows[m]) * stride, stride,
                            out.data() + (w * n + n_ + m) * stride);
        }
        state_ = std::move(out);
        stride_ = stride;
        n_ = n;
    }

    /// For checkpoints (io/checkpoint.hpp), in this order.
    template <class Archive>
    void serialize(Archive& ar) {
        ar(law_)(walls_)(loads_)(stats_)(state_)(stride_)(n_);
    }

private:
    Law law_{};
    std::vector<rigid_wall> walls_;
    std::vector<wall_load> loads_;
    std::vector<wall_statistics> stats_;
    // per wall, per particle: the law's history, the force and couple and the stored energy of
    // the last evaluation, the moment about the wall's point, and whether they touch
    std::vector<double> state_;
    std::size_t stride_ = 0, n_ = 0;
    // scratch of `prepare`, rebuilt each evaluation: the walls' points now, the pair moduli
    std::vector<std::array<double, 3>> now_;
    std::vector<pair_moduli<double>> moduli_;
    std::size_t materials_ = 0;
};

} // namespace floe::field
