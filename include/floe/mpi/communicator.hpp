// SPDX-License-Identifier: MIT
/// @file
/// `floe::mpi::communicator`: the few collective operations the decomposition needs, over an MPI
/// communicator (OpenMPI from Debian's libopenmpi-dev; any MPI 3 library), each checked, so a
/// failed call throws `floe::mpi::error` naming it instead of returning a code nobody reads.
///
/// Sums of integers and minima and maxima of doubles are exact whatever the order MPI combines
/// them in, so every rank gets the same value: the decomposition uses no floating-point sum
/// across ranks.
///
/// The MPI environment itself (MPI_Init, MPI_Finalize) belongs to the program (`environment`
/// below for one that has no other).
#pragma once

// the C API alone: MPI's C++ bindings were deleted from the standard in MPI 3, and OpenMPI's
// still trip -Wcast-function-type
#ifndef OMPI_SKIP_MPICXX
#define OMPI_SKIP_MPICXX 1
#endif
#ifndef MPICH_SKIP_MPICXX
#define MPICH_SKIP_MPICXX 1
#endif
#include <mpi.h>

#include <cstddef>
#include <cstdint>
#include <span>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace floe::mpi {

/// An MPI call failed (what() names the call and MPI's message), or a collective step of the
/// decomposition failed on some rank (what() names the rank and the reason).
class error : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

namespace detail {
inline void check(int code, const char* call) {
    if (code == MPI_SUCCESS) return;
    char text[MPI_MAX_ERROR_STRING];
    int len = 0;
    MPI_Error_string(code, text, &len);
    throw error(std::string(call) + " failed: " + std::string(text, std::size_t(len)));
}
} // namespace detail

/// MPI_Init and MPI_Finalize around a program's lifetime; errors of MPI calls are returned (and
/// thrown by the wrappers here) instead of aborting in MPI.
class environment {
public:
    environment(int& argc, char**& argv) {
        detail::check(MPI_Init(&argc, &argv), "MPI_Init");
        detail::check(MPI_Comm_set_errhandler(MPI_COMM_WORLD, MPI_ERRORS_RETURN), "MPI_Comm_set_errhandler");
    }
    ~environment() { MPI_Finalize(); }
    environment(const environment&) = delete;
    environment& operator=(const environment&) = delete;
};

/// A communicator (not owned: MPI_COMM_WORLD by default) and its collective operations.
class communicator {
public:
    explicit communicator(MPI_Comm c = MPI_COMM_WORLD) : comm_(c) {
        detail::check(MPI_Comm_rank(comm_, &rank_), "MPI_Comm_rank");
        detail::check(MPI_Comm_size(comm_, &size_), "MPI_Comm_size");
    }
    [[nodiscard]] int rank() const noexcept { return rank_; }
    [[nodiscard]] int size() const noexcept { return size_; }
    [[nodiscard]] MPI_Comm handle() const noexcept { return comm_; }

    /// The sum over all ranks (exact: integers).
    [[nodiscard]] std::uint64_t sum(std::uint64_t x) const {
        std::uint64_t out = 0;
        detail::check(MPI_Allreduce(&x, &out, 1, MPI_UINT64_T, MPI_SUM, comm_), "MPI_Allreduce (sum)");
        return out;
    }
    /// The minimum and maximum over all ranks, element by element (exact).
    void min_max(std::vector<double>& lo, std::vector<double>& hi) const {
        std::vector<double> a = lo, b = hi;
        detail::check(MPI_Allreduce(a.data(), lo.data(), int(lo.size()), MPI_DOUBLE, MPI_MIN, comm_), "MPI_Allreduce (min)");
        detail::check(MPI_Allreduce(b.data(), hi.data(), int(hi.size()), MPI_DOUBLE, MPI_MAX, comm_), "MPI_Allreduce (max)");
    }
    /// The largest `x` over all ranks (exact).
    [[nodiscard]] double max(double x) const {
        double out = 0.0;
        detail::check(MPI_Allreduce(&x, &out, 1, MPI_DOUBLE, MPI_MAX, comm_), "MPI_Allreduce (max)");
        return out;
    }
    /// Rank `root`'s `text` on every rank.
    void broadcast(std::string& text, int root) const {
        std::uint64_t length = text.size();
        detail::check(MPI_Bcast(&length, 1, MPI_UINT64_T, root, comm_), "MPI_Bcast (length)");
        text.resize(length);
        detail::check(MPI_Bcast(text.data(), int(length), MPI_CHAR, root, comm_), "MPI_Bcast (text)");
    }
    /// The largest `x` over all ranks and the `who` of the rank that has it (the lowest rank of
    /// equal ones).
    [[nodiscard]] std::pair<double, std::uint32_t> max_at(double x, std::uint32_t who) const {
        struct {
            double value;
            int rank;
        } in{x, rank_}, out{};
        detail::check(MPI_Allreduce(&in, &out, 1, MPI_DOUBLE_INT, MPI_MAXLOC, comm_), "MPI_Allreduce (maxloc)");
        std::uint32_t id = who;
        detail::check(MPI_Bcast(&id, 1, MPI_UINT32_T, out.rank, comm_), "MPI_Bcast");
        return {out.value, id};
    }
    /// The lowest rank where `x` holds, or -1 where it holds on none.
    [[nodiscard]] int first_rank_where(bool x) const {
        int in = x ? rank_ : size_, out = size_;
        detail::check(MPI_Allreduce(&in, &out, 1, MPI_INT, MPI_MIN, comm_), "MPI_Allreduce (min)");
        return out < size_ ? out : -1;
    }
    /// Whether `x` holds on any rank.
    [[nodiscard]] bool any(bool x) const {
        int in = x ? 1 : 0, out = 0;
        detail::check(MPI_Allreduce(&in, &out, 1, MPI_INT, MPI_LOR, comm_), "MPI_Allreduce (or)");
        return out != 0;
    }
    /// Every rank's `mine`, in rank order.
    [[nodiscard]] std::vector<double> all_gather(std::span<const double> mine) const {
        const auto n = static_cast<std::size_t>(size_);
        int count = int(mine.size());
        std::vector<int> counts(n, 0), offsets(n, 0);
        detail::check(MPI_Allgather(&count, 1, MPI_INT, counts.data(), 1, MPI_INT, comm_), "MPI_Allgather");
        for (std::size_t q = 1; q < n; ++q) offsets[q] = offsets[q - 1] + counts[q - 1];
        std::vector<double> all(std::size_t(offsets.back() + counts.back()));
        detail::check(MPI_Allgatherv(mine.data(), count, MPI_DOUBLE, all.data(), counts.data(), offsets.data(), MPI_DOUBLE,
                                     comm_),
                      "MPI_Allgatherv");
        return all;
    }

    /// `mine` (the same length on every rank) summed over the ranks element by element, from
    /// zero in rank order: the same bits on every rank, and for any schedule of the messages.
    [[nodiscard]] std::vector<double> sum_in_rank_order(std::span<const double> mine) const {
        const std::vector<double> all = all_gather(mine);
        std::vector<double> sum(mine.size(), 0.0);
        for (std::size_t r = 0; !mine.empty() && r + mine.size() <= all.size(); r += mine.size())
            for (std::size_t k = 0; k < mine.size(); ++k) sum[k] += all[r + k];
        return sum;
    }

private:
    MPI_Comm comm_;
    int rank_ = 0, size_ = 1;
};

} // namespace floe::mpi
