// SPDX-License-Identifier: MIT
/// @file
/// `floe::mpi::distributed_simulation<Model>`: one `floe::simulation<Model>` per rank over its
/// part of a scene, stepped so that every rank count gives the bits of one process (the reasons:
/// docs/parallel.md).
///
/// Set-up. Every rank builds the whole scene the same way (or reads it from one checkpoint) and
/// hands it over. The scene is cut into one box per rank by recursive bisection (parallel/rcb.hpp), each
/// particle weighted 1 + its bonds; a rank owns the particles whose centres its box holds, and
/// keeps besides them its ghosts: the other ranks' particles within
///
///   reach = max(2 r_max + skin, the longest bond) + margin
///
/// of its box (parallel/ghosts.hpp). Owned and ghost particles stay in the whole scene's order
/// (increasing index), the bonds between them in the whole scene's order
/// (`simulation::keep_particles`), so each owned particle sums its forces as the whole scene
/// does.
///
/// A step (`step`): the integrator's first half and drift on every local particle; then each
/// rank sends its owned particles' positions, velocities, spins and orientations to the ranks
/// that keep them as ghosts, and overwrites its ghosts with what their owners send
/// (`simulation::step_with`); then the forces and the second half. A ghost's own force is
/// wrong (it lacks partners beyond the reach) and is never used: its state comes from its
/// owner each step. Bonds across two ranks are computed by both from the same inputs, so both
/// see a break at the same step.
///
/// Migration. The parts are cut again from the particles' current places (`redistribute`)
/// whenever a particle anywhere has moved a quarter of the margin since the last cut, and on
/// request (`rebalance`) or when the parts' weights drift apart (`set_rebalance`). Each particle
/// then moves from its old owner to its new one and to the ranks that keep it as a ghost, with
/// its whole state (its row of the particle store); each intact bond goes from the owner of its
/// first particle to every rank that keeps both its particles, with its constants and history;
/// each contact spring from the owner of its pair's lower-id particle; a broken bond stays with
/// the owner of its first particle as a record (it exerts nothing, and is kept for the bond count
/// and the checkpoints). Every rank then holds its new part in increasing stable id and its bonds
/// in the whole scene's bond order, so the step's bits do not change: any schedule of cuts gives
/// the bits of one process. A particle that moves half the margin between two cuts (in one step,
/// for a tiny margin) stops every rank with one error.
///
/// Fields (walls, water) act on every local particle from its own state, ghosts included; their
/// per-particle state moves with its particle at a cut, and their totals (a wall's load) are
/// summed over the owned particles of all ranks in stable-id order (mpi/id_order_sum.hpp), so
/// every rank holds the whole scene's load, bit for bit.
///
/// Energy ledger (a model with `floe::track_energy`): each rank's ledger counts the terms its
/// owned particles answer for (`simulation::set_counted_rows`: a particle's where it owns it, a
/// pair's and a bond's where it owns the lower-id particle), each pair's memory of its last
/// forces moves with its spring at a cut, and `energy` sums the ranks' balances in rank order:
/// the terms of one process, summed in another order. The running sums (work, dissipation, the
/// start) stay with rank 0 when a scene is cut, and come back summed when it is gathered.
///
/// Checkpoints (`save_checkpoint`, `load_distributed`): the whole scene gathered to rank 0 and
/// written as one process writes it (io/checkpoint.hpp), so a file written on any rank count
/// resumes on any other, or in one process.
#pragma once

#include <floe/core/error.hpp>
#include <floe/io/checkpoint.hpp>
#include <floe/mpi/bond_copies.hpp>
#include <floe/mpi/communicator.hpp>
#include <floe/mpi/energy_sum.hpp>
#include <floe/mpi/halo.hpp>
#include <floe/mpi/id_order_sum.hpp>
#include <floe/mpi/parts.hpp>
#include <floe/mpi/plan.hpp>
#include <floe/mpi/rcb.hpp>
#include <floe/parallel/ghosts.hpp>
#include <floe/parallel/rcb.hpp>
#include <floe/simulation.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <limits>
#include <stdexcept>
#include <span>
#include <string>
#include <utility>
#include <vector>

namespace floe::mpi {

template <class Model>
class distributed_simulation {
public:
    using sim_type = simulation<Model>;
    using dimension = typename sim_type::dimension;
    using scalar = typename sim_type::scalar;
    using store_type = typename sim_type::store_type;
    using bond_store_type = typename sim_type::bond_store_type;
    using springs_type = decltype(std::declval<const sim_type&>().contact_springs());
    static constexpr int D = dimension::dim;
    static constexpr int R = dimension::rot_dim;
    static constexpr int Q = dimension::orient_dim;
    /// Numbers a ghost receives each step: position, velocity, spin, orientation.
    static constexpr int ghost_width = halo<store_type>::width;

    /// Cuts `whole` (the same scene on every rank of `comm`, as built or as read from a
    /// checkpoint, its particles in increasing stable id) into one part per rank and keeps this
    /// rank's (see the file comment); `margin`, m: how far a particle may move between two cuts.
    /// Throws `floe::invalid_argument` on every rank for an empty scene, one whose particles are
    /// not in stable-id order, a bad margin, or more ranks than the scene has room for (a part
    /// without a particle).
    distributed_simulation(const communicator& comm, sim_type whole, double margin)
        : comm_(comm), local_(std::move(whole)) {
        local_.set_skin(local_.skin()); // every part lists its pairs with the whole scene's skin
        plan_ = parts::make_plan(comm_, local_, margin);
        const auto& p = local_.particles();
        std::vector<std::uint8_t> kept(p.size(), 0), owned(p.size(), 0);
        for (const std::uint32_t i : plan_.local) kept[i] = 1;
        for (std::size_t m = 0; m < plan_.local.size(); ++m) owned[plan_.local[m]] = plan_.owner[m] == comm_.rank();
        const auto& bs = local_.bonds();
        for (std::size_t b = 0; b < bs.size(); ++b) // the bonds keep_particles keeps, and their places
            if (kept[bs.first()[b]] != 0 && kept[bs.second()[b]] != 0) bond_key_.push_back(b);
        for (const auto& r : local_.breaks()) // each earlier break logged by one rank
            if (owned[p.index_of(r.first)] != 0) logged_.push_back(r);
        local_.keep_particles(plan_.local);
        breaks_seen_ = local_.breaks().size();
        local_.set_threads(1);
        guard_every_ = local_.guard(); // run collectively in the step's hook instead
        local_.set_guard(0);
        if constexpr (sim_type::tracks_energy)
            if (comm_.rank() != 0) { // the ledger's running sums stay with rank 0 alone
                auto t = local_.energy_totals();
                t.balance = {};
                t.power_prev = 0.0;
                local_.set_energy_totals(t);
            }
        restart_plan();
    }

    /// This rank's simulation: its owned particles and its ghosts.
    [[nodiscard]] sim_type& local() noexcept { return local_; }
    [[nodiscard]] const sim_type& local() const noexcept { return local_; }
    /// Local indices of the particles this rank owns, increasing.
    [[nodiscard]] std::span<const std::uint32_t> owned() const noexcept { return plan_.owned; }
    /// This rank's box, and every rank's.
    [[nodiscard]] const parallel::box<D>& box() const noexcept { return plan_.boxes[std::size_t(comm_.rank())]; }
    [[nodiscard]] const std::vector<parallel::box<D>>& boxes() const noexcept { return plan_.boxes; }
    /// The reach of the ghosts, m (margin included).
    [[nodiscard]] double reach() const noexcept { return plan_.reach; }
    /// Ghosts this rank keeps, and the numbers it sends and receives each step.
    [[nodiscard]] std::size_t ghost_count() const noexcept { return local_.particles().size() - plan_.owned.size(); }
    [[nodiscard]] std::size_t values_sent_per_step() const noexcept { return halo_.values_sent(); }

    /// Wall seconds this rank spent in the ghost exchange so far (packing, messages, waiting,
    /// unpacking), and the exchanges done.
    [[nodiscard]] double exchange_seconds() const noexcept { return halo_.seconds(); }
    [[nodiscard]] std::uint64_t exchanges() const noexcept { return halo_.exchanges(); }
    /// Messages this rank sends a step.
    [[nodiscard]] std::size_t messages_per_step() const noexcept { return halo_.messages(); }
    /// Cuts made after the set-up (`redistribute`), the wall seconds this rank spent in them, and
    /// the bytes it sent in them.
    [[nodiscard]] std::uint64_t redistributions() const noexcept { return redistributions_; }
    [[nodiscard]] double redistribute_seconds() const noexcept { return redistribute_seconds_; }
    [[nodiscard]] std::uint64_t redistribute_bytes() const noexcept { return redistribute_bytes_; }

    /// Wall seconds this rank spent summing the fields' totals over the ranks (a wall's load:
    /// mpi/id_order_sum.hpp), and the rows it sent for them.
    [[nodiscard]] double field_sum_seconds() const noexcept { return field_sum_seconds_; }
    [[nodiscard]] std::uint64_t field_sum_rows() const noexcept { return field_sum_rows_; }

    /// Whether the parts are cut again when a particle has moved a quarter of the margin (the
    /// default); off, such a run stops at half the margin with an error, as a static cut must.
    void set_migration(bool on) noexcept { migrate_ = on; }
    /// Cuts the parts again every `every` steps at which the heaviest part's weight (1 + its
    /// bonds, per particle) exceeds `limit` times the mean (limit 0: never, the default).
    /// Throws `floe::invalid_argument` for a limit that is not 0 or >= 1, or every = 0.
    void set_rebalance(double limit, std::size_t every = 1000) {
        if (!(limit == 0.0 || limit >= 1.0) || !std::isfinite(limit))
            throw invalid_argument("rebalance limit must be 0 (off) or a finite number >= 1, got " +
                                   floe::detail::format_value(limit));
        if (every == 0) throw invalid_argument("rebalance interval must be at least 1 step");
        rebalance_limit_ = limit;
        rebalance_every_ = every;
    }

    /// A debug mode: every `every` steps (0: never, the default), every rank's copy of each bond
    /// (a bond across two parts is kept and computed by both) is compared with every other
    /// rank's, bit for bit; a difference stops every rank with an error naming the bond
    /// (`check_shared_bonds`). Costs an all-gather of every rank's bonds.
    void set_bond_check(std::size_t every) noexcept { bond_check_every_ = every; }
    /// The comparison of `set_bond_check` now (collective): throws `floe::mpi::error` on every
    /// rank when two ranks' copies of a bond differ in any bit of its history or state.
    void check_shared_bonds() const { compare_bond_copies(comm_, local_, bond_key_); }

    /// Advances `n` steps on every rank (collective: every rank calls it with the same n).
    /// The step's guard (`simulation::set_guard` of the whole scene) runs over all ranks: when it
    /// trips on one, every rank throws the same `floe::simulation_error`.
    void step(std::size_t n = 1) {
        for (; n > 0; --n) { // one at a time: a cut comes between two steps
            part_hook hook{this, id_order_sum(comm_, plan_.is_owned, &field_sum_seconds_, &field_sum_rows_)};
            local_.step_with(1, hook);
            if (bond_check_every_ != 0 && local_.step_count() % bond_check_every_ == 0) check_shared_bonds();
            if (due_ || (rebalance_limit_ != 0.0 && local_.step_count() % rebalance_every_ == 0 && imbalanced()))
                redistribute();
        }
    }
    /// The guard's test on every rank's particles (collective): throws the same
    /// `floe::simulation_error` on every rank when it fails on any (the lowest such rank's).
    void check() const {
        std::string what;
        std::uint64_t step = 0;
        std::uint32_t who = 0;
        try {
            local_.check();
        } catch (const simulation_error& e) {
            what = e.what();
            step = e.step();
            who = e.particle();
        }
        const int root = comm_.first_rank_where(!what.empty());
        if (root < 0) return;
        comm_.broadcast(what, root);
        detail::check(MPI_Bcast(&step, 1, MPI_UINT64_T, root, comm_.handle()), "MPI_Bcast (guard)");
        detail::check(MPI_Bcast(&who, 1, MPI_UINT32_T, root, comm_.handle()), "MPI_Bcast (guard)");
        throw simulation_error(what, step, who);
    }
    /// The communicator the parts are spread over.
    [[nodiscard]] const communicator& comm() const noexcept { return comm_; }
    /// Whether the particle at local index i is owned here.
    [[nodiscard]] bool is_owned(std::size_t i) const noexcept { return plan_.is_owned[i] != 0; }

    /// Cuts the parts again now (collective; see `redistribute`).
    void rebalance() { redistribute(); }
    /// Cuts the parts again from the particles' current places and weights and moves each
    /// particle, bond and contact spring to the ranks that need them (collective; the file
    /// comment). The step's bits do not change.
    void redistribute() {
        const double t0 = MPI_Wtime();
        const auto& p = local_.particles();
        const auto& bs = local_.bonds();
        const int ranks = comm_.size();
        const std::size_t no = plan_.owned.size(), nl = p.size();
        // the new cut, from the owned particles and their weights
        std::array<std::vector<double>, std::size_t(D)> x;
        std::array<std::span<const double>, std::size_t(D)> xs;
        for (int c = 0; c < D; ++c) {
            auto& xc = x[std::size_t(c)];
            for (const std::uint32_t i : plan_.owned) xc.push_back(double(p.x(c)[i]));
            xs[std::size_t(c)] = xc;
        }
        std::vector<std::uint32_t> slot(nl, none);
        for (std::size_t m = 0; m < no; ++m) slot[plan_.owned[m]] = std::uint32_t(m);
        const std::vector<std::uint64_t> w = owned_weights(slot);
        double longest = 0.0;
        for (std::size_t b = 0; b < bs.size(); ++b)
            if (bs.alive()[b] != 0 && slot[bs.first()[b]] != none)
                longest = std::max(longest, parts::bond_length(p, bs.first()[b], bs.second()[b]));
        longest = comm_.max(longest);
        const double r_max = comm_.max(double(p.max_radius()));
        const auto part = rcb_partition<D>(comm_, xs, w, ranks);
        parts::require_weights(part, comm_.sum(no));
        const double reach = parallel::ghost_reach(r_max, double(local_.skin()), longest) + plan_.margin;
        // which ranks need each local particle (owned and ghosts: a bond's or pair's far end),
        // among the ranks whose box is near this rank's particles at all
        std::array<std::vector<double>, std::size_t(D)> xl;
        std::array<std::span<const double>, std::size_t(D)> xls;
        for (int c = 0; c < D; ++c) {
            xl[std::size_t(c)].assign(p.x(c).begin(), p.x(c).end());
            xls[std::size_t(c)] = xl[std::size_t(c)];
        }
        const std::vector<int> near = parallel::parts_near<D>(part.boxes, xls, reach);
        const std::size_t nn = near.size();
        std::vector<std::uint8_t> need(nl * nn); // by local particle, then by near rank
        for (std::size_t i = 0; i < nl; ++i) {
            const auto xi = position(p, i);
            for (std::size_t k = 0; k < nn; ++k)
                need[i * nn + k] = part.boxes[std::size_t(near[k])].distance(xi) <= reach;
        }
        const auto needs = [&](std::size_t i, std::size_t k) { return need[i * nn + k] != 0; };
        std::vector<piece> out;
        for (int q = 0; q < ranks; ++q) out.emplace_back(empty_store(), local_.fields().empty_like());
        std::vector<std::vector<std::uint32_t>> rows(static_cast<std::size_t>(ranks));
        for (std::size_t m = 0; m < no; ++m)
            for (std::size_t k = 0; k < nn; ++k)
                if (needs(plan_.owned[m], k)) {
                    rows[std::size_t(near[k])].push_back(plan_.owned[m]);
                    out[std::size_t(near[k])].owner.push_back(part.part[m]);
                }
        for (int q = 0; q < ranks; ++q) {
            out[std::size_t(q)].particles.append(p, rows[std::size_t(q)]);
            out[std::size_t(q)].fields.append(local_.fields(), rows[std::size_t(q)]);
        }
        // the bonds this rank answers for (first particle owned): intact ones to every rank that
        // keeps both particles, broken ones (and the records) to the new owner of the first
        for (std::size_t b = 0; b < bs.size(); ++b) {
            const std::uint32_t i = bs.first()[b], j = bs.second()[b];
            if (slot[i] == none) continue;
            if (bs.alive()[b] == 0) {
                out[std::size_t(part.part[slot[i]])].bonds.push(bs, b, bond_key_[b], p.ids()[i], p.ids()[j]);
                continue;
            }
            for (std::size_t k = 0; k < nn; ++k)
                if (needs(i, k) && needs(j, k))
                    out[std::size_t(near[k])].bonds.push(bs, b, bond_key_[b], p.ids()[i], p.ids()[j]);
        }
        for (std::size_t k = 0; k < detached_.size(); ++k)
            out[std::size_t(part.part[slot[p.index_of(detached_.a[k])]])].bonds.push(detached_, k);
        // the springs of the pairs whose lower-id particle is owned here
        local_.contact_springs().for_each([&](particle_id a, particle_id b, const auto& xi) {
            const std::size_t ia = p.index_of(a), ib = p.index_of(b);
            if (slot[ia] == none) return;
            for (std::size_t k = 0; k < nn; ++k)
                if (needs(ia, k) && needs(ib, k)) out[std::size_t(near[k])].push_spring(a, b, xi);
        });
        // the breaks seen so far stay with the rank that logs them
        for (std::size_t k = breaks_seen_; k < local_.breaks().size(); ++k) {
            const auto& r = local_.breaks()[k];
            if (plan_.is_owned[p.index_of(r.first)] != 0) logged_.push_back(r);
        }
        collectively([&] {
            const std::vector<piece> in = swap(out);
            take(in, std::vector<bond::break_record>{});
        });
        plan_.boxes = part.boxes;
        plan_.reach = reach;
        breaks_seen_ = 0;
        restart_plan();
        due_ = false;
        ++redistributions_;
        redistribute_seconds_ += MPI_Wtime() - t0;
    }

public:
    /// Numbers `fn(local index, out)` writes for each owned particle (K of them), gathered from
    /// every rank and put in stable-id order: on every rank, `out[id * K + k]` for the ids below
    /// the whole scene's id count (collective).
    template <int K, class Fn>
    [[nodiscard]] std::vector<double> gather_by_id(Fn&& fn) const {
        return gather_by_id<K>(fn, [](particle_id) { return true; });
    }
    /// The same for the owned particles whose id `wanted(id)` is true (the others stay 0).
    template <int K, class Fn, class Wanted>
    [[nodiscard]] std::vector<double> gather_by_id(Fn&& fn, Wanted&& wanted) const {
        const auto& p = local_.particles();
        std::vector<double> mine;
        mine.reserve(plan_.owned.size() * std::size_t(K + 1));
        for (const std::uint32_t i : plan_.owned) {
            if (!wanted(p.ids()[i])) continue;
            std::array<double, std::size_t(K)> v{};
            fn(std::size_t(i), v);
            mine.push_back(double(p.ids()[i]));
            mine.insert(mine.end(), v.begin(), v.end());
        }
        const std::vector<double> all = all_gather(mine);
        std::vector<double> out(plan_.id_count * std::size_t(K), 0.0);
        for (std::size_t r = 0; r + std::size_t(K) < all.size(); r += std::size_t(K + 1)) {
            const auto id = std::size_t(all[r]);
            for (int k = 0; k < K; ++k) out[id * std::size_t(K) + std::size_t(k)] = all[r + 1 + std::size_t(k)];
        }
        return out;
    }

    /// Every rank's breaks, each logged once (by the owner of the bond's first particle when it
    /// broke), in the order one process logs them: by step, then by the pair's stable ids
    /// (collective).
    [[nodiscard]] std::vector<bond::break_record> breaks() const {
        const auto& p = local_.particles();
        std::vector<double> mine;
        const auto add = [&](const bond::break_record& b) {
            mine.insert(mine.end(), {b.time, double(b.step), double(b.first), double(b.second), double(int(b.mode)),
                                     b.sigma, b.tau, b.position[0], b.position[1], b.position[2]});
        };
        for (const auto& b : logged_) add(b);
        for (std::size_t k = breaks_seen_; k < local_.breaks().size(); ++k)
            if (plan_.is_owned[p.index_of(local_.breaks()[k].first)] != 0) add(local_.breaks()[k]);
        const std::vector<double> all = all_gather(mine);
        std::vector<bond::break_record> out;
        for (std::size_t r = 0; r + 9 < all.size(); r += 10)
            out.push_back({all[r], std::uint64_t(all[r + 1]), particle_id(all[r + 2]), particle_id(all[r + 3]),
                           bond::break_mode(int(all[r + 4])), all[r + 5], all[r + 6], {all[r + 7], all[r + 8], all[r + 9]}});
        std::stable_sort(out.begin(), out.end(), [](const bond::break_record& a, const bond::break_record& b) {
            if (a.step != b.step) return a.step < b.step;
            return a.first != b.first ? a.first < b.first : a.second < b.second;
        });
        return out;
    }

    /// The whole scene's energy ledger (core/energy.hpp; a model with `floe::track_energy`),
    /// collective: each rank's balance of the terms it answers for (sim/energy_ledger.hpp: its
    /// owned particles, the pairs and bonds whose lower-id particle it owns), summed over the
    /// ranks in rank order. The same terms as one process, summed in another order.
    [[nodiscard]] energy_balance energy()
        requires(sim_type::tracks_energy)
    {
        return sum_in_rank_order(comm_, local_.energy());
    }
    /// Restarts the ledger on every rank at the current state (collective).
    void reset_energy()
        requires(sim_type::tracks_energy)
    {
        local_.reset_energy();
    }

    /// Bonds over all ranks, intact and broken, each counted once (collective).
    [[nodiscard]] std::uint64_t bond_count() const { return comm_.sum(answered_bonds(false)); }
    /// Intact bonds over all ranks (collective).
    [[nodiscard]] std::uint64_t intact_bond_count() const { return comm_.sum(answered_bonds(true)); }

    /// The whole scene as one process holds it now, on rank 0 (collective; the other ranks get
    /// their part back unchanged): its particles in stable-id order, every bond in the scene's
    /// bond order, the contacts' springs, the fields' state, the break log, the guard.
    [[nodiscard]] sim_type gather_whole() const { return gather(false); }
    /// The same on every rank (collective): what a program that measures the whole scene
    /// between steps (examples/ice_structure.cpp) reads on every rank, so that every rank takes
    /// the same decisions. Each rank sends its part to every other.
    [[nodiscard]] sim_type gather_whole_everywhere() const { return gather(true); }

private:
    [[nodiscard]] sim_type gather(bool everywhere) const {
        const auto& p = local_.particles();
        const auto& bs = local_.bonds();
        piece mine(empty_store(), local_.fields().empty_like());
        mine.owner.assign(plan_.owned.size(), 0);
        mine.particles.append(p, plan_.owned);
        mine.fields.append(local_.fields(), plan_.owned);
        for (std::size_t b = 0; b < bs.size(); ++b)
            if (plan_.is_owned[bs.first()[b]] != 0)
                mine.bonds.push(bs, b, bond_key_[b], p.ids()[bs.first()[b]], p.ids()[bs.second()[b]]);
        for (std::size_t k = 0; k < detached_.size(); ++k) mine.bonds.push(detached_, k);
        local_.contact_springs().for_each([&](particle_id a, particle_id b, const auto& xi) {
            if (plan_.is_owned[p.index_of(a)] != 0) mine.push_spring(a, b, xi);
        });
        std::vector<piece> out;
        for (int q = 0; q < comm_.size(); ++q)
            out.push_back(q == 0 || everywhere ? mine : piece(empty_store(), local_.fields().empty_like()));
        auto log = breaks();
        sim_type whole = local_;
        collectively([&] {
            const std::vector<piece> in = swap(out);
            if (comm_.rank() != 0 && !everywhere) return;
            assembled a = assemble(in);
            install(whole, std::move(a), std::move(log));
            whole.set_guard(guard_every_);
        });
        if constexpr (sim_type::tracks_energy) { // the ledger's running sums of all ranks
            auto t = local_.energy_totals();
            t.balance = sum_in_rank_order(comm_, t.balance);
            const double power[] = {t.power_prev};
            t.power_prev = comm_.sum_in_rank_order(power)[0];
            whole.set_energy_totals(t);
        }
        return whole;
    }

public:
    /// Writes the whole scene (`gather_whole`) and `extra` to `path` with `note`, as one process
    /// writes its checkpoint (io/checkpoint.hpp), from rank 0 (collective): the file resumes on
    /// any rank count (`load_distributed`) or in one process (`io::load_checkpoint`). A failure
    /// to write throws the same `io::checkpoint_error` on every rank.
    template <class... Extra>
    void save_checkpoint(const std::filesystem::path& path, const io::checkpoint_note& note, const Extra&... extra) const {
        const sim_type whole = gather_whole();
        std::string what;
        if (comm_.rank() == 0) {
            try {
                io::save_checkpoint(path, note, whole, extra...);
            } catch (const std::exception& e) {
                what = e.what();
                if (what.empty()) what = "checkpoint " + path.string() + " could not be written";
            }
        }
        comm_.broadcast(what, 0);
        if (!what.empty()) throw io::checkpoint_error(what);
    }

private:
    static constexpr std::uint32_t none = 0xffffffffu;

    using plan = parts::plan<D>;

    /// The step's hook (`simulation::step_with`): the ghosts brought up to date between the drift
    /// and the forces, the fields' totals summed over the ranks in stable-id order.
    struct part_hook {
        distributed_simulation* self;
        id_order_sum sum;
        void operator()(store_type& p) { self->between_drift_and_forces(p); }
        [[nodiscard]] id_order_sum& field_sum() noexcept { return sum; }
    };
    void between_drift_and_forces(store_type& p) {
        halo_.exchange(comm_, p);
        check_margin(p);
        if (guard_every_ != 0 && (local_.step_count() + 1) % guard_every_ == 0) check();
    }

    using bond_records = parts::bond_records<sim_type>;
    using piece = parts::piece<sim_type>;
    using assembled = parts::assembled<sim_type>;

    /// Runs `fn` on every rank; where it throws on any, every rank throws `mpi::error` with the
    /// lowest such rank's message, so no rank is left waiting in the next collective call.
    template <class Fn>
    void collectively(Fn&& fn) const {
        std::string what;
        try {
            fn();
        } catch (const std::exception& e) {
            what = e.what();
            if (what.empty()) what = "an error";
        }
        const int root = comm_.first_rank_where(!what.empty());
        if (root < 0) return;
        comm_.broadcast(what, root);
        throw error("distributed_simulation: " + what + " (on rank " + std::to_string(root) + ")");
    }

    [[nodiscard]] store_type empty_store() const { return parts::empty_like(local_.particles()); }
    [[nodiscard]] assembled assemble(const std::vector<piece>& in) const {
        return parts::assemble<sim_type>(in, local_.particles(), local_.fields());
    }
    /// Gives `sim` the part `a` and the break log `log`.
    static void install(sim_type& sim, assembled a, std::vector<bond::break_record> log) {
        if constexpr (sim_type::has_fields)
            sim.replace_part(std::move(a.particles), std::move(a.bonds), a.springs, std::move(log), a.fields);
        else
            sim.replace_part(std::move(a.particles), std::move(a.bonds), a.springs, std::move(log));
    }

    /// Installs this rank's new part from the pieces it received.
    void take(const std::vector<piece>& in, std::vector<bond::break_record> log) {
        assembled a = assemble(in);
        bond_key_ = std::move(a.keys);
        detached_ = std::move(a.detached);
        plan_.owner = std::move(a.owner);
        install(local_, std::move(a), std::move(log));
    }

    /// Every rank's pieces for this one (collective: one all-to-all of their bytes).
    [[nodiscard]] std::vector<piece> swap(const std::vector<piece>& out) const {
        return parts::exchange<sim_type>(comm_, out, local_.particles(), local_.fields(), redistribute_bytes_);
    }

    /// After a cut: the owned particles, the ghost lists, the buffers and the places the margin
    /// is measured from, from the local particles' owners (`plan_.owner`).
    void restart_plan() {
        const auto& p = local_.particles();
        const int ranks = comm_.size(), me = comm_.rank();
        plan_.owned.clear();
        plan_.is_owned.assign(p.size(), 0);
        std::vector<std::vector<std::uint32_t>> send(static_cast<std::size_t>(ranks)), recv(static_cast<std::size_t>(ranks));
        origin_.clear();
        std::array<std::vector<double>, std::size_t(D)> x;
        std::array<std::span<const double>, std::size_t(D)> xs;
        for (int c = 0; c < D; ++c) {
            for (std::size_t i = 0; i < p.size(); ++i)
                if (plan_.owner[i] == me) x[std::size_t(c)].push_back(double(p.x(c)[i]));
            xs[std::size_t(c)] = x[std::size_t(c)];
        }
        const std::vector<int> near = parallel::parts_near<D>(plan_.boxes, xs, plan_.reach); // of the owned
        for (std::size_t i = 0; i < p.size(); ++i) {
            const int q = plan_.owner[i];
            if (q != me) {
                recv[std::size_t(q)].push_back(std::uint32_t(i));
                continue;
            }
            plan_.owned.push_back(std::uint32_t(i));
            plan_.is_owned[i] = 1;
            const auto xi = position(p, i);
            for (int c = 0; c < D; ++c) origin_.push_back(xi[std::size_t(c)]);
            for (const int r : near)
                if (r != me && plan_.boxes[std::size_t(r)].distance(xi) <= plan_.reach)
                    send[std::size_t(r)].push_back(std::uint32_t(i));
        }
        halo_.reset(std::move(send), std::move(recv));
        plan_.local.clear();
        if constexpr (sim_type::tracks_energy) local_.set_counted_rows(plan_.is_owned); // each term on one rank
    }

    [[nodiscard]] static std::array<double, std::size_t(D)> position(const store_type& p, std::size_t i) {
        std::array<double, std::size_t(D)> x;
        for (int c = 0; c < D; ++c) x[std::size_t(c)] = double(p.x(c)[i]);
        return x;
    }

    /// 1 + the intact bonds of each owned particle (`slot`: its number among the owned, by local index).
    [[nodiscard]] std::vector<std::uint64_t> owned_weights(const std::vector<std::uint32_t>& slot) const {
        const auto& bs = local_.bonds();
        std::vector<std::uint64_t> w(plan_.owned.size(), 1);
        for (std::size_t b = 0; b < bs.size(); ++b) {
            if (bs.alive()[b] == 0) continue;
            if (slot[bs.first()[b]] != none) ++w[slot[bs.first()[b]]];
            if (slot[bs.second()[b]] != none) ++w[slot[bs.second()[b]]];
        }
        return w;
    }
    /// Whether the heaviest part exceeds the rebalance limit times the mean (collective).
    [[nodiscard]] bool imbalanced() const {
        std::vector<std::uint32_t> slot(local_.particles().size(), none);
        for (std::size_t m = 0; m < plan_.owned.size(); ++m) slot[plan_.owned[m]] = std::uint32_t(m);
        std::uint64_t mine = 0;
        for (const std::uint64_t v : owned_weights(slot)) mine += v;
        const double heaviest = comm_.max(double(mine));
        const double mean = double(comm_.sum(mine)) / double(comm_.size());
        return heaviest > rebalance_limit_ * mean;
    }
    /// Bonds this rank answers for: those whose first particle it owns, and its broken records.
    [[nodiscard]] std::uint64_t answered_bonds(bool intact_only) const {
        const auto& bs = local_.bonds();
        std::uint64_t n = intact_only ? 0 : detached_.size();
        for (std::size_t b = 0; b < bs.size(); ++b)
            if (plan_.is_owned[bs.first()[b]] != 0 && (!intact_only || bs.alive()[b] != 0)) ++n;
        return n;
    }


    /// Every rank stops with the same error when a particle anywhere has moved more than half the
    /// margin since the last cut; with migration on, a particle that has moved a quarter of it
    /// makes the next cut due (after this step).
    void check_margin(const store_type& p) {
        const auto moved2 = [&](std::size_t m) {
            double d2 = 0.0;
            for (int c = 0; c < D; ++c) {
                const double d = double(p.x(c)[plan_.owned[m]]) - origin_[m * std::size_t(D) + std::size_t(c)];
                d2 += d * d;
            }
            return d2;
        };
        double worst = 0.0; // a loop without branches first: the common case finds nothing
        for (std::size_t m = 0; m < plan_.owned.size(); ++m) worst = std::max(worst, moved2(m));
        const double most = comm_.max(worst), half = 0.5 * plan_.margin, quarter = 0.25 * plan_.margin;
        if (migrate_ && most > quarter * quarter) due_ = true;
        if (most <= half * half) return;
        std::uint32_t who = 0;
        for (std::size_t m = 0; m < plan_.owned.size(); ++m)
            if (moved2(m) == worst) {
                who = p.ids()[plan_.owned[m]];
                break;
            }
        const auto [far, id] = comm_.max_at(std::sqrt(worst), who);
        throw invalid_argument("particle " + std::to_string(id) + " moved " + floe::detail::format_value(far) +
                               " m since the parts were cut, more than half their margin of " +
                               floe::detail::format_value(plan_.margin) + " m" +
                               (migrate_ ? std::string(" within one step (the parts are cut again when a particle has "
                                                       "moved a quarter of it): give a larger margin")
                                         : std::string(": the parts are not cut again (set_migration(false)); give a "
                                                       "larger margin or let them be cut")));
    }

    /// Every rank's `mine`, in rank order (collective).
    [[nodiscard]] std::vector<double> all_gather(const std::vector<double>& mine) const { return comm_.all_gather(mine); }

    communicator comm_;
    sim_type local_;
    plan plan_;
    std::vector<double> origin_;              // owned particles' positions at the last cut
    std::vector<std::uint64_t> bond_key_;     // each local bond's place in the whole scene's bond order
    bond_records detached_;                   // broken bonds answered for here, not in the store
    std::vector<bond::break_record> logged_;  // breaks logged here before the last cut
    std::size_t breaks_seen_ = 0;             // local breaks before that are in logged_ (or another rank's)
    bool migrate_ = true, due_ = false;
    double rebalance_limit_ = 0.0;
    std::size_t rebalance_every_ = 1000;
    std::size_t bond_check_every_ = 0;
    std::uint64_t redistributions_ = 0;
    mutable std::uint64_t redistribute_bytes_ = 0; // counted by every exchange of parts
    double redistribute_seconds_ = 0.0;
    double field_sum_seconds_ = 0.0;
    std::uint64_t field_sum_rows_ = 0;
    std::size_t guard_every_ = 0;
    halo<store_type> halo_;
};

/// Reads the checkpoint at `path` (written by `distributed_simulation::save_checkpoint` on any
/// rank count, or by one process) into `whole` (a simulation of the same model, built as the
/// scene was; its state is replaced) and `extra` on every rank of `comm`, and cuts it over the
/// ranks with `margin` (collective). A file that any rank cannot read stops every rank with the
/// same `io::checkpoint_error`.
template <class Model, class... Extra>
[[nodiscard]] distributed_simulation<Model> load_distributed(const communicator& comm, const std::filesystem::path& path,
                                                             simulation<Model> whole, double margin, Extra&... extra) {
    std::string what;
    try {
        io::load_checkpoint(path, whole, extra...);
    } catch (const std::exception& e) {
        what = e.what();
        if (what.empty()) what = "checkpoint " + path.string() + " could not be read";
    }
    const int bad = comm.first_rank_where(!what.empty());
    if (bad >= 0) {
        comm.broadcast(what, bad);
        throw io::checkpoint_error(what + (comm.size() > 1 ? " (on rank " + std::to_string(bad) + ")" : std::string()));
    }
    return distributed_simulation<Model>(comm, std::move(whole), margin);
}

} // namespace floe::mpi
