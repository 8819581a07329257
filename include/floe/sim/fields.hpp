// SPDX-License-Identifier: MIT
/// @file
/// `sim::field_set`: the external fields of a model (concepts/field.hpp), held in the model's
/// order, with their optional members' defaults. An empty set (a model without fields) is an
/// empty tuple whose calls compile to nothing.
#pragma once

#include <floe/concepts/field.hpp>
#include <floe/core/error.hpp>
#include <floe/store/particle_store.hpp>

#include <cstddef>
#include <cstdint>
#include <span>
#include <tuple>
#include <type_traits>
#include <utility>

namespace floe::sim {

template <class Dim, class Contact, class Fields>
class field_set;

/// The fields `F...` of dimension Dim and contact law Contact (see the file comment).
template <class Dim, class Contact, class... F>
class field_set<Dim, Contact, std::tuple<F...>> {
public:
    using context = field_context<Dim, Contact>;
    static constexpr bool empty = sizeof...(F) == 0;

    /// The field of type T (the first, if the model lists it twice).
    template <class T>
    [[nodiscard]] T& get() noexcept {
        return std::get<T>(fields_);
    }
    template <class T>
    [[nodiscard]] const T& get() const noexcept {
        return std::get<T>(fields_);
    }

    void prepare(const particle_store<Dim>& p, double time) {
        each([&](auto& f) {
            if constexpr (requires { f.prepare(p, time); }) f.prepare(p, time);
        });
    }
    void apply(context& ctx) {
        each([&](auto& f) { f.apply(ctx); });
        each([&](auto& f) {
            if constexpr (requires { f.finish(ctx); }) f.finish(ctx);
        });
    }
    /// The fields' totals, summed by `sum` (concepts/field.hpp: `particle_order_sum` in one
    /// process).
    template <class Sum>
    void commit(const particle_store<Dim>& p, Sum& sum) {
        each([&](auto& f) {
            if constexpr (requires { f.commit(p, sum); }) f.commit(p, sum);
            else if constexpr (requires { f.commit(p); }) {
                static_assert(std::is_same_v<Sum, particle_order_sum> && sizeof(f) > 0, // (dependent: checked per field)
                              "this field sums its totals in one process only (it has no commit(particles, sum))");
                f.commit(p);
            }
        });
    }
    void commit(const particle_store<Dim>& p) {
        particle_order_sum sum;
        commit(p, sum);
    }
    /// After the particles were reordered: order[new] = old.
    void permute(std::span<const std::uint32_t> order) {
        each([&](auto& f) {
            if constexpr (requires { f.permute(order); }) f.permute(order);
        });
    }
    /// After the particles were cut down to a part (particle_store::select: keep[new] = old).
    /// A field that keeps per-particle state (it has `permute`) must have `select` too.
    void select(std::span<const std::uint32_t> keep) {
        each([&](auto& f) {
            if constexpr (requires { f.template select<Dim>(keep); }) f.template select<Dim>(keep);
            else static_assert(!requires { f.permute(keep); },
                               "this field keeps per-particle state but cannot be cut down to a part (no select)");
        });
    }
    /// After the particles `rows` of another part were appended (particle_store::append): their
    /// per-particle state from `from`, the same fields over that part.
    void append(const field_set& from, std::span<const std::uint32_t> rows) {
        std::apply(
            [&](auto&... f) {
                std::apply([&](const auto&... g) { (append_one(f, g, rows), ...); }, from.fields_);
            },
            fields_);
    }
    /// The same fields without particles: what `append` fills.
    [[nodiscard]] field_set empty_like() const {
        field_set e = *this;
        e.select({});
        return e;
    }

    /// The energy the fields store under gravity g, J; of the rows `counted` where it is not
    /// empty (a field that stores energy then needs `energy(p, g, counted)`).
    [[nodiscard]] double energy(const particle_store<Dim>& p, const typename Dim::vector& g,
                                std::span<const std::uint8_t> counted = {}) const {
        double e = 0.0;
        std::apply(
            [&](const auto&... f) {
                (
                    [&] {
                        if constexpr (requires { f.energy(p, g, counted); }) e += double(f.energy(p, g, counted));
                        else if constexpr (requires { f.energy(p, g); }) {
                            if (!counted.empty())
                                throw invalid_argument("a field's stored energy cannot be counted over part of the "
                                                       "particles (it has no energy(p, g, counted))");
                            e += double(f.energy(p, g));
                        }
                    }(),
                    ...);
            },
            fields_);
        return e;
    }

    /// For checkpoints (io/checkpoint.hpp): each field in the model's order.
    template <class Archive>
    void serialize(Archive& ar) {
        each([&](auto& f) { ar(f); });
    }

private:
    template <class T>
    static void append_one(T& f, const T& from, std::span<const std::uint32_t> rows) {
        if constexpr (requires { f.template append<Dim>(from, rows); }) f.template append<Dim>(from, rows);
        else static_assert(!requires { f.permute(rows); },
                           "this field keeps per-particle state but cannot take another part's (no append)");
    }
    template <class Fn>
    void each(Fn&& fn) {
        std::apply([&](auto&... f) { (fn(f), ...); }, fields_);
    }

    std::tuple<F...> fields_;
};

} // namespace floe::sim
