// SPDX-License-Identifier: MIT
/// @file
/// `sim::contact_state`: what a contact law needs of a scene pair by pair.
///
/// The candidate pairs are the Verlet list's (neighbor/verlet_list.hpp): every pair closer
/// than the sum of radii plus a skin, rebuilt only when some particle has moved more than half
/// the skin. The skin defaults to 0.2 of the mean radius, the mean and not the largest so
/// that a few large tools do not coarsen the list. Each listed pair (a slot of the list) keeps
/// the law's history (its tangential spring), carried to the pair's new slot when the list is
/// rebuilt (zero for a new pair); a slot may be switched off, where a bonded pair does not
/// feel the contact law. A pair's R* = r_i r_j / (r_i + r_j), m* and the moduli E*, G* of
/// its two materials (core/material.hpp) are what the law takes with the kinematics.
#pragma once

#include <floe/concepts/contact_law.hpp>
#include <floe/contact/pair.hpp>
#include <floe/core/material.hpp>
#include <floe/detail/contact_loop.hpp>
#include <floe/neighbor/verlet_list.hpp>
#include <floe/store/particle_store.hpp>

#include <algorithm>
#include <array>
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

namespace floe::sim {

/// The neighbour list and the per-pair state of contact law `Law` (see the file comment).
/// Indices are the store's; spans from `list` go stale when it is rebuilt.
template <class Dim, class Law>
struct contact_state {
private:
    static constexpr int D = Dim::dim;
    static constexpr int R = Dim::rot_dim;
    static constexpr int H = contact::history_size_of<Law, D, R>;

public:
    using scalar = typename Dim::scalar;
    using vector = typename Dim::vector;
    using store_type = particle_store<Dim>;
    using list_type = neighbor::verlet_list<scalar, Dim::dim>;
    using history_type = detail::contact_history<Dim, Law>;
    /// Numbers of history per pair.
    static constexpr int history_size = H;

    list_type list;                          ///< candidate pairs, CSR, i < j
    std::vector<pair_moduli<scalar>> moduli; ///< of material pair (a, b) at a * materials + b
    history_type history;                    ///< the law's history, by slot
    std::vector<std::uint8_t> skip;          ///< 1: the slot's contact is off; empty: all on
    bool between_bonded = true;              ///< whether bonded pairs feel the contact law
    scalar skin = scalar(0);                 ///< m
    bool skin_set = false;                   ///< false: the default at the next update

    /// The moduli of every pair of `mats`.
    void set_materials(const std::vector<material<scalar>>& mats) {
        const std::size_t n = mats.size();
        moduli.assign(n * n, {});
        for (std::size_t a = 0; a < n; ++a)
            for (std::size_t b = 0; b < n; ++b) moduli[a * n + b] = combine(mats[a], mats[b]);
    }
    /// Skin, m (>= 0).
    void set_skin(scalar s) {
        detail::require_non_negative("skin", s);
        skin = s;
        skin_set = true;
        list.set_skin(s);
    }

    /// Brings the list up to date with the particles `p`; returns whether it was rebuilt (the
    /// histories then moved with their pairs). Throws where the list does (a non-finite
    /// position).
    bool update(const store_type& p) {
        if (!skin_set) set_default_skin(p);
        if (!list.needs_rebuild(positions(p), p.size())) return false;
        rebuild(p);
        return true;
    }
    /// Whether `update` would rebuild the list, from the particles [lo, hi) of `p` alone (one
    /// thread's share of the check: the list needs a rebuild when some share says so).
    [[nodiscard]] bool needs_rebuild(const store_type& p, std::size_t lo, std::size_t hi) const noexcept {
        return !skin_set || list.needs_rebuild(positions(p), p.size(), lo, hi);
    }
    /// Rebuilds the list now (the histories move with their pairs). Throws where the list does.
    void rebuild(const store_type& p) {
        if (!skin_set) set_default_skin(p);
        list.build(positions(p), p.radius(), p.inv_mass());
        const auto prev = list.previous_slot();
        for (std::size_t c = 0; c < std::size_t(H); ++c) {
            history_old_[c].swap(history[c]);
            detail::reserve_headroom(history[c], prev.size());
            history[c].assign(prev.size(), scalar(0));
            for (std::size_t k = 0; k < prev.size(); ++k)
                if (prev[k] != list_type::npos) history[c][k] = history_old_[c][prev[k]];
        }
    }
    /// After a rebuild: each bond's slot in `bonds`, and the slots switched off (the intact
    /// bonded pairs, unless `between_bonded`).
    template <class Bonds>
    void map_bond_slots(Bonds& bonds) {
        detail::reserve_headroom(skip, between_bonded ? 0 : list.pair_count());
        skip.assign(between_bonded ? 0 : list.pair_count(), 0);
        const auto off = list.offsets();
        const auto nb = list.partners();
        const auto bi = bonds.first();
        const auto bj = bonds.second();
        auto slot = bonds.slot();
        for (std::size_t b = 0; b < bonds.size(); ++b) {
            const auto first = nb.begin() + off[bi[b]], last = nb.begin() + off[bi[b] + 1];
            const auto it = std::lower_bound(first, last, bj[b]);
            slot[b] = (it != last && *it == bj[b]) ? static_cast<std::uint32_t>(it - nb.begin()) : Bonds::npos;
            if (!between_bonded && bonds.alive()[b] && slot[b] != Bonds::npos) skip[slot[b]] = 1;
        }
    }
    /// Whether the fields agree with each other and with `materials` materials (a checkpoint
    /// read back).
    [[nodiscard]] bool fits(std::size_t materials) const noexcept {
        const std::size_t pairs = list.pair_count();
        bool ok = moduli.size() == materials * materials && (skip.empty() || skip.size() == pairs);
        for (const auto& h : history) ok = ok && h.size() == pairs;
        return ok;
    }
    /// The bond of the pair in `slot` broke (npos: not listed): its contact is on again.
    void bond_broke(std::uint32_t slot, std::uint32_t npos) noexcept {
        if (!skip.empty() && slot != npos) skip[slot] = 0;
    }

    /// The contacts of the list's rows [lo, hi) under `law` over a step of h, into `sink`;
    /// returns the touching pairs (detail/contact_loop.hpp).
    template <class Sink>
    std::size_t forces(store_type& p, const Law& law, scalar h, std::size_t lo, std::size_t hi, Sink& sink) {
        return detail::contact_forces_rows(p, law, list, history, std::span<const pair_moduli<scalar>>(moduli),
                                           p.materials().size(), h, std::span<const std::uint8_t>(skip), lo, hi, sink);
    }

    /// R*, m*, E*, G* of the pair (i, j) of `p`.
    [[nodiscard]] contact::pair_props<scalar> props(const store_type& p, std::size_t i, std::size_t j) const noexcept {
        const auto rad = p.radius();
        const auto mat = p.material_index();
        const auto& mod = moduli[std::size_t(mat[i]) * p.materials().size() + mat[j]];
        return {rad[i] * rad[j] / (rad[i] + rad[j]),
                detail::effective_mass(p.inv_mass()[i], p.inv_mass()[j], p.mass()[i], p.mass()[j]), mod.e_eff,
                mod.g_eff};
    }
    /// fn(i, j, slot, overlap, props, unit normal from i to j) for each touching listed pair.
    template <class Fn>
    void for_each_touching(const store_type& p, Fn&& fn) const {
        const auto off = list.offsets();
        const auto nb = list.partners();
        const auto rad = p.radius();
        for (std::size_t i = 0; i + 1 < off.size() && i < p.size(); ++i)
            for (std::uint32_t k = off[i]; k < off[i + 1]; ++k) {
                const std::size_t j = nb[k];
                const vector d = p.position(j) - p.position(i);
                const scalar dist = d.norm();
                const scalar delta = rad[i] + rad[j] - dist;
                if (delta > scalar(0) && dist > scalar(0)) fn(i, j, k, delta, props(p, i, j), vector(d / dist));
            }
    }
    /// The kinematics of pair (i, j) with normal n and overlap delta as if at rest (no relative
    /// motion, dt = 0): what the law's energy and stored-state forces take.
    [[nodiscard]] static contact::kinematics<scalar, D, R> resting_kinematics(const store_type& p, std::size_t i,
                                                                             std::size_t j, scalar delta,
                                                                             const contact::pair_props<scalar>& pr,
                                                                             const vector& n) noexcept {
        contact::kinematics<scalar, D, R> k{};
        for (int c = 0; c < D; ++c) k.n[c] = n[c];
        k.delta = delta;
        k.a_i = p.radius()[i] - scalar(0.5) * delta;
        k.a_j = p.radius()[j] - scalar(0.5) * delta;
        k.props = pr;
        return k;
    }
    /// The history of the pair in slot k.
    [[nodiscard]] std::array<scalar, std::size_t(H)> history_at(std::size_t k) const noexcept {
        std::array<scalar, std::size_t(H)> h{};
        for (int c = 0; c < H; ++c) h[std::size_t(c)] = history[std::size_t(c)][k];
        return h;
    }

    /// The first D numbers of the history of the pair in slot k (H >= D: a tangential spring).
    [[nodiscard]] vector tangential(std::size_t k) const noexcept
        requires(H >= D)
    {
        vector s;
        for (int c = 0; c < D; ++c) s[c] = history[std::size_t(c)][k];
        return s;
    }

    /// Elastic energy of the touching pairs under `law`, J: the normal springs plus the law's
    /// history springs.
    [[nodiscard]] double energy(const store_type& p, const Law& law) const {
        return energy(p, law, [](std::size_t, std::size_t) { return true; });
    }
    /// The same over the pairs of rows (i, j) for which `counts(i, j)` is true.
    template <class Counts>
    [[nodiscard]] double energy(const store_type& p, const Law& law, Counts&& counts) const {
        double e = 0.0;
        for_each_touching(p, [&](std::size_t i, std::size_t j, std::uint32_t k, scalar delta, const auto& pr,
                                 const vector& n) {
            if (!counts(i, j)) return;
            const auto h = history_at(k);
            e += double(law.normal_energy(delta, pr)) +
                 double(contact::spring_energy_of(law, resting_kinematics(p, i, j, delta, pr, n), h.data()));
        });
        return e;
    }
    /// The energy ledger's memory (detail::contact_memory) of the touching pairs from their
    /// springs at rest, as after a reorder: spring energy, tangential force and couple.
    template <class Memory>
    void rest_memory(const store_type& p, const Law& law, Memory& memory) const {
        memory.clear(list.pair_count());
        for_each_touching(p, [&](std::size_t i, std::size_t j, std::uint32_t k, scalar delta, const auto& pr,
                                 const vector& n) {
            const auto kin = resting_kinematics(p, i, j, delta, pr, n);
            std::array<scalar, std::size_t(H)> h = history_at(k);
            memory.spring[k] = contact::spring_energy_of(law, kin, h.data());
            const auto f = law.force(kin, h.data()); // at rest: the springs' forces
            for (int c = 0; c < D; ++c) memory.ft[std::size_t(c)][k] = f.tangential[c];
            for (std::size_t c = 0; c < memory.couple.size(); ++c) memory.couple[c][k] = f.couple[int(c)];
        });
    }

    /// The skin the next build uses for `p`: the one set, or the default.
    [[nodiscard]] scalar skin_for(const store_type& p) const noexcept { return skin_set ? skin : default_skin(p); }

private:
    /// The skin's default: 0.2 of the mean radius of `p`.
    [[nodiscard]] static scalar default_skin(const store_type& p) noexcept {
        double mean = 0.0;
        for (scalar r : p.radius()) mean += double(r);
        return scalar(0.2 * mean / double(std::max<std::size_t>(p.size(), 1)));
    }
    void set_default_skin(const store_type& p) {
        skin = default_skin(p);
        list.set_skin(skin);
        skin_set = true;
    }
    [[nodiscard]] static std::array<std::span<const scalar>, D> positions(const store_type& p) noexcept {
        std::array<std::span<const scalar>, D> x;
        for (int k = 0; k < D; ++k) x[k] = p.x(k);
        return x;
    }

    history_type history_old_; // the histories before the last rebuild (scratch)
};

} // namespace floe::sim
