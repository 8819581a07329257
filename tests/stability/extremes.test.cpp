// SPDX-License-Identifier: MIT
// Stability at the extremes (issue 5, item 5): how far the time-step estimate, the integrator,
// the guard and the resolution check hold up at the edges of what a scene can be.
//
//   1. a bonded lattice at 0.95 of critical_time_step() keeps its energy for 10^6 steps;
//   2. above the estimate: 1.1x trips the guard where the estimate is tight (a chain of axial
//      springs), and the true limit of the hexagonal lattice, measured by bisection, is above
//      the estimate (the estimate is safe; the ratio is logged);
//   3. bond moduli 1 MPa .. 1000 GPa, diameters 0.1 mm .. 1 m and a 1:1000 density ratio are
//      all stable at 0.5 of the estimate (the examples' `--dt auto`);
//   4. an impact (the bending beam's pin at 10 m/s) runs, breaks bonds and closes its energy
//      balance;
//   5. float: fine near the origin, refused 1 km away and with the paper's slow pin;
//   6. 10^7 steps of an undamped bond oscillator keep its amplitude to 1e-6;
//   7. degenerate input: zero, tiny and huge loading speeds, an empty scene, a single particle.
//
// Stability of velocity Verlet (central differences) on a linear network: a mode of angular
// frequency omega is stable while omega dt < 2, so the true limit is dt_true = 2 / omega_max.
// floe's estimate (detail/stability.hpp) bounds omega_max^2 from above by Gershgorin row sums,
// so dt_est <= dt_true; the ratio dt_true / dt_est measures how conservative it is. Just above
// dt_true the highest mode grows per step by |lambda| = 1 + sqrt(8 eps) (omega dt = 2 (1 + eps);
// lambda + 1/lambda = 2 - (omega dt)^2), so a few thousand steps tell a stable step from an
// unstable one to a relative 1e-6 or so: the bisections below resolve the limit to 2e-4.
//
// The stored energy E = kinetic + bond strain is read from the energy ledger (floe::track_energy,
// core/energy.hpp). Its kinetic part is velocity Verlet's own measure m v_{n-1/2} . v_{n+1/2} / 2,
// which the scheme conserves exactly for linear forces (no (omega dt)^2 / 8 swing): what is left
// comes from the bonds turning (their incremental shear and moment laws are conservative only to
// the order of the step) and round-off.
//
// Run time: the whole file takes about 2.7 s in Release on one core (items 1 and 6 about 1 s
// each). Under AddressSanitizer (about 10x slower) those two long runs take 10x fewer steps (see
// `sanitized`); every other case runs as in Release.
#include "../support/test_support.hpp"

#include <floe/floe.hpp>
#include <floe/scene/lattice.hpp>

#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <numbers>
#include <string>
#include <vector>

namespace {

// Whether this build runs under AddressSanitizer (GCC defines __SANITIZE_ADDRESS__, clang has
// __has_feature): the two long runs are then shortened 10x to keep the suite's time.
#if defined(__SANITIZE_ADDRESS__)
constexpr bool sanitized = true;
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
constexpr bool sanitized = true;
#else
constexpr bool sanitized = false;
#endif
#else
constexpr bool sanitized = false;
#endif

using Dim = floe::disk2d<double>;
using floe::motion;
using floe_test::rel_err;

/// Energy drift allowed over a stable run (issue 5: 1 %). Measured: 3.3e-3 after 10^6 steps
/// (item 1; it grows as t^2, see the known problem after it) and at most 3.9e-6 over the
/// 20,000-step runs of item 3.
constexpr double energy_drift_tol = 0.01;
/// Energy balance of the impact (issue 5: 5 %). Measured: 8.6e-5 at the end, 4.6e-4 at worst.
constexpr double impact_balance_tol = 0.05;
/// Amplitude drift of the bond oscillator over 10^7 steps (issue 5: 1e-6). The scheme conserves
/// the amplitude exactly for a linear spring; measured: 1.5e-10, round-off.
constexpr double amplitude_drift_tol = 1e-6;
/// float against double on the cantilever near the origin, relative to the tip amplitude. A float
/// coordinate at 0.12 m is 7.5e-9 m coarse, 1.7e-4 of the 4.4e-5 m amplitude; the trajectories
/// part by a few such spacings: measured 7e-4.
constexpr double float_tol = 5e-3;
/// The same scene in double, 1 km from the origin against at the origin: double coordinates at
/// 1 km are 1.1e-13 m apart, 2.6e-9 of the amplitude, and their rounding random-walks over the
/// 20,000 steps (sqrt(2e4) x 2.6e-9 = 3.7e-7): measured 1.4e-7.
constexpr double offset_tol = 1e-6;

// --- the bonded lattice -------------------------------------------------------------------------

using lattice_model = floe::model<Dim, floe::contact::no_contact, floe::bond::parallel_bond,
                                  floe::integrate::velocity_verlet, floe::track_energy>;
using lattice_sim = floe::simulation<lattice_model>;

/// A 2D hexagonal lattice (scene::hex_sites) of equal disks, every touching pair bonded, no
/// contacts, no supports, no damping: a free linear spring network whose energy only the
/// integrator can change. Bonds never break (strengths 1e30 Pa).
struct lattice_spec {
    std::size_t rows = 5, per_row = 6; ///< 5 x 6: 28 particles, 63 bonds
    double d = 0.01;                   ///< diameter = lattice spacing, m
    double youngs = 1e9;               ///< E_b, Pa
    double density = 920;              ///< even rows, kg/m^3
    double density_ratio = 1;          ///< odd rows: density * density_ratio
    double stiffness_ratio = 2;        ///< lambda_ns = k_bn / k_bt
    double radius_factor = 1;          ///< lambda_R
    /// Every particle starts with a random velocity (each component uniform in [-v, v],
    /// v = strain sqrt(E_b / rho)) and spin (in [-v/r, v/r]), so every mode is excited with a
    /// strain of this order: small enough to keep the bonds linear.
    double strain = 1e-5;
    /// Velocities along x only, no spin: for a chain along x, whose shear springs are too weak
    /// to hold it straight, so that it does not swing sideways as a mechanism.
    bool axial_only = false;
    /// Nonzero: no random start; the lattice spins rigidly at this rate, rad/s, about its
    /// centroid (v = spin z x (x - x_c), every disk's own spin = spin).
    double spin = 0.0;
    std::uint64_t seed = 1;
};

lattice_sim make_lattice(const lattice_spec& s) {
    lattice_sim sim(Dim(floe_test::thickness), {},
                    floe::bond::parallel_bond({.youngs_modulus = s.youngs,
                                               .stiffness_ratio = s.stiffness_ratio,
                                               .radius_factor = s.radius_factor,
                                               .tensile_strength = 1e30,
                                               .shear_strength = 1e30}));
    const auto even = sim.add_material({s.density, 1e9, 0.3});
    const auto odd = sim.add_material({s.density * s.density_ratio, 1e9, 0.3});
    const double v = s.strain * std::sqrt(s.youngs / s.density), r = s.d / 2;
    floe::scene::splitmix64 rng(s.seed);
    const auto pm = [&] { return 2.0 * rng.uniform() - 1.0; };
    const auto sites = floe::scene::hex_sites(s.rows, s.per_row, 1, s.d);
    double cx = 0.0, cy = 0.0;
    for (const auto& site : sites) {
        cx += site.x / double(sites.size());
        cy += site.y / double(sites.size());
    }
    for (const auto& site : sites) {
        floe::particle_spec<Dim> p;
        p.position = Dim::vector(site.x, site.y);
        p.radius = r;
        p.material = site.row % 2 == 0 ? even : odd;
        p.velocity = Dim::vector(v * pm(), v * pm());
        p.angular_velocity[0] = v / r * pm();
        if (s.axial_only) {
            p.velocity[1] = 0.0;
            p.angular_velocity[0] = 0.0;
        }
        if (s.spin != 0.0) {
            p.velocity = Dim::vector(-s.spin * (site.y - cy), s.spin * (site.x - cx));
            p.angular_velocity[0] = s.spin;
        }
        sim.add_particle(p);
    }
    floe::scene::bond_touching(sim);
    return sim;
}

/// Relative drift of the stored energy over `steps` steps at the time step already set,
/// sampled every `every` steps: max |E_n / E_0 - 1|.
double energy_drift(lattice_sim& sim, std::size_t steps, std::size_t every) {
    const double e0 = sim.energy().stored();
    double worst = 0.0;
    for (std::size_t n = 0; n < steps; n += every) {
        sim.step(every);
        worst = std::max(worst, rel_err(sim.energy().stored(), e0));
    }
    return worst;
}

/// Whether the lattice, forced at `fraction` of its estimate, blows up within `steps` steps:
/// the guard trips, or the stored energy grows tenfold (the highest mode holds about 1 % of the
/// starting energy, so that is a thousandfold growth of an unstable mode).
bool blows_up(const lattice_spec& s, double fraction, std::size_t steps = 4000) {
    auto sim = make_lattice(s);
    sim.set_time_step(fraction * sim.critical_time_step(), floe::time_step_check::force);
    const double e0 = sim.energy().stored();
    try {
        for (std::size_t n = 0; n < steps; n += 100) {
            sim.step(100);
            if (!(sim.energy().stored() < 10.0 * e0)) return true;
        }
    } catch (const floe::simulation_error&) {
        return true;
    }
    return false;
}

/// The true stability limit of the lattice as a multiple of its estimate, by bisection on the
/// forced fraction between `lo` (must be stable) and `hi` (must blow up): 14 halvings of [1, 4]
/// leave 2e-4.
double stability_threshold(const lattice_spec& s, double lo = 1.0, double hi = 4.0, int halvings = 14) {
    REQUIRE_FALSE(blows_up(s, lo));
    REQUIRE(blows_up(s, hi));
    for (int k = 0; k < halvings; ++k) {
        const double mid = 0.5 * (lo + hi);
        (blows_up(s, mid) ? hi : lo) = mid;
    }
    return 0.5 * (lo + hi);
}

/// A straight chain of N disks whose bonds are (almost) pure axial springs: lambda_ns = 1e6
/// (shear spring 1e-6 of the axial one) and lambda_R = 1e-3 (bending stiffness ~ R_b^3, 1e-9 of
/// the default). Its highest axial mode, the zigzag, has
///   omega_max^2 = 4 (k/m) sin^2(pi (N - 1) / (2 N)) = 4 (k/m) cos^2(pi / (2 N)),
/// while every inner Gershgorin row is k (1/m + 1/m) + k (1/m + 1/m) = 4 k/m, so the estimate is
/// tight up to dt_true / dt_est = 1 / cos(pi / (2 N)) (1.00137 at N = 30). For N = 2 both rows
/// are end rows, k (1/m + 1/m) = 2 k/m = omega^2: exact. Perturbed along the chain only.
lattice_spec axial_chain(std::size_t n) {
    lattice_spec s;
    s.axial_only = true;
    s.rows = 1;
    s.per_row = n;
    s.stiffness_ratio = 1e6;
    s.radius_factor = 1e-3;
    return s;
}

// --- the bending beam ----------------------------------------------------------------------------

using beam_model = floe::model<Dim, floe::contact::hertz, floe::bond::parallel_bond>;
using beam_energy_model = floe::model<Dim, floe::contact::hertz, floe::bond::parallel_bond,
                                      floe::integrate::velocity_verlet, floe::track_energy>;

/// The paper's three-point bending beam at d = 2 cm (141 particles, 338 bonds) or any d, paper
/// defaults otherwise: Hertz contacts with restitution 0.3 and friction 0.015, E_b = 1 GPa,
/// sigma_b = 1 MPa, ice of density 920; the pin driven down at `speed`.
template <class Model>
struct beam {
    using sim_type = floe::simulation<Model>;
    using dim = typename Model::dimension;
    using S = typename dim::scalar;
    sim_type sim{floe_test::make_dimension<dim>(), floe::contact::hertz{{.restitution = 0.3, .friction = 0.015}},
                 floe::bond::parallel_bond{{.youngs_modulus = 1e9, .tensile_strength = 1e6}}};
    floe::scene::specimen sp;
    explicit beam(double speed, double d = 0.02) {
        floe::scene::specimen_spec spec;
        spec.d = d;
        spec.speed = speed;
        spec.material = sim.add_material(floe_test::ice<S>());
        spec.tool_material = spec.material;
        sp = floe::scene::build_specimen(sim, spec);
        floe::scene::bond_specimen(sim, sp);
    }
    [[nodiscard]] std::size_t pin() const { return sim.particles().index_of(sp.loaded.front()); }
};

template <class Sim>
bool all_finite(const Sim& sim) {
    const auto& p = sim.particles();
    for (std::size_t i = 0; i < p.size(); ++i) {
        for (int k = 0; k < Sim::dim; ++k)
            if (!std::isfinite(double(p.x(k)[i])) || !std::isfinite(double(p.v(k)[i]))) return false;
        if (!std::isfinite(double(p.omega(0)[i]))) return false;
    }
    return true;
}

/// Distance from |x| to the next representable value of its type, m.
template <class S>
double spacing_at(S x) {
    const S a = std::abs(x);
    return double(std::nextafter(a, std::numeric_limits<S>::infinity()) - a);
}

// --- the float cantilever ------------------------------------------------------------------------

/// A bonded cantilever of 3 hexagonal rows x 12 disks (d = 1 cm, 35 particles, 76 bonds, no
/// contacts), the particles of its first column fixed, the others started with a velocity
/// v_y = v0 x / L growing along it: it swings at its first modes. Every position is shifted by
/// `offset` in x and y before bonding. No driven particle, so float's only limit is its
/// coordinate spacing.
template <class S>
struct cantilever {
    using dim = floe::disk2d<S>;
    using model = floe::model<dim, floe::contact::no_contact, floe::bond::parallel_bond>;
    floe::simulation<model> sim{dim(S(floe_test::thickness)), {},
                                floe::bond::parallel_bond({.youngs_modulus = 1e9,
                                                           .tensile_strength = 1e30,
                                                           .shear_strength = 1e30})};
    std::size_t tip = 0; ///< the last particle of the bottom row
    double y0 = 0.0;     ///< its starting height, m

    explicit cantilever(double offset, double v0 = 0.1) {
        sim.add_material(floe_test::ice<S>());
        constexpr double d = 0.01, length = 0.12;
        for (const auto& site : floe::scene::hex_sites(3, 12, 1, d)) {
            floe::particle_spec<dim> p;
            p.position = typename dim::vector(S(site.x + offset), S(site.y + offset));
            p.radius = S(d / 2);
            p.motion = site.x < d ? motion::fixed : motion::free;
            if (p.motion == motion::free) p.velocity[1] = S(v0 * site.x / length);
            const auto id = sim.add_particle(p);
            if (site.row == 0) tip = sim.particles().index_of(id);
        }
        floe::scene::bond_touching(sim);
        y0 = double(sim.particles().x(1)[tip]);
    }
    [[nodiscard]] double deflection() const { return double(sim.particles().x(1)[tip]) - y0; }
};

/// The tip's deflection every 100 steps over 20,000 steps (0.032 s at dt auto: the tip swings
/// through about 12 periods).
template <class S>
std::vector<double> tip_history(cantilever<S>& c, double dt) {
    c.sim.set_time_step(dt);
    std::vector<double> u;
    for (int k = 0; k < 200; ++k) {
        c.sim.step(100);
        u.push_back(c.deflection());
    }
    return u;
}

double amplitude(const std::vector<double>& u) {
    double a = 0.0;
    for (double x : u) a = std::max(a, std::abs(x));
    return a;
}

/// max |a_k - b_k| / max |b_k|.
double history_difference(const std::vector<double>& a, const std::vector<double>& b) {
    double worst = 0.0;
    for (std::size_t k = 0; k < a.size() && k < b.size(); ++k) worst = std::max(worst, std::abs(a[k] - b[k]));
    return worst / amplitude(b);
}

} // namespace

TEST_SUITE("stability") {

    // --- 1. long run at 0.95 of the estimate -----------------------------------------------------

    TEST_CASE("extremes: a bonded lattice at 0.95 of the estimate keeps its energy over 10^6 steps") {
        // 28 disks, 63 bonds, every mode excited by the random start; no damping, no driver: the
        // stored energy can only change through the integrator. Sampled every 1000 steps.
        // The perturbation (strain 1e-5, 1 cm/s) is what drives the drift: it scales as the
        // strain squared (2.7e-5 at 1 mm/s) and, the bonds' known problem, as t^2. Measured:
        // drift 3.3e-3 over 10^6 steps (0.9 s in Release); 10^5 steps under ASan (2.3e-5).
        const std::size_t steps = sanitized ? 100'000 : 1'000'000;
        auto sim = make_lattice({});
        REQUIRE(sim.bonds().size() == 63);
        sim.set_time_step(0.95 * sim.critical_time_step());
        const double drift = energy_drift(sim, steps, 1000);
        MESSAGE("lattice at 0.95 dt_est: energy drift " << drift << " over " << steps << " steps");
        CHECK(drift < energy_drift_tol);
        CHECK(sim.step_count() == steps);
        CHECK(sim.energy().relative_residual() < energy_drift_tol); // the ledger agrees
        CHECK(all_finite(sim));
    }

    // A bonded floe spinning rigidly at Omega: its bonds turn by Omega dt a step without
    // stretching. A normal increment k_bn S_b (V . n) dt along the axis n at the end of the step
    // would count |d| (1 - cos dtheta) of stretch each step, one-signed: the floe would build
    // tension, contract and spin up, gaining (Omega dt)^2 of its energy every step (measured so
    // before the bond loop took the length change to dtheta^4, `stretch_rate` in bond_loop.hpp:
    // 1.8e-5 after 20,000 steps at 10 rad/s). Now the gain must stay far below that.
    TEST_CASE("extremes: a rigidly spinning bonded lattice keeps its energy") {
        lattice_spec s;
        s.spin = 10.0;
        auto sim = make_lattice(s);
        sim.set_time_step(0.95 * sim.critical_time_step());
        const double e0 = sim.energy().stored();
        sim.step(20'000);
        const double gain = sim.energy().stored() / e0 - 1.0;
        const double per_step = s.spin * sim.time_step();
        MESSAGE("lattice spinning at 10 rad/s: energy gain " << gain << " after 20,000 steps; 20,000 (Omega dt)^2 = "
                                                             << 20'000 * per_step * per_step);
        CHECK(std::abs(gain) < 1e-6);
    }

    // --- 2. above the estimate -------------------------------------------------------------------

    TEST_CASE("extremes: at 1.1x the estimate the guard trips on a chain of axial springs") {
        // The estimate is tight for this chain (dt_true / dt_est = 1 / cos(pi / 60) = 1.00137):
        // at 1.1x omega_max dt = 2.2 / 1.00137 = 2.197, |lambda| = 2.4 per step, and the zigzag
        // mode reaches half a radius per step within a hundred steps. Measured: trips at the
        // guard's check after step 100.
        auto chain = make_lattice(axial_chain(30));
        REQUIRE(chain.bonds().size() == 29);
        chain.set_time_step(1.1 * chain.critical_time_step(), floe::time_step_check::force);
        std::uint64_t tripped_at = 0;
        try {
            chain.step(10'000);
        } catch (const floe::simulation_error& e) {
            tripped_at = e.step();
        }
        MESSAGE("axial chain at 1.1 dt_est: the guard tripped after step " << tripped_at);
        CHECK(tripped_at > 0);
        CHECK(tripped_at <= 1000);

        // and just below the estimate the same chain runs on with its energy kept
        auto below = make_lattice(axial_chain(30));
        below.set_time_step(0.99 * below.critical_time_step());
        double drift = 1.0;
        CHECK_NOTHROW(drift = energy_drift(below, 20'000, 100));
        MESSAGE("axial chain at 0.99 dt_est: energy drift " << drift << " over 20,000 steps");
        CHECK(drift < energy_drift_tol);
    }

    TEST_CASE("extremes: the measured limit of the axial chain is 1 / cos(pi / 2N) of the estimate") {
        // Bisected as below (14 halvings of [1, 4], each trial 4000 steps). Measured: 1.00137
        // (N = 30) against 1.00137; a pair of axial springs (N = 2, omega^2 = 2 k/m exactly as
        // the estimate) 1.00009 against 1.
        for (const std::size_t n : {std::size_t(2), std::size_t(30)}) {
            CAPTURE(n);
            const double measured = stability_threshold(axial_chain(n));
            const double exact = n == 2 ? 1.0 : 1.0 / std::cos(std::numbers::pi / (2.0 * double(n)));
            MESSAGE("axial chain of " << n << ": dt_true / dt_est = " << measured << " (analytic " << exact << ")");
            CHECK(measured >= 1.0);
            CHECK(rel_err(measured, exact) < 2e-3);
        }
    }

    TEST_CASE("extremes: the measured limit of the hexagonal lattice is above the estimate") {
        // The estimate is conservative where the network is not a line of springs: each
        // translational Gershgorin row sums the normal and the shear springs of all six bonds
        // with their rotational coupling, although they act on different components. The true
        // limit, bisected over the forced fraction (each trial 4000 steps from the random
        // start), must be >= 1 (the estimate is safe). Measured: 1.556 (5 x 6), 1.545 (8 x 10),
        // 1.347 with a 1:1000 density ratio between rows, 1.258 for one bond of the default
        // parallel bond between two disks, 1.525 for a straight chain of 30 such bonds.
        struct config {
            std::string name;
            lattice_spec spec;
        };
        lattice_spec big, heavy, pair, chain;
        big.rows = 8;
        big.per_row = 10;
        heavy.density_ratio = 1000;
        pair.rows = 1;
        pair.per_row = 2;
        chain.rows = 1;
        chain.per_row = 30;
        for (const config& c : {config{"hexagonal lattice 5 x 6", {}}, config{"hexagonal lattice 8 x 10", big},
                                config{"hexagonal lattice 5 x 6, density 1:1000 between rows", heavy},
                                config{"two disks, one default bond", pair},
                                config{"chain of 30 disks, default bonds", chain}}) {
            CAPTURE(c.name);
            const double ratio = stability_threshold(c.spec);
            MESSAGE(c.name << ": true stability limit = " << ratio << " x critical_time_step()");
            CHECK(ratio >= 1.0);
        }
    }

    // --- 3. moduli, sizes and densities at 0.5 of the estimate -----------------------------------

    TEST_CASE("extremes: bond moduli 1 MPa to 1000 GPa and diameters 0.1 mm to 1 m are stable at dt auto") {
        // Every combination of E_b = 1e6, 1e9, 1e12 Pa, d = 1e-4, 1e-2, 1 m, and equal density or
        // rows of alternating density 920 and 920,000 kg/m^3 (1:1000 between touching rows), at
        // 0.5 of the estimate. 20,000 steps: the fastest mode has a period of 2 pi / omega_max =
        // pi dt_true = 2 pi (dt_true / dt_est) dt, about 10 steps, so that is ~2000 periods of it.
        // No guard trip, energy within 1 %. Measured: drift at most 3.9e-6 (each run 0.02 s).
        double worst = 0.0;
        for (const double youngs : {1e6, 1e9, 1e12})
            for (const double d : {1e-4, 1e-2, 1.0})
                for (const double ratio : {1.0, 1000.0}) {
                    CAPTURE(youngs);
                    CAPTURE(d);
                    CAPTURE(ratio);
                    lattice_spec s;
                    s.youngs = youngs;
                    s.d = d;
                    s.density_ratio = ratio;
                    auto sim = make_lattice(s);
                    sim.set_time_step_fraction(0.5);
                    double drift = 1.0;
                    CHECK_NOTHROW(drift = energy_drift(sim, 20'000, 100));
                    CHECK(drift < energy_drift_tol);
                    CHECK(all_finite(sim));
                    worst = std::max(worst, drift);
                }
        MESSAGE("18 lattices at 0.5 dt_est, 20,000 steps: largest energy drift " << worst);
    }

    // --- 4. impact ---------------------------------------------------------------------------------

    TEST_CASE("extremes: the beam hit by its pin at 10 m/s breaks and closes its energy balance") {
        // The pin, driven at 10 m/s, travels 3 cm (990 steps at 0.5 dt_est = 3.0e-6 s) through
        // the 7.2 cm beam. Energy ledger every 10 steps, every sample checked. Measured: 118 of
        // 338 bonds break, the fragments fly at up to 18 m/s; residual 8.6e-5 of the 57 J the pin
        // does at the end, 4.6e-4 at worst (after the first 10 steps), and second order in dt
        // (worst 2.1e-4 at 0.25 dt_est, 5e-5 at 0.1). (With the ledger's earlier dashpot tally,
        // gamma v_n^2 dt, the first 10 steps were off by 5 % at any step: the dashpot force starts
        // as delta^(1/4) ~ t^(1/4), and a first-order tally misses a fixed fraction of such a
        // start; the trapezoidal tally of core/energy.hpp does not.)
        beam<beam_energy_model> b(10.0);
        b.sim.set_time_step_fraction(0.5);
        const double dt = b.sim.time_step();
        const auto steps = static_cast<std::size_t>(std::ceil(0.03 / 10.0 / dt));
        double worst = 0.0;
        bool tripped = false;
        try {
            for (std::size_t n = 0; n < steps; n += 10) {
                b.sim.step(10);
                worst = std::max(worst, b.sim.energy().relative_residual());
            }
        } catch (const floe::simulation_error& e) {
            tripped = true;
            MESSAGE(e.what());
        }
        const auto e = b.sim.energy();
        MESSAGE("impact at 10 m/s: " << b.sim.breaks().size() << " of " << b.sim.bonds().size()
                                     << " bonds broken; balance residual " << e.relative_residual() << " at the end, "
                                     << worst << " at worst (work " << e.work_in << " J)");
        CHECK_FALSE(tripped);
        CHECK(all_finite(b.sim));
        CHECK(b.sim.breaks().size() > 10);
        CHECK(e.work_in > 0.0);
        CHECK(e.relative_residual() < impact_balance_tol);
        CHECK(worst < impact_balance_tol);
    }

    // --- 5. float far from the origin ----------------------------------------------------------------

    TEST_CASE("extremes: float near the origin follows double and 1 km away it is refused") {
        cantilever<double> cd(0.0);
        cantilever<float> cf(0.0);
        REQUIRE(cd.sim.bonds().size() == 76);
        REQUIRE(cf.sim.bonds().size() == 76);
        const double dt = 0.5 * cd.sim.critical_time_step();
        const auto ud = tip_history(cd, dt);
        const auto uf = tip_history(cf, dt); // accepted: no throw
        const double amp = amplitude(ud);
        const double diff = history_difference(uf, ud);
        MESSAGE("cantilever near the origin: tip amplitude " << amp << " m (double), " << amplitude(uf)
                                                             << " m (float); float - double, worst over the run: "
                                                             << diff << " of the amplitude");
        CHECK(amp > 1e-5); // it swings
        CHECK(diff < float_tol);

        // 1 km away: float coordinates there are 2^-14 m = 6.1e-5 m apart, more than 1e-3 of
        // the radius (5e-6 m); set_time_step refuses it and says so, naming the spacing
        cantilever<float> ff(1000.0);
        const double far_spacing = spacing_at(1000.11f);
        REQUIRE(far_spacing == std::ldexp(1.0, -14));
        try {
            ff.sim.set_time_step(dt);
            FAIL("float 1 km from the origin was accepted");
        } catch (const floe::invalid_argument& e) {
            const std::string what = e.what();
            MESSAGE(what);
            CHECK(what.find("apart in this scalar") != std::string::npos);
            CHECK(what.find(floe::detail::format_value(far_spacing)) != std::string::npos); // 6.10352e-05
            CHECK(what.find("use double") != std::string::npos);
        }
        CHECK(ff.sim.time_step() == 0.0); // nothing was kept
        CHECK_THROWS_AS(ff.sim.set_time_step_fraction(0.5), floe::invalid_argument);

        // double 1 km away is accepted and gives the run at the origin
        cantilever<double> fd(1000.0);
        REQUIRE(fd.sim.bonds().size() == 76);
        CHECK(rel_err(fd.sim.critical_time_step(), cd.sim.critical_time_step()) < 1e-9);
        const auto uo = tip_history(fd, dt);
        const double shift = history_difference(uo, ud);
        MESSAGE("cantilever in double 1 km away against at the origin: " << shift << " of the amplitude");
        CHECK(shift < offset_tol);
    }


    TEST_CASE("extremes: float with the paper's slow pin is refused and double accepted") {
        // The paper's beam (d = 1 cm, 556 disks, pin at 2 mm/s) at dt auto, 0.5 dt_est = 1.5e-6 s:
        // the pin moves 3e-9 m a step. Float coordinates at its height (0.08 m) are 7.5e-9 m
        // apart, so each step would be rounded away (the pin stands still) and check_resolution
        // asks for 100 spacings; double's spacing there is 1.4e-17 m. The coordinates themselves
        // (up to 0.7 m: 6e-8 m apart) pass in float: it is the drive that is refused.
        beam<floe::model<floe::disk2d<float>, floe::contact::hertz, floe::bond::parallel_bond>> bf(0.002, 0.01);
        beam<beam_model> bd(0.002, 0.01);
        const double dt = 0.5 * bd.sim.critical_time_step();
        MESSAGE("paper beam at d = 1 cm: dt auto = " << dt << " s");
        CHECK(dt == doctest::Approx(1.5e-6).epsilon(0.05));

        const auto pin_f = bf.sim.particles().x(1)[bf.pin()];
        REQUIRE(0.002 * dt < 100.0 * spacing_at(pin_f));
        try {
            bf.sim.set_time_step(dt);
            FAIL("float with a 2 mm/s pin was accepted");
        } catch (const floe::invalid_argument& e) {
            const std::string what = e.what();
            MESSAGE(what);
            CHECK(what.find("driven particle " + std::to_string(bf.sp.loaded.front())) != std::string::npos);
            CHECK(what.find("100 coordinate spacings") != std::string::npos);
            CHECK(what.find("apart in this scalar") == std::string::npos); // not the coordinates
        }
        CHECK_THROWS_AS(bf.sim.set_time_step_fraction(0.5), floe::invalid_argument);
        CHECK(bf.sim.time_step() == 0.0);

        // double: accepted (below the stable limit, so also without forcing), and the pin moves
        // at its speed
        CHECK_NOTHROW(bd.sim.set_time_step(dt));
        const double y0 = bd.sim.particles().x(1)[bd.pin()];
        bd.sim.step(1000);
        // (each step is rounded to the 1.4e-17 m spacing at the pin: 2e-9 relative at worst)
        CHECK(rel_err(y0 - bd.sim.particles().x(1)[bd.pin()], 0.002 * 1000 * dt) < 1e-6);
    }

    // --- 6. a long undamped oscillator ------------------------------------------------------------

    TEST_CASE("extremes: an undamped bond oscillator keeps its amplitude over 10^7 steps") {
        // One fixed and one free disk (r = 5 mm) on one parallel bond, no contacts; the free disk
        // starts at the bond's rest length with v0 = 1 m/s along the bond, so it oscillates
        // axially on the spring k = k_bn S_b (the shear and bending springs stay unloaded:
        // nothing moves across the bond). Velocity Verlet keeps, for a linear spring, exactly
        //   v_n^2 + omega^2 (1 - (omega dt / 2)^2) u_n^2 = const,   omega^2 = k / m,
        // u the displacement, so the discrete amplitude A_n = sqrt(u_n^2 + v_n^2 / (omega^2 (1 -
        // (omega dt / 2)^2))) is constant up to round-off; it is sampled every 10^4 steps. The
        // largest |u| over the last 10^5 steps, which needs no formula, must reach A_0 too (the
        // phases n theta fill [0, pi) to 3e-5 rad over 10^5 steps, so the sampled maximum lies
        // within 5e-10 of the amplitude). dt = 0.1 dt_est, omega dt = 0.13: 2e5 periods.
        // A = v0 / omega = 8.5e-6 m (strain 8.5e-4): with v0 = 1 mm/s the 8.5 nm amplitude is
        // only 5e9 spacings of the coordinate (1.7e-18 m at 1 cm), whose rounding random-walks
        // to sqrt(1e7) x 2e-10 = 6e-7 over the run (measured so: 5.5e-7), which is round-off,
        // not the integrator. Measured: drift 1.5e-10, peak 1.1e-10 below A_0; 10^7 steps in
        // 1.0 s in Release (10^6 under ASan).
        using osc_model = floe::model<Dim, floe::contact::no_contact, floe::bond::parallel_bond>;
        floe::simulation<osc_model> sim(Dim(floe_test::thickness), {},
                                        floe::bond::parallel_bond({.tensile_strength = 1e30, .shear_strength = 1e30}));
        sim.add_material(floe_test::ice<double>());
        constexpr double r = 0.005, v0 = 1.0;
        floe::particle_spec<Dim> p;
        p.radius = r;
        p.motion = motion::fixed;
        const auto a = sim.add_particle(p);
        p.motion = motion::free;
        p.position = Dim::vector(2 * r, 0);
        p.velocity = Dim::vector(v0, 0);
        const auto b = sim.add_particle(p);
        sim.add_bond(a, b);
        const std::size_t i = sim.particles().index_of(b);
        const double x0 = sim.particles().x(0)[i];
        const double k = sim.bonds().constant(floe::bond::parallel_bond::kn_area)[0], m = sim.particles().mass()[i];
        CHECK(rel_err(m, floe_test::analytic_mass<Dim>(920.0, r)) < 1e-12);
        const double omega = std::sqrt(k / m);
        const double dt = sim.set_time_step_fraction(0.1);
        const double h = omega * dt, c = 1.0 - 0.25 * h * h;
        const auto amplitude_now = [&] {
            const double u = sim.particles().x(0)[i] - x0, v = sim.particles().v(0)[i];
            return std::sqrt(u * u + v * v / (omega * omega * c));
        };
        const double a0 = v0 / (omega * std::sqrt(c));
        const std::size_t steps = sanitized ? 1'000'000 : 10'000'000, window = 100'000;
        double drift = 0.0;
        for (std::size_t n = 0; n + window < steps; n += 10'000) {
            sim.step(10'000);
            drift = std::max(drift, rel_err(amplitude_now(), a0));
        }
        double peak = 0.0;
        while (sim.step_count() < steps) {
            sim.step();
            peak = std::max(peak, std::abs(sim.particles().x(0)[i] - x0));
        }
        MESSAGE("bond oscillator, " << steps << " steps at omega dt = " << h << ": amplitude drift " << drift
                                    << ", last-window peak |u| / A_0 - 1 = " << peak / a0 - 1.0);
        CHECK(sim.step_count() == steps);
        CHECK(sim.particles().x(1)[i] == 0.0); // nothing moved across the bond
        CHECK(drift < amplitude_drift_tol);
        CHECK(rel_err(peak, a0) < amplitude_drift_tol);
    }

    // --- 7. degenerate input ------------------------------------------------------------------------

    TEST_CASE("extremes: a pin at rest loads nothing and the specimen test reports no modulus") {
        // speed 0 is valid (a driven particle at rest passes the resolution check: it takes no
        // step). Nothing moves, so there is nothing to measure: the test runs to max_time without
        // failing, P_max = 0, sigma = 0 and E_s NaN (its "not measured" value) from no fit points.
        beam<beam_model> b(0.0);
        b.sim.set_time_step_fraction(0.5);
        const double y0 = b.sim.particles().x(1)[b.pin()];
        floe::measure::test_options opt;
        opt.max_time = 1e-3;
        const auto out = floe::measure::run_specimen_test(b.sim, b.sp, opt, [](double, double) {});
        CHECK(out.error.empty());
        CHECK_FALSE(out.failed);
        CHECK(out.first_break == -1.0);
        CHECK(b.sim.breaks().empty());
        CHECK(b.sim.time() >= opt.max_time);
        double load = 0.0;
        for (const auto& pt : out.curve) load = std::max(load, std::abs(pt.load));
        CHECK(load < 1e-12);
        CHECK(out.result.p_max == 0.0);
        CHECK(out.result.strength == 0.0);
        CHECK(std::isnan(out.result.modulus));
        CHECK(out.result.fit_points == 0);
        CHECK(b.sim.particles().x(1)[b.pin()] == y0);
        double vmax = 0.0;
        for (std::size_t j = 0; j < b.sim.particles().size(); ++j)
            vmax = std::max(vmax, std::hypot(b.sim.particles().v(0)[j], b.sim.particles().v(1)[j]));
        CHECK(vmax < 1e-12);
    }

    TEST_CASE("extremes: a pin at 1e-9 m/s is refused under 100 coordinate spacings a step and followed above") {
        // The pin sits at y = 0.082 m, where double coordinates are 2^-56 = 1.4e-17 m apart: the
        // resolution check asks v dt >= 100 spacings, 1.4e-15 m, i.e. dt >= 1.4e-6 s at 1e-9 m/s.
        // At dt = 1e-6 s it is refused; at dt auto (3.0e-6 s, 3.0e-15 m a step) accepted, and the
        // pin then moves at its speed to the 0.5 % the check promises (each step is rounded by at
        // most half a spacing). In float it is refused at any stable step.
        beam<beam_model> b(1e-9);
        const double y0 = b.sim.particles().x(1)[b.pin()];
        const double gap = spacing_at(y0);
        CHECK(gap == std::ldexp(1.0, -56));
        REQUIRE(1e-9 * 1e-6 < 100.0 * gap);
        CHECK_THROWS_WITH_AS(b.sim.set_time_step(1e-6), doctest::Contains("driven particle"), floe::invalid_argument);
        const double dt = b.sim.set_time_step_fraction(0.5);
        REQUIRE(1e-9 * dt >= 100.0 * gap);
        b.sim.step(1000);
        const double moved = y0 - b.sim.particles().x(1)[b.pin()];
        MESSAGE("pin at 1e-9 m/s: moved " << moved << " m in 1000 steps of " << dt << " s (expected "
                                          << 1e-9 * 1000 * dt << " m)");
        CHECK(rel_err(moved, 1e-9 * 1000 * dt) < 5e-3);
        CHECK(b.sim.breaks().empty());
        CHECK(std::abs(b.sim.particles().f(1)[b.pin()]) < 1e-6); // N: a load of nothing
        CHECK(all_finite(b.sim));

        beam<floe::model<floe::disk2d<float>, floe::contact::hertz, floe::bond::parallel_bond>> bf(1e-9);
        CHECK_THROWS_WITH_AS(bf.sim.set_time_step_fraction(0.5), doctest::Contains("driven particle"),
                             floe::invalid_argument);
    }

    TEST_CASE("extremes: a pin at 1000 m/s shatters the beam without tripping the guard") {
        // At dt auto (3.0e-6 s) the pin moves 3 mm = 0.15 d a step, within the guard's half
        // radius; the disks it hits stay slower than the pin (at most 460 m/s, 0.14 r a step:
        // the dashpots take 87 % of its work), and the contacts, stiffer than at the estimate's
        // 1 m/s impact, are still soft next to the bonds (omega dt = 0.04 at a 3 mm overlap).
        // The guard checks every step here (the run is 50 steps); the pin crosses 15 cm, twice
        // the beam's height. A disk goes from rest to hundreds of m/s within a step or two, so
        // the collisions are not resolved in time and the ledger's balance is first order here:
        // it must close to 10 % at dt auto and better at 0.1 dt_est. Measured: 68 bonds break;
        // residual 5.2 % of the 2.9e4 J the pin does at dt auto, 1.1 % at 0.1 dt_est (2.2 % and
        // 0.14 % with the ledger's earlier dashpot tally, gamma v_n^2 dt). The specimen test
        // stops after two samples (failed), with P_max 9.8e4 N and no rising branch to fit
        // (E_s NaN).
        const auto shatter = [](double fraction) {
            beam<beam_energy_model> b(1e3);
            const double dt = b.sim.set_time_step_fraction(fraction);
            b.sim.set_guard(1);
            const auto steps = static_cast<std::size_t>(std::ceil(0.15 / 1e3 / dt));
            CHECK_NOTHROW(b.sim.step(steps));
            const auto e = b.sim.energy();
            MESSAGE("pin at 1000 m/s, dt = " << fraction << " dt_est: " << b.sim.breaks().size() << " bonds broken in "
                                             << steps << " steps, balance residual " << e.relative_residual() << " of "
                                             << e.work_in << " J");
            CHECK(all_finite(b.sim));
            CHECK(b.sim.breaks().size() > 10);
            return e.relative_residual();
        };
        const double coarse = shatter(0.5), fine = shatter(0.1);
        CHECK(coarse < 0.1);
        CHECK(fine < coarse);

        beam<beam_model> t(1e3);
        t.sim.set_time_step_fraction(0.5);
        floe::measure::test_options opt;
        opt.max_time = 1e-3;
        opt.max_travel = 1.0; // the pin crosses the beam within a sample: past the default cap of h
        const auto out = floe::measure::run_specimen_test(t.sim, t.sp, opt, [](double, double) {});
        CHECK(out.error.empty());
        CHECK(out.failed);
        CHECK(std::isfinite(out.result.p_max));
        CHECK(out.result.p_max > 0.0);
        CHECK(out.result.fit_points < 2);
        CHECK(std::isnan(out.result.modulus));
    }

    // Sampled every 1e-5 s, the 1000 m/s impact's curve jumps past 20 % of P_max at its first
    // sample (2.19e5 N of 5.92e5 N) and falls at the next (2.06e5 N) while the gauge rises: a fit
    // of those two points as the "rising branch" gave E_s = -6.9e11 Pa. measure::analyse now
    // reports no modulus (NaN) when no sample below A brackets the branch or the slope is not
    // positive.
    TEST_CASE("extremes: a finely sampled impact at 1000 m/s reports no negative modulus") {
        beam<beam_model> t(1e3);
        t.sim.set_time_step_fraction(0.5);
        floe::measure::test_options opt;
        opt.max_time = 1e-3;
        opt.sample_interval = 1e-5;
        const auto out = floe::measure::run_specimen_test(t.sim, t.sp, opt, [](double, double) {});
        MESSAGE("1000 m/s sampled every 1e-5 s: E_s = " << out.result.modulus << " Pa from " << out.result.fit_points
                                                        << " points");
        CHECK((std::isnan(out.result.modulus) || out.result.modulus > 0.0));
    }

    TEST_CASE("extremes: an empty scene has no time step to derive and refuses to step") {
        floe::simulation<beam_energy_model> sim(Dim(floe_test::thickness));
        CHECK(sim.critical_time_step() == std::numeric_limits<double>::infinity());
        CHECK_THROWS_WITH_AS(sim.set_time_step_fraction(0.5), doctest::Contains("no interaction"),
                             floe::invalid_argument);
        CHECK_THROWS_WITH_AS(sim.step(), doctest::Contains("time step is not set"), floe::invalid_argument);
        CHECK_NOTHROW(sim.set_time_step(1e-6)); // a step may be set before the scene is built
        CHECK_THROWS_WITH_AS(sim.step(), doctest::Contains("empty"), floe::invalid_argument);
        CHECK(sim.step_count() == 0);
        CHECK(sim.time() == 0.0);
        CHECK(floe::scene::bond_touching(sim) == 0);
        CHECK_NOTHROW(sim.sort_particles());
        CHECK_NOTHROW(sim.check());
        const auto e = sim.energy();
        CHECK(e.stored() == 0.0);
        CHECK(e.relative_residual() == 0.0);
    }

    TEST_CASE("extremes: a single particle has no stable limit and flies ballistically") {
        // One free disk with Hertz contacts and bonds compiled in (the neighbour list holds one
        // particle): nothing interacts, so critical_time_step() is +infinity and no fraction of it
        // can be taken; a step given in seconds is accepted. Under gravity velocity Verlet is
        // exact for a constant force: x = x0 + v0 t, y = y0 + w0 t - g t^2 / 2, theta = omega0 t,
        // and the energy m v^2 / 2 + m g y is kept; only round-off is left.
        floe::simulation<beam_energy_model> sim(Dim(floe_test::thickness),
                                                floe::contact::hertz{{.restitution = 0.3, .friction = 0.015}});
        sim.add_material(floe_test::ice<double>());
        floe::particle_spec<Dim> p;
        p.radius = 0.005;
        p.position = Dim::vector(0.3, 0.2);
        p.velocity = Dim::vector(1.5, -2.0);
        p.angular_velocity[0] = 3.0;
        const auto id = sim.add_particle(p);
        constexpr double g = 9.81;
        sim.set_gravity(Dim::vector(0, -g));
        CHECK(sim.critical_time_step() == std::numeric_limits<double>::infinity());
        CHECK_THROWS_WITH_AS(sim.set_time_step_fraction(0.5), doctest::Contains("no interaction"),
                             floe::invalid_argument);
        sim.set_time_step(1e-4);
        sim.step(1);
        const double e1 = sim.energy().stored();
        sim.step(999);
        const double t = sim.time();
        CHECK(t == doctest::Approx(0.1).epsilon(1e-12));
        const std::size_t i = sim.particles().index_of(id);
        const auto& q = sim.particles();
        CHECK(rel_err(q.x(0)[i], 0.3 + 1.5 * t) < 1e-12);
        CHECK(rel_err(q.x(1)[i], 0.2 - 2.0 * t - 0.5 * g * t * t) < 1e-12);
        CHECK(rel_err(q.v(0)[i], 1.5) < 1e-12);
        CHECK(rel_err(q.v(1)[i], -2.0 - g * t) < 1e-12);
        CHECK(rel_err(q.orientation(0)[i], 3.0 * t) < 1e-12);
        CHECK(sim.contact_count() == 0);
        // the stored energy, kept to round-off from the first step on
        CHECK(rel_err(sim.energy().stored(), e1) < 1e-12);
        // the ledger's balance: off by (g dt)^2 / 8 per unit mass (2.4e-8 of the energy here),
        // because the ledger takes its start before the first force evaluation, without
        // velocity Verlet's kinetic correction -dt^2 |F|^2 / (8 m) that every later reading has
        // (reported; harmless where the scene starts unloaded)
        const double offset = 0.125 * (g * 1e-4) * (g * 1e-4) / (0.5 * (1.5 * 1.5 + 2.0 * 2.0) + g * 0.2);
        MESSAGE("single particle under gravity: ledger residual " << sim.energy().relative_residual()
                                                                  << ", start offset (g dt)^2 / 8 / (E / m) = " << offset);
        CHECK(sim.energy().relative_residual() < 1e-6);
    }
}
