// SPDX-License-Identifier: MIT
/// @file
/// Where the contact and bond loops put the forces they compute.
///
/// `scatter_sink` adds them to both particles at once (one thread). `slot_sink` keeps them
/// per contact slot and per bond instead, in one record per item (`item_forces`), so several
/// threads can run the loops over disjoint ranges of pairs and bonds without writing to the
/// same particle; `gather_forces` then sums, per particle, its contacts in slot order and its
/// bonds in bond order: the order in which the one-thread loops add them. The sums are therefore the same bits whatever the number of
/// threads (IEEE addition is deterministic; `a - b` is `a + (-b)`; a pair that does not touch
/// adds +0, which leaves every sum as it is but may turn a -0 into +0).
///
/// The per-particle order comes from `incidence`: for each particle, (item << 1 | side) in
/// increasing item order, side 0 where the particle is the item's first particle, 1 where it
/// is the second, over one numbering of the items (the listed pairs, then the bonds), so one
/// loop per particle reads both. A counting sort over the items in increasing order builds it.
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
///
/// A part of a distributed scene counts a pair where it counts the row of the pair's lower-id
/// particle (`counted`, by row, with the rows' stable ids `ids`; null: every pair), so that the
/// parts' tallies add up to the whole scene's.
template <bool On, class S = double, int D = 2, int C = 0>
struct dissipation_tally {
    static constexpr bool tracks_energy = false;
    void release(std::size_t, std::size_t, std::size_t) noexcept {}
};
template <class S, int D, int C>
struct dissipation_tally<true, S, D, C> {
    static constexpr bool tracks_energy = true;
    double damping = 0.0;  ///< dashpots, J
    double friction = 0.0; ///< Coulomb slip, and tangential springs dropped when their contact opens, J
    contact_memory<S, D, C>* memory = nullptr;
    const std::uint8_t* counted = nullptr; ///< by row: whether this part counts it (null: all)
    const particle_id* ids = nullptr;      ///< the rows' stable ids, with `counted`
    /// Whether the pair of rows (i, j) is counted here.
    [[nodiscard]] bool counts(std::size_t i, std::size_t j) const noexcept {
        return counted == nullptr || counted[ids[i] < ids[j] ? i : j] != 0;
    }
    /// Pair k of rows (i, j) does not touch (any more): the energy its tangential spring held is lost.
    void release(std::size_t k, std::size_t i, std::size_t j) noexcept {
        auto& m = *memory;
        if (m.fd[k] == S(0) && m.spring[k] == S(0)) return; // most listed pairs (a touching one sets fd)
        if (counts(i, j)) friction += double(m.spring[k]);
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
    void no_contact(std::size_t k, std::size_t i, std::size_t j) noexcept {
        if constexpr (Energy) this->release(k, i, j);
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

/// Per-item forces of the threaded step, one record of `width` = D + 2R numbers per item: the
/// force on the item's second particle (its opposite acts on the first), the torque on the
/// first and the torque on the second, each with the sign the gather adds. A record is one
/// contiguous run (32 bytes in 2D), so the gather reads one or two cache lines per item and
/// side instead of one per component; the contacts' records come first, in slot order, then
/// the bonds'.
template <class S, int D, int R>
struct item_forces {
    static constexpr std::size_t width = std::size_t(D + 2 * R);
    /// Alignment of the first record, bytes: a cache line, so no 2D record straddles two.
    static constexpr std::size_t alignment = 64;
    std::size_t items = 0;

    /// Room for n items; grows with headroom, so a list that grows a little after a neighbour
    /// rebuild does not allocate again. The items' numbers are not kept.
    void resize(std::size_t n) {
        constexpr std::size_t pad = alignment / sizeof(S);
        const std::size_t need = n * width + pad;
        if (storage_.capacity() < need) storage_.reserve(need + (n / 4 + 16) * width);
        storage_.resize(need);
        const auto at = reinterpret_cast<std::uintptr_t>(storage_.data());
        base_ = storage_.data() + ((alignment - at % alignment) % alignment) / sizeof(S);
        items = n;
    }
    /// The record of item k (k = items: one past the last). Stale after `resize`.
    [[nodiscard]] S* record(std::size_t k) noexcept { return base_ + k * width; }
    [[nodiscard]] const S* record(std::size_t k) const noexcept { return base_ + k * width; }

private:
    std::vector<S> storage_;
    S* base_ = nullptr;
};

/// Keeps each contact's and bond's forces in the records of `item_forces`, for
/// `gather_forces`: contact slot k in `contacts + k width`, bond b in `bonds + b width`.
template <class Dim, bool Energy = false, int C = 0>
struct slot_sink : dissipation_tally<Energy, typename Dim::scalar, Dim::dim, C> {
    using S = typename Dim::scalar;
    static constexpr int D = Dim::dim;
    static constexpr int R = Dim::rot_dim;
    static constexpr std::size_t width = item_forces<S, D, R>::width;
    S* contacts;
    S* bonds;
    slot_sink(S* contact_records, S* bond_records) noexcept : contacts(contact_records), bonds(bond_records) {}
    void contact(std::size_t k, std::size_t, std::size_t, const S* fj, const S* ti, const S* tj) noexcept {
        S* r = contacts + k * width;
        for (int c = 0; c < D; ++c) r[c] = fj[c];
        for (int c = 0; c < R; ++c) {
            r[D + c] = -ti[c];
            r[D + R + c] = -tj[c];
        }
    }
    /// A listed pair that does not touch adds zeros (cheaper in the gather than a test whose
    /// outcome changes from pair to pair; x + 0 = x).
    void no_contact(std::size_t k, std::size_t i, std::size_t j) noexcept {
        if constexpr (Energy) this->release(k, i, j);
        S* r = contacts + k * width;
        for (std::size_t c = 0; c < width; ++c) r[c] = S(0);
    }
    void bond(std::size_t b, std::size_t, std::size_t, const S* fj, const S* tj, const S* ti) noexcept {
        S* r = bonds + b * width;
        for (int c = 0; c < D; ++c) r[c] = fj[c];
        for (int c = 0; c < R; ++c) {
            r[D + c] = ti[c];
            r[D + R + c] = tj[c];
        }
    }
    /// Bond b adds nothing (it broke in this evaluation).
    void no_bond(std::size_t b) noexcept {
        S* r = bonds + b * width;
        for (std::size_t c = 0; c < width; ++c) r[c] = S(0);
    }
};

/// For each of `n` particles, its items in increasing order as (item << 1 | side).
struct incidence {
    std::vector<std::uint32_t> offsets; ///< n + 1
    std::vector<std::uint32_t> entries;

    /// `each(add)` calls `add(e, a, b)` for the items to keep, in increasing e, each with its
    /// first particle a and second b (below n); it is called twice (a count, then the fill).
    template <class Each>
    void build(std::size_t n, Each&& each) {
        grow(offsets, n + 1);
        std::fill(offsets.begin(), offsets.end(), 0u);
        std::size_t total = 0;
        each([&](std::size_t, std::size_t a, std::size_t b) {
            ++offsets[a + 1];
            ++offsets[b + 1];
            total += 2;
        });
        for (std::size_t i = 0; i < n; ++i) offsets[i + 1] += offsets[i];
        grow(entries, total);
        std::vector<std::uint32_t>& fill = scratch_;
        grow(fill, n);
        std::copy(offsets.begin(), offsets.end() - 1, fill.begin());
        each([&](std::size_t e, std::size_t a, std::size_t b) {
            entries[fill[a]++] = static_cast<std::uint32_t>(e << 1);
            entries[fill[b]++] = static_cast<std::uint32_t>((e << 1) | 1u);
        });
    }

private:
    /// Resizes with headroom, so a list that grows a little does not allocate again.
    static void grow(std::vector<std::uint32_t>& v, std::size_t n) {
        if (v.capacity() < n) v.reserve(n + n / 4 + 16);
        v.resize(n);
    }
    std::vector<std::uint32_t> scratch_;
};

/// f and torque of the particles [lo, hi) from zero: their items in increasing order (the
/// contacts in slot order, zero where not touching, then the bonds in bond order: the order
/// of the one-thread loops), then gravity on free particles. A side-0 item adds the opposite
/// of its force: (-1) x is exact and a + (-x) is a - x, so the sum is the one-thread sum.
template <class Dim>
void gather_forces(particle_store<Dim>& p, std::size_t lo, std::size_t hi, const incidence& items,
                   const item_forces<typename Dim::scalar, Dim::dim, Dim::rot_dim>& forces,
                   const typename Dim::scalar* gravity) noexcept {
    using S = typename Dim::scalar;
    constexpr int D = Dim::dim;
    constexpr int R = Dim::rot_dim;
    constexpr std::size_t W = item_forces<S, D, R>::width;
    S* f[D];
    S* t[R];
    for (int c = 0; c < D; ++c) f[c] = p.f(c).data();
    for (int c = 0; c < R; ++c) t[c] = p.torque(c).data();
    const S* const im = p.inv_mass().data();
    const S* const mass = p.mass().data();
    const std::uint32_t* const off = items.offsets.data();
    const std::uint32_t* const e = items.entries.data();
    const S* const rec = forces.record(0);
    const S sign[2] = {S(-1), S(1)};
    for (std::size_t i = lo; i < hi; ++i) {
        S fi[D], ti[R];
        for (int c = 0; c < D; ++c) fi[c] = S(0);
        for (int c = 0; c < R; ++c) ti[c] = S(0);
        for (std::uint32_t q = off[i]; q < off[i + 1]; ++q) {
            const std::uint32_t side = e[q] & 1u;
            const S* const r = rec + std::size_t(e[q] >> 1) * W;
            const S sg = sign[side];
            for (int c = 0; c < D; ++c) fi[c] += sg * r[c];
            const S* const tr = r + D + std::size_t(side) * R;
            for (int c = 0; c < R; ++c) ti[c] += tr[c];
        }
        if (gravity && im[i] > S(0))
            for (int c = 0; c < D; ++c) fi[c] += mass[i] * gravity[c];
        for (int c = 0; c < D; ++c) f[c][i] = fi[c];
        for (int c = 0; c < R; ++c) t[c][i] = ti[c];
    }
}

} // namespace floe::detail
