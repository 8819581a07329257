// SPDX-License-Identifier: MIT
/// @file
/// `simulation<Model>`: particles, the policies of `Model`, and the step loop
///
///   before_force (integrator: kick, drift)
///   neighbour list update (only when a particle moved more than skin/2)
///   zero forces -> contacts -> bonds -> external forces (gravity on free particles)
///   after_force (integrator: kick)
///
/// A policy that is switched off (`no_contact`, `no_bond`) is compiled out with `if constexpr`.
/// Time is kept in double whatever the scalar, so float builds do not lose the clock.
#pragma once

#include <floe/bond/break_record.hpp>
#include <floe/core/energy.hpp>
#include <floe/core/error.hpp>
#include <floe/core/material.hpp>
#include <floe/core/model.hpp>
#include <floe/detail/bond_loop.hpp>
#include <floe/detail/contact_loop.hpp>
#include <floe/detail/force_sink.hpp>
#include <floe/detail/stability.hpp>
#include <floe/neighbor/verlet_list.hpp>
#include <floe/store/bond_store.hpp>
#include <floe/store/particle_store.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <span>
#include <string>
#include <utility>
#include <vector>

#ifdef _OPENMP
#include <omp.h>
#endif

namespace floe {

/// Whether `set_time_step` refuses a step above the estimated stable limit.
enum class time_step_check { enforce, force };

template <class Model>
class simulation {
public:
    using model_type = Model;
    using dimension = typename Model::dimension;
    using contact_law = typename Model::contact_law;
    using bond_law = typename Model::bond_law;
    using integrator = typename Model::integrator;
    using scalar = typename dimension::scalar;
    using vector = typename dimension::vector;
    using store_type = particle_store<dimension>;
    using neighbor_list = neighbor::verlet_list<scalar, dimension::dim>;
    using bond_store_type = bond_store_of<dimension, bond_law>;
    static constexpr int D = dimension::dim;
    static constexpr int R = dimension::rot_dim;
    /// Numbers of contact history per pair (the law's `history_size`).
    static constexpr int H = contact::history_size_of<contact_law, D, R>;
    /// Components of the couple a contact law applies (0: a law without couples).
    static constexpr int couple_dim = contact::has_couples<contact_law> ? R : 0;
    static constexpr bool has_contacts = contact_law::enabled;
    static constexpr bool has_bonds = bond_law::enabled;
    /// Whether the model keeps the energy ledger (`floe::track_energy`).
    static constexpr bool tracks_energy = Model::energy_tracking::enabled;

    explicit simulation(dimension dim, contact_law contact = {}, bond_law bond = {})
        : store_(dim), contact_(contact), bond_(bond) {}

    // --- building the scene ------------------------------------------------------------
    /// Adds a material; returns its index for `particle_spec::material`.
    std::uint16_t add_material(const material<scalar>& m) {
        const auto id = store_.add_material(m);
        const auto& mats = store_.materials();
        const std::size_t n = mats.size();
        moduli_.assign(n * n, {});
        for (std::size_t a = 0; a < n; ++a)
            for (std::size_t b = 0; b < n; ++b) moduli_[a * n + b] = combine(mats[a], mats[b]);
        return id;
    }
    /// Adds a particle; returns its stable id.
    particle_id add_particle(const particle_spec<dimension>& spec) {
        const auto id = store_.add(spec);
        refresh();
        scene_changed_ = true;
        return id;
    }
    /// Gravity, m/s^2 (default none). Acts on free particles only.
    void set_gravity(const vector& g) {
        for (int k = 0; k < D; ++k) detail::require_finite("gravity", g[k]);
        gravity_ = g;
        has_gravity_ = !g.isZero();
        refresh();
    }
    /// Verlet skin, m. Default: 0.1 of the mean diameter at the first neighbour build.
    void set_skin(scalar skin) {
        detail::require_non_negative("skin", skin);
        skin_ = skin;
        skin_set_ = true;
        nl_.set_skin(skin);
    }
    /// Call after editing positions or velocities in `particles()` by hand: forces are
    /// recomputed and the neighbour list rebuilt before the next step.
    void refresh() noexcept {
        forces_valid_ = false;
        nl_.invalidate();
    }

    // --- bonds -------------------------------------------------------------------------
    /// Bonds particles `a` and `b` (stable ids) with the bond law's constants for their radii.
    /// Returns the bond's index.
    std::size_t add_bond(particle_id a, particle_id b)
        requires(has_bonds)
    {
        auto i = static_cast<std::uint32_t>(store_.index_of(a));
        auto j = static_cast<std::uint32_t>(store_.index_of(b));
        if (i == j) throw invalid_argument("a bond needs two different particles (id " + std::to_string(a) + ")");
        if (i > j) std::swap(i, j);
        const vector d = store_.position(j) - store_.position(i);
        const scalar dist = d.norm();
        if (!(dist > scalar(0))) throw invalid_argument("bonded particles must not coincide");
        scalar axis[D];
        for (int k = 0; k < D; ++k) axis[k] = d[k] / dist;
        const auto r = store_.radius();
        bonds_.add(i, j, bond_.constants(store_.dimension(), r[i], r[j]), initial_bond_history(axis));
        refresh();
        scene_changed_ = true;
        return bonds_.size() - 1;
    }
    /// A new bond's history along axis n: the law's `initial_history`, or zeros.
    [[nodiscard]] auto initial_bond_history(const scalar (&n)[D]) const noexcept
        requires(has_bonds)
    {
        if constexpr (requires { bond_.initial_history(n); }) return bond_.initial_history(n);
        else return std::array<scalar, std::size_t(bond::history_size_of<bond_law, D>)>{};
    }
    /// Bonds every pair whose gap is at most `tolerance` times the sum of radii (touching
    /// particles of a lattice). Returns the number of bonds made.
    std::size_t bond_touching(scalar tolerance = scalar(1e-6))
        requires(has_bonds)
    {
        detail::require_non_negative("bond tolerance", tolerance);
        if (store_.empty()) return 0;
        // no finer than the scalar resolves at the scene's coordinates (detail::roundoff_tolerance)
        double extent = 0.0;
        for (int k = 0; k < D; ++k)
            for (scalar v : store_.x(k)) extent = std::max(extent, std::abs(double(v)));
        tolerance = std::max(tolerance, scalar(detail::roundoff_tolerance<scalar>(extent, 2.0 * double(store_.min_radius()))));
        neighbor_list nl(scalar(2) * tolerance * store_.max_radius());
        std::array<std::span<const scalar>, D> x;
        for (int k = 0; k < D; ++k) x[k] = store_.x(k);
        nl.build(x, store_.radius());
        const auto off = nl.offsets();
        const auto nb = nl.partners();
        const auto rad = store_.radius();
        const auto ids = store_.ids();
        std::size_t made = 0;
        for (std::size_t i = 0; i < store_.size(); ++i)
            for (std::uint32_t k = off[i]; k < off[i + 1]; ++k) {
                const std::size_t j = nb[k];
                const scalar dist = (store_.position(j) - store_.position(i)).norm();
                if (dist <= (rad[i] + rad[j]) * (scalar(1) + tolerance)) {
                    add_bond(ids[i], ids[j]);
                    ++made;
                }
            }
        return made;
    }
    /// Whether overlapping bonded pairs also feel the contact law (default true: the parallel
    /// bond acts beside the contact, as in the paper).
    void set_contact_between_bonded(bool on) noexcept {
        contact_between_bonded_ = on;
        refresh();
    }
    [[nodiscard]] bool contact_between_bonded() const noexcept { return contact_between_bonded_; }
    [[nodiscard]] const bond_store_type& bonds() const noexcept { return bonds_; }
    [[nodiscard]] bond_store_type& bonds() noexcept { return bonds_; }
    /// Every bond broken so far, in order.
    [[nodiscard]] const std::vector<bond::break_record>& breaks() const noexcept { return breaks_; }

    /// Strain energy stored in the intact bonds, J (the bond law's `energy`).
    [[nodiscard]] double bond_energy() const
        requires(has_bonds)
    {
        double e = 0.0;
        const auto alive = bonds_.alive();
        for (std::size_t b = 0; b < bonds_.size(); ++b)
            if (alive[b]) e += bond_energy(b);
        return e;
    }
    /// Strain energy of bond b from its state (the bond law's `energy`), J.
    [[nodiscard]] double bond_energy(std::size_t b) const
        requires(has_bonds)
    {
        const auto c = bonds_.constants_of(b);
        const auto h = bonds_.history_of(b);
        return bond_.template energy<D>(c.data(), h.data());
    }

    // --- time step ---------------------------------------------------------------------
    /// Stable limit of the time step for the current scene, s (+infinity when nothing
    /// interacts). See detail/stability.hpp.
    [[nodiscard]] double critical_time_step() {
        rows_.reset(store_.size());
        if constexpr (has_contacts) {
            prepare_neighbors();
            add_contact_stiffness();
        }
        if constexpr (has_bonds) add_bond_stiffness();
        return rows_.critical_step();
    }
    /// Sets the time step, s. Throws `floe::invalid_argument` unless finite and positive, and
    /// unless `check` is `force`: `floe::unstable_time_step` when above `critical_time_step()`,
    /// `floe::invalid_argument` when the scalar cannot resolve the motion (`check_resolution`).
    void set_time_step(double dt, time_step_check check = time_step_check::enforce) {
        detail::require_positive("time step", dt);
        if (check == time_step_check::enforce) check_resolution(dt);
        dt_check_ = check;
        scene_changed_ = false;
        if (check == time_step_check::enforce) require_stable(dt, "this scene; use a smaller step or force it");
        rebase_clock();
        dt_ = dt;
    }
    /// Sets the time step to `fraction` of the critical one; returns it.
    double set_time_step_fraction(double fraction) {
        detail::require_in_range("time step fraction", fraction, 1e-9, 1.0);
        const double limit = critical_time_step();
        if (!std::isfinite(limit))
            throw invalid_argument("the scene has no interaction to derive a time step from; give it in seconds");
        check_resolution(fraction * limit);
        rebase_clock();
        dt_ = fraction * limit;
        dt_check_ = time_step_check::enforce;
        scene_changed_ = false;
        return dt_;
    }

    /// Particles or bonds were added after the time step was set: the checks of
    /// `set_time_step` again, on the scene as it is now.
    void recheck_time_step() {
        check_resolution(dt_);
        require_stable(dt_, "the scene as it is now (particles or bonds were added after set_time_step); set "
                            "the step again or force it");
        scene_changed_ = false;
    }
    /// Throws `floe::unstable_time_step` when dt is above `critical_time_step()`; `what` ends
    /// the message ("... the stable limit L s of <what>").
    void require_stable(double dt, const std::string& what) {
        const double limit = critical_time_step();
        if (dt > limit)
            throw unstable_time_step("time step " + detail::format_value(dt) + " s is above the stable limit " +
                                         detail::format_value(limit) + " s of " + what,
                                     dt, limit);
    }

    /// Throws `floe::invalid_argument` when the scalar cannot resolve the scene at time step
    /// dt (float far from the origin, or a slow drive): where neighbouring coordinates at the
    /// scene's largest |x| lie more than 1e-3 of the smallest radius apart (overlaps and bond
    /// stretches would be a few spacings), or where a driven particle's step |v_k| dt is less
    /// than 100 spacings at its position (each step rounds its motion by up to half a spacing,
    /// so the drive would run more than 0.5 % off its speed, or stand still), or more than half
    /// its radius (the guard's limit, `check`: the drive is too fast for the step). Called by
    /// `set_time_step` (unless forced); double passes both tests in any scene of a sane size.
    void check_resolution(double dt) const {
        if (store_.empty()) return;
        const auto spacing = [](scalar x) {
            const scalar a = std::abs(x);
            return double(std::nextafter(a, std::numeric_limits<scalar>::infinity()) - a);
        };
        scalar far = 0;
        for (int k = 0; k < D; ++k)
            for (scalar x : store_.x(k)) far = std::max(far, std::abs(x));
        const double r_min = double(store_.min_radius());
        if (spacing(far) > 1e-3 * r_min)
            throw invalid_argument("coordinates near " + detail::format_value(double(far)) + " m are " +
                                   detail::format_value(spacing(far)) + " m apart in this scalar, more than 1e-3 of " +
                                   "the smallest radius (" + detail::format_value(r_min) +
                                   " m): move the scene to the origin or use double");
        // the components that carry the drive: a driven particle that barely moves (the
        // centre of an imposed strain, a round-off residue of a direction) is not the drive
        const auto motions = store_.motions();
        double fastest = 0.0;
        for (std::size_t i = 0; i < store_.size(); ++i)
            if (motions[i] == motion::driven)
                for (int k = 0; k < D; ++k) fastest = std::max(fastest, std::abs(double(store_.v(k)[i])) * dt);
        for (std::size_t i = 0; i < store_.size(); ++i) {
            if (motions[i] != motion::driven) continue;
            // the guard's limit: a drive that moves a particle more than half its radius a step
            double v2 = 0.0;
            for (int k = 0; k < D; ++k) v2 += double(store_.v(k)[i]) * double(store_.v(k)[i]);
            const double r = double(store_.radius()[i]);
            if (std::sqrt(v2) * dt > 0.5 * r)
                throw invalid_argument("driven particle " + std::to_string(store_.ids()[i]) + " moves " +
                                       detail::format_value(std::sqrt(v2) * dt / r) + " of its radius a step (" +
                                       detail::format_value(std::sqrt(v2)) + " m/s at a time step of " +
                                       detail::format_value(dt) + " s); the step's guard allows half a radius: " +
                                       "at most " + detail::format_value(0.5 * r / dt) + " m/s at this step");
            for (int k = 0; k < D; ++k) {
                const double step = std::abs(double(store_.v(k)[i])) * dt;
                const double gap = spacing(store_.x(k)[i]);
                if (step > 1e-3 * fastest && step < 100.0 * gap)
                    throw invalid_argument(
                        "driven particle " + std::to_string(store_.ids()[i]) + " moves " + detail::format_value(step) +
                        " m a step, under 100 coordinate spacings of this scalar at its position (" +
                        detail::format_value(gap) + " m): round-off would distort the drive; use double, a " +
                        "faster drive or a larger time step");
            }
        }
    }
    [[nodiscard]] double time_step() const noexcept { return dt_; }

    // --- memory order --------------------------------------------------------------------
    /// Reorders the particles along a Morton (Z-order) curve over cells of one largest
    /// diameter, so that neighbours in space are neighbours in memory, and sorts the bonds by
    /// their first particle: the loops then gather from a few cache lines instead of all over
    /// the store. Stable ids, bond states, break records and the contacts' tangential springs
    /// are kept; indices into the store and bond indices change. Scene builders that add
    /// particles row by row already give a good order; a scene added in random order gains
    /// most (bench: `sorted_scene`).
    void sort_particles() {
        const std::size_t n = store_.size();
        if (n < 2) return;
        // the springs of touching pairs, by stable ids (a < b); a spring is the second
        // particle's displacement relative to the first, so it changes sign with the order
        struct spring {
            particle_id a, b;
            std::array<scalar, std::size_t(H)> xi;
        };
        const auto before = [](const spring& x, const spring& y) { return x.a != y.a ? x.a < y.a : x.b < y.b; };
        std::vector<spring> springs;
        const auto ids = store_.ids();
        (void)before, (void)ids; // without contacts there are no springs
        if constexpr (has_contacts) {
            const auto off = nl_.offsets();
            const auto nb = nl_.partners();
            for (std::size_t i = 0; i + 1 < off.size() && i < n; ++i)
                for (std::uint32_t k = off[i]; k < off[i + 1]; ++k) {
                    const particle_id a = ids[i], b = ids[nb[k]];
                    const scalar sign = a < b ? scalar(1) : scalar(-1);
                    std::array<scalar, std::size_t(H)> v;
                    bool any = false;
                    for (int c = 0; c < H; ++c) any |= (v[std::size_t(c)] = sign * xi_[std::size_t(c)][k]) != scalar(0);
                    if (any) springs.push_back({std::min(a, b), std::max(a, b), v});
                }
            std::sort(springs.begin(), springs.end(), before);
        }
        // Morton keys of the cells
        vector lo, hi;
        for (int c = 0; c < D; ++c) {
            const auto x = store_.x(c);
            lo[c] = *std::min_element(x.begin(), x.end());
            hi[c] = *std::max_element(x.begin(), x.end());
        }
        const double cell = 2.0 * double(store_.max_radius());
        constexpr int bits = D == 2 ? 31 : 21;
        std::vector<std::uint64_t> key(n);
        for (std::size_t i = 0; i < n; ++i) {
            std::uint64_t k = 0;
            for (int c = 0; c < D; ++c) {
                const double q = std::floor((double(store_.x(c)[i]) - double(lo[c])) / cell);
                const auto u = static_cast<std::uint64_t>(std::clamp(q, 0.0, double((1ull << bits) - 1)));
                for (int bit = 0; bit < bits; ++bit) k |= ((u >> bit) & 1ull) << (bit * D + c);
            }
            key[i] = k;
        }
        std::vector<std::uint32_t> order(n), new_index(n);
        for (std::size_t i = 0; i < n; ++i) order[i] = static_cast<std::uint32_t>(i);
        std::stable_sort(order.begin(), order.end(), [&](std::uint32_t a, std::uint32_t b) { return key[a] < key[b]; });
        for (std::size_t m = 0; m < n; ++m) new_index[order[m]] = static_cast<std::uint32_t>(m);
        store_.permute(order);
        if constexpr (has_bonds) bonds_.renumber(new_index, bond::swap_parity_of<bond_law, D>);
        bond_incidence_ = {};
        contact_incidence_ = {};
        nl_.invalidate();
        if constexpr (has_contacts) {
            prepare_neighbors(); // rebuilds the list (its carried springs are replaced below)
            const auto off = nl_.offsets();
            const auto nb = nl_.partners();
            const auto new_ids = store_.ids();
            for (std::size_t i = 0; i + 1 < off.size() && i < n; ++i)
                for (std::uint32_t k = off[i]; k < off[i + 1]; ++k) {
                    const particle_id a = new_ids[i], b = new_ids[nb[k]];
                    const scalar sign = a < b ? scalar(1) : scalar(-1);
                    const spring key{std::min(a, b), std::max(a, b), {}};
                    const auto it = std::lower_bound(springs.begin(), springs.end(), key, before);
                    const bool found = it != springs.end() && it->a == key.a && it->b == key.b;
                    for (int c = 0; c < H; ++c) xi_[std::size_t(c)][k] = found ? sign * it->xi[std::size_t(c)] : scalar(0);
                }
            if constexpr (tracks_energy) { // the ledger's memory of the springs, from them
                memory_.clear(nl_.pair_count());
                for_each_touching([&](std::size_t i, std::size_t j, std::uint32_t k, scalar delta, const auto& pr,
                                      const vector& n) {
                    const auto kin = resting_kinematics(i, j, delta, pr, n);
                    std::array<scalar, std::size_t(H)> h = history_at(k);
                    memory_.spring[k] = contact::spring_energy_of(contact_, kin, h.data());
                    const auto f = contact_.force(kin, h.data()); // at rest: the springs' forces
                    for (int c = 0; c < D; ++c) memory_.ft[std::size_t(c)][k] = f.tangential[c];
                    for (int c = 0; c < couple_dim; ++c) memory_.couple[std::size_t(c)][k] = f.couple[c];
                });
            }
        }
    }

    // --- threads -------------------------------------------------------------------------
    /// Threads for the step (default 1). 0: automatic, every thread OpenMP offers for a scene
    /// large enough to gain from them, one for a small one (each step of a threaded run pays
    /// for a few barriers, several microseconds each on a virtual machine, which a scene of a
    /// few thousand bonds does not win back; see `auto_work_per_thread`). Results do not depend
    /// on the count: with more than one thread every force is summed per particle in the order
    /// one thread uses, so any count gives the same bits. Throws `floe::invalid_argument` above
    /// 1 when the including code is not compiled with OpenMP.
    void set_threads(unsigned n) {
        if (n > 1 && !openmp_enabled)
            throw invalid_argument("threads = " + std::to_string(n) +
                                   " needs OpenMP: compile with it (CMake: FLOE_OPENMP=ON) or use 1");
        auto_threads_ = n == 0;
        threads_ = n == 0 ? available_threads() : n;
    }
    /// The threads the next step uses.
    [[nodiscard]] unsigned threads() const noexcept {
        if (!auto_threads_) return threads_;
        std::size_t work = store_.size();
        if constexpr (has_bonds) work += bonds_.size();
        if constexpr (has_contacts) work += nl_.pair_count() > 0 ? nl_.pair_count() : std::size_t(D) * store_.size();
        return unsigned(std::clamp<std::size_t>(work / auto_work_per_thread, 1, threads_));
    }
    /// With `set_threads(0)`: each thread gets at least this many items (particles + bonds +
    /// listed pairs). Measured on the 2D bending beam (docs/performance-notes.md): two threads
    /// lose at d = 10 mm (about 3,800 items) and win at d = 5 mm (about 15,000).
    static constexpr std::size_t auto_work_per_thread = 6000;
    /// Whether this translation unit was compiled with OpenMP.
#ifdef _OPENMP
    static constexpr bool openmp_enabled = true;
#else
    static constexpr bool openmp_enabled = false;
#endif
    /// Threads OpenMP would use (1 without OpenMP).
    [[nodiscard]] static unsigned available_threads() noexcept {
#ifdef _OPENMP
        return static_cast<unsigned>(std::max(1, omp_get_max_threads()));
#else
        return 1;
#endif
    }

    // --- running -------------------------------------------------------------------------
    /// The guard: every `every` steps (default 100; 0 switches it off) the step checks that
    /// every position, velocity and spin is finite and that no particle moved more than half
    /// its radius, or turned more than half a radian, in one step, which no stable run does.
    /// When one did, `step` throws `floe::simulation_error` naming the step and the particle's
    /// stable id. One pass over the velocities per check: well under 1 % of a step at 100.
    void set_guard(std::size_t every) noexcept { guard_every_ = every; }
    [[nodiscard]] std::size_t guard() const noexcept { return guard_every_; }

    /// Cundall's local (non-viscous) damping, as PFC and Yade's NewtonIntegrator: each force
    /// and torque component on a free particle becomes F - alpha |F| sign(v) at the velocity
    /// the force is evaluated with. It takes energy out of every motion, bounded by the forces,
    /// so quasi-static loading reaches equilibrium sooner; it is not a physical dissipation.
    /// alpha in [0, 1); 0 (the default) switches it off.
    void set_local_damping(double alpha) {
        detail::require_in_range("local damping", alpha, 0.0, 0.999999);
        local_damping_ = alpha;
        refresh();
    }
    [[nodiscard]] double local_damping() const noexcept { return local_damping_; }

    /// The energy ledger now (core/energy.hpp): stored energies from the state, work and
    /// dissipation tallied since the ledger started (the first step, or `reset_energy`).
    [[nodiscard]] energy_balance energy()
        requires(tracks_energy)
    {
        energy_balance e = ledger_;
        stored_energy(e);
        if (!ledger_started_) e.start = e.stored();
        return e;
    }
    /// Restarts the ledger at the current state: work and dissipation from zero.
    void reset_energy()
        requires(tracks_energy)
    {
        ledger_started_ = false;
    }

    /// Advances `n` steps. Throws `floe::simulation_error` when the guard trips (the state is
    /// then that of the step where it tripped).
    void step(std::size_t n = 1) {
        if (!(dt_ > 0.0)) throw invalid_argument("time step is not set (call set_time_step first)");
        if (store_.empty()) throw invalid_argument("the scene is empty: add particles before stepping");
        if (scene_changed_ && dt_check_ == time_step_check::enforce) recheck_time_step();
        if constexpr (tracks_energy)
            if (!ledger_started_) start_ledger();
        if (guard_every_ == 0) {
            advance(n);
            return;
        }
        while (n > 0) {
            const std::uint64_t to_check = guard_every_ - steps_ % guard_every_;
            const std::size_t m = std::size_t(std::min<std::uint64_t>(to_check, n));
            advance(m);
            n -= m;
            if (steps_ % guard_every_ == 0) check_state();
        }
    }

    /// The guard's test now (see `set_guard`): throws `floe::simulation_error` for a
    /// non-finite state or a particle that moves more than half its radius (turns more than
    /// half a radian) per step at its current velocity.
    void check() const { check_state(); }

private:
    void check_state() const {
        const double dt = dt_;
        const auto r = store_.radius();
        for (std::size_t i = 0; i < store_.size(); ++i) {
            double v2 = 0.0, w2 = 0.0;
            bool finite = true;
            for (int k = 0; k < D; ++k) {
                const double x = store_.x(k)[i], v = store_.v(k)[i];
                finite = finite && std::isfinite(x) && std::isfinite(v);
                v2 += v * v;
            }
            for (int k = 0; k < dimension::rot_dim; ++k) {
                const double w = store_.omega(k)[i];
                finite = finite && std::isfinite(w);
                w2 += w * w;
            }
            const double half = 0.5 * double(r[i]);
            if (finite && v2 * dt * dt <= half * half && w2 * dt * dt <= 0.25) continue;
            const std::string what = !finite ? "has a non-finite position, velocity or spin"
                                     : v2 * dt * dt > half * half
                                         ? "moved " + detail::format_value(std::sqrt(v2) * dt / double(r[i])) +
                                               " of its radius in one step"
                                         : "turned " + detail::format_value(std::sqrt(w2) * dt) + " rad in one step";
            // the cause this run can see: a drive too fast for the step, a step that was not
            // checked against the stable limit, or (the step checked) the scene itself
            const std::string cause =
                store_.motions()[i] == motion::driven
                    ? "; it is driven at " + detail::format_value(std::sqrt(v2)) +
                          " m/s, too fast for the time step " + detail::format_value(dt) + " s (a slower drive)"
                : dt_check_ == time_step_check::force
                    ? "; the time step " + detail::format_value(dt) +
                          " s was set without the stability check and is likely above the stable limit"
                    : "; the time step " + detail::format_value(dt) +
                          " s passed the stability check, so look at the scene: particles that started with a "
                          "large overlap, or an impact faster than the step resolves";
            throw simulation_error("step " + std::to_string(steps_) + " (t = " + detail::format_value(time_) +
                                       " s): particle " + std::to_string(store_.ids()[i]) + " " + what + cause,
                                   steps_, store_.ids()[i]);
        }
    }

    void advance(std::size_t n) {
        const auto h = static_cast<scalar>(dt_);
#ifdef _OPENMP
        if (const unsigned team = threads(); team > 1) {
            step_threaded(n, h, team);
            return;
        }
#endif
        if (!forces_valid_) compute_forces(scalar(0));
        for (std::size_t s = 0; s < n; ++s) {
            integrator::before_force(store_, h);
            compute_forces(h);
            integrator::after_force(store_, h);
            ++steps_;
            time_ = clock_at(steps_);
        }
    }

public:
    /// Simulated time, s.
    [[nodiscard]] double time() const noexcept { return time_; }
    [[nodiscard]] std::uint64_t step_count() const noexcept { return steps_; }

    // --- state ---------------------------------------------------------------------------
    [[nodiscard]] store_type& particles() noexcept { return store_; }
    [[nodiscard]] const store_type& particles() const noexcept { return store_; }
    [[nodiscard]] const contact_law& contact() const noexcept { return contact_; }
    [[nodiscard]] const bond_law& bond() const noexcept { return bond_; }
    [[nodiscard]] const neighbor_list& neighbors() const noexcept { return nl_; }
    /// Number of touching pairs at the last force evaluation.
    [[nodiscard]] std::size_t contact_count() const noexcept { return touching_; }
    /// The contact law's history of the pair in neighbour-list slot k (for hooke and hertz the
    /// tangential spring displacement, m).
    [[nodiscard]] std::array<scalar, std::size_t(H)> history_at(std::size_t k) const noexcept {
        std::array<scalar, std::size_t(H)> h{};
        for (int c = 0; c < H; ++c) h[std::size_t(c)] = xi_[std::size_t(c)][k];
        return h;
    }
    /// The first D entries of the pair's history: the tangential spring displacement, m, for
    /// the spring-dashpot laws.
    [[nodiscard]] vector tangential_displacement(std::size_t k) const noexcept
        requires(H >= D)
    {
        vector s;
        for (int c = 0; c < D; ++c) s[c] = xi_[std::size_t(c)][k];
        return s;
    }
    /// The kinematics of pair (i, j) with normal n and overlap delta as if at rest (no relative
    /// motion, dt = 0): what the law's energy and stored-state forces take.
    [[nodiscard]] contact::kinematics<scalar, D, R> resting_kinematics(std::size_t i, std::size_t j, scalar delta,
                                                                      const contact::pair_props<scalar>& pr,
                                                                      const vector& n) const noexcept {
        contact::kinematics<scalar, D, R> k{};
        for (int c = 0; c < D; ++c) k.n[c] = n[c];
        k.delta = delta;
        k.a_i = store_.radius()[i] - scalar(0.5) * delta;
        k.a_j = store_.radius()[j] - scalar(0.5) * delta;
        k.props = pr;
        return k;
    }

    /// Elastic energy stored in the contacts, J: the normal springs plus the law's history
    /// springs (k_t |xi|^2 / 2 for the tangential spring).
    [[nodiscard]] double contact_energy() const
        requires(has_contacts)
    {
        double e = 0.0;
        for_each_touching([&](std::size_t i, std::size_t j, std::uint32_t k, scalar delta, const auto& props,
                              const vector& n) {
            const auto h = history_at(k);
            e += double(contact_.normal_energy(delta, props)) +
                 double(contact::spring_energy_of(contact_, resting_kinematics(i, j, delta, props, n), h.data()));
        });
        return e;
    }

    /// The whole state in a fixed order, for checkpoints (`floe::io::save_checkpoint`,
    /// io/checkpoint.hpp): particles, materials, laws, bonds and break records, the neighbour
    /// list with the contacts' tangential springs, the forces of the last evaluation, time,
    /// step and time step, the guard, local damping and the energy ledger. Not kept: the
    /// thread count (a setting of the machine; results do not depend on it) and scratch that
    /// the next step rebuilds.
    template <class Archive>
    void serialize(Archive& ar) {
        ar(store_)(contact_)(bond_)(nl_)(moduli_)(xi_)(bonds_)(breaks_)(skip_)(contact_between_bonded_);
        ar(gravity_)(has_gravity_)(skin_)(skin_set_)(forces_valid_)(dt_)(time_)(time_offset_)(steps_)(step_base_);
        ar(touching_)(guard_every_)(local_damping_)(dt_check_)(scene_changed_);
        ar(ledger_)(memory_)(parts_)(power_prev_)(ledger_started_);
        if constexpr (Archive::loading) {
            const std::size_t n = store_.size(), pairs = nl_.pair_count();
            const std::size_t mats = store_.materials().size();
            bool ok = moduli_.size() == mats * mats && (skip_.empty() || skip_.size() == pairs);
            for (const auto& c : xi_) ok = ok && c.size() == pairs;
            if constexpr (tracks_energy)
                ok = ok && (memory_.fd.empty() || (memory_.fd.size() == pairs && memory_.spring.size() == pairs));
            for (const std::uint32_t j : bonds_.second()) ok = ok && j < n;
            if (!ok) ar.fail("corrupt: the simulation's fields disagree");
            // per-thread orders and shares: rebuilt by the next threaded step
            bond_incidence_ = {};
            contact_incidence_ = {};
            incidence_builds_ = std::numeric_limits<std::size_t>::max();
#ifdef _OPENMP
            split_.clear();
#endif
        }
    }

private:
    /// Time at the end of step n under the current dt: counted from the last change of dt, so
    /// the clock does not accumulate round-off step by step.
    [[nodiscard]] double clock_at(std::uint64_t n) const noexcept { return time_offset_ + double(n - step_base_) * dt_; }
    void rebase_clock() noexcept {
        time_offset_ = time_;
        step_base_ = steps_;
    }

    void prepare_neighbors() {
        if (!skin_set_) {
            // the mean, not the largest radius: a few large tools must not coarsen the list
            double mean = 0.0;
            for (scalar r : store_.radius()) mean += double(r);
            skin_ = scalar(0.2 * mean / double(std::max<std::size_t>(store_.size(), 1)));
            nl_.set_skin(skin_);
            skin_set_ = true;
        }
        std::array<std::span<const scalar>, D> x;
        for (int k = 0; k < D; ++k) x[k] = store_.x(k);
        bool rebuilt = false;
        try {
            rebuilt = nl_.update(x, store_.radius(), store_.inv_mass());
        } catch (const std::exception&) {
            check_state(); // a non-finite position: name the step and the particle
            throw;
        }
        if (rebuilt) {
            remap_history();
            if constexpr (has_bonds) map_bond_slots();
        }
    }

    /// Finds each bond's neighbour-list slot and marks the slots whose contact is off.
    void map_bond_slots() {
        detail::reserve_headroom(skip_, contact_between_bonded_ ? 0 : nl_.pair_count());
        skip_.assign(contact_between_bonded_ ? 0 : nl_.pair_count(), 0);
        const auto off = nl_.offsets();
        const auto nb = nl_.partners();
        const auto bi = bonds_.first();
        const auto bj = bonds_.second();
        auto slot = bonds_.slot();
        for (std::size_t b = 0; b < bonds_.size(); ++b) {
            const auto first = nb.begin() + off[bi[b]], last = nb.begin() + off[bi[b] + 1];
            const auto it = std::lower_bound(first, last, bj[b]);
            slot[b] = (it != last && *it == bj[b]) ? static_cast<std::uint32_t>(it - nb.begin()) : bond_store_type::npos;
            if (!contact_between_bonded_ && bonds_.alive()[b] && slot[b] != bond_store_type::npos) skip_[slot[b]] = 1;
        }
    }

    void remap_history() {
        const auto prev = nl_.previous_slot();
        for (std::size_t c = 0; c < std::size_t(H); ++c) {
            xi_old_[c].swap(xi_[c]);
            detail::reserve_headroom(xi_[c], prev.size());
            xi_[c].assign(prev.size(), scalar(0));
            for (std::size_t k = 0; k < prev.size(); ++k)
                if (prev[k] != neighbor_list::npos) xi_[c][k] = xi_old_[c][prev[k]];
        }
        if constexpr (tracks_energy) memory_.remap(prev, neighbor_list::npos);
    }

    void compute_forces(scalar h) {
        store_.clear_forces();
        if constexpr (tracks_energy) parts_.resize(std::max<std::size_t>(parts_.size(), 1));
        if constexpr (has_contacts) {
            prepare_neighbors();
            detail::scatter_sink<dimension, tracks_energy, couple_dim> sink(store_);
            if constexpr (tracks_energy) sink.memory = &memory_;
            touching_ = detail::contact_forces_rows(store_, contact_, nl_, xi_,
                                                    std::span<const pair_moduli<scalar>>(moduli_),
                                                    store_.materials().size(), h,
                                                    std::span<const std::uint8_t>(skip_), 0, store_.size(), sink);
            if constexpr (tracks_energy) {
                parts_[0].damping += sink.damping;
                parts_[0].friction += sink.friction;
            }
        }
        if constexpr (has_bonds) {
            detail::scatter_sink<dimension, tracks_energy, couple_dim> sink(store_);
            auto on_break = [&](std::size_t b, bond::break_mode mode, scalar sigma, scalar tau) {
                record_break(b, mode, sigma, tau);
                bonds_.break_bond(b);
            };
            detail::bond_forces_range(store_, bonds_, bond_, h, 0, bonds_.size(), sink, on_break);
        }
        if (has_gravity_) {
            const auto im = store_.inv_mass();
            const auto m = store_.mass();
            for (int k = 0; k < D; ++k) {
                auto f = store_.f(k);
                const scalar g = gravity_[k];
                for (std::size_t i = 0; i < store_.size(); ++i)
                    if (im[i] > scalar(0)) f[i] += m[i] * g;
            }
        }
        if constexpr (tracks_energy) {
            finish_forces(0, store_.size(), h, &parts_[0]);
            account(double(h));
        } else {
            finish_forces(0, store_.size(), h, nullptr);
        }
        forces_valid_ = true;
    }

    // --- local damping and the energy ledger -------------------------------------------
    /// What one thread tallies between two `account` calls.
    struct ledger_part {
        double damping = 0.0, friction = 0.0, local = 0.0, power_in = 0.0;
    };

    /// After the forces of [lo, hi) are summed: local damping, and (ledger on, `part` given)
    /// the power of the driven particles and the local damping's dissipation over h.
    void finish_forces(std::size_t lo, std::size_t hi, scalar h, ledger_part* part) noexcept {
        const auto im = store_.inv_mass();
        if (local_damping_ > 0.0) {
            const auto alpha = static_cast<scalar>(local_damping_);
            double lost = 0.0;
            const auto damp = [&](scalar& f, scalar v) {
                const scalar fa = std::abs(f);
                const scalar sv = v > scalar(0) ? scalar(1) : v < scalar(0) ? scalar(-1) : scalar(0);
                f -= alpha * fa * sv;
                if constexpr (tracks_energy) lost += double(alpha * fa * std::abs(v));
            };
            for (int c = 0; c < D; ++c) {
                auto f = store_.f(c);
                const auto v = store_.v(c);
                for (std::size_t i = lo; i < hi; ++i)
                    if (im[i] > scalar(0)) damp(f[i], v[i]);
            }
            const auto ii = store_.inv_inertia();
            for (int c = 0; c < dimension::rot_dim; ++c) {
                auto t = store_.torque(c);
                const auto w = store_.omega(c);
                for (std::size_t i = lo; i < hi; ++i)
                    if (ii[i] > scalar(0)) damp(t[i], w[i]);
            }
            if (part) part->local += lost * double(h);
        }
        if constexpr (tracks_energy)
            if (part) part->power_in += driven_power(lo, hi);
    }

    /// Power the driven particles of [lo, hi) put into the scene, W: minus that of the forces
    /// and torques the scene puts on them.
    [[nodiscard]] double driven_power(std::size_t lo, std::size_t hi) const noexcept {
        const auto im = store_.inv_mass();
        double power = 0.0;
        for (std::size_t i = lo; i < hi; ++i) {
            if (im[i] > scalar(0)) continue;
            for (int c = 0; c < D; ++c) power -= double(store_.f(c)[i]) * double(store_.v(c)[i]);
            for (int c = 0; c < dimension::rot_dim; ++c)
                power -= double(store_.torque(c)[i]) * double(store_.omega(c)[i]);
        }
        return power;
    }

    /// The ledger after a force evaluation that ended a step of h (0: the first one): the
    /// driven particles' work by the trapezoidal rule, the dissipation the threads tallied.
    void account(double h) noexcept {
        double power = 0.0;
        for (auto& q : parts_) {
            power += q.power_in;
            ledger_.damping += q.damping;
            ledger_.friction += q.friction;
            ledger_.local_damping += q.local;
            q = {};
        }
        ledger_.work_in += 0.5 * h * (power_prev_ + power);
        power_prev_ = power;
    }

    /// The stored energies of the current state into e.
    void stored_energy(energy_balance& e) const {
        const auto im = store_.inv_mass();
        const auto ii = store_.inv_inertia();
        const auto m = store_.mass();
        const auto in = store_.inertia();
        double kin = 0.0, pot = 0.0;
        for (std::size_t i = 0; i < store_.size(); ++i) {
            if (im[i] > scalar(0)) {
                double v2 = 0.0, gx = 0.0;
                for (int c = 0; c < D; ++c) {
                    v2 += double(store_.v(c)[i]) * double(store_.v(c)[i]);
                    gx += double(gravity_[c]) * double(store_.x(c)[i]);
                }
                kin += 0.5 * double(m[i]) * v2;
                pot -= double(m[i]) * gx;
            }
            if (ii[i] > scalar(0)) {
                double w2 = 0.0;
                for (int c = 0; c < dimension::rot_dim; ++c) w2 += double(store_.omega(c)[i]) * double(store_.omega(c)[i]);
                kin += 0.5 * double(in[i]) * w2;
            }
        }
        // the integrator's own measure of the kinetic energy (velocity Verlet:
        // m v_{n-1/2} . v_{n+1/2} / 2), which its steps keep far better than m v_n^2 / 2
        if constexpr (requires { integrator::kinetic_energy_correction(store_, scalar(0)); })
            if (forces_valid_) kin += integrator::kinetic_energy_correction(store_, static_cast<scalar>(dt_));
        e.kinetic = kin;
        e.gravity_potential = pot;
        if constexpr (has_bonds) e.bond_strain = bond_energy();
        if constexpr (has_contacts) e.contact_elastic = contact_energy();
    }

    /// Starts the ledger at the current state (the neighbour list brought up to date first,
    /// so the contact energy sees every touching pair).
    void start_ledger() {
        // the forces first: the kinetic energy in the integrator's form needs them
        if (!forces_valid_) compute_forces(scalar(0));
        if constexpr (has_contacts) prepare_neighbors();
        ledger_ = {};
        stored_energy(ledger_);
        ledger_.start = ledger_.stored();
        ledger_.kinetic = ledger_.bond_strain = ledger_.contact_elastic = ledger_.gravity_potential = 0.0;
        for (auto& q : parts_) q = {};
        // the power of the forces the next step starts from (set by that step's first force
        // evaluation when they are not known yet)
        power_prev_ = forces_valid_ ? driven_power(0, store_.size()) : 0.0;
        ledger_started_ = true;
    }

#ifdef _OPENMP
    // --- threads ---------------------------------------------------------------------------
    // One parallel region for all the steps of a `step(n)` call. Per step:
    //   before_force on each thread's share of the particles; barrier
    //   one thread: the breaks of the previous force evaluation (in bond order), the
    //     neighbour list, the per-particle orders; barrier
    //   each thread: its share of the list's rows (contacts) and of the bond chunks, the forces
    //     kept per slot and per bond (force_sink.hpp); barrier
    //   each thread: the forces of its particles summed in one-thread order, after_force
    // A bond that breaks is not applied and is recorded (with the step, time and position of
    // the break) before any later force evaluation, as on one thread, so every count of threads
    // gives the same bits.

    static constexpr bool range_integrator = RangeIntegrator<integrator, dimension>;

    /// [lo, hi) of n items for thread t of nt.
    [[nodiscard]] static std::pair<std::size_t, std::size_t> share(std::size_t n, int t, int nt) noexcept {
        return {n * std::size_t(t) / std::size_t(nt), n * std::size_t(t + 1) / std::size_t(nt)};
    }

    struct pending_break {
        std::size_t bond;
        bond::break_record record;
    };

    void step_threaded(std::size_t n, scalar h, unsigned team) {
        pending_.resize(team);
        for (auto& part : pending_) part.clear();
        touching_parts_.assign(team, 0);
        for (auto* v : {&contact_time_, &bond_time_, &pairs_done_, &rate_}) v->assign(team, 0.0);
        const std::uint64_t base = steps_;
        const bool initial = !forces_valid_;
        if constexpr (tracks_energy) parts_.resize(std::max<std::size_t>(parts_.size(), team));
#pragma omp parallel num_threads(team)
        {
            const int t = omp_get_thread_num(), nt = omp_get_num_threads();
            const auto [lo, hi] = share(store_.size(), t, nt);
            if (initial) {
#pragma omp single
                {
                    prepare_threaded();
                    if constexpr (has_contacts) balance(nt);
                }
                forces_share(scalar(0), t, nt);
#pragma omp barrier
                gather_share(lo, hi, scalar(0), t);
            }
            for (std::size_t s = 0; s < n; ++s) {
                if constexpr (range_integrator) {
                    integrator::before_force(store_, h, lo, hi);
#pragma omp barrier
                } else {
#pragma omp barrier
#pragma omp single
                    integrator::before_force(store_, h);
                }
#pragma omp single
                {
                    steps_ = base + s;
                    time_ = clock_at(steps_);
                    if constexpr (tracks_energy) {
                        if (s > 0) account(double(h));
                        else if (initial) account(0.0);
                    }
                    commit_pending();
                    prepare_threaded();
                    if constexpr (has_contacts) balance(nt);
                }
                forces_share(h, t, nt);
#pragma omp barrier
                gather_share(lo, hi, h, t);
                if constexpr (range_integrator) {
                    integrator::after_force(store_, h, lo, hi);
                } else {
#pragma omp barrier
#pragma omp single
                    integrator::after_force(store_, h);
                }
            }
        }
        steps_ = base + n;
        time_ = clock_at(steps_);
        if constexpr (tracks_energy) {
            if (n > 0) account(double(h));
            else if (initial) account(0.0);
        }
        commit_pending();
        forces_valid_ = true;
    }

    /// One thread, before the force loops: the neighbour list and the per-particle orders.
    void prepare_threaded() {
        const std::size_t np = store_.size();
        if constexpr (has_contacts) {
            prepare_neighbors();
            // keyed on the list's build count: a rebuild outside the step (the time-step
            // estimate, the ledger's start) must renew the orders too
            if (nl_.builds() != incidence_builds_ || contact_incidence_.offsets.size() != np + 1) {
                incidence_builds_ = nl_.builds();
                const auto off = nl_.offsets();
                const auto nb = nl_.partners();
                detail::reserve_headroom(row_of_, nl_.pair_count());
                row_of_.resize(nl_.pair_count());
                for (std::size_t i = 0; i + 1 < off.size(); ++i)
                    for (std::uint32_t k = off[i]; k < off[i + 1]; ++k) row_of_[k] = static_cast<std::uint32_t>(i);
                contact_incidence_.build(
                    np, nl_.pair_count(), [&](std::size_t k) { return row_of_[k]; }, [&](std::size_t k) { return nb[k]; });
                contact_slots_.resize(nl_.pair_count());
            }
        }
        if constexpr (has_bonds) {
            if (bond_incidence_.offsets.size() != np + 1 || bond_slots_.items != bonds_.size()) {
                const auto bi = bonds_.first();
                const auto bj = bonds_.second();
                bond_incidence_.build(
                    np, bonds_.size(), [&](std::size_t b) { return bi[b]; }, [&](std::size_t b) { return bj[b]; });
                bond_slots_.resize(bonds_.size());
            }
        }
    }

    /// Thread t's share of the contacts (the rows from pair `split_[t]` to `split_[t + 1]`)
    /// and of the bonds (1/nt of the bond chunks, so the lanes pair the bonds as on one
    /// thread). Contiguous shares keep each thread's particles in its own cache. Touching pairs
    /// cost far more than the others and gather where the scene is compressed, so the contact
    /// split moves with the measured times until the threads finish together (`balance`);
    /// which thread computes an item never changes its result.
    void forces_share(scalar h, int t, int nt) {
        const std::size_t np = store_.size();
        detail::slot_sink<dimension, tracks_energy, couple_dim> sink(contact_slots_, bond_slots_);
        if constexpr (tracks_energy) sink.memory = &memory_;
        const double t0 = omp_get_wtime();
        if constexpr (has_contacts) {
            const auto off = nl_.offsets();
            const auto row_at = [&](std::size_t k) {
                return std::size_t(std::lower_bound(off.begin(), off.end() - 1, std::uint32_t(k)) - off.begin());
            };
            const std::size_t lo = t == 0 ? 0 : row_at(split_[std::size_t(t)]);
            const std::size_t hi = t + 1 == nt ? np : row_at(split_[std::size_t(t) + 1]);
            touching_parts_[std::size_t(t)] =
                detail::contact_forces_rows(store_, contact_, nl_, xi_, std::span<const pair_moduli<scalar>>(moduli_),
                                            store_.materials().size(), h, std::span<const std::uint8_t>(skip_), lo, hi,
                                            sink);
            pairs_done_[std::size_t(t)] = double(off[hi] - off[lo]);
            if constexpr (tracks_energy) {
                parts_[std::size_t(t)].damping += sink.damping;
                parts_[std::size_t(t)].friction += sink.friction;
            }
        }
        const double t1 = omp_get_wtime();
        if constexpr (has_bonds) {
            constexpr std::size_t chunk = detail::bond_loop_detail::bond_chunk;
            const std::size_t chunks = (bonds_.size() + chunk - 1) / chunk;
            const auto [c_lo, c_hi] = share(chunks, t, nt);
            auto& mine = pending_[std::size_t(t)];
            // a bond that breaks adds nothing in this step: its slot is cleared, and it stays
            // intact in the store until commit_pending, so the gather still reads that slot
            auto defer = [&](std::size_t b, bond::break_mode mode, scalar sigma, scalar tau) {
                for (int c = 0; c < D; ++c) bond_slots_.f[std::size_t(c)][b] = scalar(0);
                for (int c = 0; c < dimension::rot_dim; ++c)
                    bond_slots_.t[std::size_t(c)][2 * b] = bond_slots_.t[std::size_t(c)][2 * b + 1] = scalar(0);
                mine.push_back({b, make_break_record(b, mode, sigma, tau)});
            };
            detail::bond_forces_range(store_, bonds_, bond_, h, c_lo * chunk, c_hi * chunk, sink, defer);
        }
        const double t2 = omp_get_wtime();
        contact_time_[std::size_t(t)] = t1 - t0;
        bond_time_[std::size_t(t)] = t2 - t1;
    }

    /// One thread: moves the contact split so that each thread's contacts plus bonds take the
    /// same time, from each thread's measured pairs per second (half way each step, so noise
    /// does not make it swing).
    void balance(int nt) {
        const std::size_t n = std::size_t(nt);
        const double pairs = double(nl_.pair_count());
        if (split_.size() != n + 1 || split_.back() != std::size_t(pairs)) {
            split_.resize(n + 1);
            for (std::size_t t = 0; t <= n; ++t) split_[t] = std::size_t(pairs * double(t) / double(n));
            return;
        }
        double rate_sum = 0.0, weighted = 0.0;
        for (std::size_t t = 0; t < n; ++t) {
            if (!(contact_time_[t] > 0.0) || !(pairs_done_[t] > 0.0)) return;
            rate_[t] = pairs_done_[t] / contact_time_[t];
            rate_sum += rate_[t];
            weighted += rate_[t] * bond_time_[t];
        }
        const double finish = (pairs + weighted) / rate_sum; // every thread done at this time
        double at = 0.0;
        for (std::size_t t = 0; t + 1 < n; ++t) {
            const double want = std::max(0.0, rate_[t] * (finish - bond_time_[t]));
            const double now = double(split_[t + 1] - split_[t]);
            at += 0.5 * (now + want);
            split_[t + 1] = std::size_t(std::clamp(at, double(split_[t]), pairs));
        }
    }

    /// Thread t: the forces of its particles [lo, hi), then their local damping and ledger.
    void gather_share(std::size_t lo, std::size_t hi, scalar h, int t) {
        detail::gather_forces(store_, lo, hi, has_contacts ? &contact_incidence_ : nullptr,
                              has_contacts ? &contact_slots_ : nullptr, has_bonds ? &bond_incidence_ : nullptr,
                              has_bonds ? &bond_slots_ : nullptr, has_bonds ? bonds_.alive().data() : nullptr,
                              has_gravity_ ? gravity_.data() : nullptr);
        finish_forces(lo, hi, h, tracks_energy ? &parts_[std::size_t(t)] : nullptr);
    }

    /// One thread: the breaks found by the last force evaluation, in bond order.
    void commit_pending() {
        touching_ = 0;
        for (std::size_t c : touching_parts_) touching_ += c;
        if constexpr (has_bonds) {
            // in bond order, as one thread finds them
            auto& all = pending_all_;
            all.clear();
            for (auto& part : pending_) {
                all.insert(all.end(), part.begin(), part.end());
                part.clear();
            }
            std::sort(all.begin(), all.end(), [](const pending_break& x, const pending_break& y) { return x.bond < y.bond; });
            for (const auto& pb : all) {
                commit_break(pb.bond, pb.record);
                bonds_.break_bond(pb.bond);
            }
        }
    }
#endif

    [[nodiscard]] contact::pair_props<scalar> props(std::size_t i, std::size_t j) const noexcept {
        const auto rad = store_.radius();
        const auto mat = store_.material_index();
        const auto& mod = moduli_[std::size_t(mat[i]) * store_.materials().size() + mat[j]];
        return {rad[i] * rad[j] / (rad[i] + rad[j]),
                detail::effective_mass(store_.inv_mass()[i], store_.inv_mass()[j], store_.mass()[i], store_.mass()[j]),
                mod.e_eff, mod.g_eff};
    }

    template <class Fn>
    void for_each_touching(Fn&& fn) const {
        const auto off = nl_.offsets();
        const auto nb = nl_.partners();
        const auto rad = store_.radius();
        for (std::size_t i = 0; i + 1 < off.size() && i < store_.size(); ++i)
            for (std::uint32_t k = off[i]; k < off[i + 1]; ++k) {
                const std::size_t j = nb[k];
                const vector d = store_.position(j) - store_.position(i);
                const scalar dist = d.norm();
                const scalar delta = rad[i] + rad[j] - dist;
                if (delta > scalar(0) && dist > scalar(0)) fn(i, j, k, delta, props(i, j), vector(d / dist));
            }
    }

    /// The record of bond b breaking in the step in progress (steps_ + 1, which ends at the
    /// break time).
    [[nodiscard]] bond::break_record make_break_record(std::size_t b, bond::break_mode mode, scalar sigma,
                                                       scalar tau) const {
        const std::size_t i = bonds_.first()[b], j = bonds_.second()[b];
        const auto r = store_.radius();
        const vector c = (r[j] * store_.position(i) + r[i] * store_.position(j)) / (r[i] + r[j]);
        std::array<double, 3> pos{0, 0, 0};
        for (int k = 0; k < D; ++k) pos[std::size_t(k)] = double(c[k]);
        return {clock_at(steps_ + 1), steps_ + 1, store_.ids()[i], store_.ids()[j], mode, double(sigma), double(tau), pos};
    }
    /// Logs the break; the pair feels the contact law from the next step on.
    void commit_break(std::size_t b, const bond::break_record& rec) {
        breaks_.push_back(rec);
        if constexpr (tracks_energy) ledger_.breakage += bond_energy(b); // before the store clears it
        if constexpr (has_contacts)
            if (!skip_.empty() && bonds_.slot()[b] != bond_store_type::npos) skip_[bonds_.slot()[b]] = 0;
    }
    void record_break(std::size_t b, bond::break_mode mode, scalar sigma, scalar tau) {
        commit_break(b, make_break_record(b, mode, sigma, tau));
    }

    void add_bond_stiffness() {
        const auto bi = bonds_.first();
        const auto bj = bonds_.second();
        const auto alive = bonds_.alive();
        const auto im = store_.inv_mass();
        const auto ii = store_.inv_inertia();
        const auto rad = store_.radius();
        for (std::size_t b = 0; b < bonds_.size(); ++b) {
            if (!alive[b]) continue;
            const std::size_t i = bi[b], j = bj[b];
            const auto c = bonds_.constants_of(b);
            const auto k = bond_.template stiffness<D>(c.data());
            rows_.add_normal(i, j, k.normal, im[i], im[j]);
            rows_.add_tangential(i, j, k.tangential, im[i], im[j], rad[i], rad[j], ii[i], ii[j]);
            rows_.add_rotational(i, j, k.rotational, ii[i], ii[j]);
        }
    }

    void add_contact_stiffness() {
        const auto off = nl_.offsets();
        const auto nb = nl_.partners();
        const auto rad = store_.radius();
        const auto im = store_.inv_mass();
        const auto ii = store_.inv_inertia();
        rows_.begin_damped(contact::damping_ratio_of(contact_));
        for (std::size_t i = 0; i < store_.size(); ++i)
            for (std::uint32_t k = off[i]; k < off[i + 1]; ++k) {
                const std::size_t j = nb[k];
                const scalar dist = (store_.position(j) - store_.position(i)).norm();
                const scalar delta = std::max(scalar(0), rad[i] + rad[j] - dist);
                const auto kref = contact_.reference_stiffness(props(i, j), delta);
                rows_.add_normal(i, j, kref.normal, im[i], im[j]);
                if (kref.tangential > scalar(0))
                    rows_.add_tangential(i, j, kref.tangential, im[i], im[j], rad[i], rad[j], ii[i], ii[j]);
                if (kref.rolling > scalar(0)) rows_.add_rotational(i, j, kref.rolling, ii[i], ii[j]);
            }
        // contacts that have not formed yet: a free particle with no pair in the list may still
        // meet the lightest free particle of the scene, so its row gets one such contact
        // (charged to it alone); particles with listed pairs are bounded by those
        std::vector<std::uint8_t>& listed = listed_;
        listed.assign(store_.size(), 0);
        for (std::size_t i = 0; i < store_.size(); ++i)
            for (std::uint32_t k = off[i]; k < off[i + 1]; ++k) listed[i] = listed[nb[k]] = 1;
        std::size_t light = store_.size();
        for (std::size_t i = 0; i < store_.size(); ++i)
            if (im[i] > scalar(0) && (light == store_.size() || im[i] > im[light])) light = i;
        if (light < store_.size())
            for (std::size_t i = 0; i < store_.size(); ++i) {
                if (!(im[i] > scalar(0)) || listed[i] || store_.size() < 2) continue;
                const auto kref = contact_.reference_stiffness(props(i, light), scalar(0));
                rows_.add_normal(i, light, kref.normal, im[i], im[light], true);
                if (kref.tangential > scalar(0))
                    rows_.add_tangential(i, light, kref.tangential, im[i], im[light], rad[i], rad[light], ii[i],
                                         ii[light], true);
            }
        rows_.end_damped();
    }

    store_type store_;
    contact_law contact_;
    bond_law bond_;
    neighbor_list nl_;
    std::vector<pair_moduli<scalar>> moduli_;
    detail::contact_history<dimension, contact_law> xi_, xi_old_; // the contact law's history, by slot
    bond_store_type bonds_;
    std::vector<bond::break_record> breaks_;
    std::vector<std::uint8_t> skip_, listed_;
    bool contact_between_bonded_ = true;
    detail::stiffness_rows<scalar> rows_;
    vector gravity_ = vector::Zero();
    bool has_gravity_ = false;
    scalar skin_ = scalar(0);
    bool skin_set_ = false;
    bool forces_valid_ = false;
    double dt_ = 0.0;
    double time_ = 0.0;
    double time_offset_ = 0.0;
    std::uint64_t steps_ = 0;
    std::uint64_t step_base_ = 0;
    std::size_t touching_ = 0;
    unsigned threads_ = 1;
    bool auto_threads_ = false;
    std::size_t guard_every_ = 100;
    double local_damping_ = 0.0;
    time_step_check dt_check_ = time_step_check::enforce;
    bool scene_changed_ = false; // particles or bonds added since set_time_step
    // the energy ledger (tracks_energy): its integrals, per-thread tallies, the driven power at
    // the last force evaluation
    energy_balance ledger_;
    detail::contact_memory<scalar, D, couple_dim> memory_;
    std::vector<ledger_part> parts_;
    double power_prev_ = 0.0;
    bool ledger_started_ = false;
    // per-slot and per-bond forces and the per-particle order for the threaded step
    detail::incidence contact_incidence_, bond_incidence_;
    detail::item_forces<scalar, D, dimension::rot_dim> contact_slots_, bond_slots_;
    std::vector<std::uint32_t> row_of_;
    std::size_t incidence_builds_ = 0;
    std::vector<std::size_t> touching_parts_;
#ifdef _OPENMP
    std::vector<std::vector<pending_break>> pending_;
    std::vector<pending_break> pending_all_;
    std::vector<std::size_t> split_;                              // contact split, in listed pairs
    std::vector<double> contact_time_, bond_time_, pairs_done_, rate_; // per thread, last step
#endif
};

} // namespace floe
