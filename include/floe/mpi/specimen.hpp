// SPDX-License-Identifier: MIT
/// @file
/// `floe::mpi::distributed_specimen<Model>`: a specimen test (measure/specimen_test.hpp) run over
/// the ranks with `measure::run_specimen_test` unchanged, giving the curve and results of one
/// process to the bit.
///
/// `run_specimen_test` reads a simulation through a few members and functions; this type has
/// them, each answered collectively, so every rank takes the same decisions (when to sample, to
/// slow the drive, to stop) from the same numbers:
///  - `particles()`: a small store of the particles the test reads (the tools and the gauge
///    rows, with their stable ids), refreshed after each `step` from their owners; so the tool's
///    load (`measure::tool_load`, the sum over the pin's particles in the specimen's order), the
///    gauge and the reactions are the whole scene's, bit for bit;
///  - `breaks()`: the whole break log (`distributed_simulation::breaks`);
///  - `set_tool_speed` sets the pin's speed on every rank that keeps a pin particle;
///  - `max_bond_utilisation`: each rank's largest over the bonds whose first particle it owns,
///    and the largest of those (an exact maximum);
///  - `check()`: the guard over all ranks;
///  - `field<F>()`: this rank's field F. A platen's load (field::walls) is summed over the ranks
///    in stable-id order, so every rank has the load of one process; the drive sets the top
///    platen's speed on every rank (`set_velocity` at the same time and speed everywhere).
#pragma once

#include <floe/core/error.hpp>
#include <floe/measure/specimen_test.hpp>
#include <floe/mpi/decomposition.hpp>
#include <floe/scene/specimen.hpp>

#include <algorithm>
#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace floe::mpi {

template <class Model>
class distributed_specimen {
public:
    using sim_type = simulation<Model>;
    using model_type = Model;
    using dimension = typename sim_type::dimension;
    using contact_law = typename sim_type::contact_law;
    using bond_law = typename sim_type::bond_law;
    using scalar = typename sim_type::scalar;
    using vector = typename sim_type::vector;
    using store_type = typename sim_type::store_type;
    static constexpr int dim = sim_type::dim;
    static constexpr bool has_bonds = sim_type::has_bonds;

    /// Cuts `whole` (built with `s` on every rank, its time step set, not stepped) over the ranks
    /// of `comm` with `margin` (distributed_simulation). Throws `floe::invalid_argument` on every
    /// rank where `distributed_simulation` does.
    distributed_specimen(const communicator& comm, sim_type whole, const scene::specimen& s, double margin)
        : spec_(s), view_(measured(whole, s)), ds_(comm, std::move(whole), margin) {
        refresh();
        breaks_ = ds_.breaks();
    }

    [[nodiscard]] distributed_simulation<Model>& distributed() noexcept { return ds_; }
    [[nodiscard]] const distributed_simulation<Model>& distributed() const noexcept { return ds_; }

    // --- what run_specimen_test reads ----------------------------------------------------
    /// The particles the test reads (tools, gauge rows), as the whole scene has them now.
    [[nodiscard]] const store_type& particles() const noexcept { return view_; }
    [[nodiscard]] double time() const noexcept { return ds_.local().time(); }
    [[nodiscard]] double time_step() const noexcept { return ds_.local().time_step(); }
    [[nodiscard]] std::uint64_t step_count() const noexcept { return ds_.local().step_count(); }
    /// The guard's interval of the whole scene (its test runs inside `step` and in `check`).
    [[nodiscard]] std::size_t guard() const noexcept { return 1; }
    void check() const { ds_.check(); }
    void step(std::size_t n) {
        ds_.step(n);
        refresh();
        breaks_ = ds_.breaks();
    }
    [[nodiscard]] const std::vector<bond::break_record>& breaks() const noexcept { return breaks_; }
    /// This rank's field F (its totals are the whole scene's: see the file comment).
    template <class F>
    [[nodiscard]] F& field() noexcept {
        return ds_.local().template field<F>();
    }
    template <class F>
    [[nodiscard]] const F& field() const noexcept {
        return ds_.local().template field<F>();
    }

    /// The pin's (or top plate's) speed, moving down, on every rank that keeps its particles;
    /// the top platen's on every rank.
    friend void set_tool_speed(distributed_specimen& d, const scene::specimen& s, double speed) {
        if (s.spec.plates == scene::plate_kind::platens) return measure::set_tool_speed(d.ds_.local(), s, speed);
        auto& p = d.ds_.local().particles();
        for (const auto id : s.loaded) {
            const std::size_t i = p.find(id);
            if (i == store_type::npos) continue;
            auto v = p.velocity(i);
            v[1] = static_cast<scalar>(-speed);
            p.set_velocity(i, v);
        }
    }
    /// The most loaded intact bond's utilisation over all ranks (measure/quasi_static_drive.hpp).
    friend double max_bond_utilisation(const distributed_specimen& d) {
        double r = 0.0;
        if constexpr (has_bonds) {
            const auto& sim = d.ds_.local();
            const auto& p = sim.particles();
            const auto& bs = sim.bonds();
            for (std::size_t b = 0; b < bs.size(); ++b) {
                if (!bs.alive()[b] || !d.ds_.is_owned(bs.first()[b])) continue;
                const vector dx = p.position(bs.second()[b]) - p.position(bs.first()[b]);
                const scalar len = dx.norm();
                scalar n[dim];
                for (int c = 0; c < dim; ++c) n[c] = dx[c] / len;
                const auto c = bs.constants_of(b);
                const auto h = bs.history_of(b);
                r = std::max(r, double(sim.bond().check(n, c.data(), h.data()).utilisation));
            }
        }
        std::vector<double> lo{-r}, hi{r};
        d.ds_.comm().min_max(lo, hi);
        return hi[0];
    }

private:
    /// The whole scene's particles that the test reads, in a store of their own.
    static store_type measured(const sim_type& whole, const scene::specimen& s) {
        std::vector<std::uint32_t> keep;
        const auto& p = whole.particles();
        for (const auto* ids : {&s.loaded, &s.fixed, &s.gauge_near, &s.gauge_far})
            for (const particle_id id : *ids) keep.push_back(std::uint32_t(p.index_of(id)));
        std::sort(keep.begin(), keep.end());
        keep.erase(std::unique(keep.begin(), keep.end()), keep.end());
        store_type view = p;
        view.select(keep);
        return view;
    }
    /// The measured particles' positions, velocities and forces from their owners.
    void refresh() {
        constexpr int K = 3 * dim;
        const auto& p = ds_.local().particles();
        std::vector<std::uint8_t> wanted(view_.ids().empty() ? 0 : std::size_t(*std::max_element(view_.ids().begin(), view_.ids().end())) + 1, 0);
        for (const particle_id id : view_.ids()) wanted[id] = 1;
        const auto all = ds_.template gather_by_id<K>(
            [&](std::size_t i, auto& o) {
                for (int c = 0; c < dim; ++c) {
                    o[std::size_t(c)] = double(p.x(c)[i]);
                    o[std::size_t(dim + c)] = double(p.v(c)[i]);
                    o[std::size_t(2 * dim + c)] = double(p.f(c)[i]);
                }
            },
            [&](particle_id id) { return id < wanted.size() && wanted[id] != 0; });
        for (std::size_t m = 0; m < view_.size(); ++m) {
            const std::size_t id = view_.ids()[m];
            for (int c = 0; c < dim; ++c) {
                view_.x(c)[m] = scalar(all[id * std::size_t(K) + std::size_t(c)]);
                view_.v(c)[m] = scalar(all[id * std::size_t(K) + std::size_t(dim + c)]);
                view_.f(c)[m] = scalar(all[id * std::size_t(K) + std::size_t(2 * dim + c)]);
            }
        }
    }

    scene::specimen spec_;
    store_type view_;
    distributed_simulation<Model> ds_;
    std::vector<bond::break_record> breaks_;
};

} // namespace floe::mpi
