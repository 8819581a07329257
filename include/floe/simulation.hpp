// SPDX-License-Identifier: MIT
/// @file
/// `simulation<Model>`: particles, the policies of `Model`, and the step loop
///
///   before_force (integrator: kick, drift)
///   neighbour list update (only when a particle moved more than skin/2)
///   zero forces -> contacts -> bonds -> gravity on free particles -> the model's fields
///   after_force (integrator: kick)
///
/// A policy that is switched off (`no_contact`, `no_bond`) is compiled out with `if constexpr`.
/// The class holds the state and runs the loop; each other job is a part of it, in sim/: the
/// contacts' and the bonds' state, the clock, the time-step policy, the guard, gravity, local
/// damping, the energy ledger, the memory order and the threaded step. Bonds between touching
/// particles are made by `scene::bond_touching` (scene/bonding.hpp).
#pragma once

#include <floe/bond/break_record.hpp>
#include <floe/core/energy.hpp>
#include <floe/core/error.hpp>
#include <floe/core/material.hpp>
#include <floe/core/model.hpp>
#include <floe/detail/bond_loop.hpp>
#include <floe/detail/force_sink.hpp>
#include <floe/sim/bond_state.hpp>
#include <floe/sim/clock.hpp>
#include <floe/sim/contact_state.hpp>
#include <floe/sim/energy_ledger.hpp>
#include <floe/sim/fields.hpp>
#include <floe/sim/gravity.hpp>
#include <floe/sim/guard.hpp>
#include <floe/sim/local_damping.hpp>
#include <floe/sim/ordering.hpp>
#include <floe/sim/thread_scheduler.hpp>
#include <floe/sim/time_step.hpp>
#include <floe/store/particle_store.hpp>

#include <array>
#include <cstddef>
#include <cstdint>
#include <exception>
#include <span>
#include <string>
#include <type_traits>
#include <vector>

namespace floe {

template <class Model>
class simulation {
    static constexpr int D = Model::dimension::dim;
    static constexpr int R = Model::dimension::rot_dim;

public:
    using model_type = Model;
    using dimension = typename Model::dimension;
    using contact_law = typename Model::contact_law;
    using bond_law = typename Model::bond_law;
    using integrator = typename Model::integrator;
    using scalar = typename dimension::scalar;
    using vector = typename dimension::vector;
    using store_type = particle_store<dimension>;
    using contact_state = sim::contact_state<dimension, contact_law>;
    using neighbor_list = typename contact_state::list_type;
    using bond_state = sim::bond_state<dimension, bond_law>;
    using bond_store_type = typename bond_state::store_type;
    using field_set = sim::field_set<dimension, contact_law, typename Model::fields>;
    /// Components of a position and of a spin.
    static constexpr int dim = dimension::dim;
    static constexpr int rot_dim = dimension::rot_dim;
    /// Numbers of contact history per pair (the law's `history_size`).
    static constexpr int history_size = contact_state::history_size;
    /// Components of the couple a contact law applies (0: a law without couples).
    static constexpr int couple_dim = contact::has_couples<contact_law> ? R : 0;
    static constexpr bool has_contacts = contact_law::enabled;
    static constexpr bool has_bonds = bond_law::enabled;
    static constexpr bool has_fields = !field_set::empty;
    /// Whether the model keeps the energy ledger (`floe::track_energy`).
    static constexpr bool tracks_energy = Model::energy_tracking::enabled;
    /// What each touching pair carries by its particles' stable ids when the particles are cut
    /// down or replaced (`keep_particles`, `replace_part`): the law's history, and with the
    /// energy ledger its memory of the pair (the tangential force and couple, which turn with the
    /// pair's orientation, then the dashpot's force and the springs' energy, which do not).
    using contact_carry = sim::spring_carry<scalar, history_size + (tracks_energy ? dim + couple_dim + 2 : 0),
                                            tracks_energy ? 2 : 0>;

    explicit simulation(dimension dim, contact_law contact = {}, bond_law bond = {})
        : store_(dim), contact_(contact), bond_(bond) {}

    // --- building the scene ------------------------------------------------------------
    /// Adds a material; returns its index for `particle_spec::material`.
    std::uint16_t add_material(const material<scalar>& m) {
        const auto id = store_.add_material(m);
        contacts_.set_materials(store_.materials());
        return id;
    }
    /// Adds a particle; returns its stable id.
    particle_id add_particle(const particle_spec<dimension>& spec) {
        const auto id = store_.add(spec);
        refresh();
        time_step_.scene_edited();
        return id;
    }
    /// Gravity, m/s^2 (default none). Acts on free particles only.
    void set_gravity(const vector& g) {
        gravity_.set(g);
        refresh();
    }
    /// Verlet skin, m. Default: 0.1 of the mean diameter at the first neighbour build.
    void set_skin(scalar skin) { contacts_.set_skin(skin); }
    /// The Verlet skin the next neighbour build uses, m: the one set, or the default for the
    /// particles now.
    [[nodiscard]] scalar skin() const noexcept { return contacts_.skin_for(store_); }
    /// After editing `particles()` by hand: forces and neighbour list are renewed before the next step.
    void refresh() noexcept {
        forces_valid_ = false;
        contacts_.list.invalidate();
    }

    // --- bonds (sim/bond_state.hpp) ----------------------------------------------------
    /// Bonds particles `a` and `b` (stable ids) with the bond law's constants for their radii.
    /// Returns the bond's index. `scene::bond_touching` bonds every touching pair.
    std::size_t add_bond(particle_id a, particle_id b)
        requires(has_bonds)
    {
        const std::size_t made = bonds_.add(store_, bond_, a, b);
        refresh();
        time_step_.scene_edited();
        return made;
    }
    /// Whether overlapping bonded pairs also feel the contact law (default true: the parallel
    /// bond acts beside the contact, as in the paper).
    void set_contact_between_bonded(bool on) noexcept {
        contacts_.between_bonded = on;
        refresh();
    }
    [[nodiscard]] bool contact_between_bonded() const noexcept { return contacts_.between_bonded; }
    [[nodiscard]] const bond_store_type& bonds() const noexcept { return bonds_.store; }
    [[nodiscard]] bond_store_type& bonds() noexcept { return bonds_.store; }
    /// Every bond broken so far, in order.
    [[nodiscard]] const std::vector<bond::break_record>& breaks() const noexcept { return bonds_.breaks; }
    /// Strain energy stored in the intact bonds, J (the bond law's `energy`).
    [[nodiscard]] double bond_energy() const
        requires(has_bonds)
    {
        return bonds_.energy(bond_);
    }
    /// Strain energy of bond b from its state (the bond law's `energy`), J.
    [[nodiscard]] double bond_energy(std::size_t b) const
        requires(has_bonds)
    {
        return bonds_.energy(bond_, b);
    }

    // --- time step (sim/time_step.hpp) -------------------------------------------------
    /// Stable limit of the time step for the current scene, s (+infinity when nothing
    /// interacts). See detail/stability.hpp.
    [[nodiscard]] double critical_time_step() {
        time_step_.begin(store_.size());
        if constexpr (has_contacts) {
            prepare_neighbors();
            time_step_.add_contacts(store_, contact_, contacts_.list,
                                    [this](std::size_t i, std::size_t j) { return contacts_.props(store_, i, j); });
        }
        if constexpr (has_bonds) time_step_.add_bonds(store_, bonds_.store, bond_);
        return time_step_.limit();
    }
    /// Sets the time step, s: refused unless finite and positive and, unless `check` is `force`,
    /// within `critical_time_step()` and what the scalar resolves (`time_step_policy::accept`).
    void set_time_step(double dt, time_step_check check = time_step_check::enforce) {
        time_step_.accept(store_, dt, check, [this] { return critical_time_step(); });
        clock_.set_dt(dt);
    }
    /// Sets the time step to `fraction` of the critical one; returns it.
    double set_time_step_fraction(double fraction) {
        clock_.set_dt(time_step_.accept_fraction(store_, fraction, [this] { return critical_time_step(); }));
        return clock_.dt;
    }
    /// Throws `floe::unstable_time_step` when dt is above `critical_time_step()`; `what` ends the message.
    void require_stable(double dt, const std::string& what) {
        sim::time_step_policy<scalar>::require_stable(dt, critical_time_step(), what);
    }
    /// Throws `floe::invalid_argument` when the scalar cannot resolve the scene at time step dt.
    void check_resolution(double dt) const { sim::time_step_policy<scalar>::check_resolution(store_, dt); }
    [[nodiscard]] double time_step() const noexcept { return clock_.dt; }

    // --- memory order (sim/ordering.hpp) -----------------------------------------------
    /// Reorders the particles along a Morton curve, so that neighbours in space are neighbours in
    /// memory, and sorts the bonds by their first particle. Stable ids, bond states, break
    /// records and the contacts' springs are kept; store and bond indices change.
    void sort_particles() {
        const std::size_t n = store_.size();
        if (n < 2) return;
        sim::spring_carry<scalar, history_size> springs;
        if constexpr (has_contacts) springs.take(store_.ids(), contacts_.list, contacts_.history, n);
        const auto order = sim::morton_order(store_);
        if constexpr (tracks_energy) ledger_.set_counted({}); // a whole scene's order: every row
        store_.permute(order);
        if constexpr (has_fields) fields_.permute(order);
        if constexpr (has_bonds) bonds_.store.renumber(sim::inverse_order(order), bond::swap_parity_of<bond_law, D>);
        scheduler_.forget_orders();
        contacts_.list.invalidate();
        if constexpr (has_contacts) {
            prepare_neighbors(); // rebuilds the list (its carried springs are replaced here)
            springs.give(store_.ids(), contacts_.list, contacts_.history, n);
            if constexpr (tracks_energy) contacts_.rest_memory(store_, contact_, ledger_.memory());
        }
    }

    /// Keeps the particles at the increasing indices `keep` and the bonds between them, and
    /// drops the rest: a rank's part of a scene in a domain decomposition (mpi/decomposition.hpp).
    /// The kept particles keep their order, stable ids and state, the kept bonds their order and
    /// state, the touching pairs among them their springs; the break log stays whole. Throws
    /// `floe::invalid_argument` for indices that do not increase or are out of range. With the
    /// energy ledger, the pairs keep its memory and every row is counted again
    /// (`set_counted_rows`).
    void keep_particles(std::span<const std::uint32_t> keep) {
        const std::size_t n = store_.size();
        for (std::size_t m = 0; m < keep.size(); ++m)
            if (keep[m] >= n || (m > 0 && keep[m] <= keep[m - 1]))
                throw invalid_argument("the particles to keep must be increasing indices below " + std::to_string(n));
        const contact_carry springs = contact_springs();
        std::vector<std::uint32_t> new_index(n, bond_store_type::npos);
        for (std::size_t m = 0; m < keep.size(); ++m) new_index[keep[m]] = static_cast<std::uint32_t>(m);
        store_.select(keep);
        if constexpr (has_fields) fields_.select(keep);
        if constexpr (has_bonds) (void)bonds_.store.select(new_index, bond::swap_parity_of<bond_law, D>);
        relist(springs);
    }

    /// The contacts' springs now, keyed by the stable ids of each pair (`contact_carry`; empty
    /// without a contact history or ledger): what `replace_part` takes back.
    [[nodiscard]] contact_carry contact_springs() const {
        contact_carry springs;
        if constexpr (has_contacts) {
            std::vector<scalar> zeros; // the ledger's memory before its first evaluation
            springs.take(store_.ids(), contacts_.list, carried_columns(*this, zeros), store_.size());
        }
        return springs;
    }
    /// Replaces the particles by `particles` (in increasing stable id, as the whole scene holds
    /// them), the bonds by `bonds` (indices into `particles`, in the whole scene's bond order),
    /// the contacts' springs by `springs` (for the pairs the new list holds) and the break log by
    /// `breaks`; the time, the laws and the settings stay. How a rank takes its new part of a
    /// scene when particles move between ranks (mpi/decomposition.hpp). Throws
    /// `floe::invalid_argument` for a bond whose particles are out of range or not increasing.
    /// With the energy ledger, every row is counted again (`set_counted_rows`).
    void replace_part(store_type particles, bond_store_type bonds, const contact_carry& springs,
                      std::vector<bond::break_record> breaks)
        requires(!has_fields)
    {
        replace_rows(std::move(particles), std::move(bonds), springs, std::move(breaks));
    }
    /// The same for a model with fields: `fields` holds the fields' per-particle state of
    /// `particles`, row for row (sim/fields.hpp, `append`); the fields' own settings stay.
    void replace_part(store_type particles, bond_store_type bonds, const contact_carry& springs,
                      std::vector<bond::break_record> breaks, const field_set& fields)
        requires(has_fields)
    {
        replace_rows(std::move(particles), std::move(bonds), springs, std::move(breaks));
        const std::size_t n = store_.size();
        std::vector<std::uint32_t> all(n);
        for (std::size_t i = 0; i < n; ++i) all[i] = static_cast<std::uint32_t>(i);
        fields_.select({});
        fields_.append(fields, all);
    }
    /// The model's fields together: what a part of a distributed scene moves with its particles
    /// (`replace_part`).
    [[nodiscard]] const field_set& fields() const noexcept { return fields_; }

private:
    void replace_rows(store_type particles, bond_store_type bonds, const contact_carry& springs,
                      std::vector<bond::break_record> breaks) {
        for (std::size_t b = 0; b < bonds.size(); ++b)
            if (!(bonds.first()[b] < bonds.second()[b] && bonds.second()[b] < particles.size()))
                throw invalid_argument("replace_part: bond " + std::to_string(b) +
                                       " has particles out of range or not in increasing order");
        store_ = std::move(particles);
        if constexpr (has_bonds) {
            bonds_.store = std::move(bonds);
            bonds_.breaks = std::move(breaks);
        }
        relist(springs);
    }

public:
    // --- threads (sim/thread_scheduler.hpp) --------------------------------------------
    /// Threads for the step (default 1; 0: as many as the scene gains from, see
    /// `auto_work_per_thread`). Results do not depend on the count. Throws
    /// `floe::invalid_argument` above 1 when the including code is not compiled with OpenMP.
    void set_threads(unsigned n) { scheduler_.set_threads(n); }
    /// The threads the next step uses.
    [[nodiscard]] unsigned threads() const noexcept { return scheduler_.threads(*this); }
    /// With `set_threads(0)`: the fewest items (particles, bonds, listed pairs) per thread.
    static constexpr std::size_t auto_work_per_thread = sim::thread_scheduler<dimension>::auto_work_per_thread;
    /// Whether this translation unit was compiled with OpenMP.
    static constexpr bool openmp_enabled = sim::openmp_enabled;
    /// Threads OpenMP would use (1 without OpenMP).
    [[nodiscard]] static unsigned available_threads() noexcept { return sim::available_threads(); }

    // --- running -------------------------------------------------------------------------
    /// The guard: `step` makes the test of `check` every `every` steps (default 100; 0: off).
    void set_guard(std::size_t every) noexcept { guard_.set_every(every); }
    [[nodiscard]] std::size_t guard() const noexcept { return guard_.every(); }
    /// Cundall's local damping alpha in [0, 1) (sim/local_damping.hpp); 0, the default, is off.
    void set_local_damping(double alpha) {
        damping_.set(alpha);
        refresh();
    }
    [[nodiscard]] double local_damping() const noexcept { return damping_.alpha(); }

    /// The energy ledger now (core/energy.hpp): stored energies from the state, work and
    /// dissipation tallied since the ledger started (the first step, or `reset_energy`).
    [[nodiscard]] energy_balance energy()
        requires(tracks_energy)
    {
        return ledger_.now([&](energy_balance& e) { stored_energy(e); });
    }
    /// For a part of a distributed scene (mpi/decomposition.hpp): the ledger counts only the
    /// terms of the rows where `rows` is nonzero (a particle's where its row is, a pair's and a
    /// bond's where its lower-id particle's row is), so that the parts' balances add up to the
    /// whole scene's (sim/energy_ledger.hpp); empty: every row, as a whole scene counts. Cutting
    /// or replacing the particles counts every row again. Throws `floe::invalid_argument` when
    /// `rows` is neither empty nor one entry per particle.
    void set_counted_rows(std::vector<std::uint8_t> rows)
        requires(tracks_energy)
    {
        if (!rows.empty() && rows.size() != store_.size())
            throw invalid_argument("counted rows: " + std::to_string(rows.size()) + " entries for " +
                                   std::to_string(store_.size()) + " particles");
        ledger_.set_counted(std::move(rows));
    }
    /// The ledger's running sums (the work and dissipation so far, the start, the driven power
    /// of the last evaluation), and their replacement: how a distributed scene gives one part
    /// the whole scene's and takes the sum of the parts' back (mpi/decomposition.hpp).
    [[nodiscard]] typename sim::energy_ledger<dimension, couple_dim>::totals energy_totals() const
        requires(tracks_energy)
    {
        return ledger_.running();
    }
    void set_energy_totals(const typename sim::energy_ledger<dimension, couple_dim>::totals& t)
        requires(tracks_energy)
    {
        ledger_.set_running(t);
    }
    /// Restarts the ledger at the current state: work and dissipation from zero.
    void reset_energy()
        requires(tracks_energy)
    {
        ledger_.restart();
    }

    /// Advances `n` steps. Throws `floe::simulation_error` when the guard trips (at that step).
    void step(std::size_t n = 1) { step_with(n, no_hook{}); }
    /// Advances `n` steps as `step` does, calling `between(particles())` in each step after the
    /// integrator's first half (the drift) and before the forces: where a distributed step brings
    /// its ghosts up to date (mpi/decomposition.hpp). A hook with `field_sum()` also gives the sum
    /// of the fields' totals (concepts/field.hpp: a wall's load over the ranks in stable-id
    /// order). With a hook the step runs on one thread.
    template <class Between>
    void step_with(std::size_t n, Between&& between) {
        if (!(clock_.dt > 0.0)) throw invalid_argument("time step is not set (call set_time_step first)");
        if (store_.empty()) throw invalid_argument("the scene is empty: add particles before stepping");
        if constexpr (has_fields) fields_.prepare(store_, clock_.time); // a field refuses here, off the threads
        if (time_step_.recheck_due()) // particles or bonds added since set_time_step: its checks again
            time_step_.recheck(store_, clock_.dt, [this] { return critical_time_step(); });
        if constexpr (tracks_energy)
            if (!ledger_.started()) start_ledger();
        if (guard_.every() == 0) return advance(n, between);
        while (n > 0) {
            const std::size_t m = guard_.steps_before_check(clock_.steps, n);
            advance(m, between);
            n -= m;
            if (guard_.due(clock_.steps)) check();
        }
    }
    /// The guard's test now (sim/guard.hpp): throws `floe::simulation_error` for a non-finite
    /// state or a particle that moves more than half its radius (or half a radian) a step.
    void check() const { sim::guard::check(store_, clock_.dt, time_step_.check(), clock_.steps, clock_.time); }
    /// Simulated time, s.
    [[nodiscard]] double time() const noexcept { return clock_.time; }
    [[nodiscard]] std::uint64_t step_count() const noexcept { return clock_.steps; }

    // --- state (sim/contact_state.hpp for the pairs) -----------------------------------
    [[nodiscard]] store_type& particles() noexcept { return store_; }
    [[nodiscard]] const store_type& particles() const noexcept { return store_; }
    [[nodiscard]] const contact_law& contact() const noexcept { return contact_; }
    [[nodiscard]] const bond_law& bond() const noexcept { return bond_; }
    /// The model's field of type F (concepts/field.hpp): set it up through this reference.
    template <class F> [[nodiscard]] F& field() noexcept { return fields_.template get<F>(); }
    template <class F> [[nodiscard]] const F& field() const noexcept { return fields_.template get<F>(); }
    [[nodiscard]] const neighbor_list& neighbors() const noexcept { return contacts_.list; }
    /// Number of touching pairs at the last force evaluation.
    [[nodiscard]] std::size_t contact_count() const noexcept { return touching_; }
    /// The contact law's history of the pair in neighbour-list slot k (for hooke and hertz the
    /// tangential spring displacement, m).
    [[nodiscard]] std::array<scalar, std::size_t(history_size)> history_at(std::size_t k) const noexcept {
        return contacts_.history_at(k);
    }
    /// Elastic energy stored in the contacts, J: the normal springs plus the law's history springs.
    [[nodiscard]] double contact_energy() const
        requires(has_contacts)
    {
        return contacts_.energy(store_, contact_);
    }

    /// The whole state in a fixed order, for checkpoints (io/checkpoint.hpp): each part's
    /// state, the forces of the last evaluation. Not kept: the thread count (a setting of the
    /// machine; results do not depend on it) and scratch that the next step rebuilds.
    template <class Archive>
    void serialize(Archive& ar) {
        auto& c = contacts_; // its fields lie among the others in the format's order
        ar(store_)(contact_)(bond_)(c.list)(c.moduli)(c.history)(bonds_.store)(bonds_.breaks)(c.skip);
        ar(c.between_bonded)(gravity_)(c.skin)(c.skin_set)(forces_valid_)(clock_);
        ar(touching_)(guard_)(damping_)(time_step_)(ledger_);
        if constexpr (has_fields) ar(fields_);
        if constexpr (Archive::loading) {
            const std::size_t n = store_.size(), pairs = c.list.pair_count();
            bool ok = c.fits(store_.materials().size()) && (!tracks_energy || ledger_.fits(pairs));
            for (const std::uint32_t j : bonds_.store.second()) ok = ok && j < n;
            if (!ok) ar.fail("corrupt: the simulation's fields disagree");
            scheduler_.reset(); // per-thread orders and shares: rebuilt by the next threaded step
        }
    }

private:
    friend class sim::thread_scheduler<dimension>; // runs the force loops below in shares
    using ledger_type = sim::energy_ledger<dimension, couple_dim>;

    /// After the particles were cut down or replaced: lists the pairs again and gives them the
    /// springs carried by their stable ids.
    void relist(const contact_carry& springs) {
        scheduler_.forget_orders();
        contacts_.list.invalidate();
        if constexpr (tracks_energy) ledger_.set_counted({});
        if constexpr (has_contacts) {
            if (!store_.empty()) {
                prepare_neighbors();
                if constexpr (tracks_energy) ledger_.memory().clear(contacts_.list.pair_count());
                std::vector<scalar> unused;
                auto columns = carried_columns(*this, unused);
                springs.give(store_.ids(), contacts_.list, columns, store_.size());
            }
        }
    }
    /// The columns `contact_carry` carries, by list slot: the law's history, then the ledger's
    /// memory (`zeros` stands in for a memory not filled yet; a const `self` reads).
    template <class Self>
    [[nodiscard]] static auto carried_columns(Self& self, std::vector<scalar>& zeros) {
        using S = std::conditional_t<std::is_const_v<Self>, const scalar, scalar>;
        std::array<std::span<S>, std::size_t(contact_carry::width)> cols{};
        std::size_t c = 0;
        for (auto& h : self.contacts_.history) cols[c++] = std::span<S>(h);
        if constexpr (tracks_energy) {
            auto& m = self.ledger_.memory();
            const std::size_t pairs = self.contacts_.list.pair_count();
            const bool filled = m.fd.size() == pairs;
            if (!filled) zeros.assign(pairs, scalar(0));
            const auto col = [&](auto& v) { return filled ? std::span<S>(v) : std::span<S>(zeros); };
            for (auto& v : m.ft) cols[c++] = col(v);
            for (auto& v : m.couple) cols[c++] = col(v);
            cols[c++] = col(m.fd);
            cols[c++] = col(m.spring);
        }
        return cols;
    }

    /// Brings the neighbour list up to date (`rebuild`: at once, without the displacement
    /// check, which the threads made on their shares).
    void prepare_neighbors(bool rebuild = false) {
        bool rebuilt = true;
        try {
            if (rebuild) contacts_.rebuild(store_);
            else rebuilt = contacts_.update(store_);
        } catch (const std::exception&) {
            check(); // a non-finite position: name the step and the particle
            throw;
        }
        if (rebuilt) {
            if constexpr (tracks_energy) ledger_.memory().remap(contacts_.list.previous_slot(), neighbor_list::npos);
            if constexpr (has_bonds) contacts_.map_bond_slots(bonds_.store);
        }
    }

    void compute_forces(scalar h) {
        no_hook none;
        compute_forces(h, none);
    }
    /// The forces; the fields' totals summed by the step hook's `field_sum()` where it has one
    /// (a distributed step's order over the ranks, concepts/field.hpp).
    template <class Hook>
    void compute_forces(scalar h, Hook& hook) {
        store_.clear_forces();
        if constexpr (has_fields) fields_.prepare(store_, evaluation_time(h));
        if constexpr (tracks_energy) ledger_.use_threads(1);
        if constexpr (has_contacts) {
            prepare_neighbors();
            detail::scatter_sink<dimension, tracks_energy, couple_dim> sink(store_);
            if constexpr (tracks_energy) ledger_.attach(sink, store_.ids());
            touching_ = contacts_.forces(store_, contact_, h, 0, store_.size(), sink);
            if constexpr (tracks_energy) {
                ledger_.part(0).damping += sink.damping;
                ledger_.part(0).friction += sink.friction;
            }
        }
        if constexpr (has_bonds) {
            detail::scatter_sink<dimension, tracks_energy, couple_dim> sink(store_);
            auto on_break = [&](std::size_t b, bond::break_mode mode, scalar sigma, scalar tau) {
                commit_break(b, make_break_record(b, mode, sigma, tau));
                bonds_.store.break_bond(b);
            };
            detail::bond_forces_range(store_, bonds_.store, bond_, h, 0, bonds_.store.size(), sink, on_break);
        }
        gravity_.apply(store_);
        finish_forces(0, store_.size(), h, tracks_energy ? &ledger_.part(0) : nullptr);
        if constexpr (has_fields) {
            if constexpr (requires { hook.field_sum(); }) fields_.commit(store_, hook.field_sum());
            else fields_.commit(store_);
        }
        if constexpr (tracks_energy) ledger_.account(double(h));
        forces_valid_ = true;
    }
    /// After the forces of [lo, hi) are summed: the fields, local damping, and (ledger on,
    /// `part` given) the power of the driven particles and the local damping's dissipation over h.
    void finish_forces(std::size_t lo, std::size_t hi, scalar h, typename ledger_type::tally* part) {
        if constexpr (has_fields) {
            typename field_set::context ctx{store_, contact_, lo, hi, h, evaluation_time(h), gravity_.value(),
                                            part ? &part->field : nullptr, counted_rows()};
            fields_.apply(ctx);
        }
        if (damping_.on()) {
            const double lost = damping_.apply<tracks_energy>(store_, lo, hi, counted_rows());
            if (part) part->local += lost * double(h);
        }
        if constexpr (tracks_energy)
            if (part) part->power_in += ledger_type::driven_power(store_, lo, hi, ledger_.counted());
    }

    /// The step's hook where none is given.
    struct no_hook {
        void operator()(store_type&) const noexcept {}
    };
    template <class Between>
    void advance(std::size_t n, Between& between) {
        const auto h = static_cast<scalar>(clock_.dt);
#ifdef _OPENMP
        if constexpr (std::is_same_v<std::remove_cvref_t<Between>, no_hook>)
            if (const unsigned team = threads(); team > 1) return scheduler_.step(*this, n, h, team);
#endif
        if (!forces_valid_) compute_forces(scalar(0), between);
        for (std::size_t s = 0; s < n; ++s) {
            integrator::before_force(store_, h);
            between(store_);
            compute_forces(h, between);
            integrator::after_force(store_, h);
            clock_.set_step(clock_.steps + 1);
        }
    }

    /// The rows the ledger counts (empty: all, and always without the ledger).
    [[nodiscard]] std::span<const std::uint8_t> counted_rows() const noexcept {
        if constexpr (tracks_energy) return ledger_.counted();
        else return {};
    }
    /// Time of the positions a force evaluation ending a step of h sees (h = 0: the first), s.
    [[nodiscard]] double evaluation_time(scalar h) const noexcept {
        return h > scalar(0) ? clock_.at(clock_.steps + 1) : clock_.time;
    }

    /// The stored energies of the current state into e.
    /// The stored energies of the current state into e (of the rows the ledger counts).
    void stored_energy(energy_balance& e) const {
        const auto counted = ledger_.counted();
        ledger_type::template motion_energy<integrator>(store_, gravity_.value(), forces_valid_, scalar(clock_.dt), e,
                                                        counted);
        const auto pair_counted = [&](std::size_t i, std::size_t j) { return ledger_.counts(store_.ids(), i, j); };
        (void)pair_counted; // a model without bonds or contacts
        if constexpr (has_bonds) e.bond_strain = bonds_.energy_where(bond_, pair_counted);
        if constexpr (has_contacts) e.contact_elastic = contacts_.energy(store_, contact_, pair_counted);
        if constexpr (has_fields) e.field_stored = fields_.energy(store_, gravity_.value(), counted);
    }
    /// Starts the ledger at the current state, the forces and the list brought up to date first.
    void start_ledger() {
        if (!forces_valid_) compute_forces(scalar(0));
        if constexpr (has_contacts) prepare_neighbors();
        energy_balance e;
        stored_energy(e);
        ledger_.start(e.stored(),
                      forces_valid_ ? ledger_type::driven_power(store_, 0, store_.size(), ledger_.counted()) : 0.0);
    }

    /// The record of bond b breaking in the step in progress (steps + 1, ending at the break).
    [[nodiscard]] bond::break_record make_break_record(std::size_t b, bond::break_mode mode, scalar sigma,
                                                       scalar tau) const {
        return make_break_record(b, mode, sigma, tau, clock_.steps);
    }
    /// The same in the step after step `steps` (the threaded step keeps its count off the clock).
    [[nodiscard]] bond::break_record make_break_record(std::size_t b, bond::break_mode mode, scalar sigma, scalar tau,
                                                       std::uint64_t steps) const {
        return bonds_.record(store_, b, mode, sigma, tau, steps + 1, clock_.at(steps + 1));
    }
    /// Logs the break; the pair feels the contact law from the next step on.
    void commit_break(std::size_t b, const bond::break_record& rec) {
        bonds_.breaks.push_back(rec);
        if constexpr (tracks_energy) // before the store clears it; in a part, where its lower-id end is counted
            if (ledger_.counts(store_.ids(), bonds_.store.first()[b], bonds_.store.second()[b]))
                ledger_.add_breakage(bond_energy(b));
        if constexpr (has_contacts) contacts_.bond_broke(bonds_.store.slot()[b], bond_store_type::npos);
    }

    store_type store_;
    contact_law contact_;
    bond_law bond_;
    contact_state contacts_;
    bond_state bonds_;
    sim::gravity<dimension> gravity_;
    bool forces_valid_ = false;
    sim::clock clock_;
    std::size_t touching_ = 0;
    sim::guard guard_;
    sim::local_damping damping_;
    sim::time_step_policy<scalar> time_step_;
    ledger_type ledger_;
    field_set fields_;
    sim::thread_scheduler<dimension> scheduler_;
};

} // namespace floe
