// SPDX-License-Identifier: MIT
/// @file
/// Structure-of-arrays particle store: one contiguous array per scalar field.
///
/// Hot state per particle, double 2D: position, velocity, force (2 x 3 x 8 B), angle, angular
/// velocity, torque (3 x 8 B), radius, inverse mass, inverse inertia (3 x 8 B): 96 B. 3D: 200 B.
/// Cold state: mass, inertia, stable id, material index, motion flag.
///
/// Fixed and driven particles keep their true mass and inertia, but their *effective* inverse
/// mass and inertia are zero, so the integrators need no branch: a kick by a force changes
/// nothing, and the drift moves them at their prescribed velocity.
///
/// Spans handed out by the accessors go stale when a particle is added (the arrays may
/// reallocate); take them again after `add`.
#pragma once

#include <floe/core/error.hpp>
#include <floe/core/math.hpp>
#include <floe/core/material.hpp>
#include <floe/core/motion.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <limits>
#include <span>
#include <string>
#include <type_traits>
#include <vector>

namespace floe {

/// What a new particle is made of and how it starts.
template <class Dim>
struct particle_spec {
    using scalar = typename Dim::scalar;
    typename Dim::vector position = Dim::vector::Zero();
    typename Dim::vector velocity = Dim::vector::Zero();
    typename Dim::angular angular_velocity = Dim::angular::Zero();
    scalar radius = scalar(0);       ///< r, m
    std::uint16_t material = 0;      ///< index into the store's material table
    floe::motion motion = floe::motion::free;
};

/// Stable identifier of a particle: survives reordering of the arrays.
using particle_id = std::uint32_t;

template <class Dim>
class particle_store {
    using S = typename Dim::scalar;
    static constexpr int D = Dim::dim;
    static constexpr int R = Dim::rot_dim;
    static constexpr int Q = Dim::orient_dim;

public:
    using dimension_type = Dim;
    using scalar = S;
    using vector = typename Dim::vector;
    using angular = typename Dim::angular;
    /// Components of a position, of a spin and of an orientation.
    static constexpr int dim = D;
    static constexpr int rot_dim = R;
    static constexpr int orient_dim = Q;

    explicit particle_store(Dim dim) : dim_(dim) {}

    /// Adds a material and returns its index. Throws `floe::invalid_argument` on bad values.
    std::uint16_t add_material(const material<S>& m) {
        m.validate();
        if (materials_.size() >= std::numeric_limits<std::uint16_t>::max())
            throw invalid_argument("too many materials");
        materials_.push_back(m);
        return static_cast<std::uint16_t>(materials_.size() - 1);
    }
    [[nodiscard]] const std::vector<material<S>>& materials() const noexcept { return materials_; }

    /// Adds a particle and returns its stable id. Throws `floe::invalid_argument` naming the
    /// field for a non-positive or non-finite radius, a non-finite position or velocity, or an
    /// unknown material.
    particle_id add(const particle_spec<Dim>& p) {
        detail::require_positive("radius", p.radius);
        for (int k = 0; k < D; ++k) {
            detail::require_finite("position", p.position[k]);
            detail::require_finite("velocity", p.velocity[k]);
        }
        for (int k = 0; k < R; ++k) detail::require_finite("angular_velocity", p.angular_velocity[k]);
        if (p.material >= materials_.size())
            throw invalid_argument("material index " + std::to_string(p.material) +
                                   " is unknown (add_material first; " +
                                   std::to_string(materials_.size()) + " defined)");
        if (p.motion != motion::free && p.motion != motion::fixed && p.motion != motion::driven)
            throw invalid_argument("motion flag is unknown");
        const S m = dim_.mass(materials_[p.material].density, p.radius);
        const S inertia = Dim::inertia(m, p.radius);
        detail::require_positive("mass", m);

        for (int k = 0; k < D; ++k) {
            x_[k].push_back(p.position[k]);
            v_[k].push_back(p.motion == motion::fixed ? S(0) : p.velocity[k]);
            f_[k].push_back(S(0));
        }
        for (int k = 0; k < R; ++k) {
            w_[k].push_back(p.motion == motion::fixed ? S(0) : p.angular_velocity[k]);
            t_[k].push_back(S(0));
        }
        const auto q0 = Dim::identity_orientation();
        for (int k = 0; k < Q; ++k) q_[k].push_back(q0[k]);
        radius_.push_back(p.radius);
        mass_.push_back(m);
        inertia_.push_back(inertia);
        inv_mass_.push_back(p.motion == motion::free ? S(1) / m : S(0));
        inv_inertia_.push_back(p.motion == motion::free ? S(1) / inertia : S(0));
        material_.push_back(p.material);
        motion_.push_back(p.motion);
        const auto id = static_cast<particle_id>(index_of_.size());
        id_.push_back(id);
        index_of_.push_back(static_cast<std::uint32_t>(radius_.size() - 1));
        return id;
    }

    /// Changes how particle `i` (an index, not an id) moves. Fixing a particle zeroes its
    /// velocities; driving keeps the current ones as the prescribed ones.
    void set_motion(std::size_t i, motion m) {
        motion_[i] = m;
        inv_mass_[i] = m == motion::free ? S(1) / mass_[i] : S(0);
        inv_inertia_[i] = m == motion::free ? S(1) / inertia_[i] : S(0);
        if (m == motion::fixed) {
            for (int k = 0; k < D; ++k) v_[k][i] = S(0);
            for (int k = 0; k < R; ++k) w_[k][i] = S(0);
        }
    }

    /// Sets the mass of particle `i` (an index), its moment of inertia scaled with it: a weight
    /// carried on the particle, such as a point load m g. Throws `floe::invalid_argument` for a
    /// mass that is not finite and positive.
    void set_mass(std::size_t i, S m) {
        detail::require_positive("mass", m);
        inertia_[i] *= m / mass_[i];
        mass_[i] = m;
        set_motion(i, motion_[i]);
    }

    [[nodiscard]] std::size_t size() const noexcept { return radius_.size(); }
    [[nodiscard]] bool empty() const noexcept { return radius_.empty(); }
    [[nodiscard]] const Dim& dimension() const noexcept { return dim_; }

    // --- per-component fields (spans go stale after add) -------------------------------
    [[nodiscard]] std::span<S> x(int k) noexcept { return x_[k]; }
    [[nodiscard]] std::span<const S> x(int k) const noexcept { return x_[k]; }
    [[nodiscard]] std::span<S> v(int k) noexcept { return v_[k]; }
    [[nodiscard]] std::span<const S> v(int k) const noexcept { return v_[k]; }
    [[nodiscard]] std::span<S> f(int k) noexcept { return f_[k]; }
    [[nodiscard]] std::span<const S> f(int k) const noexcept { return f_[k]; }
    [[nodiscard]] std::span<S> omega(int k) noexcept { return w_[k]; }
    [[nodiscard]] std::span<const S> omega(int k) const noexcept { return w_[k]; }
    [[nodiscard]] std::span<S> torque(int k) noexcept { return t_[k]; }
    [[nodiscard]] std::span<const S> torque(int k) const noexcept { return t_[k]; }
    [[nodiscard]] std::span<S> orientation(int k) noexcept { return q_[k]; }
    [[nodiscard]] std::span<const S> orientation(int k) const noexcept { return q_[k]; }
    [[nodiscard]] std::span<const S> radius() const noexcept { return radius_; }
    [[nodiscard]] std::span<const S> mass() const noexcept { return mass_; }
    [[nodiscard]] std::span<const S> inertia() const noexcept { return inertia_; }
    /// 1/m for free particles, 0 for fixed and driven ones.
    [[nodiscard]] std::span<const S> inv_mass() const noexcept { return inv_mass_; }
    /// 1/I for free particles, 0 for fixed and driven ones.
    [[nodiscard]] std::span<const S> inv_inertia() const noexcept { return inv_inertia_; }
    [[nodiscard]] std::span<const std::uint16_t> material_index() const noexcept { return material_; }
    [[nodiscard]] std::span<const motion> motions() const noexcept { return motion_; }
    [[nodiscard]] std::span<const particle_id> ids() const noexcept { return id_; }

    /// Index of the particle with stable id `id`. Throws for an unknown id.
    [[nodiscard]] std::size_t index_of(particle_id id) const {
        if (id >= index_of_.size() || index_of_[id] == unknown)
            throw invalid_argument("unknown particle id " + std::to_string(id));
        return index_of_[id];
    }

    /// What `find` returns for an id not in the store.
    static constexpr std::size_t npos = std::size_t(-1);
    /// Index of the particle with stable id `id`, or `npos` where the store does not hold it
    /// (never added, or dropped by `select`).
    [[nodiscard]] std::size_t find(particle_id id) const noexcept {
        return id < index_of_.size() && index_of_[id] != unknown ? std::size_t(index_of_[id]) : npos;
    }

    // --- gathered views of one particle ------------------------------------------------
    [[nodiscard]] vector position(std::size_t i) const noexcept { return gather<D>(x_, i); }
    [[nodiscard]] vector velocity(std::size_t i) const noexcept { return gather<D>(v_, i); }
    [[nodiscard]] vector force(std::size_t i) const noexcept { return gather<D>(f_, i); }
    [[nodiscard]] angular angular_velocity(std::size_t i) const noexcept { return gather<R>(w_, i); }
    [[nodiscard]] angular torque_of(std::size_t i) const noexcept { return gather<R>(t_, i); }
    void set_position(std::size_t i, const vector& p) noexcept { scatter<D>(x_, i, p); }
    /// For a driven particle this is its prescribed velocity.
    void set_velocity(std::size_t i, const vector& u) noexcept { scatter<D>(v_, i, u); }
    void set_angular_velocity(std::size_t i, const angular& u) noexcept { scatter<R>(w_, i, u); }

    /// Sets every force and torque to zero.
    void clear_forces() noexcept {
        for (auto& c : f_) std::fill(c.begin(), c.end(), S(0));
        for (auto& c : t_) std::fill(c.begin(), c.end(), S(0));
    }

    /// Largest radius, 0 for an empty store.
    [[nodiscard]] S max_radius() const noexcept {
        S r = S(0);
        for (S v : radius_) r = std::max(r, v);
        return r;
    }
    [[nodiscard]] S min_radius() const noexcept {
        S r = std::numeric_limits<S>::infinity();
        for (S v : radius_) r = std::min(r, v);
        return radius_.empty() ? S(0) : r;
    }

    /// Reorders the particles: the particle at index `order[n]` moves to index n (`order` is a
    /// permutation of 0..size()-1). Stable ids stay with their particles.
    void permute(std::span<const std::uint32_t> order) {
        if (order.size() != size()) throw invalid_argument("a permutation must cover every particle");
        select(order);
    }

    /// Keeps the particles at indices keep[0], keep[1], ... (in that order) and drops the rest:
    /// a part of a scene (a rank's share in mpi/). Stable ids stay with their particles; a
    /// dropped particle's id is unknown afterwards (`index_of` throws), and ids of particles
    /// added later follow the largest id ever given. Throws `floe::invalid_argument` for an index
    /// out of range or twice.
    void select(std::span<const std::uint32_t> keep) {
        std::vector<std::uint8_t> seen(size(), 0);
        for (const std::uint32_t i : keep) {
            if (i >= size()) throw invalid_argument("particle index " + std::to_string(i) + " is out of range");
            if (seen[i]++ != 0) throw invalid_argument("particle index " + std::to_string(i) + " is kept twice");
        }
        const std::vector<std::uint32_t> order(keep.begin(), keep.end());
        const auto apply = [&](auto& v) {
            auto old = v;
            v.resize(order.size());
            for (std::size_t n = 0; n < order.size(); ++n) v[n] = old[order[n]];
        };
        for (auto& c : x_) apply(c);
        for (auto& c : v_) apply(c);
        for (auto& c : f_) apply(c);
        for (auto& c : w_) apply(c);
        for (auto& c : t_) apply(c);
        for (auto& c : q_) apply(c);
        apply(radius_);
        apply(mass_);
        apply(inertia_);
        apply(inv_mass_);
        apply(inv_inertia_);
        apply(material_);
        apply(motion_);
        apply(id_);
        std::fill(index_of_.begin(), index_of_.end(), unknown);
        for (std::size_t n = 0; n < id_.size(); ++n) index_of_[id_[n]] = static_cast<std::uint32_t>(n);
    }

    /// Appends the particles at indices rows[0], rows[1], ... of `from`, a store of the same
    /// scene (the same materials), with their stable ids and their whole state: how a rank takes
    /// the particles that move to it (mpi/decomposition.hpp). Throws `floe::invalid_argument` for
    /// another dimension or materials, an index out of range, or an id this store has already.
    void append(const particle_store& from, std::span<const std::uint32_t> rows) {
        if constexpr (!std::is_empty_v<Dim>) // a disk's thickness; a sphere has no state
            if (std::memcmp(&dim_, &from.dim_, sizeof(Dim)) != 0)
                throw invalid_argument("append: the stores are of different dimensions (thickness)");
        bool same = materials_.size() == from.materials_.size();
        for (std::size_t m = 0; same && m < materials_.size(); ++m) {
            const auto &a = materials_[m], &b = from.materials_[m];
            same = a.density == b.density && a.youngs_modulus == b.youngs_modulus && a.poisson == b.poisson;
        }
        if (!same) throw invalid_argument("append: the stores have different materials (not parts of one scene)");
        for (const std::uint32_t i : rows) {
            if (i >= from.size()) throw invalid_argument("append: particle index " + std::to_string(i) + " is out of range");
            const particle_id id = from.id_[i];
            if (id < index_of_.size() && index_of_[id] != unknown)
                throw invalid_argument("append: particle id " + std::to_string(id) + " is in the store already");
            if (id >= index_of_.size()) index_of_.resize(std::size_t(id) + 1, unknown);
            index_of_[id] = static_cast<std::uint32_t>(id_.size());
            const auto push = [&](auto& to, const auto& src) { to.push_back(src[i]); };
            for (int k = 0; k < D; ++k) {
                push(x_[k], from.x_[k]);
                push(v_[k], from.v_[k]);
                push(f_[k], from.f_[k]);
            }
            for (int k = 0; k < R; ++k) {
                push(w_[k], from.w_[k]);
                push(t_[k], from.t_[k]);
            }
            for (int k = 0; k < Q; ++k) push(q_[k], from.q_[k]);
            push(radius_, from.radius_);
            push(mass_, from.mass_);
            push(inertia_, from.inertia_);
            push(inv_mass_, from.inv_mass_);
            push(inv_inertia_, from.inv_inertia_);
            push(material_, from.material_);
            push(motion_, from.motion_);
            id_.push_back(id);
        }
    }

    /// Every field in a fixed order, for checkpoints (io/checkpoint.hpp). Loading throws
    /// `floe::io`'s reader error (through `ar.fail`) when the fields disagree in length.
    template <class Archive>
    void serialize(Archive& ar) {
        ar(dim_)(x_)(v_)(f_)(w_)(t_)(q_)(radius_)(mass_)(inertia_)(inv_mass_)(inv_inertia_);
        ar(material_)(motion_)(id_)(index_of_)(materials_);
        if constexpr (Archive::loading) {
            const std::size_t n = radius_.size();
            bool same = mass_.size() == n && inertia_.size() == n && inv_mass_.size() == n &&
                        inv_inertia_.size() == n && material_.size() == n && motion_.size() == n &&
                        id_.size() == n && index_of_.size() >= n;
            for (const auto* c : {&x_, &v_, &f_}) for (const auto& a : *c) same = same && a.size() == n;
            for (const auto* c : {&w_, &t_}) for (const auto& a : *c) same = same && a.size() == n;
            for (const auto& a : q_) same = same && a.size() == n;
            for (std::size_t i = 0; same && i < n; ++i)
                same = material_[i] < materials_.size() && id_[i] < index_of_.size() && index_of_[id_[i]] == i;
            if (!same) ar.fail("corrupt: the particle fields disagree");
        }
    }

    /// Every field but the map from stable ids to indices, which loading rebuilds from the
    /// ids: the store as a part of a scene moves between ranks (mpi/parts.hpp), its bytes
    /// proportional to its particles however large their ids are. Loading throws `floe::io`'s
    /// reader error (through `ar.fail`) when the fields disagree in length or an id repeats.
    template <class Archive>
    void serialize_rows(Archive& ar) {
        ar(dim_)(x_)(v_)(f_)(w_)(t_)(q_)(radius_)(mass_)(inertia_)(inv_mass_)(inv_inertia_);
        ar(material_)(motion_)(id_)(materials_);
        if constexpr (Archive::loading) {
            const std::size_t n = radius_.size();
            bool same = mass_.size() == n && inertia_.size() == n && inv_mass_.size() == n &&
                        inv_inertia_.size() == n && material_.size() == n && motion_.size() == n && id_.size() == n;
            for (const auto* c : {&x_, &v_, &f_}) for (const auto& a : *c) same = same && a.size() == n;
            for (const auto* c : {&w_, &t_}) for (const auto& a : *c) same = same && a.size() == n;
            for (const auto& a : q_) same = same && a.size() == n;
            for (std::size_t i = 0; same && i < n; ++i) same = material_[i] < materials_.size();
            if (!same) ar.fail("corrupt: the particle fields disagree");
            particle_id top = 0;
            for (const particle_id id : id_) top = std::max(top, id);
            index_of_.assign(n == 0 ? 0 : std::size_t(top) + 1, unknown);
            for (std::size_t i = 0; i < n; ++i) {
                if (index_of_[id_[i]] != unknown) ar.fail("corrupt: a particle id repeats");
                index_of_[id_[i]] = static_cast<std::uint32_t>(i);
            }
        }
    }

private:
    template <int N, class Arr>
    static Eigen::Matrix<S, N, 1> gather(const Arr& a, std::size_t i) noexcept {
        Eigen::Matrix<S, N, 1> out;
        for (int k = 0; k < N; ++k) out[k] = a[k][i];
        return out;
    }
    template <int N, class Arr, class V>
    static void scatter(Arr& a, std::size_t i, const V& val) noexcept {
        for (int k = 0; k < N; ++k) a[k][i] = val[k];
    }

    Dim dim_;
    std::array<std::vector<S>, D> x_, v_, f_;
    std::array<std::vector<S>, R> w_, t_;
    std::array<std::vector<S>, Q> q_;
    std::vector<S> radius_, mass_, inertia_, inv_mass_, inv_inertia_;
    std::vector<std::uint16_t> material_;
    std::vector<motion> motion_;
    std::vector<particle_id> id_;
    static constexpr std::uint32_t unknown = 0xffffffffu; // index_of_ of an id not in the store
    std::vector<std::uint32_t> index_of_;
    std::vector<material<S>> materials_;
};

} // namespace floe
