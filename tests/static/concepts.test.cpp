// SPDX-License-Identifier: MIT
/// @file
/// Concept conformance of the policies, checked at compile time (positive and negative): a
/// policy that breaks its concept must fail here, not in a loop deep inside simulation<>.
#include "../support/test_support.hpp"

#include <floe/floe.hpp>
#include <floe/io/checkpoint.hpp>

#include <doctest/doctest.h>

#include <filesystem>
#include <random>
#include <type_traits>
#include <vector>

namespace {

using floe::disk2d;
using floe::sphere3d;
using floe::contact::hertz;
using floe::contact::hooke;
using floe::contact::no_contact;
using floe::bond::no_bond;
using floe::integrate::symplectic_euler;
using floe::integrate::velocity_verlet;

// --- Dimension ---------------------------------------------------------------------------
static_assert(floe::Dimension<disk2d<double>>);
static_assert(floe::Dimension<disk2d<float>>);
static_assert(floe::Dimension<sphere3d<double>>);
static_assert(floe::Dimension<sphere3d<float>>);
static_assert(!floe::Dimension<int>);
static_assert(!floe::Dimension<double>);

/// Everything a dimension needs, but 4 translational components.
struct four_d : sphere3d<double> {
    static constexpr int dim = 4;
};
static_assert(!floe::Dimension<four_d>);

/// Everything but the bond section.
struct no_section {
    using scalar = double;
    static constexpr int dim = 2, rot_dim = 1, orient_dim = 1;
    using vector = floe::vec<double, 2>;
    using angular = floe::vec<double, 1>;
    double mass(double, double) const { return 1; }
    static double inertia(double, double) { return 1; }
    static vector cross(const angular&, const vector&) { return vector::Zero(); }
    static angular moment(const vector&, const vector&) { return angular::Zero(); }
    static void rotate(double**, std::size_t, const double**, double) {}
};
static_assert(!floe::Dimension<no_section>);

/// An integer scalar is not a floating-point field type.
struct int_scalar : disk2d<double> {
    using scalar = int;
};
static_assert(!floe::Dimension<int_scalar>);

// --- ContactLaw --------------------------------------------------------------------------
static_assert(floe::ContactLaw<hertz, disk2d<double>>);
static_assert(floe::ContactLaw<hertz, disk2d<float>>);
static_assert(floe::ContactLaw<hertz, sphere3d<double>>);
static_assert(floe::ContactLaw<hertz, sphere3d<float>>);
static_assert(floe::ContactLaw<hooke, disk2d<double>>);
static_assert(floe::ContactLaw<hooke, disk2d<float>>);
static_assert(floe::ContactLaw<hooke, sphere3d<double>>);
static_assert(floe::ContactLaw<hooke, sphere3d<float>>);
static_assert(floe::ContactLaw<no_contact, disk2d<double>>);
static_assert(floe::ContactLaw<no_contact, disk2d<float>>);
static_assert(floe::ContactLaw<no_contact, sphere3d<double>>);
static_assert(!floe::ContactLaw<hertz, int>); // a law needs a valid dimension
static_assert(!floe::ContactLaw<int, disk2d<double>>);

/// The smallest complete law: a linear normal spring of 1 N/m and nothing else (no history
/// numbers used, no couple, no damping). The optional members take their defaults.
struct toy_law {
    static constexpr bool enabled = true;
    template <class V, int D, int R>
    floe::contact::contact_force<V, D, R> force(const floe::contact::kinematics<V, D, R>& k, V*) const noexcept {
        floe::contact::contact_force<V, D, R> f{};
        f.normal = k.delta;
        for (int c = 0; c < D; ++c) f.tangential[c] = V(0.0);
        f.damping = V(0.0);
        f.sliding = k.delta < V(0.0);
        return f;
    }
    template <class S>
    S normal_energy(S delta, const floe::contact::pair_props<S>&) const noexcept { return S(0.5) * delta * delta; }
    template <class S>
    floe::contact::stiffness_bound<S> reference_stiffness(const floe::contact::pair_props<S>&, S) const noexcept {
        return {S(1), S(0)};
    }
};
static_assert(floe::ContactLaw<toy_law, disk2d<double>>);
static_assert(floe::ContactLaw<toy_law, sphere3d<float>>);
static_assert(floe::contact::history_size_of<toy_law, 2, 1> == 2); // default: a tangential spring
static_assert(!floe::contact::has_couples<toy_law>);

/// A law with every optional member: one number of history (the time it has been touching),
/// a couple, a spring energy and a damping ratio, and its own serialisation.
struct full_toy_law : toy_law {
    template <int D, int R>
    static constexpr int history_size = 1;
    static constexpr bool couples = true;
    std::vector<double> log; // not trivially copyable: serialize() says what a checkpoint keeps
    template <class V, int D, int R>
    floe::contact::contact_force<V, D, R> force(const floe::contact::kinematics<V, D, R>& k, V* h) const noexcept {
        auto f = toy_law::force(k, h);
        h[0] = h[0] + k.dt;
        for (int c = 0; c < R; ++c) f.couple[c] = V(1e-3) * h[0];
        return f;
    }
    template <class V, int D, int R>
    V spring_energy(const floe::contact::kinematics<V, D, R>&, const V* h) const noexcept { return h[0]; }
    double damping_ratio() const noexcept { return 0.25; }
    template <class Archive>
    void serialize(Archive& ar) { ar(log); }
};
static_assert(floe::ContactLaw<full_toy_law, disk2d<double>>);
static_assert(floe::ContactLaw<full_toy_law, sphere3d<double>>);
static_assert(floe::contact::history_size_of<full_toy_law, 3, 3> == 1);
static_assert(floe::contact::has_couples<full_toy_law>);

/// toy_law without `force`.
struct missing_force {
    static constexpr bool enabled = true;
    template <class S>
    S normal_energy(S delta, const floe::contact::pair_props<S>&) const noexcept { return delta; }
    template <class S>
    floe::contact::stiffness_bound<S> reference_stiffness(const floe::contact::pair_props<S>&, S) const noexcept {
        return {S(1), S(0)};
    }
};
static_assert(!floe::ContactLaw<missing_force, disk2d<double>>);

/// toy_law without `normal_energy`: the energy ledger could not count its springs.
struct missing_energy {
    static constexpr bool enabled = true;
    template <class V, int D, int R>
    floe::contact::contact_force<V, D, R> force(const floe::contact::kinematics<V, D, R>& k, V* h) const noexcept {
        return toy_law{}.force(k, h);
    }
    template <class S>
    floe::contact::stiffness_bound<S> reference_stiffness(const floe::contact::pair_props<S>&, S) const noexcept {
        return {S(1), S(0)};
    }
};
static_assert(!floe::ContactLaw<missing_energy, disk2d<double>>);

/// A `force` for the scalar only: the SIMD loop calls it on packs too.
struct scalar_only_force : toy_law {
    floe::contact::contact_force<double, 2, 1> force(const floe::contact::kinematics<double, 2, 1>& k,
                                                     double* h) const noexcept {
        return toy_law::force(k, h);
    }
};
static_assert(!floe::ContactLaw<scalar_only_force, disk2d<double>>);

/// Claims to be enabled but provides nothing.
struct enabled_but_empty {
    static constexpr bool enabled = true;
};
static_assert(!floe::ContactLaw<enabled_but_empty, disk2d<double>>);
static_assert(!floe::ContactLaw<enabled_but_empty, sphere3d<double>>);

/// No `enabled` flag at all: neither disabled nor active.
struct no_flag {};
static_assert(!floe::ContactLaw<no_flag, disk2d<double>>);

/// `force` that may throw: the loop is noexcept, so the law must be too.
struct throwing_force : toy_law {
    template <class V, int D, int R>
    floe::contact::contact_force<V, D, R> force(const floe::contact::kinematics<V, D, R>& k, V* h) const {
        return toy_law::force(k, h);
    }
};
static_assert(!floe::ContactLaw<throwing_force, disk2d<double>>);

/// `force` returning the wrong type.
struct wrong_return : toy_law {
    template <class V, int D, int R>
    V force(const floe::contact::kinematics<V, D, R>& k, V*) const noexcept { return k.delta; }
};
static_assert(!floe::ContactLaw<wrong_return, disk2d<double>>);

/// The time-step bound as one bare number (normal and tangential springs not told apart).
struct scalar_reference_stiffness : toy_law {
    template <class S>
    S reference_stiffness(const floe::contact::pair_props<S>&, S) const noexcept { return S(1); }
};
static_assert(!floe::ContactLaw<scalar_reference_stiffness, disk2d<double>>);

/// Not trivially copyable and no `serialize`: a checkpoint could not hold it.
struct uncheckpointable : toy_law {
    std::vector<double> table;
};
static_assert(!floe::ContactLaw<uncheckpointable, disk2d<double>>);

// --- BondLaw -----------------------------------------------------------------------------
static_assert(floe::BondLaw<no_bond, disk2d<double>>);
static_assert(floe::BondLaw<no_bond, sphere3d<double>>);
static_assert(floe::BondLaw<no_bond, disk2d<float>>);
static_assert(!floe::BondLaw<no_bond, int>);
static_assert(!floe::BondLaw<hertz, disk2d<double>>); // a contact law is not a bond law
static_assert(!floe::BondLaw<enabled_but_empty, disk2d<double>>);

// --- Integrator --------------------------------------------------------------------------
static_assert(floe::Integrator<velocity_verlet, disk2d<double>>);
static_assert(floe::Integrator<velocity_verlet, disk2d<float>>);
static_assert(floe::Integrator<velocity_verlet, sphere3d<double>>);
static_assert(floe::Integrator<velocity_verlet, sphere3d<float>>);
static_assert(floe::Integrator<symplectic_euler, disk2d<double>>);
static_assert(floe::Integrator<symplectic_euler, sphere3d<double>>);
static_assert(velocity_verlet::order == 2);
static_assert(symplectic_euler::order == 1);

/// Only half an integrator.
struct no_before_force {
    static constexpr int order = 1;
    template <class Dim>
    static void after_force(floe::particle_store<Dim>&, typename Dim::scalar) noexcept {}
};
static_assert(!floe::Integrator<no_before_force, disk2d<double>>);

/// Both halves, but no order of accuracy.
struct no_order {
    template <class Dim>
    static void before_force(floe::particle_store<Dim>&, typename Dim::scalar) noexcept {}
    template <class Dim>
    static void after_force(floe::particle_store<Dim>&, typename Dim::scalar) noexcept {}
};
static_assert(!floe::Integrator<no_order, disk2d<double>>);
static_assert(!floe::Integrator<velocity_verlet, int>);

// --- model -------------------------------------------------------------------------------
template <class Dim, class C, class B, class I>
concept makes_model = requires { typename floe::model<Dim, C, B, I>; };

using ice2d = floe::model<disk2d<double>, hertz, no_bond, velocity_verlet>;
using ice3f = floe::model<sphere3d<float>, hooke, no_bond, symplectic_euler>;
static_assert(std::is_same_v<ice2d::scalar, double>);
static_assert(std::is_same_v<ice3f::scalar, float>);
static_assert(std::is_same_v<ice2d::contact_law, hertz>);
static_assert(std::is_same_v<ice3f::integrator, symplectic_euler>);
static_assert(std::is_same_v<floe::model<disk2d<double>, no_contact, no_bond>::integrator, velocity_verlet>);
static_assert(makes_model<disk2d<double>, no_contact, no_bond, velocity_verlet>);
static_assert(!makes_model<int, hertz, no_bond, velocity_verlet>);
static_assert(!makes_model<disk2d<double>, missing_force, no_bond, velocity_verlet>);
static_assert(!makes_model<disk2d<double>, hertz, hertz, velocity_verlet>);
static_assert(!makes_model<disk2d<double>, hertz, no_bond, no_before_force>);

// A simulation of each instantiates (members are instantiated on use).
static_assert(floe::simulation<ice2d>::has_contacts && !floe::simulation<ice2d>::has_bonds);
static_assert(!floe::simulation<floe::model<sphere3d<double>, no_contact, no_bond>>::has_contacts);
static_assert(floe::simulation<ice3f>::dim == 3);

} // namespace

TEST_SUITE("static") {
TEST_CASE("concepts: policies conform at run time too") {
    // The same facts as above, seen by the test runner so the file registers a ctest entry,
    // plus the one a compile-time check cannot see: a custom law really runs in a simulation.
    CHECK(floe::ContactLaw<hertz, disk2d<double>>);
    CHECK_FALSE(floe::ContactLaw<enabled_but_empty, disk2d<double>>);
    CHECK_FALSE(floe::Dimension<int>);

    floe::simulation<floe::model<disk2d<double>, toy_law, no_bond>> sim(disk2d<double>(0.07));
    sim.add_material({});
    floe::particle_spec<disk2d<double>> p;
    p.radius = 0.01;
    sim.add_particle(p);
    p.position[0] = 0.015; // overlap 0.005: toy_law's force is the overlap itself, 0.005 N
    sim.add_particle(p);
    sim.set_time_step(1e-6);
    sim.step();
    CHECK(sim.contact_count() == 1);
    CHECK(sim.particles().force(1)[0] == doctest::Approx(0.005).epsilon(1e-6));
}

TEST_CASE_TEMPLATE("concepts: a law with every optional member steps with the ledger and checkpoints", Dim,
                   disk2d<double>, sphere3d<double>) {
    using Sim = floe::simulation<floe::model<Dim, full_toy_law, no_bond, velocity_verlet, floe::track_energy>>;
    Sim sim(floe_test::make_dimension<Dim>(), full_toy_law{});
    sim.add_material({});
    floe::particle_spec<Dim> p;
    p.radius = 0.01;
    sim.add_particle(p);
    p.position[0] = 0.015;
    sim.add_particle(p);
    sim.set_time_step(1e-4);
    sim.step(10);
    // the history counted the ten steps; the couple turned the particles (R components)
    CHECK(sim.history_at(0)[0] == doctest::Approx(1e-3).epsilon(1e-9));
    CHECK(sim.particles().torque(Dim::rot_dim - 1)[1] != 0.0);
    const auto e = sim.energy();
    CHECK(e.contact_elastic > 0.0);
    // a file of this process alone: ctest runs the 2D and 3D cases side by side
    const auto path = std::filesystem::temp_directory_path() /
                      ("floe_full_toy_law_" + std::to_string(Dim::dim) + "d_" +
                       std::to_string(std::random_device{}()) + ".ckpt");
    floe::io::save_checkpoint(path, sim);
    Sim restored(floe_test::make_dimension<Dim>(), full_toy_law{});
    floe::io::load_checkpoint(path, restored);
    std::filesystem::remove(path);
    sim.step(5);
    restored.step(5);
    CHECK(restored.history_at(0)[0] == sim.history_at(0)[0]);
    CHECK(restored.particles().x(0)[1] == sim.particles().x(0)[1]);
    CHECK(restored.energy().residual() == sim.energy().residual());
}
}
