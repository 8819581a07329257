// SPDX-License-Identifier: MIT
/// @file
/// `sim::thread_scheduler`: a simulation's steps on several threads (OpenMP), with the same
/// bits as on one.
///
/// One parallel region runs all the steps of a `step(n)` call. Per step:
///   before_force on each thread's share of the particles; barrier
///   one thread: the breaks of the previous force evaluation (in bond order), the neighbour
///     list, the per-particle orders, the contact split; barrier
///   each thread: its share of the list's rows (contacts) and of the bond chunks, the forces
///     kept per slot and per bond (detail/force_sink.hpp); barrier
///   each thread: the forces of its particles summed in one-thread order, after_force
/// A bond that breaks is not applied and is recorded (with the step, time and position of the
/// break) before any later force evaluation, as on one thread, so every count of threads gives
/// the same bits.
///
/// The shares are contiguous, so each thread's particles stay in its own cache. Touching pairs
/// cost far more than the others and gather where the scene is compressed, so the contact split
/// (`contact_split`) moves with the measured times until the threads finish together: thread t
/// runs its contacts at r_t pairs/s and takes b_t s for its bonds; all finish at
///
///   T = (P + sum_t r_t b_t) / sum_t r_t   (P listed pairs),
///
/// when thread t has r_t (T - b_t) pairs. Each step moves the split half way there, so noise
/// does not make it swing. Which thread computes an item never changes its result.
///
/// The scheduler runs the simulation's own force loops on the simulation's state: it is the
/// simulation's friend. Its members are the same with and without OpenMP (the class has one
/// layout in every translation unit); only the parallel step is compiled with OpenMP alone.
#pragma once

#include <floe/bond/break_record.hpp>
#include <floe/concepts/integrator.hpp>
#include <floe/core/error.hpp>
#include <floe/detail/bond_loop.hpp>
#include <floe/detail/force_sink.hpp>
#include <floe/neighbor/cell_list.hpp>

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#ifdef _OPENMP
#include <omp.h>
#endif

namespace floe::sim {

/// Whether this translation unit is compiled with OpenMP.
#ifdef _OPENMP
inline constexpr bool openmp_enabled = true;
#else
inline constexpr bool openmp_enabled = false;
#endif

/// Threads OpenMP would use (1 without OpenMP).
[[nodiscard]] inline unsigned available_threads() noexcept {
#ifdef _OPENMP
    return static_cast<unsigned>(std::max(1, omp_get_max_threads()));
#else
    return 1;
#endif
}

/// [lo, hi) of n items for thread t of nt: contiguous, sizes differing by at most one.
[[nodiscard]] constexpr std::pair<std::size_t, std::size_t> share(std::size_t n, int t, int nt) noexcept {
    return {n * std::size_t(t) / std::size_t(nt), n * std::size_t(t + 1) / std::size_t(nt)};
}

/// Where each thread's contacts begin, in listed pairs, and its balance from the times each
/// thread measured in the last step (see the file comment).
class contact_split {
public:
    /// A step of a team of `team` threads begins: nothing measured yet.
    void begin(unsigned team) {
        for (auto* v : {&contact_time_, &bond_time_, &pairs_done_, &rate_}) v->assign(team, 0.0);
    }
    /// Thread t did `pairs` listed pairs in `contact_s` s and its bonds in `bond_s` s.
    void record(int t, double pairs, double contact_s, double bond_s) noexcept {
        pairs_done_[std::size_t(t)] = pairs;
        contact_time_[std::size_t(t)] = contact_s;
        bond_time_[std::size_t(t)] = bond_s;
    }
    /// For `pairs` listed pairs and nt threads: an even split when there is none yet or the
    /// list changed its length, else each bound half way to where the threads finish together
    /// (unchanged until every thread has measured some contacts).
    void balance(std::size_t pair_count, int nt) {
        const std::size_t n = std::size_t(nt);
        const double pairs = double(pair_count);
        if (split_.size() != n + 1 || split_.back() != std::size_t(pairs)) {
            split_.resize(n + 1);
            for (std::size_t t = 0; t <= n; ++t) split_[t] = std::size_t(pairs * double(t) / double(n));
            return;
        }
        double rate_sum = 0.0, weighted = 0.0;
        for (std::size_t t = 0; t < n; ++t) {
            if (!(contact_time_[t] > 0.0) || !(pairs_done_[t] > 0.0)) return;
            rate_[t] = pairs_done_[t] / contact_time_[t];
            rate_sum += rate_[t];
            weighted += rate_[t] * bond_time_[t];
        }
        const double finish = (pairs + weighted) / rate_sum; // every thread done at this time
        double at = 0.0;
        for (std::size_t t = 0; t + 1 < n; ++t) {
            const double want = std::max(0.0, rate_[t] * (finish - bond_time_[t]));
            const double now = double(split_[t + 1] - split_[t]);
            at += 0.5 * (now + want);
            split_[t + 1] = std::size_t(std::clamp(at, double(split_[t]), pairs));
        }
    }
    /// The first listed pair of thread t (t = nt: the end).
    [[nodiscard]] std::size_t operator[](std::size_t t) const noexcept { return split_[t]; }
    /// The bounds: nt + 1 entries after `balance`, none before.
    [[nodiscard]] const std::vector<std::size_t>& bounds() const noexcept { return split_; }
    /// Forgets the split; the next `balance` starts even.
    void clear() noexcept { split_.clear(); }

private:
    std::vector<std::size_t> split_;                                   // in listed pairs
    std::vector<double> contact_time_, bond_time_, pairs_done_, rate_; // per thread, last step
};

/// The thread count of a simulation and its threaded step (see the file comment). Dim: the
/// dimension policy.
template <class Dim>
class thread_scheduler {
    static constexpr int D = Dim::dim;
    static constexpr int R = Dim::rot_dim;

public:
    using scalar = typename Dim::scalar;
    /// With `set_threads(0)`: each thread gets at least this many items (particles + bonds +
    /// listed pairs). Measured on the 2D bending beam (docs/performance-notes.md): two threads
    /// lose at d = 10 mm (about 3,800 items) and win at d = 5 mm (about 15,000).
    static constexpr std::size_t auto_work_per_thread = 6000;

    /// n threads; 0: automatic (every thread OpenMP offers, fewer for a small scene). Throws
    /// `floe::invalid_argument` above 1 without OpenMP.
    void set_threads(unsigned n) {
        if (n > 1 && !openmp_enabled)
            throw invalid_argument("threads = " + std::to_string(n) +
                                   " needs OpenMP: compile with it (CMake: FLOE_OPENMP=ON) or use 1");
        auto_threads_ = n == 0;
        threads_ = n == 0 ? available_threads() : n;
    }
    /// The threads for the next step of `s`: the count set, or with `set_threads(0)` one per
    /// `auto_work_per_thread` items (particles, bonds and listed pairs, D per particle before
    /// the list is built), at least one, at most every thread OpenMP offers.
    template <class Sim>
    [[nodiscard]] unsigned threads(const Sim& s) const noexcept {
        if (!auto_threads_) return threads_;
        std::size_t work = s.store_.size();
        if constexpr (Sim::has_bonds) work += s.bonds_.store.size();
        const std::size_t pairs = s.contacts_.list.pair_count();
        if constexpr (Sim::has_contacts) work += pairs > 0 ? pairs : std::size_t(D) * s.store_.size();
        return unsigned(std::clamp<std::size_t>(work / auto_work_per_thread, 1, threads_));
    }

    /// Runs n steps of `s` with time step h on `team` threads (compiled with OpenMP only).
    template <class Sim>
    void step(Sim& s, std::size_t n, scalar h, unsigned team);

    /// The particles or bonds were renumbered: the per-particle orders are built again.
    void forget_orders() noexcept {
        contact_incidence_ = {};
        bond_incidence_ = {};
    }
    /// A state was read into the simulation: everything is built again, the split evenly.
    void reset() noexcept {
        forget_orders();
        incidence_builds_ = std::numeric_limits<std::size_t>::max();
        split_.clear();
    }

private:
    struct pending_break {
        std::size_t bond;
        bond::break_record record;
    };

    /// One thread, before the force loops: the neighbour list and the per-particle orders.
    template <class Sim>
    void prepare(Sim& s) {
        const std::size_t np = s.store_.size();
        if constexpr (Sim::has_contacts) {
            s.prepare_neighbors();
            // keyed on the list's build count: a rebuild outside the step (the time-step
            // estimate, the ledger's start) must renew the orders too
            const auto& nl = s.contacts_.list;
            if (nl.builds() != incidence_builds_ || contact_incidence_.offsets.size() != np + 1) {
                incidence_builds_ = nl.builds();
                const auto off = nl.offsets();
                const auto nb = nl.partners();
                detail::reserve_headroom(row_of_, nl.pair_count());
                row_of_.resize(nl.pair_count());
                for (std::size_t i = 0; i + 1 < off.size(); ++i)
                    for (std::uint32_t k = off[i]; k < off[i + 1]; ++k) row_of_[k] = static_cast<std::uint32_t>(i);
                contact_incidence_.build(
                    np, nl.pair_count(), [&](std::size_t k) { return row_of_[k]; }, [&](std::size_t k) { return nb[k]; });
                contact_slots_.resize(nl.pair_count());
            }
        }
        if constexpr (Sim::has_bonds) {
            const auto& bonds = s.bonds_.store;
            if (bond_incidence_.offsets.size() != np + 1 || bond_slots_.items != bonds.size()) {
                const auto bi = bonds.first();
                const auto bj = bonds.second();
                bond_incidence_.build(
                    np, bonds.size(), [&](std::size_t b) { return bi[b]; }, [&](std::size_t b) { return bj[b]; });
                bond_slots_.resize(bonds.size());
            }
        }
    }

    /// Thread t of nt: its share of the contacts (the rows from pair `split_[t]` to
    /// `split_[t + 1]`) and of the bonds (1/nt of the bond chunks, so the lanes pair the bonds
    /// as on one thread), into the slots.
    template <class Sim>
    void forces_share(Sim& s, scalar h, int t, int nt);

    /// Thread t: the forces of its particles [lo, hi), then their local damping and ledger.
    template <class Sim>
    void gather_share(Sim& s, std::size_t lo, std::size_t hi, scalar h, int t) {
        constexpr bool contacts = Sim::has_contacts, bonds = Sim::has_bonds;
        detail::gather_forces(s.store_, lo, hi, contacts ? &contact_incidence_ : nullptr,
                              contacts ? &contact_slots_ : nullptr, bonds ? &bond_incidence_ : nullptr,
                              bonds ? &bond_slots_ : nullptr, bonds ? s.bonds_.store.alive().data() : nullptr,
                              s.gravity_.data());
        s.finish_forces(lo, hi, h, Sim::tracks_energy ? &s.ledger_.part(std::size_t(t)) : nullptr);
    }

    /// One thread: the touching pairs of the last force evaluation, and the breaks it found,
    /// committed in bond order (as one thread finds them).
    template <class Sim>
    void commit_pending(Sim& s) {
        s.touching_ = 0;
        for (std::size_t c : touching_parts_) s.touching_ += c;
        if constexpr (Sim::has_bonds) {
            auto& all = pending_all_;
            all.clear();
            for (auto& part : pending_) {
                all.insert(all.end(), part.begin(), part.end());
                part.clear();
            }
            std::sort(all.begin(), all.end(), [](const pending_break& x, const pending_break& y) { return x.bond < y.bond; });
            for (const auto& pb : all) {
                s.commit_break(pb.bond, pb.record);
                s.bonds_.store.break_bond(pb.bond);
            }
        }
    }

    unsigned threads_ = 1;
    bool auto_threads_ = false;
    // per-slot and per-bond forces and the per-particle order of the threaded step
    detail::incidence contact_incidence_, bond_incidence_;
    detail::item_forces<scalar, D, R> contact_slots_, bond_slots_;
    std::vector<std::uint32_t> row_of_;  // the list's row of each slot
    std::size_t incidence_builds_ = 0;   // the list's build count the orders are of
    std::vector<std::size_t> touching_parts_; // touching pairs, per thread
    std::vector<std::vector<pending_break>> pending_; // breaks found, per thread
    std::vector<pending_break> pending_all_;
    contact_split split_;
};

#ifdef _OPENMP
template <class Dim>
template <class Sim>
void thread_scheduler<Dim>::step(Sim& s, std::size_t n, scalar h, unsigned team) {
    using integrator = typename Sim::integrator;
    constexpr bool range_integrator = RangeIntegrator<integrator, Dim>;
    pending_.resize(team);
    for (auto& part : pending_) part.clear();
    touching_parts_.assign(team, 0);
    split_.begin(team);
    const std::uint64_t base = s.clock_.steps;
    const bool initial = !s.forces_valid_;
    if constexpr (Sim::tracks_energy) s.ledger_.use_threads(team);
#pragma omp parallel num_threads(team)
    {
        const int t = omp_get_thread_num(), nt = omp_get_num_threads();
        const auto [lo, hi] = share(s.store_.size(), t, nt);
        if (initial) {
#pragma omp single
            {
                prepare(s);
                if constexpr (Sim::has_fields) s.fields_.prepare(s.store_, s.evaluation_time(scalar(0)));
                if constexpr (Sim::has_contacts) split_.balance(s.contacts_.list.pair_count(), nt);
            }
            forces_share(s, scalar(0), t, nt);
#pragma omp barrier
            gather_share(s, lo, hi, scalar(0), t);
        }
        for (std::size_t k = 0; k < n; ++k) {
            if constexpr (range_integrator) {
                integrator::before_force(s.store_, h, lo, hi);
#pragma omp barrier
            } else {
#pragma omp barrier
#pragma omp single
                integrator::before_force(s.store_, h);
            }
#pragma omp single
            {
                s.clock_.set_step(base + k);
                if constexpr (Sim::has_fields)
                    if (k > 0 || initial) s.fields_.commit(s.store_);
                if constexpr (Sim::tracks_energy) {
                    if (k > 0) s.ledger_.account(double(h));
                    else if (initial) s.ledger_.account(0.0);
                }
                commit_pending(s);
                prepare(s);
                if constexpr (Sim::has_fields) s.fields_.prepare(s.store_, s.evaluation_time(h));
                if constexpr (Sim::has_contacts) split_.balance(s.contacts_.list.pair_count(), nt);
            }
            forces_share(s, h, t, nt);
#pragma omp barrier
            gather_share(s, lo, hi, h, t);
            if constexpr (range_integrator) {
                integrator::after_force(s.store_, h, lo, hi);
            } else {
#pragma omp barrier
#pragma omp single
                integrator::after_force(s.store_, h);
            }
        }
    }
    s.clock_.set_step(base + n);
    if constexpr (Sim::has_fields)
        if (n > 0 || initial) s.fields_.commit(s.store_);
    if constexpr (Sim::tracks_energy) {
        if (n > 0) s.ledger_.account(double(h));
        else if (initial) s.ledger_.account(0.0);
    }
    commit_pending(s);
    s.forces_valid_ = true;
}

template <class Dim>
template <class Sim>
void thread_scheduler<Dim>::forces_share(Sim& s, scalar h, int t, int nt) {
    const std::size_t np = s.store_.size();
    detail::slot_sink<Dim, Sim::tracks_energy, Sim::couple_dim> sink(contact_slots_, bond_slots_);
    if constexpr (Sim::tracks_energy) sink.memory = &s.ledger_.memory();
    double pairs = 0.0;
    const double t0 = omp_get_wtime();
    if constexpr (Sim::has_contacts) {
        const auto off = s.contacts_.list.offsets();
        const auto row_at = [&](std::size_t k) {
            return std::size_t(std::lower_bound(off.begin(), off.end() - 1, std::uint32_t(k)) - off.begin());
        };
        const std::size_t lo = t == 0 ? 0 : row_at(split_[std::size_t(t)]);
        const std::size_t hi = t + 1 == nt ? np : row_at(split_[std::size_t(t) + 1]);
        touching_parts_[std::size_t(t)] = s.contacts_.forces(s.store_, s.contact_, h, lo, hi, sink);
        pairs = double(off[hi] - off[lo]);
        if constexpr (Sim::tracks_energy) {
            auto& part = s.ledger_.part(std::size_t(t));
            part.damping += sink.damping;
            part.friction += sink.friction;
        }
    }
    const double t1 = omp_get_wtime();
    if constexpr (Sim::has_bonds) {
        constexpr std::size_t chunk = detail::bond_loop_detail::bond_chunk;
        const std::size_t chunks = (s.bonds_.store.size() + chunk - 1) / chunk;
        const auto [c_lo, c_hi] = share(chunks, t, nt);
        auto& mine = pending_[std::size_t(t)];
        // a bond that breaks adds nothing in this step: its slot is cleared, and it stays
        // intact in the store until commit_pending, so the gather still reads that slot
        auto defer = [&](std::size_t b, bond::break_mode mode, scalar sigma, scalar tau) {
            for (int c = 0; c < D; ++c) bond_slots_.f[std::size_t(c)][b] = scalar(0);
            for (int c = 0; c < R; ++c)
                bond_slots_.t[std::size_t(c)][2 * b] = bond_slots_.t[std::size_t(c)][2 * b + 1] = scalar(0);
            mine.push_back({b, s.make_break_record(b, mode, sigma, tau)});
        };
        detail::bond_forces_range(s.store_, s.bonds_.store, s.bond_, h, c_lo * chunk, c_hi * chunk, sink, defer);
    }
    const double t2 = omp_get_wtime();
    split_.record(t, pairs, t1 - t0, t2 - t1);
}
#endif

} // namespace floe::sim
