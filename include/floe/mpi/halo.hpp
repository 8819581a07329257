// SPDX-License-Identifier: MIT
/// @file
/// `floe::mpi::halo`: the ghost exchange of a distributed simulation (mpi/decomposition.hpp).
/// Each step every rank sends its owned particles' positions, velocities, spins and
/// orientations to the ranks that keep them as ghosts, one message a rank
/// (`MPI_Isend`/`MPI_Irecv`), and overwrites its ghosts with what their owners send. The lists
/// are local indices in increasing order on both sides (the parts keep the whole scene's order),
/// so the m-th number sent is the m-th ghost received.
#pragma once

#include <floe/mpi/communicator.hpp>

#include <cstddef>
#include <cstdint>
#include <utility>
#include <vector>

namespace floe::mpi {

template <class Store>
class halo {
public:
    using scalar = typename Store::scalar;
    static constexpr int D = Store::dim, R = Store::rot_dim, Q = Store::orient_dim;
    /// Numbers a ghost receives each step: position, velocity, spin, orientation.
    static constexpr int width = 2 * D + R + Q;

    /// New lists, by rank: `send[q]`, the owned particles rank q keeps as ghosts; `recv[q]`, rank
    /// q's particles kept here.
    void reset(std::vector<std::vector<std::uint32_t>> send, std::vector<std::vector<std::uint32_t>> recv) {
        send_ = std::move(send);
        recv_ = std::move(recv);
        send_buf_.clear();
        recv_buf_.clear();
        for (std::size_t q = 0; q < send_.size(); ++q) {
            send_buf_.emplace_back(send_[q].size() * std::size_t(width));
            recv_buf_.emplace_back(recv_[q].size() * std::size_t(width));
        }
    }

    /// The ghosts of `p` from their owners (collective among the ranks that share ghosts).
    void exchange(const communicator& comm, Store& p) {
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
        requests.reserve(2 * send_.size());
        constexpr int tag = 71;
        for (std::size_t q = 0; q < recv_.size(); ++q) {
            if (recv_[q].empty()) continue;
            requests.emplace_back();
            detail::check(MPI_Irecv(recv_buf_[q].data(), int(recv_buf_[q].size()), MPI_DOUBLE, int(q), tag,
                                    comm.handle(), &requests.back()),
                          "MPI_Irecv (ghosts)");
        }
        for (std::size_t q = 0; q < send_.size(); ++q) {
            if (send_[q].empty()) continue;
            for (std::size_t m = 0; m < send_[q].size(); ++m)
                pack(send_[q][m], send_buf_[q].data() + m * std::size_t(width));
            requests.emplace_back();
            detail::check(MPI_Isend(send_buf_[q].data(), int(send_buf_[q].size()), MPI_DOUBLE, int(q), tag,
                                    comm.handle(), &requests.back()),
                          "MPI_Isend (ghosts)");
        }
        detail::check(MPI_Waitall(int(requests.size()), requests.data(), MPI_STATUSES_IGNORE), "MPI_Waitall (ghosts)");
        for (std::size_t q = 0; q < recv_.size(); ++q)
            for (std::size_t m = 0; m < recv_[q].size(); ++m)
                unpack(recv_[q][m], recv_buf_[q].data() + m * std::size_t(width));
        seconds_ += MPI_Wtime() - t0;
        ++exchanges_;
    }

    /// Numbers and messages this rank sends a step.
    [[nodiscard]] std::size_t values_sent() const noexcept {
        std::size_t n = 0;
        for (const auto& s : send_) n += s.size() * std::size_t(width);
        return n;
    }
    [[nodiscard]] std::size_t messages() const noexcept {
        std::size_t n = 0;
        for (const auto& s : send_) n += !s.empty();
        return n;
    }
    /// Wall seconds in the exchanges so far (packing, messages, waiting, unpacking), and their
    /// count.
    [[nodiscard]] double seconds() const noexcept { return seconds_; }
    [[nodiscard]] std::uint64_t exchanges() const noexcept { return exchanges_; }

private:
    std::vector<std::vector<std::uint32_t>> send_, recv_;
    std::vector<std::vector<double>> send_buf_, recv_buf_;
    double seconds_ = 0.0;
    std::uint64_t exchanges_ = 0;
};

} // namespace floe::mpi
