// SPDX-License-Identifier: MIT
/// @file
/// `sim::thread_scheduler`: a simulation's steps on several threads (OpenMP), with the same
/// bits as on one.
///
/// One parallel region runs all the steps of a `step(n)` call. Per step, two barriers:
///   each thread on its share of the particles: the forces of the last evaluation summed in
///     one-thread order, after_force, before_force of this step, and its share of the
///     neighbour list's displacement check (a flag); barrier
///   each thread: its share of the list's rows (contacts) and of the bond chunks, the forces
///     kept per slot and per bond (detail/force_sink.hpp); barrier
/// Every thread reads the same flags after the first barrier, so all of them agree whether
/// the step needs one thread's work before the force loops: the first step of a call, a list
/// to rebuild (some share moved more than skin/2), breaks to commit, or a model with fields.
/// Such a step runs it in a `single` (a third barrier): the breaks of the previous evaluation
/// (in bond order), the list, the per-particle orders, the fields. Otherwise thread 0 folds
/// the energy ledger's tallies while the others start on their forces (they keep their
/// tallies aside until the gather). Thread 0 also moves the two splits, each read only on the
/// other side of a barrier: the contact split after its gather, the particle split before
/// its forces.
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
/// does not make it swing, and leaves each thread at least a quarter of an even share. The
/// particles (the gather, the integrator and the displacement check) are split the same way
/// (b_t = 0), from the time each thread took between the barriers: the two cores of a virtual
/// machine need not run at the same speed. Which thread computes an item never changes its
/// result.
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
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <exception>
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

/// Where each thread's share begins (of the listed pairs, or of the particles), and its
/// balance from the times each thread measured in the last step (see the file comment).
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
        if (split_.size() != n + 1 || split_.back() != pair_count) return fit(pair_count, nt);
        double rate_sum = 0.0, weighted = 0.0;
        for (std::size_t t = 0; t < n; ++t) {
            if (!(contact_time_[t] > 0.0) || !(pairs_done_[t] > 0.0)) return;
            rate_[t] = pairs_done_[t] / contact_time_[t];
            rate_sum += rate_[t];
            weighted += rate_[t] * bond_time_[t];
        }
        const double finish = (pairs + weighted) / rate_sum; // every thread done at this time
        // each thread keeps a quarter of an even share: a thread that was descheduled in the
        // last step measures a tiny rate, and with no pairs at all it would measure none again
        const double least = std::floor(0.25 * pairs / double(n));
        double at = 0.0;
        for (std::size_t t = 0; t + 1 < n; ++t) {
            const double want = std::max(0.0, rate_[t] * (finish - bond_time_[t]));
            const double now = double(split_[t + 1] - split_[t]);
            at += 0.5 * (now + want);
            at = std::clamp(at, double(split_[t]) + least, pairs - double(n - 1 - t) * least);
            split_[t + 1] = std::size_t(at);
        }
    }
    /// An even split for `pairs` listed pairs and nt threads unless the split is already for
    /// them (after a neighbour rebuild, before the first step).
    void fit(std::size_t pair_count, int nt) {
        const std::size_t n = std::size_t(nt);
        if (split_.size() == n + 1 && split_.back() == pair_count) return;
        split_.resize(n + 1);
        for (std::size_t t = 0; t <= n; ++t) split_[t] = std::size_t(double(pair_count) * double(t) / double(n));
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
    void forget_orders() noexcept { items_key_ = {}; }
    /// A state was read into the simulation: everything is built again, the split evenly.
    void reset() noexcept {
        forget_orders();
        split_.clear();
        particle_split_.clear();
    }

private:
    struct pending_break {
        std::size_t bond;
        bond::break_record record;
    };
    /// What one thread keeps of its own through a step, a cache line away from the others'.
    struct alignas(64) thread_part {
        std::vector<pending_break> breaks; // found in its bond chunks at the last evaluation
        std::size_t touching = 0;          // its touching pairs at the last evaluation
        double damping = 0.0, friction = 0.0; // its contacts' ledger tallies, until its gather
        bool moved = false;                // a particle of its share moved more than skin/2
        bool broke = false;                // `breaks` is not empty (as a flag, read by all)
    };
    /// What the per-particle order was built for: particles, list builds, bonds, intact bonds.
    using items_key = std::array<std::size_t, 4>;

    /// One thread, before the force loops: the neighbour list (checked whole when `check`,
    /// else rebuilt when `moved`, the threads' check of their shares) and the per-particle
    /// order of the items, when the list or the bonds changed.
    template <class Sim>
    void prepare(Sim& s, bool check, bool moved) {
        const std::size_t np = s.store_.size();
        items_key key{np, 0, 0, 0};
        std::size_t pairs = 0;
        if constexpr (Sim::has_contacts) {
            if (check) s.prepare_neighbors();
            else if (moved) s.prepare_neighbors(true);
            // keyed on the list's build count: a rebuild outside the step (the time-step
            // estimate, the ledger's start) must renew the order too
            key[1] = s.contacts_.list.builds();
            pairs = s.contacts_.list.pair_count();
        }
        if constexpr (Sim::has_bonds) {
            const auto alive = s.bonds_.store.alive();
            key[2] = alive.size();
            for (const std::uint8_t a : alive) key[3] += a;
        }
        if (key == items_key_) return;
        items_key_ = key;
        // the items: the listed pairs in slot order, then the intact bonds in bond order; a
        // bond that breaks later keeps its entries, its record cleared (`forces_share`)
        bond_base_ = pairs;
        items_.build(np, [&](auto&& add) {
            if constexpr (Sim::has_contacts) {
                const auto off = s.contacts_.list.offsets();
                const auto nb = s.contacts_.list.partners();
                for (std::size_t i = 0; i + 1 < off.size() && i < np; ++i)
                    for (std::uint32_t k = off[i]; k < off[i + 1]; ++k) add(k, i, nb[k]);
            }
            if constexpr (Sim::has_bonds) {
                const auto bi = s.bonds_.store.first();
                const auto bj = s.bonds_.store.second();
                const auto alive = s.bonds_.store.alive();
                for (std::size_t b = 0; b < bi.size(); ++b)
                    if (alive[b]) add(pairs + b, bi[b], bj[b]);
            }
        });
        forces_.resize(pairs + key[2]);
    }

    /// Thread t of nt: its share of the contacts (the rows from pair `split_[t]` to
    /// `split_[t + 1]`) and of the bonds (1/nt of the bond chunks, so the lanes pair the bonds
    /// as on one thread), into the records, in the step after step `steps`.
    template <class Sim>
    void forces_share(Sim& s, scalar h, int t, int nt, std::uint64_t steps);

    /// Thread t: the forces of its particles [lo, hi), then their local damping and ledger.
    template <class Sim>
    void gather_share(Sim& s, std::size_t lo, std::size_t hi, scalar h, int t) {
        if constexpr (Sim::tracks_energy) {
            auto& mine = parts_[std::size_t(t)];
            auto& tally = s.ledger_.part(std::size_t(t));
            tally.damping += mine.damping;
            tally.friction += mine.friction;
            mine.damping = mine.friction = 0.0;
        }
        detail::gather_forces(s.store_, lo, hi, items_, forces_, s.gravity_.data());
        s.finish_forces(lo, hi, h, Sim::tracks_energy ? &s.ledger_.part(std::size_t(t)) : nullptr);
    }

    /// One thread: the touching pairs of the last force evaluation, and the breaks it found,
    /// committed in bond order (as one thread finds them).
    template <class Sim>
    void commit_pending(Sim& s) {
        s.touching_ = 0;
        for (const auto& part : parts_) s.touching_ += part.touching;
        if constexpr (Sim::has_bonds) {
            auto& all = pending_all_;
            all.clear();
            for (auto& part : parts_) {
                all.insert(all.end(), part.breaks.begin(), part.breaks.end());
                part.breaks.clear();
            }
            std::sort(all.begin(), all.end(), [](const pending_break& x, const pending_break& y) { return x.bond < y.bond; });
            for (const auto& pb : all) {
                s.commit_break(pb.bond, pb.record);
                s.bonds_.store.break_bond(pb.bond);
            }
            // their records stay cleared: the order need not be built again
            if (items_key_[3] >= all.size()) items_key_[3] -= all.size();
        }
    }

    unsigned threads_ = 1;
    bool auto_threads_ = false;
    // per-item forces and the per-particle order of the threaded step
    detail::incidence items_;
    detail::item_forces<scalar, D, R> forces_;
    std::size_t bond_base_ = 0; // the record of bond 0: after the listed pairs
    items_key items_key_{};     // what `items_` was built for (all zero: nothing)
    std::vector<thread_part> parts_;
    std::vector<pending_break> pending_all_;
    contact_split split_;          // of the listed pairs, for the contact loop
    contact_split particle_split_; // of the particles, for the gather and the integrator
};

#ifdef _OPENMP
template <class Dim>
template <class Sim>
void thread_scheduler<Dim>::step(Sim& s, std::size_t n, scalar h, unsigned team) {
    using integrator = typename Sim::integrator;
    constexpr bool range_integrator = RangeIntegrator<integrator, Dim>;
    // the threads check their shares of the list's displacement only after a drift of their own
    constexpr bool shares_checked = range_integrator && Sim::has_contacts;
    // fields see the whole store before and after each evaluation; an integrator without
    // ranges moves it on one thread
    constexpr bool always_serial = Sim::has_fields || !range_integrator;
    parts_.resize(team);
    for (auto& part : parts_) part = {};
    split_.begin(team);
    particle_split_.begin(team);
    const std::uint64_t base = s.clock_.steps;
    const bool initial = !s.forces_valid_;
    if constexpr (Sim::tracks_energy) s.ledger_.use_threads(team);
    std::exception_ptr error; // what the list's update threw, rethrown off the threads
    const auto guarded = [&](auto&& work) {
        try {
            work();
        } catch (...) {
            error = std::current_exception();
        }
    };
    const auto account = [&](std::size_t k) { // the ledger's tallies of the evaluation before step k
        if constexpr (Sim::tracks_energy) {
            if (k > 0) s.ledger_.account(double(h));
            else if (initial) s.ledger_.account(0.0);
        }
    };
#pragma omp parallel num_threads(team)
    {
        const int t = omp_get_thread_num(), nt = omp_get_num_threads();
        auto& mine = parts_[std::size_t(t)];
#pragma omp single
        particle_split_.fit(s.store_.size(), nt); // the last call's, unless the count changed
        // this thread's particles, from the split; it changes only after the forces' barrier
        std::size_t lo = particle_split_[std::size_t(t)], hi = particle_split_[std::size_t(t) + 1];
        double since = 0.0; // when this thread's share of the particles began, s (0: not yet)
        if (initial) {
#pragma omp single
            guarded([&] {
                prepare(s, true, false);
                if constexpr (Sim::has_fields) s.fields_.prepare(s.store_, s.evaluation_time(scalar(0)));
                if constexpr (Sim::has_contacts) split_.fit(s.contacts_.list.pair_count(), nt);
            });
            if (!error) forces_share(s, scalar(0), t, nt, base);
#pragma omp barrier
            if (!error) gather_share(s, lo, hi, scalar(0), t);
        }
        for (std::size_t k = 0; k < n && !error; ++k) {
            if constexpr (range_integrator) {
                integrator::before_force(s.store_, h, lo, hi);
                if constexpr (shares_checked) mine.moved = s.contacts_.needs_rebuild(s.store_, lo, hi);
                mine.broke = !mine.breaks.empty();
                if (since > 0.0) particle_split_.record(t, double(hi - lo), omp_get_wtime() - since, 0.0);
#pragma omp barrier
            } else {
#pragma omp barrier
#pragma omp single
                integrator::before_force(s.store_, h);
            }
            // the same flags for every thread, so all take the same branch (the flags are
            // written before the first barrier and next after the second)
            bool moved = false, breaks = false;
            for (int u = 0; u < nt; ++u) {
                moved = moved || parts_[std::size_t(u)].moved;
                breaks = breaks || parts_[std::size_t(u)].broke;
            }
            if (always_serial || k == 0 || moved || breaks) {
#pragma omp single
                guarded([&] {
                    s.clock_.set_step(base + k);
                    if constexpr (Sim::has_fields)
                        if (k > 0 || initial) s.fields_.commit(s.store_);
                    account(k);
                    commit_pending(s);
                    prepare(s, !shares_checked, moved);
                    if constexpr (Sim::has_fields) s.fields_.prepare(s.store_, s.evaluation_time(h));
                    if constexpr (Sim::has_contacts) split_.fit(s.contacts_.list.pair_count(), nt);
                });
                if (error) break; // the clock is at the last step done
            } else if (t == 0) {
                account(k); // the other threads add to no tally before their gather
            }
            // the particles' split of the next share, from this one's times (read after the
            // barrier below)
            if (t == 0) particle_split_.balance(s.store_.size(), nt);
            forces_share(s, h, t, nt, base + k);
#pragma omp barrier
            since = omp_get_wtime();
            lo = particle_split_[std::size_t(t)];
            hi = particle_split_[std::size_t(t) + 1];
            gather_share(s, lo, hi, h, t);
            if constexpr (range_integrator) {
                integrator::after_force(s.store_, h, lo, hi);
            } else {
#pragma omp barrier
#pragma omp single
                integrator::after_force(s.store_, h);
            }
            // the next step's split, from this one's times (read by the force loops only)
            if constexpr (Sim::has_contacts)
                if (t == 0) split_.balance(s.contacts_.list.pair_count(), nt);
        }
    }
    if (error) std::rethrow_exception(error);
    s.clock_.set_step(base + n);
    if constexpr (Sim::has_fields)
        if (n > 0 || initial) s.fields_.commit(s.store_);
    account(n);
    commit_pending(s);
    s.forces_valid_ = true;
}

template <class Dim>
template <class Sim>
void thread_scheduler<Dim>::forces_share(Sim& s, scalar h, int t, int nt, std::uint64_t steps) {
    const std::size_t np = s.store_.size();
    auto& mine = parts_[std::size_t(t)];
    detail::slot_sink<Dim, Sim::tracks_energy, Sim::couple_dim> sink(forces_.record(0), forces_.record(bond_base_));
    if constexpr (Sim::tracks_energy) s.ledger_.attach(sink, s.store_.ids());
    double pairs = 0.0;
    const double t0 = omp_get_wtime();
    if constexpr (Sim::has_contacts) {
        const auto off = s.contacts_.list.offsets();
        const auto row_at = [&](std::size_t k) {
            return std::size_t(std::lower_bound(off.begin(), off.end() - 1, std::uint32_t(k)) - off.begin());
        };
        const std::size_t lo = t == 0 ? 0 : row_at(split_[std::size_t(t)]);
        const std::size_t hi = t + 1 == nt ? np : row_at(split_[std::size_t(t) + 1]);
        mine.touching = s.contacts_.forces(s.store_, s.contact_, h, lo, hi, sink);
        pairs = double(off[hi] - off[lo]);
        if constexpr (Sim::tracks_energy) { // into the ledger at the gather (see `step`)
            mine.damping = sink.damping;
            mine.friction = sink.friction;
        }
    }
    const double t1 = omp_get_wtime();
    if constexpr (Sim::has_bonds) {
        constexpr std::size_t chunk = detail::bond_loop_detail::bond_chunk;
        const std::size_t chunks = (s.bonds_.store.size() + chunk - 1) / chunk;
        const auto [c_lo, c_hi] = share(chunks, t, nt);
        // a bond that breaks adds nothing in this step: its record is cleared, and it stays
        // intact in the store until commit_pending
        auto defer = [&](std::size_t b, bond::break_mode mode, scalar sigma, scalar tau) {
            sink.no_bond(b);
            mine.breaks.push_back({b, s.make_break_record(b, mode, sigma, tau, steps)});
        };
        detail::bond_forces_range(s.store_, s.bonds_.store, s.bond_, h, c_lo * chunk, c_hi * chunk, sink, defer);
    }
    const double t2 = omp_get_wtime();
    split_.record(t, pairs, t1 - t0, t2 - t1);
}
#endif

} // namespace floe::sim
