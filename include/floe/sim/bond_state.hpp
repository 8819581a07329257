// SPDX-License-Identifier: MIT
/// @file
/// `sim::bond_state`: a scene's bonds and the record of those that broke.
///
/// A bond joins particles i < j (store indices; the store keeps i < j through reorders) with
/// the constants the bond law derives once from the two radii (`constants`) and the history it
/// starts from along the axis n = (x_j - x_i) / |x_j - x_i| (`initial_history`, zeros for a
/// law without one). A bond that breaks in step s is recorded with the time at the end of that
/// step, the criterion, the stresses at the break and its centre
///
///   c = (r_j x_i + r_i x_j) / (r_i + r_j),
///
/// the point of contact of the two spheres, and stays in the store with no force and no
/// history (bond indices are stable during a run).
#pragma once

#include <floe/bond/break_record.hpp>
#include <floe/concepts/bond_law.hpp>
#include <floe/core/error.hpp>
#include <floe/store/bond_store.hpp>
#include <floe/store/particle_store.hpp>

#include <array>
#include <cstddef>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

namespace floe::sim {

/// The bonds of bond law `Law` and the break log (see the file comment).
template <class Dim, class Law>
struct bond_state {
private:
    static constexpr int D = Dim::dim;

public:
    using scalar = typename Dim::scalar;
    using vector = typename Dim::vector;
    using store_type = bond_store_of<Dim, Law>;

    store_type store;                       ///< the bonds, intact and broken
    std::vector<bond::break_record> breaks; ///< every break so far, in order

    /// A new bond's history along axis n: the law's `initial_history`, or zeros.
    [[nodiscard]] static auto initial_history(const Law& law, const scalar (&n)[D]) noexcept {
        if constexpr (requires { law.initial_history(n); }) return law.initial_history(n);
        else return std::array<scalar, std::size_t(bond::history_size_of<Law, D>)>{};
    }
    /// Bonds the particles `a` and `b` (stable ids) of `p`; returns the bond's index. Throws
    /// `floe::invalid_argument` for one particle twice or two that coincide.
    std::size_t add(const particle_store<Dim>& p, const Law& law, particle_id a, particle_id b) {
        auto i = static_cast<std::uint32_t>(p.index_of(a));
        auto j = static_cast<std::uint32_t>(p.index_of(b));
        if (i == j) throw invalid_argument("a bond needs two different particles (id " + std::to_string(a) + ")");
        if (i > j) std::swap(i, j);
        const vector d = p.position(j) - p.position(i);
        const scalar dist = d.norm();
        if (!(dist > scalar(0))) throw invalid_argument("bonded particles must not coincide");
        scalar axis[D];
        for (int k = 0; k < D; ++k) axis[k] = d[k] / dist;
        const auto r = p.radius();
        store.add(i, j, law.constants(p.dimension(), r[i], r[j]), initial_history(law, axis));
        return store.size() - 1;
    }

    /// Strain energy of bond b from its state (the law's `energy`), J.
    [[nodiscard]] double energy(const Law& law, std::size_t b) const {
        return law.template energy<D>(store.constants_of(b).data(), store.history_of(b).data());
    }
    /// Strain energy of the intact bonds, J.
    [[nodiscard]] double energy(const Law& law) const {
        return energy_where(law, [](std::size_t, std::size_t) { return true; });
    }
    /// The same over the intact bonds of particles (i, j) for which `counts(i, j)` is true.
    template <class Counts>
    [[nodiscard]] double energy_where(const Law& law, Counts&& counts) const {
        double e = 0.0;
        const auto alive = store.alive();
        for (std::size_t b = 0; b < store.size(); ++b)
            if (alive[b] && counts(std::size_t(store.first()[b]), std::size_t(store.second()[b]))) e += energy(law, b);
        return e;
    }

    /// The record of bond b between particles of `p` breaking by `mode` at stresses sigma and
    /// tau, Pa, in step `step`, which ends at `time`, s.
    [[nodiscard]] bond::break_record record(const particle_store<Dim>& p, std::size_t b, bond::break_mode mode,
                                            scalar sigma, scalar tau, std::uint64_t step, double time) const {
        const std::size_t i = store.first()[b], j = store.second()[b];
        const auto r = p.radius();
        const vector c = (r[j] * p.position(i) + r[i] * p.position(j)) / (r[i] + r[j]);
        std::array<double, 3> pos{0, 0, 0};
        for (int k = 0; k < D; ++k) pos[std::size_t(k)] = double(c[k]);
        return {time, step, p.ids()[i], p.ids()[j], mode, double(sigma), double(tau), pos};
    }
};

} // namespace floe::sim
