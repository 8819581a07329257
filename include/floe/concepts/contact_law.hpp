// SPDX-License-Identifier: MIT
/// @file
/// `ContactLaw<L, Dim>`: the whole spec of a contact law. See contact/pair.hpp for what the
/// loop hands a law and applies from it, and the sign conventions. A law is a small struct with
/// `const noexcept` members; it never loops over particles, and its formulas are function
/// templates over the lane type V (core/lanes.hpp) so that the SIMD loop, the stress probe, the
/// energy ledger and the time-step estimate call the same code.
///
/// Required:
///   - `static constexpr bool enabled = true` (a `no_contact`-style policy says false and
///     compiles the loop out);
///   - copyable (a simulation keeps its own copy) and checkpointable: trivially copyable, or a
///     `serialize(Archive&)` member (io/archive.hpp);
///   - `force(const kinematics<V, D, R>&, V* history) -> contact_force<V, D, R>`, for V the
///     scalar and the pack of the loop: the law's normal force with its damping, its tangential
///     rule with the Coulomb cap, any couple, and the update of its history;
///   - `normal_energy(S delta, const pair_props<S>&) -> S`: the normal spring's elastic energy,
///     J, a potential of the elastic part of F_n (the energy ledger's contact_elastic);
///   - `reference_stiffness(const pair_props<S>&, S delta) -> stiffness_bound<S>`: the stiffest
///     the pair's springs may get soon, at least the current ones (the time-step estimate).
///
/// Optional, with the default the loops use when a law has none:
///   - `template <int D, int R> static constexpr int history_size`: numbers kept per pair
///     (default D: a tangential spring);
///   - `spring_energy(const kinematics<S, D, R>&, const S* history) -> S`: the energy in the
///     history's springs, J (default 0: a law without springs in its history);
///   - `static constexpr bool couples`: whether `force` sets a couple (default false: the loop
///     does not read it);
///   - `damping_ratio() -> double`: of the linearised contact, which lowers the stable step
///     (default 0).
#pragma once

#include <floe/concepts/dimension.hpp>
#include <floe/contact/pair.hpp>
#include <floe/detail/pack.hpp>
#include <floe/io/archive.hpp>

#include <concepts>
#include <type_traits>

namespace floe {

/// A policy that is switched off (`no_contact`, `no_bond`): its loop is compiled out.
template <class P>
concept DisabledPolicy = requires {
    requires !P::enabled;
};

/// Trivially copyable, or with its own `serialize`: a checkpoint can hold it.
template <class T>
concept Checkpointable = std::is_trivially_copyable_v<T> || requires(T& t, io::byte_writer& w, io::byte_reader& r) {
    t.serialize(w);
    t.serialize(r);
};

namespace contact {

/// Numbers of history a law keeps per pair (its `history_size`, else a tangential spring: D).
template <class L, int D, int R>
inline constexpr int history_size_of = [] {
    if constexpr (requires { L::template history_size<D, R>; }) return int(L::template history_size<D, R>);
    else return D;
}();

/// Whether a law's `force` sets a couple.
template <class L>
inline constexpr bool has_couples = [] {
    if constexpr (requires { L::couples; }) return bool(L::couples);
    else return false;
}();

/// A law's `damping_ratio()`, or 0.
template <class L>
[[nodiscard]] double damping_ratio_of(const L& law) noexcept {
    if constexpr (requires { law.damping_ratio(); }) return double(law.damping_ratio());
    else return 0.0;
}

/// A law's `spring_energy`, or 0.
template <class L, class V, int D, int R>
[[nodiscard]] V spring_energy_of(const L& law, const kinematics<V, D, R>& k, const V* history) noexcept {
    if constexpr (requires { law.spring_energy(k, history); }) return law.spring_energy(k, history);
    else return V(lane_scalar<V>(0));
}

} // namespace contact

template <class L, class Dim, class V>
concept ContactForceFor = requires(const L& law, const contact::kinematics<V, Dim::dim, Dim::rot_dim>& k, V* h) {
    { law.force(k, h) } noexcept -> std::same_as<contact::contact_force<V, Dim::dim, Dim::rot_dim>>;
};

template <class L, class Dim>
concept ActiveContactLaw =
    Dimension<Dim> && L::enabled && std::copy_constructible<L> && Checkpointable<L> &&
    ContactForceFor<L, Dim, typename Dim::scalar> && ContactForceFor<L, Dim, detail::native_pack<typename Dim::scalar>> &&
    requires(const L& law, typename Dim::scalar delta, const contact::pair_props<typename Dim::scalar>& p) {
        { law.normal_energy(delta, p) } noexcept -> std::same_as<typename Dim::scalar>;
        { law.reference_stiffness(p, delta) } noexcept -> std::same_as<contact::stiffness_bound<typename Dim::scalar>>;
    } && (contact::history_size_of<L, Dim::dim, Dim::rot_dim> >= 0);

template <class L, class Dim>
concept ContactLaw = Dimension<Dim> && (DisabledPolicy<L> || ActiveContactLaw<L, Dim>);

} // namespace floe
