// SPDX-License-Identifier: MIT
/// @file
/// The energy ledger's balances of the ranks summed in rank order (mpi/decomposition.hpp,
/// `distributed_simulation::energy`): each rank's balance counts the terms it answers for
/// (sim/energy_ledger.hpp), so the sum is the whole scene's, term by term.
#pragma once

#include <floe/core/energy.hpp>
#include <floe/mpi/communicator.hpp>

#include <array>
#include <cstddef>
#include <vector>

namespace floe::mpi {

/// Every rank's `e` summed term by term from zero in rank order (collective): the same bits on
/// every rank.
[[nodiscard]] inline energy_balance sum_in_rank_order(const communicator& comm, const energy_balance& e) {
    static_assert(sizeof(energy_balance) == 12 * sizeof(double), "a term of energy_balance is not summed here");
    const auto terms = [](auto& b) {
        return std::array{&b.kinetic,  &b.bond_strain, &b.contact_elastic, &b.gravity_potential,
                          &b.work_in,  &b.damping,     &b.friction,        &b.breakage,
                          &b.local_damping, &b.field_stored, &b.field_dissipated, &b.start};
    };
    energy_balance in = e, out;
    std::vector<double> mine;
    for (const double* v : terms(in)) mine.push_back(*v);
    const std::vector<double> sum = comm.sum_in_rank_order(mine);
    std::size_t k = 0;
    for (double* v : terms(out)) *v = sum[k++];
    return out;
}

} // namespace floe::mpi
