// SPDX-License-Identifier: MIT
/// @file
/// The debug check of `distributed_simulation::set_bond_check`: a bond across two parts is kept
/// and computed by both ranks from the same inputs, so every rank's copy of it must hold the
/// same bits. `compare_bond_copies` gathers every rank's bonds and compares the copies of each.
#pragma once

#include <floe/mpi/communicator.hpp>

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <numeric>
#include <span>
#include <string>
#include <vector>

namespace floe::mpi {

/// Compares every rank's copy of each bond of `local` (a rank's part; `key`: each local bond's
/// place in the whole scene's bond order) with every other rank's, bit for bit: its particles,
/// whether it is intact, its history (collective). Throws `floe::mpi::error` on every rank,
/// naming the bond and the step, where two copies differ.
template <class Sim>
void compare_bond_copies(const communicator& comm, const Sim& local, std::span<const std::uint64_t> key) {
    const auto& p = local.particles();
    const auto& bs = local.bonds();
    constexpr int H = Sim::bond_store_type::history_count;
    std::vector<double> mine; // per bond: key, first id, second id, alive, history
    for (std::size_t b = 0; b < bs.size(); ++b) {
        mine.insert(mine.end(), {double(key[b]), double(p.ids()[bs.first()[b]]), double(p.ids()[bs.second()[b]]),
                                 double(bs.alive()[b])});
        for (int q = 0; q < H; ++q) mine.push_back(double(bs.history(q)[b]));
    }
    const std::vector<double> all = comm.all_gather(mine);
    constexpr std::size_t w = 4 + std::size_t(H);
    std::vector<std::size_t> at(all.size() / w);
    std::iota(at.begin(), at.end(), std::size_t(0));
    std::stable_sort(at.begin(), at.end(), [&](std::size_t u, std::size_t v) { return all[u * w] < all[v * w]; });
    for (std::size_t k = 1; k < at.size(); ++k) {
        const double* a = &all[at[k - 1] * w];
        const double* b = &all[at[k] * w];
        if (a[0] != b[0] || std::memcmp(a, b, w * sizeof(double)) == 0) continue;
        throw error("distributed_simulation: two ranks' copies of bond " + std::to_string(std::uint64_t(a[0])) +
                    " (particles " + std::to_string(std::uint64_t(a[1])) + " and " + std::to_string(std::uint64_t(a[2])) +
                    ") differ at step " + std::to_string(local.step_count()));
    }
}

} // namespace floe::mpi
