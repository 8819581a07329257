// SPDX-License-Identifier: MIT
/// @file
/// `BondLaw<B, Dim>`: the whole spec of a bond law. `no_bond` is a disabled policy: the bond
/// store and loop are compiled out. See bond/kinematics.hpp for what the loop hands a law and
/// applies from it. A law keeps its own state per bond, which the bond store holds in SoA form:
/// `constant_count` constants derived once when the bond is made, and `history_count<D>`
/// numbers its increments update. Its formulas are function templates over the lane type V
/// (core/lanes.hpp), so the SIMD loop, the stress probe, the energy ledger and the time-step
/// estimate call the same code.
///
/// Required (S the scalar, V the scalar or the loop's pack, c a bond's constants, h its history):
///   - `static constexpr bool enabled = true`; copyable and checkpointable (trivially copyable,
///     or a `serialize(Archive&)` member);
///   - `static constexpr int constant_count` and `template <int D> static constexpr int
///     history_count`: the sizes of the state;
///   - `constants(const Dim&, S r_i, S r_j) -> std::array<S, constant_count>`;
///   - `increment(const kinematics<V, D, R>&, const V* c, V* h)`: the step's increments;
///   - `force(const kinematics<V, D, R>&, const V* c, const V* h) -> bond_force<V, D, R>`: what
///     the bond applies, from its state after the increment;
///   - `check(const S (&n)[D], const S* c, const S* h) -> failure<S>`: the break test (a law that
///     never breaks returns `broken = false`);
///   - `energy<D>(const S* c, const S* h) -> double`: its strain energy, J (the ledger);
///   - `stiffness<D>(const S* c) -> bond_stiffness<S>`: its springs (the time-step estimate).
///
/// Optional, with the default the loops use when a law has none:
///   - `initial_history(const S (&n)[D]) -> std::array<S, history_count<D>>`: a new bond's
///     history along axis n (default zeros);
///   - `turn(const kinematics<V, D, R>&, V* h)`: turns stored vectors with the bond before the
///     increment (default: nothing, a history kept in the bond's frame);
///   - `may_break(const V (&n)[D], const V* c, const V* h) -> lane_mask<V>`: a cheap screen, false
///     only where `check` cannot break the bond (default true: `check` on every bond);
///   - `template <int D> static constexpr std::array<signed char, history_count<D>>
///     swap_parity`: +1 or -1 per history number, how it changes when the bond's particles swap
///     roles (the store keeps first < second when it reorders; default -1, a quantity measured
///     from i to j).
#pragma once

#include <floe/bond/kinematics.hpp>
#include <floe/concepts/contact_law.hpp>
#include <floe/concepts/dimension.hpp>
#include <floe/detail/pack.hpp>
#include <floe/store/bond_store.hpp>

#include <array>
#include <concepts>
#include <cstddef>

namespace floe {

namespace bond {

/// A law's history size in D dimensions.
template <class B, int D>
inline constexpr int history_size_of = int(B::template history_count<D>);

/// A law's `swap_parity<D>`, or -1 for every number.
template <class B, int D>
inline constexpr std::array<signed char, std::size_t(history_size_of<B, D>)> swap_parity_of = [] {
    if constexpr (requires { B::template swap_parity<D>; }) {
        return B::template swap_parity<D>;
    } else {
        std::array<signed char, std::size_t(history_size_of<B, D>)> p{};
        for (auto& s : p) s = -1;
        return p;
    }
}();

} // namespace bond

namespace bond {
template <class Dim, class B, bool = B::enabled>
struct store_select {
    using type = bond_store<typename Dim::scalar, 0, 0>; // a disabled law keeps nothing
};
template <class Dim, class B>
struct store_select<Dim, B, true> {
    using type = bond_store<typename Dim::scalar, int(B::constant_count), history_size_of<B, int(Dim::dim)>>;
};
} // namespace bond

/// The bond store that holds law B's state in dimension Dim.
template <class Dim, class B>
using bond_store_of = typename bond::store_select<Dim, B>::type;

template <class B, class Dim, class V>
concept BondUpdateFor = requires(const B& law, const bond::kinematics<V, Dim::dim, Dim::rot_dim>& k, const V* c, V* h) {
    { law.increment(k, c, h) } noexcept;
    { law.force(k, c, h) } noexcept -> std::same_as<bond::bond_force<V, Dim::dim, Dim::rot_dim>>;
};

template <class B, class Dim>
concept ActiveBondLaw =
    Dimension<Dim> && B::enabled && std::copy_constructible<B> && Checkpointable<B> &&
    requires {
        { B::constant_count } -> std::convertible_to<int>;
        { B::template history_count<Dim::dim> } -> std::convertible_to<int>;
    } && BondUpdateFor<B, Dim, typename Dim::scalar> && BondUpdateFor<B, Dim, detail::native_pack<typename Dim::scalar>> &&
    requires(const B& law, const Dim& dim, typename Dim::scalar s, const typename Dim::scalar (&n)[Dim::dim],
             const typename Dim::scalar* c, const typename Dim::scalar* h) {
        { law.constants(dim, s, s) } noexcept -> std::same_as<std::array<typename Dim::scalar, std::size_t(B::constant_count)>>;
        { law.check(n, c, h) } noexcept -> std::same_as<bond::failure<typename Dim::scalar>>;
        { law.template energy<Dim::dim>(c, h) } noexcept -> std::same_as<double>;
        { law.template stiffness<Dim::dim>(c) } noexcept -> std::same_as<bond::bond_stiffness<typename Dim::scalar>>;
    };

template <class B, class Dim>
concept BondLaw = Dimension<Dim> && (DisabledPolicy<B> || ActiveBondLaw<B, Dim>);

} // namespace floe
