// SPDX-License-Identifier: MIT
/// @file
/// Where the contact and bond loops put the forces they compute.
///
/// `scatter_sink` adds them to both particles at once (one thread). `slot_sink` keeps them
/// per contact slot and per bond instead, so several threads can run the loops over disjoint
/// ranges of pairs and bonds without writing to the same particle; `gather_forces` then sums,
/// per particle, its contacts in slot order and its bonds in bond order: the order in which
/// the one-thread loops add them. The sums are therefore the same bits whatever the number of
/// threads (IEEE addition is deterministic; `a - b` is `a + (-b)`; a pair that does not touch
/// adds +0, which leaves every sum as it is but may turn a -0 into +0).
///
/// The per-particle order comes from `incidence`: for each particle, (item << 1 | side) in
/// increasing item order, side 0 where the particle is the item's first particle, 1 where it
/// is the second. A counting sort over the items in increasing order builds it.
#pragma once

#include <floe/store/particle_store.hpp>

#include <algorithm>
#include <array>
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

namespace floe::detail {

/// Each listed pair's contact forces at the last evaluation, for the energy ledger: the
/// normal dashpot's force, the tangential force, the law's couple (C components: 0 for a law
/// without couples) and the energy in the law's springs, by neighbour-list slot.
template <class S, int D, int C = 0>
struct contact_memory {
    std::array<std::vector<S>, D> ft;
    std::array<std::vector<S>, C> couple;
    std::vector<S> fd, spring;

    /// After a neighbour rebuild: slot k takes the old slot prev[k] (npos: a new pair, zeros).
    template <class Prev>
    void remap(const Prev& prev, std::size_t npos) {
        const auto move = [&](std::vector<S>& v) {
            std::vector<S>& old = scratch_;
            old.swap(v);
            if (v.capacity() < prev.size()) v.reserve(prev.size() + prev.size() / 4 + 16);
            v.assign(prev.size(), S(0));
            for (std::size_t k = 0; k < prev.size(); ++k)
                if (prev[k] != npos && prev[k] < old.size()) v[k] = old[prev[k]];
        };
        for (auto& v : ft) move(v);
        for (auto& v : couple) move(v);
        move(fd);
        move(spring);
    }
    /// For checkpoints (io/checkpoint.hpp).
    template <class Archive>
    void serialize(Archive& ar) {
        ar(ft)(couple)(fd)(spring);
    }
    void clear(std::size_t n) {
        for (auto& v : ft) v.assign(n, S(0));
        for (auto& v : couple) v.assign(n, S(0));
        fd.assign(n, S(0));
        spring.assign(n, S(0));
    }

private:
    std::vector<S> scratch_;
};

/// What a contact loop dissipates, J, when the energy ledger is on (`Sink::tracks_energy`);
/// nothing, and no code in the loop, when it is off. Each force's work is taken by the
/// trapezoidal rule over the displacement of the step, (F_before + F_now) / 2 . v_{n-1/2} dt,
/// which is how velocity Verlet moves the particles under it, so the tally is second order in
/// dt (a contact's dashpot alone, taken as gamma v^2 dt, is first order and off by ~0.5 % in a
/// collision at a fiftieth of the critical step).
template <bool On, class S = double, int D = 2, int C = 0>
struct dissipation_tally {
    static constexpr bool tracks_energy = false;
    void release(std::size_t) noexcept {}
};
template <class S, int D, int C>
struct dissipation_tally<true, S, D, C> {
    static constexpr bool tracks_energy = true;
    double damping = 0.0;  ///< dashpots, J
    double friction = 0.0; ///< Coulomb slip, and tangential springs dropped when their contact opens, J
    contact_memory<S, D, C>* memory = nullptr;
    /// Pair k does not touch (any more): the energy its tangential spring held is lost.
    void release(std::size_t k) noexcept {
        auto& m = *memory;
        if (m.fd[k] == S(0) && m.spring[k] == S(0)) return; // most listed pairs (a touching one sets fd)
        friction += double(m.spring[k]);
        for (auto& v : m.ft) v[k] = S(0);
        for (auto& v : m.couple) v[k] = S(0);
        m.fd[k] = m.spring[k] = S(0);
    }
};

/// Adds each force and torque to the particles at once.
template <class Dim, bool Energy = false, int C = 0>
struct scatter_sink : dissipation_tally<Energy, typename Dim::scalar, Dim::dim, C> {
    using S = typename Dim::scalar;
    static constexpr int D = Dim::dim;
    static constexpr int R = Dim::rot_dim;
    S* f[D];
    S* t[R];
    explicit scatter_sink(particle_store<Dim>& p) noexcept {
        for (int c = 0; c < D; ++c) f[c] = p.f(c).data();
        for (int c = 0; c < R; ++c) t[c] = p.torque(c).data();
    }
    /// A contact: force `fj` on j (its opposite on i), torques -ti on i and -tj on j.
    void contact(std::size_t, std::size_t i, std::size_t j, const S* fj, const S* ti, const S* tj) noexcept {
        for (int c = 0; c < D; ++c) {
            f[c][i] -= fj[c];
            f[c][j] += fj[c];
        }
        for (int c = 0; c < R; ++c) {
            t[c][i] -= ti[c];
            t[c][j] -= tj[c];
        }
    }
    void no_contact(std::size_t k) noexcept {
        if constexpr (Energy) this->release(k);
    }
    /// A bond: force `fj` on j (its opposite on i), torques tj on j and ti on i.
    void bond(std::size_t, std::size_t i, std::size_t j, const S* fj, const S* tj, const S* ti) noexcept {
        for (int c = 0; c < D; ++c) {
            f[c][j] += fj[c];
            f[c][i] -= fj[c];
        }
        for (int c = 0; c < R; ++c) {
            t[c][j] += tj[c];
            t[c][i] += ti[c];
        }
    }
};

/// Per-item force buffers: the force on the second particle and the two torques, each torque
/// stored at 2 item + side with the sign that the gather adds.
template <class S, int D, int R>
struct item_forces {
    std::array<std::vector<S>, D> f;
    std::array<std::vector<S>, R> t;
    std::size_t items = 0;

    /// Room for n items; grows with headroom, so a list that grows a little after a
    /// neighbour rebuild does not allocate again.
    void resize(std::size_t n) {
        for (auto& v : f) grow(v, n);
        for (auto& v : t) grow(v, 2 * n);
        items = n;
    }

private:
    template <class T>
    static void grow(std::vector<T>& v, std::size_t n) {
        if (v.capacity() < n) v.reserve(n + n / 4 + 16);
        v.resize(n);
    }
};

/// Keeps each contact's and bond's forces in `item_forces`, for `gather_forces`.
template <class Dim, bool Energy = false, int C = 0>
struct slot_sink : dissipation_tally<Energy, typename Dim::scalar, Dim::dim, C> {
    using S = typename Dim::scalar;
    static constexpr int D = Dim::dim;
    static constexpr int R = Dim::rot_dim;
    S* cf[D];
    S* ct[R];
    S* bf[D];
    S* bt[R];
    slot_sink(item_forces<S, D, R>& contacts, item_forces<S, D, R>& bonds) noexcept {
        for (int c = 0; c < D; ++c) {
            cf[c] = contacts.f[c].data();
            bf[c] = bonds.f[c].data();
        }
        for (int c = 0; c < R; ++c) {
            ct[c] = contacts.t[c].data();
            bt[c] = bonds.t[c].data();
        }
    }
    void contact(std::size_t k, std::size_t, std::size_t, const S* fj, const S* ti, const S* tj) noexcept {
        for (int c = 0; c < D; ++c) cf[c][k] = fj[c];
        for (int c = 0; c < R; ++c) {
            ct[c][2 * k] = -ti[c];
            ct[c][2 * k + 1] = -tj[c];
        }
    }
    /// A listed pair that does not touch adds zeros (cheaper in the gather than a test whose
    /// outcome changes from pair to pair; x + 0 = x).
    void no_contact(std::size_t k) noexcept {
        if constexpr (Energy) this->release(k);
        for (int c = 0; c < D; ++c) cf[c][k] = S(0);
        for (int c = 0; c < R; ++c) ct[c][2 * k] = ct[c][2 * k + 1] = S(0);
    }
    void bond(std::size_t b, std::size_t, std::size_t, const S* fj, const S* tj, const S* ti) noexcept {
        for (int c = 0; c < D; ++c) bf[c][b] = fj[c];
        for (int c = 0; c < R; ++c) {
            bt[c][2 * b] = ti[c];
            bt[c][2 * b + 1] = tj[c];
        }
    }
};

/// For each of `n` particles, its items in increasing order as (item << 1 | side).
struct incidence {
    std::vector<std::uint32_t> offsets; ///< n + 1
    std::vector<std::uint32_t> entries;

    /// `first(e)`, `second(e)`: the particles of item e, for e in [0, items).
    template <class First, class Second>
    void build(std::size_t n, std::size_t items, First&& first, Second&& second) {
        grow(offsets, n + 1);
        std::fill(offsets.begin(), offsets.end(), 0u);
        for (std::size_t e = 0; e < items; ++e) {
            ++offsets[first(e) + 1];
            ++offsets[second(e) + 1];
        }
        for (std::size_t i = 0; i < n; ++i) offsets[i + 1] += offsets[i];
        grow(entries, 2 * items);
        std::vector<std::uint32_t>& fill = scratch_;
        grow(fill, n);
        std::copy(offsets.begin(), offsets.end() - 1, fill.begin());
        for (std::size_t e = 0; e < items; ++e) {
            entries[fill[first(e)]++] = static_cast<std::uint32_t>(e << 1);
            entries[fill[second(e)]++] = static_cast<std::uint32_t>((e << 1) | 1u);
        }
    }

private:
    /// Resizes with headroom, so a list that grows a little does not allocate again.
    static void grow(std::vector<std::uint32_t>& v, std::size_t n) {
        if (v.capacity() < n) v.reserve(n + n / 4 + 16);
        v.resize(n);
    }
    std::vector<std::uint32_t> scratch_;
};

/// f and torque of the particles [lo, hi) from zero: their contacts (zero where not touching), then
/// their bonds (those intact), each in increasing order, then gravity on free particles.
template <class Dim>
void gather_forces(particle_store<Dim>& p, std::size_t lo, std::size_t hi, const incidence* contacts,
                   const item_forces<typename Dim::scalar, Dim::dim, Dim::rot_dim>* cforces, const incidence* bonds,
                   const item_forces<typename Dim::scalar, Dim::dim, Dim::rot_dim>* bforces,
                   const std::uint8_t* bond_alive, const typename Dim::scalar* gravity) noexcept {
    using S = typename Dim::scalar;
    constexpr int D = Dim::dim;
    constexpr int R = Dim::rot_dim;
    S* f[D];
    S* t[R];
    for (int c = 0; c < D; ++c) f[c] = p.f(c).data();
    for (int c = 0; c < R; ++c) t[c] = p.torque(c).data();
    const S* im = p.inv_mass().data();
    const S* mass = p.mass().data();
    const S sign[2] = {S(-1), S(1)};
    for (std::size_t i = lo; i < hi; ++i) {
        S fi[D], ti[R];
        for (int c = 0; c < D; ++c) fi[c] = S(0);
        for (int c = 0; c < R; ++c) ti[c] = S(0);
        if (contacts && i + 1 < contacts->offsets.size()) {
            const std::uint32_t* e = contacts->entries.data();
            for (std::uint32_t q = contacts->offsets[i]; q < contacts->offsets[i + 1]; ++q) {
                const std::uint32_t k = e[q] >> 1, side = e[q] & 1u;
                for (int c = 0; c < D; ++c) fi[c] += sign[side] * cforces->f[c][k];
                for (int c = 0; c < R; ++c) ti[c] += cforces->t[c][2 * std::size_t(k) + side];
            }
        }
        if (bonds && i + 1 < bonds->offsets.size()) {
            const std::uint32_t* e = bonds->entries.data();
            for (std::uint32_t q = bonds->offsets[i]; q < bonds->offsets[i + 1]; ++q) {
                const std::uint32_t b = e[q] >> 1, side = e[q] & 1u;
                if (!bond_alive[b]) continue;
                for (int c = 0; c < D; ++c) fi[c] += sign[side] * bforces->f[c][b];
                for (int c = 0; c < R; ++c) ti[c] += bforces->t[c][2 * std::size_t(b) + side];
            }
        }
        if (gravity && im[i] > S(0))
            for (int c = 0; c < D; ++c) fi[c] += mass[i] * gravity[c];
        for (int c = 0; c < D; ++c) f[c][i] = fi[c];
        for (int c = 0; c < R; ++c) t[c][i] = ti[c];
    }
}

} // namespace floe::detail
