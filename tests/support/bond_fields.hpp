// SPDX-License-Identifier: MIT
/// @file
/// The parallel bond's state in a simulation's bond store, by name: the store keeps the law's
/// fields by number (store/bond_store.hpp), the law names them (bond/parallel_bond.hpp).
#pragma once

#include <floe/bond/parallel_bond.hpp>

#include <span>

namespace floe_test {

enum class bond_field { normal, shear, moment, axis };

/// History field `f` (component k) of every bond of a parallel-bond store.
template <class Store>
[[nodiscard]] auto bond_history(Store& bs, bond_field f, int k = 0) {
    constexpr int D = Store::history_count == floe::bond::parallel_bond::history_count<2> ? 2 : 3;
    using F = floe::bond::parallel_bond::history_fields<D>;
    const int first = f == bond_field::normal ? F::normal
                      : f == bond_field::shear ? F::shear
                      : f == bond_field::moment ? F::moment
                                                : F::axis;
    return bs.history(first + k);
}

} // namespace floe_test
