// SPDX-License-Identifier: MIT
/// @file
/// `floe::mpi::id_order_sum`: how a field sums its per-particle terms (the load on a structure)
/// over a distributed scene's ranks (concepts/field.hpp, "Totals over the particles"). Each rank
/// counts the particles it owns; the rows of every rank are gathered to every rank and added in
/// increasing stable id within each group, starting from zero: the order, and so the bits, of one
/// process whose particles are in stable-id order, on every rank. Costs one all-gather of the
/// rows an evaluation (a wall's touching particles: a surface of the scene, not its volume).
#pragma once

#include <floe/mpi/communicator.hpp>

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <numeric>
#include <span>
#include <vector>

namespace floe::mpi {

class id_order_sum {
public:
    /// Sums over `comm`, counting the local particles whose `owned` entry is not 0; adds the wall
    /// seconds of each `total` to `*seconds` and the rows it sends to `*rows` where given.
    id_order_sum(const communicator& comm, std::span<const std::uint8_t> owned, double* seconds = nullptr,
                 std::uint64_t* rows = nullptr) noexcept
        : comm_(&comm), owned_(owned), seconds_(seconds), rows_(rows) {}

    [[nodiscard]] bool counts(std::size_t i) const noexcept { return owned_[i] != 0; }

    /// rows: (group, stable id, `width` values) each, this rank's (collective).
    void total(std::size_t /*groups*/, std::size_t width, std::span<const double> rows, std::span<double> totals,
               std::span<std::uint64_t> counts) {
        const double t0 = MPI_Wtime();
        const std::vector<double> all = comm_->all_gather(rows);
        const std::size_t w = width + 2, n = all.size() / w;
        if (rows_) *rows_ += rows.size() / w;
        order_.resize(n);
        std::iota(order_.begin(), order_.end(), std::size_t(0));
        std::sort(order_.begin(), order_.end(), [&](std::size_t a, std::size_t b) {
            return all[a * w] != all[b * w] ? all[a * w] < all[b * w] : all[a * w + 1] < all[b * w + 1];
        });
        std::fill(totals.begin(), totals.end(), 0.0);
        std::fill(counts.begin(), counts.end(), std::uint64_t(0));
        for (const std::size_t r : order_) {
            const double* row = all.data() + r * w;
            const auto g = static_cast<std::size_t>(row[0]);
            ++counts[g];
            for (std::size_t k = 0; k < width; ++k) totals[g * width + k] += row[2 + k];
        }
        if (seconds_) *seconds_ += MPI_Wtime() - t0;
    }

private:
    const communicator* comm_;
    std::span<const std::uint8_t> owned_;
    std::vector<std::size_t> order_;
    double* seconds_;
    std::uint64_t* rows_;
};

} // namespace floe::mpi
