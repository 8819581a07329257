// SPDX-License-Identifier: MIT
/// @file
/// The SoA particle store: input checks, masses and inertias, stable ids, and how fixed and
/// driven particles move (not at all, or at their prescribed velocity) while forces act on them.
#include "../support/test_support.hpp"

#include <floe/floe.hpp>

#include <doctest/doctest.h>

#include <cmath>
#include <limits>
#include <string>

namespace {

using floe_test::rel_err;

/// mass and inertia are a few products in the store's scalar: float round-off.
template <class S>
constexpr double formula_tol = std::is_same_v<S, float> ? 1e-6 : 1e-14;

template <class Dim>
floe::particle_spec<Dim> spec_at(double x, double r, floe::motion m = floe::motion::free) {
    floe::particle_spec<Dim> p;
    p.position = floe_test::axis_vector<Dim>(0, x);
    p.radius = typename Dim::scalar(r);
    p.motion = m;
    return p;
}

} // namespace

TEST_SUITE("store") {

TEST_CASE_TEMPLATE("particle_store: masses and inertias and stable ids", Dim, floe::disk2d<float>,
                   floe::disk2d<double>, floe::sphere3d<float>, floe::sphere3d<double>) {
    using S = typename Dim::scalar;
    floe::particle_store<Dim> store(floe_test::make_dimension<Dim>());
    CHECK(store.empty());
    CHECK(store.add_material(floe_test::ice<S>()) == 0);
    CHECK(store.add_material({S(2000), S(5e9), S(0.2)}) == 1);
    const double radii[] = {0.001, 0.005, 0.02};
    for (int i = 0; i < 3; ++i) {
        auto p = spec_at<Dim>(0.1 * i, radii[i], i == 2 ? floe::motion::fixed : floe::motion::free);
        p.material = std::uint16_t(i % 2);
        CHECK(store.add(p) == floe::particle_id(i));
    }
    REQUIRE(store.size() == 3);
    for (std::size_t i = 0; i < 3; ++i) {
        CAPTURE(i);
        const double rho = i % 2 ? 2000.0 : 920.0;
        const double m = floe_test::analytic_mass<Dim>(rho, radii[i]);
        const double inertia = floe_test::analytic_inertia<Dim>(m, radii[i]);
        CHECK(rel_err(store.mass()[i], m) < formula_tol<S>);
        CHECK(rel_err(store.inertia()[i], inertia) < formula_tol<S>);
        CHECK(store.index_of(floe::particle_id(i)) == i);
        CHECK(store.ids()[i] == floe::particle_id(i));
        CHECK(store.material_index()[i] == i % 2);
        CHECK(store.radius()[i] == S(radii[i]));
        if (i < 2) {
            CHECK(rel_err(store.inv_mass()[i], 1.0 / m) < formula_tol<S>);
            CHECK(rel_err(store.inv_inertia()[i], 1.0 / inertia) < formula_tol<S>);
        } else { // fixed: infinitely heavy to the integrators, true mass kept
            CHECK(store.inv_mass()[i] == S(0));
            CHECK(store.inv_inertia()[i] == S(0));
        }
    }
    CHECK(store.max_radius() == S(0.02));
    CHECK(store.min_radius() == S(0.001));
    CHECK_THROWS_WITH_AS((void)store.index_of(3), doctest::Contains("unknown particle id"), floe::invalid_argument);
    // orientation starts at the identity, components 1 (2D angle) or 4 (quaternion)
    CHECK(store.orientation(0)[0] == S(Dim::dim == 2 ? 0 : 1));
    // fixing a particle zeroes its velocity; freeing it restores 1/m
    store.set_velocity(0, floe_test::axis_vector<Dim>(1, 2.0));
    store.set_motion(0, floe::motion::fixed);
    CHECK(store.velocity(0).isZero());
    CHECK(store.inv_mass()[0] == S(0));
    store.set_motion(0, floe::motion::free);
    CHECK(rel_err(store.inv_mass()[0], 1.0 / double(store.mass()[0])) < formula_tol<S>);
}

TEST_CASE_TEMPLATE("particle_store: invalid inputs are refused with the field named", Dim, floe::disk2d<float>,
                   floe::disk2d<double>, floe::sphere3d<float>, floe::sphere3d<double>) {
    using S = typename Dim::scalar;
    const S nan = std::numeric_limits<S>::quiet_NaN(), inf = std::numeric_limits<S>::infinity();
    floe::particle_store<Dim> store(floe_test::make_dimension<Dim>());

    // materials
    CHECK_THROWS_WITH_AS(store.add_material({S(0), S(1e9), S(0.3)}), doctest::Contains("density"),
                         floe::invalid_argument);
    CHECK_THROWS_WITH_AS(store.add_material({nan, S(1e9), S(0.3)}), doctest::Contains("density"),
                         floe::invalid_argument);
    CHECK_THROWS_WITH_AS(store.add_material({S(920), S(-1), S(0.3)}), doctest::Contains("youngs_modulus"),
                         floe::invalid_argument);
    CHECK_THROWS_WITH_AS(store.add_material({S(920), S(1e9), S(0.5)}), doctest::Contains("poisson"),
                         floe::invalid_argument);
    CHECK_THROWS_WITH_AS(store.add_material({S(920), S(1e9), S(-0.1)}), doctest::Contains("poisson"),
                         floe::invalid_argument);
    CHECK(store.materials().empty()); // nothing half-added

    // a particle before any material exists, then with an unknown index
    CHECK_THROWS_WITH_AS(store.add(spec_at<Dim>(0, 0.01)), doctest::Contains("material"), floe::invalid_argument);
    store.add_material(floe_test::ice<S>());
    auto p = spec_at<Dim>(0, 0.01);
    p.material = 3;
    CHECK_THROWS_WITH_AS(store.add(p), doctest::Contains("material index 3"), floe::invalid_argument);

    for (S bad : {S(0), S(-1), nan, inf}) {
        CAPTURE(bad);
        CHECK_THROWS_WITH_AS(store.add(spec_at<Dim>(0, double(bad))), doctest::Contains("radius"),
                             floe::invalid_argument);
    }
    p = spec_at<Dim>(0, 0.01);
    p.position[Dim::dim - 1] = nan;
    CHECK_THROWS_WITH_AS(store.add(p), doctest::Contains("position"), floe::invalid_argument);
    p.position[Dim::dim - 1] = inf;
    CHECK_THROWS_WITH_AS(store.add(p), doctest::Contains("position"), floe::invalid_argument);
    p = spec_at<Dim>(0, 0.01);
    p.velocity[0] = inf;
    CHECK_THROWS_WITH_AS(store.add(p), doctest::Contains("velocity"), floe::invalid_argument);
    p = spec_at<Dim>(0, 0.01);
    p.angular_velocity[0] = nan;
    CHECK_THROWS_WITH_AS(store.add(p), doctest::Contains("angular_velocity"), floe::invalid_argument);
    CHECK(store.empty()); // every refusal left the store as it was
    CHECK(store.add(spec_at<Dim>(0, 0.01)) == 0);
}

TEST_CASE("particle_store: disk thickness is checked") {
    CHECK_THROWS_WITH_AS(floe::disk2d<double>(0.0), doctest::Contains("thickness"), floe::invalid_argument);
    CHECK_THROWS_WITH_AS(floe::disk2d<double>(-0.07), doctest::Contains("thickness"), floe::invalid_argument);
    CHECK_THROWS_WITH_AS(floe::disk2d<double>(std::numeric_limits<double>::quiet_NaN()),
                         doctest::Contains("thickness"), floe::invalid_argument);
    CHECK_THROWS_WITH_AS(floe::disk2d<float>(std::numeric_limits<float>::infinity()), doctest::Contains("thickness"),
                         floe::invalid_argument);
}

TEST_CASE_TEMPLATE("particle_store: fixed and driven particles follow their motion and not the forces", Dim,
                   floe::disk2d<float>, floe::disk2d<double>, floe::sphere3d<float>, floe::sphere3d<double>) {
    // a free particle squeezed between a fixed and a driven one moving towards it, under
    // gravity: the fixed one never moves, the driven one keeps its velocity, both feel forces
    using S = typename Dim::scalar;
    using V = typename Dim::vector;
    const double r = 0.01, u = 0.05; // m, m/s
    floe::simulation<floe::model<Dim, floe::contact::hooke, floe::bond::no_bond>> sim(
        floe_test::make_dimension<Dim>(),
        floe::contact::hooke(floe::contact::hooke::parameters{.stiffness = 1e4, .friction = 0.5}));
    sim.add_material(floe_test::ice<S>());
    sim.set_gravity(floe_test::axis_vector<Dim>(1, -9.81));
    auto fixed = spec_at<Dim>(-0.0199, r, floe::motion::fixed);
    fixed.velocity = floe_test::axis_vector<Dim>(1, 1.0); // ignored: a fixed particle is at rest
    fixed.angular_velocity.setConstant(S(3));
    auto driven = spec_at<Dim>(0.0201, r, floe::motion::driven);
    driven.velocity = floe_test::axis_vector<Dim>(0, -u);
    driven.angular_velocity.setConstant(S(2)); // spins as prescribed, rubbing on the free one
    const auto id_fixed = sim.add_particle(fixed);
    const auto id_free = sim.add_particle(spec_at<Dim>(0.0, r));
    const auto id_driven = sim.add_particle(driven);
    const auto& ps = sim.particles();
    const std::size_t f = ps.index_of(id_fixed), c = ps.index_of(id_free), d = ps.index_of(id_driven);
    CHECK(ps.velocity(f).isZero());
    CHECK(ps.angular_velocity(f).isZero());

    const V x_fixed = ps.position(f), x_driven = ps.position(d);
    const double dt = 0.1 * sim.critical_time_step();
    sim.set_time_step(dt);
    double max_force_fixed = 0, max_force_driven = 0;
    for (int n = 0; n < 2000; ++n) {
        sim.step();
        max_force_fixed = std::max(max_force_fixed, double(ps.force(f).norm()));
        max_force_driven = std::max(max_force_driven, double(ps.force(d).norm()));
        REQUIRE(ps.position(f) == x_fixed); // bit for bit
        REQUIRE(ps.velocity(f).isZero());
        REQUIRE(ps.angular_velocity(f).isZero());
        REQUIRE(ps.velocity(d) == driven.velocity);
        REQUIRE(ps.angular_velocity(d) == driven.angular_velocity);
    }
    const double t = sim.time();
    // x += dt u each step in the store's scalar: up to half an ulp of x lost per step
    const double drift_tol = 2000 * std::numeric_limits<S>::epsilon() * 0.02;
    CHECK(std::abs(double(ps.position(d)[0]) - (double(x_driven[0]) - u * t)) < drift_tol);
    // the free particle was pushed away and spun up; fixed and driven recorded the contact
    // forces (gravity acts on free particles only, so these are contact forces alone)
    CHECK(max_force_fixed > 0.1);
    CHECK(max_force_driven > 0.1);
    CHECK(ps.velocity(c).norm() > S(0.01));
    CHECK(ps.angular_velocity(c).norm() > S(0));
}
}

TEST_CASE_TEMPLATE("particle_store: set_mass carries a weight and scales the inertia with it", Dim,
                   floe::disk2d<double>, floe::sphere3d<double>) {
    floe::particle_store<Dim> p(floe_test::make_dimension<Dim>());
    p.add_material(floe_test::ice<double>());
    p.add(spec_at<Dim>(0.0, 0.01));
    p.add(spec_at<Dim>(0.1, 0.01, floe::motion::fixed));
    const double m = p.mass()[0], in = p.inertia()[0];
    p.set_mass(0, 3.0 * m);
    CHECK(p.mass()[0] == doctest::Approx(3.0 * m));
    CHECK(p.inertia()[0] == doctest::Approx(3.0 * in));
    CHECK(p.inv_mass()[0] == doctest::Approx(1.0 / (3.0 * m)));
    p.set_mass(1, 2.0 * m); // a fixed particle stays fixed
    CHECK(p.inv_mass()[1] == 0.0);
    CHECK_THROWS_WITH_AS(p.set_mass(0, 0.0), doctest::Contains("mass"), floe::invalid_argument);
    CHECK_THROWS_AS(p.set_mass(0, std::numeric_limits<double>::quiet_NaN()), floe::invalid_argument);
}

TEST_CASE_TEMPLATE("particle_store: select keeps a part in the given order with its ids and state and forgets the rest", Dim,
                   floe::disk2d<double>, floe::sphere3d<float>) {
    using S = typename Dim::scalar;
    floe::particle_store<Dim> store(floe_test::make_dimension<Dim>());
    store.add_material(floe_test::ice<S>());
    for (int i = 0; i < 6; ++i) {
        store.add(spec_at<Dim>(0.1 * i, 0.01 * (i + 1)));
        store.set_velocity(std::size_t(i), floe_test::axis_vector<Dim>(1, double(i)));
    }
    store.set_mass(4, S(7));
    const std::uint32_t keep[] = {4, 1, 5};
    store.select(keep);
    REQUIRE(store.size() == 3);
    const floe::particle_id ids[] = {4, 1, 5};
    for (std::size_t m = 0; m < 3; ++m) {
        CAPTURE(m);
        CHECK(store.ids()[m] == ids[m]);
        CHECK(store.index_of(ids[m]) == m);
        CHECK(store.radius()[m] == S(0.01 * (ids[m] + 1)));
        CHECK(store.velocity(m) == floe_test::axis_vector<Dim>(1, double(ids[m])));
    }
    CHECK(store.mass()[0] == S(7)); // a set mass goes with its particle
    for (const floe::particle_id gone : {0u, 2u, 3u})
        CHECK_THROWS_WITH_AS((void)store.index_of(gone), doctest::Contains("unknown particle id"), floe::invalid_argument);
    CHECK(store.add(spec_at<Dim>(1.0, 0.01)) == 6); // new ids follow the largest ever given
    CHECK(store.index_of(6) == 3);
    const std::uint32_t twice[] = {0, 0}, beyond[] = {9};
    CHECK_THROWS_WITH_AS(store.select(twice), doctest::Contains("kept twice"), floe::invalid_argument);
    CHECK_THROWS_WITH_AS(store.select(beyond), doctest::Contains("out of range"), floe::invalid_argument);
    CHECK(store.size() == 4); // a refused select changes nothing
}
