// SPDX-License-Identifier: MIT
/// @file
/// `floe::mpi::distributed_simulation<Model>`: one `floe::simulation<Model>` per rank over its
/// part of a scene, stepped so that every rank count gives the bits of one process (the reasons:
/// docs/parallel.md).
///
/// Set-up. Every rank builds the whole scene the same way and hands it over before its first
/// step. The scene is cut into one box per rank by recursive bisection (parallel/rcb.hpp), each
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
/// Static: the parts are cut once. That holds while no particle has moved more than half the
/// margin from where it was at the set-up (then every partner an owned particle can have is
/// within the reach); each step checks it over all ranks and stops every rank with one error
/// when it fails. Moving particles between ranks (migration) is not done yet, so the margin must
/// cover the run: a lab test's specimen moves a few millimetres before it fails.
#pragma once

#include <floe/core/error.hpp>
#include <floe/mpi/communicator.hpp>
#include <floe/parallel/ghosts.hpp>
#include <floe/parallel/rcb.hpp>
#include <floe/simulation.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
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
    static constexpr int D = dimension::dim;
    static constexpr int R = dimension::rot_dim;
    static constexpr int Q = dimension::orient_dim;
    /// Numbers a ghost receives each step: position, velocity, spin, orientation.
    static constexpr int ghost_width = 2 * D + R + Q;

    /// Cuts `whole` (the same scene on every rank of `comm`, not stepped yet) into one part per
    /// rank and keeps this rank's (see the file comment); `margin`, m: how far a particle may
    /// move before the parts no longer hold its pairs. Throws `floe::invalid_argument` on every
    /// rank for a stepped or empty scene, a bad margin, or more ranks than the scene has room
    /// for (a part without a particle).
    distributed_simulation(const communicator& comm, sim_type whole, double margin)
        : comm_(comm), plan_(make_plan(comm, whole, margin)), local_(std::move(whole)) {
        local_.keep_particles(plan_.local);
        local_.set_threads(1);
        guard_every_ = local_.guard(); // run collectively in the step's hook instead
        local_.set_guard(0);
        const auto& p = local_.particles();
        for (const std::uint32_t i : plan_.owned)
            for (int c = 0; c < D; ++c) origin_.push_back(double(p.x(c)[i]));
        for (std::size_t q = 0; q < plan_.send.size(); ++q) {
            send_buf_.emplace_back(plan_.send[q].size() * std::size_t(ghost_width));
            recv_buf_.emplace_back(plan_.recv[q].size() * std::size_t(ghost_width));
        }
    }

    /// This rank's simulation: its owned particles and its ghosts.
    [[nodiscard]] sim_type& local() noexcept { return local_; }
    [[nodiscard]] const sim_type& local() const noexcept { return local_; }
    /// Local indices of the particles this rank owns, increasing.
    [[nodiscard]] std::span<const std::uint32_t> owned() const noexcept { return plan_.owned; }
    /// This rank's box.
    [[nodiscard]] const parallel::box<D>& box() const noexcept { return plan_.box; }
    /// The reach of the ghosts, m (margin included).
    [[nodiscard]] double reach() const noexcept { return plan_.reach; }
    /// Ghosts this rank keeps, and the numbers it sends and receives each step.
    [[nodiscard]] std::size_t ghost_count() const noexcept { return plan_.local.size() - plan_.owned.size(); }
    [[nodiscard]] std::size_t values_sent_per_step() const noexcept {
        std::size_t n = 0;
        for (const auto& s : plan_.send) n += s.size() * std::size_t(ghost_width);
        return n;
    }

    /// Wall seconds this rank spent in the ghost exchange so far (packing, messages, waiting,
    /// unpacking), and the exchanges done.
    [[nodiscard]] double exchange_seconds() const noexcept { return exchange_seconds_; }
    [[nodiscard]] std::uint64_t exchanges() const noexcept { return exchanges_; }
    /// Messages this rank sends a step.
    [[nodiscard]] std::size_t messages_per_step() const noexcept {
        std::size_t n = 0;
        for (const auto& q : plan_.send) n += !q.empty();
        return n;
    }

    /// Advances `n` steps on every rank (collective: every rank calls it with the same n).
    /// The step's guard (`simulation::set_guard` of the whole scene) runs over all ranks: when it
    /// trips on one, every rank throws the same `floe::simulation_error`.
    void step(std::size_t n = 1) {
        local_.step_with(n, [this](store_type& p) {
            exchange(p);
            check_margin(p);
            if (guard_every_ != 0 && (local_.step_count() + 1) % guard_every_ == 0) check();
        });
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
        std::vector<char> text(what.begin(), what.end());
        std::uint64_t length = text.size();
        detail::check(MPI_Bcast(&length, 1, MPI_UINT64_T, root, comm_.handle()), "MPI_Bcast (guard)");
        text.resize(length);
        detail::check(MPI_Bcast(text.data(), int(length), MPI_CHAR, root, comm_.handle()), "MPI_Bcast (guard)");
        detail::check(MPI_Bcast(&step, 1, MPI_UINT64_T, root, comm_.handle()), "MPI_Bcast (guard)");
        detail::check(MPI_Bcast(&who, 1, MPI_UINT32_T, root, comm_.handle()), "MPI_Bcast (guard)");
        throw simulation_error(std::string(text.begin(), text.end()), step, who);
    }
    /// The communicator the parts are spread over.
    [[nodiscard]] const communicator& comm() const noexcept { return comm_; }
    /// Whether the particle at local index i is owned here.
    [[nodiscard]] bool is_owned(std::size_t i) const noexcept { return plan_.is_owned[i] != 0; }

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

    /// Every rank's breaks, each logged once (by the owner of the bond's first particle), in the
    /// order one process logs them: by step, then by the pair's stable ids (collective).
    [[nodiscard]] std::vector<bond::break_record> breaks() const {
        const auto& p = local_.particles();
        std::vector<double> mine;
        for (const auto& b : local_.breaks()) {
            const std::size_t i = p.index_of(b.first);
            if (!plan_.is_owned[i]) continue;
            mine.insert(mine.end(), {b.time, double(b.step), double(b.first), double(b.second), double(int(b.mode)),
                                     b.sigma, b.tau, b.position[0], b.position[1], b.position[2]});
        }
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

private:
    struct plan {
        std::vector<std::uint32_t> local;             // whole-scene indices kept here, increasing
        std::vector<std::uint32_t> owned;             // local indices of the owned ones
        std::vector<std::uint8_t> is_owned;           // by local index
        std::vector<std::vector<std::uint32_t>> send; // by rank: owned local indices it keeps as ghosts
        std::vector<std::vector<std::uint32_t>> recv; // by rank: local indices of its particles here
        parallel::box<D> box;
        double reach = 0.0;
        double margin = 0.0;
        std::size_t id_count = 0;
    };

    static plan make_plan(const communicator& comm, const sim_type& whole, double margin) {
        if (!std::isfinite(margin) || margin < 0.0)
            throw invalid_argument("decomposition margin must be a finite number >= 0, got " +
                                   floe::detail::format_value(margin));
        if (whole.step_count() != 0)
            throw invalid_argument("distribute a scene before its first step (it has taken " +
                                   std::to_string(whole.step_count()) + ")");
        const auto& p = whole.particles();
        const std::size_t n = p.size();
        if (n == 0) throw invalid_argument("the scene is empty: add particles before distributing it");
        std::array<std::vector<double>, std::size_t(D)> x;
        std::array<std::span<const double>, std::size_t(D)> xs;
        for (int c = 0; c < D; ++c) {
            x[std::size_t(c)].assign(p.x(c).begin(), p.x(c).end());
            xs[std::size_t(c)] = x[std::size_t(c)];
        }
        std::vector<std::uint64_t> w(n, 1);
        double longest = 0.0;
        if constexpr (sim_type::has_bonds) {
            const auto& bs = whole.bonds();
            for (std::size_t b = 0; b < bs.size(); ++b) {
                if (bs.alive()[b] == 0) continue;
                ++w[bs.first()[b]];
                ++w[bs.second()[b]];
                double d2 = 0.0;
                for (std::size_t c = 0; c < std::size_t(D); ++c) {
                    const double d = x[c][bs.second()[b]] - x[c][bs.first()[b]];
                    d2 += d * d;
                }
                longest = std::max(longest, std::sqrt(d2));
            }
        }
        const int ranks = comm.size(), me = comm.rank();
        const auto part = parallel::rcb_partition<D>(xs, w, ranks);
        for (int q = 0; q < ranks; ++q)
            if (part.weight[std::size_t(q)] == 0)
                throw invalid_argument(std::to_string(ranks) + " ranks are more than this scene of " + std::to_string(n) +
                                       " particles can be cut into: part " + std::to_string(q) + " holds none");
        plan out;
        out.margin = margin;
        out.reach = parallel::ghost_reach(double(p.max_radius()), double(whole.skin()), longest) + margin;
        out.box = part.boxes[std::size_t(me)];
        for (const particle_id id : p.ids()) out.id_count = std::max(out.id_count, std::size_t(id) + 1);
        const auto ghosts = parallel::ghost_sets<D>(xs, part, out.reach);
        std::vector<std::uint32_t> keep;
        for (std::size_t i = 0; i < n; ++i)
            if (part.part[i] == me) keep.push_back(std::uint32_t(i));
        keep.insert(keep.end(), ghosts[std::size_t(me)].begin(), ghosts[std::size_t(me)].end());
        std::sort(keep.begin(), keep.end());
        std::vector<std::uint32_t> local_of(n, 0xffffffffu);
        for (std::size_t m = 0; m < keep.size(); ++m) local_of[keep[m]] = std::uint32_t(m);
        out.is_owned.assign(keep.size(), 0);
        for (std::size_t m = 0; m < keep.size(); ++m)
            if (part.part[keep[m]] == me) {
                out.owned.push_back(std::uint32_t(m));
                out.is_owned[m] = 1;
            }
        out.send.resize(std::size_t(ranks));
        out.recv.resize(std::size_t(ranks));
        for (int q = 0; q < ranks; ++q) {
            if (q == me) continue;
            for (const std::uint32_t i : ghosts[std::size_t(q)]) // my particles that q keeps, by index
                if (part.part[i] == me) out.send[std::size_t(q)].push_back(local_of[i]);
            for (const std::uint32_t i : ghosts[std::size_t(me)]) // q's particles I keep, by index
                if (part.part[i] == q) out.recv[std::size_t(q)].push_back(local_of[i]);
        }
        out.local = std::move(keep);
        return out;
    }

    /// The ghosts' state from their owners (see the file comment).
    void exchange(store_type& p) {
        const double t0 = MPI_Wtime();
        const auto pack = [&](std::size_t i, double* out) {
            int k = 0;
            for (int c = 0; c < D; ++c) out[k++] = double(p.x(c)[i]);
            for (int c = 0; c < D; ++c) out[k++] = double(p.v(c)[i]);
            for (int c = 0; c < R; ++c) out[k++] = double(p.omega(c)[i]);
            for (int c = 0; c < Q; ++c) out[k++] = double(p.orientation(c)[i]);
        };
        const auto unpack = [&](std::size_t i, const double* in) {
            int k = 0;
            for (int c = 0; c < D; ++c) p.x(c)[i] = scalar(in[k++]);
            for (int c = 0; c < D; ++c) p.v(c)[i] = scalar(in[k++]);
            for (int c = 0; c < R; ++c) p.omega(c)[i] = scalar(in[k++]);
            for (int c = 0; c < Q; ++c) p.orientation(c)[i] = scalar(in[k++]);
        };
        std::vector<MPI_Request> requests;
        requests.reserve(2 * plan_.send.size());
        constexpr int tag = 71;
        for (std::size_t q = 0; q < plan_.recv.size(); ++q) {
            if (plan_.recv[q].empty()) continue;
            requests.emplace_back();
            detail::check(MPI_Irecv(recv_buf_[q].data(), int(recv_buf_[q].size()), MPI_DOUBLE, int(q), tag,
                                    comm_.handle(), &requests.back()),
                          "MPI_Irecv (ghosts)");
        }
        for (std::size_t q = 0; q < plan_.send.size(); ++q) {
            if (plan_.send[q].empty()) continue;
            for (std::size_t m = 0; m < plan_.send[q].size(); ++m)
                pack(plan_.send[q][m], send_buf_[q].data() + m * std::size_t(ghost_width));
            requests.emplace_back();
            detail::check(MPI_Isend(send_buf_[q].data(), int(send_buf_[q].size()), MPI_DOUBLE, int(q), tag,
                                    comm_.handle(), &requests.back()),
                          "MPI_Isend (ghosts)");
        }
        detail::check(MPI_Waitall(int(requests.size()), requests.data(), MPI_STATUSES_IGNORE), "MPI_Waitall (ghosts)");
        for (std::size_t q = 0; q < plan_.recv.size(); ++q)
            for (std::size_t m = 0; m < plan_.recv[q].size(); ++m)
                unpack(plan_.recv[q][m], recv_buf_[q].data() + m * std::size_t(ghost_width));
        exchange_seconds_ += MPI_Wtime() - t0;
        ++exchanges_;
    }

    /// Every rank stops with the same error when a particle anywhere moved more than half the
    /// margin from its place at the set-up.
    void check_margin(const store_type& p) const {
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
        const double limit = 0.5 * plan_.margin;
        if (!comm_.any(worst > limit * limit)) return;
        std::uint32_t who = 0;
        for (std::size_t m = 0; m < plan_.owned.size(); ++m)
            if (moved2(m) == worst) {
                who = p.ids()[plan_.owned[m]];
                break;
            }
        const auto [far, id] = comm_.max_at(std::sqrt(worst), who);
        throw invalid_argument("particle " + std::to_string(id) + " moved " + floe::detail::format_value(far) +
                               " m from where the decomposition placed it, more than half its margin of " +
                               floe::detail::format_value(plan_.margin) +
                               " m: the parts are cut once (particles do not move between ranks yet); give a "
                               "larger margin");
    }

    /// Every rank's `mine`, in rank order (collective).
    [[nodiscard]] std::vector<double> all_gather(const std::vector<double>& mine) const {
        const int ranks = comm_.size();
        int count = int(mine.size());
        auto counts = std::vector<int>(std::size_t(ranks), 0);
        auto offsets = std::vector<int>(std::size_t(ranks), 0);
        detail::check(MPI_Allgather(&count, 1, MPI_INT, counts.data(), 1, MPI_INT, comm_.handle()), "MPI_Allgather");
        for (int q = 1; q < ranks; ++q) offsets[std::size_t(q)] = offsets[std::size_t(q - 1)] + counts[std::size_t(q - 1)];
        std::vector<double> all(std::size_t(offsets.back() + counts.back()));
        detail::check(MPI_Allgatherv(mine.data(), count, MPI_DOUBLE, all.data(), counts.data(), offsets.data(),
                                     MPI_DOUBLE, comm_.handle()),
                      "MPI_Allgatherv");
        return all;
    }

    communicator comm_;
    plan plan_;
    sim_type local_;
    std::vector<double> origin_; // owned particles' positions at the set-up
    std::size_t guard_every_ = 0;
    double exchange_seconds_ = 0.0;
    std::uint64_t exchanges_ = 0;
    std::vector<std::vector<double>> send_buf_, recv_buf_;
};

} // namespace floe::mpi
