// SPDX-License-Identifier: MIT
/// @file
/// `sim::energy_ledger`: the running tallies of a simulation's energy balance (the model
/// policy `floe::track_energy`; the quantities are listed in core/energy.hpp).
///
/// Stored energies are read off the state when the ledger is asked (`now`); what flows in and
/// out is tallied as the run goes. Each thread adds what its share of the force loops
/// dissipates (contact dashpots, Coulomb slip, local damping, the model's fields) and the power
/// of its driven particles and moving walls to its own `tally`; after each force evaluation
/// `account` folds the tallies into the balance in thread order and integrates the driven power
/// by the trapezoidal rule,
///
///   W_in += h (P_{n-1} + P_n) / 2,   P = -sum over driven particles of F . v + T . w,
///
/// which is second order in h, as velocity Verlet is. The per-pair state the dissipation tally
/// needs from one evaluation to the next (dashpot and tangential forces, spring energies) is
/// the ledger's `memory`, kept by neighbour-list slot.
///
/// A part of a distributed scene (mpi/decomposition.hpp) counts only what its owned particles
/// answer for (`set_counted`): a particle's terms (kinetic and potential energy, local damping,
/// driven power, what the fields do to it) where its row is counted, a pair's and a bond's
/// (dashpots, slip, breakage, stored spring and strain energy) where the row of its lower-id
/// particle is. Every term is then counted by exactly one part, and the parts' balances add up
/// to the whole scene's (`totals`: what one part carries of the running sums).
#pragma once

#include <floe/concepts/field.hpp>
#include <floe/core/energy.hpp>
#include <floe/detail/force_sink.hpp>
#include <floe/store/particle_store.hpp>

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <span>
#include <stdexcept>
#include <vector>

namespace floe::sim {

/// The energy balance's tallies (see the file comment). Dim: the dimension policy; C: the
/// components of the couple the contact law applies (0 for a law without couples).
template <class Dim, int C = 0>
class energy_ledger {
    static constexpr int D = Dim::dim;
    static constexpr int R = Dim::rot_dim;

public:
    using scalar = typename Dim::scalar;
    using vector = typename Dim::vector;
    /// The contact loops' per-slot memory.
    using memory_type = detail::contact_memory<scalar, D, C>;

    /// What one thread tallies between two `account` calls, J and W.
    struct tally {
        double damping = 0.0, friction = 0.0, local = 0.0, power_in = 0.0;
        field_tally field; ///< what the model's fields dissipated and put in
    };

    /// The running sums a ledger carries from one evaluation to the next: the tallies and the
    /// start, the driven power of the last evaluation, whether it has started.
    struct totals {
        energy_balance balance;
        double power_prev = 0.0;
        bool started = false;
    };
    [[nodiscard]] totals running() const noexcept { return {balance_, power_prev_, started_}; }
    /// Replaces the running sums (the per-pair memory stays): a part's share of a whole
    /// scene's, or the sum of the parts' when a scene is put back together.
    void set_running(const totals& t) noexcept {
        balance_ = t.balance;
        power_prev_ = t.power_prev;
        started_ = t.started;
        for (auto& q : parts_) q = {};
    }

    /// Counts only the rows where `rows` is nonzero (see the file comment); empty: every row.
    void set_counted(std::vector<std::uint8_t> rows) noexcept { counted_ = std::move(rows); }
    /// The rows counted (empty: all).
    [[nodiscard]] std::span<const std::uint8_t> counted() const noexcept { return counted_; }
    /// Whether the terms of row i are counted.
    [[nodiscard]] bool counts(std::size_t i) const noexcept { return counted_.empty() || counted_[i] != 0; }
    /// Whether the terms of the pair or bond of rows (i, j) are counted: its lower-id particle's row.
    [[nodiscard]] bool counts(std::span<const particle_id> ids, std::size_t i, std::size_t j) const noexcept {
        return counted_.empty() || counted_[ids[i] < ids[j] ? i : j] != 0;
    }
    /// Gives a force loop's sink the memory and the rows counted (stable ids `ids`).
    template <class Sink>
    void attach(Sink& sink, std::span<const particle_id> ids) noexcept {
        sink.memory = &memory_;
        sink.counted = counted_.empty() ? nullptr : counted_.data();
        sink.ids = ids.data();
    }

    /// Whether the tallies run (from the first step, or the first after `restart`).
    [[nodiscard]] bool started() const noexcept { return started_; }
    /// The next step starts the ledger again from the state it finds.
    void restart() noexcept { started_ = false; }
    /// Starts the tallies: `stored` J in the scene, the driven particles putting in `power` W.
    void start(double stored, double power) noexcept {
        balance_ = {};
        balance_.start = stored;
        for (auto& q : parts_) q = {};
        power_prev_ = power;
        started_ = true;
    }

    /// Room for the tallies of n threads (never fewer than before: a checkpoint keeps them all).
    void use_threads(std::size_t n) { parts_.resize(std::max(parts_.size(), n)); }
    /// Thread t's tally (t below the count given to `use_threads`).
    [[nodiscard]] tally& part(std::size_t t) noexcept { return parts_[t]; }
    [[nodiscard]] memory_type& memory() noexcept { return memory_; }
    [[nodiscard]] const memory_type& memory() const noexcept { return memory_; }
    /// A bond broke holding e J.
    void add_breakage(double e) noexcept { balance_.breakage += e; }

    /// After a force evaluation that ended a step of h (0: the first one): the tallies into
    /// the balance, in thread order, and the driven work by the trapezoidal rule.
    void account(double h) noexcept {
        double power = 0.0;
        for (auto& q : parts_) {
            power += q.power_in + q.field.power_in;
            balance_.damping += q.damping;
            balance_.field_dissipated += q.field.dissipated;
            balance_.friction += q.friction;
            balance_.local_damping += q.local;
            q = {};
        }
        balance_.work_in += 0.5 * h * (power_prev_ + power);
        power_prev_ = power;
    }

    /// The balance now: the tallies, with the stored energies that `stored(e)` writes into e
    /// (the start too, while the ledger has not started).
    template <class Stored>
    [[nodiscard]] energy_balance now(Stored&& stored) const {
        energy_balance e = balance_;
        stored(e);
        if (!started_) e.start = e.stored();
        return e;
    }

    /// The kinetic energy m v^2 / 2 + I w^2 / 2 and the potential -m g . x of the free
    /// particles of `p` into e (translation and rotation free separately), J. The kinetic
    /// energy is the integrator's own measure where it has one and the forces of the state are
    /// known (`forces_valid`, time step dt): velocity Verlet's m v_{n-1/2} . v_{n+1/2} / 2,
    /// which its steps keep far better than m v_n^2 / 2.
    /// `counted`: the rows counted (empty: all); an integrator's correction then takes them too.
    template <class Integrator>
    static void motion_energy(const particle_store<Dim>& p, const vector& gravity, bool forces_valid, scalar dt,
                              energy_balance& e, std::span<const std::uint8_t> counted = {}) {
        const auto im = p.inv_mass();
        const auto ii = p.inv_inertia();
        const auto m = p.mass();
        const auto in = p.inertia();
        double kin = 0.0, pot = 0.0;
        for (std::size_t i = 0; i < p.size(); ++i) {
            if (!counted.empty() && counted[i] == 0) continue;
            if (im[i] > scalar(0)) {
                double v2 = 0.0, gx = 0.0;
                for (int c = 0; c < D; ++c) {
                    v2 += double(p.v(c)[i]) * double(p.v(c)[i]);
                    gx += double(gravity[c]) * double(p.x(c)[i]);
                }
                kin += 0.5 * double(m[i]) * v2;
                pot -= double(m[i]) * gx;
            }
            if (ii[i] > scalar(0)) {
                double w2 = 0.0;
                for (int c = 0; c < R; ++c) w2 += double(p.omega(c)[i]) * double(p.omega(c)[i]);
                kin += 0.5 * double(in[i]) * w2;
            }
        }
        if constexpr (requires { Integrator::kinetic_energy_correction(p, scalar(0), counted); }) {
            if (forces_valid) kin += Integrator::kinetic_energy_correction(p, dt, counted);
        } else if constexpr (requires { Integrator::kinetic_energy_correction(p, scalar(0)); }) {
            if (!counted.empty())
                throw std::logic_error("the integrator's kinetic energy correction cannot count part of the rows");
            if (forces_valid) kin += Integrator::kinetic_energy_correction(p, dt);
        }
        e.kinetic = kin;
        e.gravity_potential = pot;
    }

    /// Power the driven particles [lo, hi) of `p` put into the scene, W: minus that of the
    /// forces and torques the scene puts on them.
    /// `counted`: the rows counted (empty: all).
    [[nodiscard]] static double driven_power(const particle_store<Dim>& p, std::size_t lo, std::size_t hi,
                                             std::span<const std::uint8_t> counted = {}) noexcept {
        const auto im = p.inv_mass();
        double power = 0.0;
        for (std::size_t i = lo; i < hi; ++i) {
            if (im[i] > scalar(0) || (!counted.empty() && counted[i] == 0)) continue;
            for (int c = 0; c < D; ++c) power -= double(p.f(c)[i]) * double(p.v(c)[i]);
            for (int c = 0; c < R; ++c) power -= double(p.torque(c)[i]) * double(p.omega(c)[i]);
        }
        return power;
    }

    /// Whether the memory fits a list of `pairs` slots (or is empty: never used).
    [[nodiscard]] bool fits(std::size_t pairs) const noexcept {
        return memory_.fd.empty() || (memory_.fd.size() == pairs && memory_.spring.size() == pairs);
    }

    /// For checkpoints (io/checkpoint.hpp), in this order.
    template <class Archive>
    void serialize(Archive& ar) {
        ar(balance_)(memory_)(parts_)(power_prev_)(started_);
    }

private:
    energy_balance balance_; // the tallies (its stored energies unused: read off the state)
    memory_type memory_;
    std::vector<tally> parts_; // one per thread of the last threaded step
    double power_prev_ = 0.0;  // the driven power at the last force evaluation, W
    bool started_ = false;
    std::vector<std::uint8_t> counted_; // by row (empty: all); not kept in checkpoints
};

} // namespace floe::sim
