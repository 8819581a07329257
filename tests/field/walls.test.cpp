// SPDX-License-Identifier: MIT
// field::walls: a wall is the contact law with R2 -> infinity (restitution, Hertz contact time,
// the same rebound as a fixed particle of huge radius), a particle slides down a slope at
// g (sin a - mu cos a), the load and moment on a wall under resting particles, the ledger with
// a moving wall, a velocity change mid-run (the position continuous, across a checkpoint), and
// the same bits for any thread count and across a checkpoint with water and walls together.
#include "../support/test_support.hpp"

#include <floe/field/walls.hpp>
#include <floe/field/water.hpp>
#include <floe/floe.hpp>
#include <floe/io/checkpoint.hpp>

#include <doctest/doctest.h>

#include <cmath>
#include <filesystem>
#include <memory>
#include <numbers>
#include <random>
#include <string>

namespace {

using floe::contact::hertz;
using walls = floe::field::walls<hertz>;
constexpr double pi = std::numbers::pi;
constexpr double g = 9.81;

template <class Dim, class... Options>
using wall_model = floe::model<Dim, hertz, floe::bond::no_bond, floe::integrate::velocity_verlet, walls, Options...>;

/// The wall y = 0 (3D: z = 0) facing up, of the ice material.
floe::field::rigid_wall floor_wall(int dim, std::array<double, 3> velocity = {}) {
    floe::field::rigid_wall w;
    w.normal[std::size_t(dim - 1)] = 1.0;
    w.velocity = velocity;
    w.material = floe_test::ice<double>();
    return w;
}

/// A particle of radius r at height z moving down at v onto the floor; returns the rebound
/// speed and the contact time.
template <class Dim>
std::pair<double, double> bounce(double r, double v, double e) {
    floe::simulation<wall_model<Dim>> sim(floe_test::make_dimension<Dim>());
    sim.add_material(floe_test::ice<typename Dim::scalar>());
    floe::particle_spec<Dim> p;
    p.radius = r;
    p.position[Dim::dim - 1] = r * 1.001;
    p.velocity[Dim::dim - 1] = -v;
    sim.add_particle(p);
    auto& w = sim.template field<walls>();
    w.set_law(hertz{{.restitution = e, .friction = 0.3}});
    w.add(floor_wall(Dim::dim));
    sim.set_time_step(2e-8);
    double t_on = -1.0, t_off = -1.0;
    for (int s = 0; s < 200000 && t_off < 0.0; ++s) {
        sim.step(1);
        const bool touching = w.load(0).contacts > 0;
        if (touching && t_on < 0.0) t_on = sim.time();
        if (!touching && t_on >= 0.0) t_off = sim.time();
    }
    return {sim.particles().v(Dim::dim - 1)[0], t_off - t_on};
}

} // namespace

TEST_SUITE("field") {

TEST_CASE_TEMPLATE("walls: a head-on bounce has the law's restitution and the Hertz contact time with R2 -> infinity",
                   Dim, floe::disk2d<double>, floe::sphere3d<double>) {
    const double r = 0.01, v = 0.5;
    for (double e : {0.3, 0.8}) {
        const auto [out, t] = bounce<Dim>(r, v, e);
        CHECK(out / v == doctest::Approx(e).epsilon(0.01));
    }
    const auto [out, t] = bounce<Dim>(r, v, 1.0);
    CHECK(out / v == doctest::Approx(1.0).epsilon(1e-3));
    // t_c = 2.87 (m*^2 / (R* E*^2 v))^(1/5), with m* = m, R* = r, E* of ice on ice
    const auto ice = floe_test::ice<double>();
    const double m = floe_test::analytic_mass<Dim>(ice.density, r);
    const double e_eff = 1.0 / (2.0 * (1.0 - ice.poisson * ice.poisson) / ice.youngs_modulus);
    const double t_hertz = 2.87 * std::pow(m * m / (r * e_eff * e_eff * v), 0.2);
    CHECK(t == doctest::Approx(t_hertz).epsilon(0.02));
}

TEST_CASE("walls: a bounce off a wall is a bounce off a fixed particle of huge radius") {
    using Dim = floe::sphere3d<double>;
    using pair_model = floe::model<Dim, hertz, floe::bond::no_bond>;
    const double r = 0.01, v = 0.5, big = 1e4 * r;
    floe::simulation<pair_model> sim(Dim{}, hertz{{.restitution = 0.5, .friction = 0.3}});
    sim.add_material(floe_test::ice<double>());
    floe::particle_spec<Dim> p;
    p.radius = r;
    p.position = {0.0, 0.0, r * 1.001};
    p.velocity = {0.0, 0.0, -v};
    sim.add_particle(p);
    p.radius = big;
    p.position = {0.0, 0.0, -big};
    p.velocity = {0.0, 0.0, 0.0};
    p.motion = floe::motion::fixed;
    sim.add_particle(p);
    sim.set_time_step(2e-8);
    sim.step(100000);
    const auto [out, t] = bounce<Dim>(r, v, 0.5);
    CHECK(out == doctest::Approx(sim.particles().v(2)[sim.particles().index_of(0)]).epsilon(2e-3));
}

TEST_CASE_TEMPLATE("walls: a particle slides down a slope at g (sin a - mu cos a)", Dim, floe::disk2d<double>,
                   floe::sphere3d<double>) {
    const double r = 0.01, alpha = pi / 6, mu = 0.1; // mu < (2/7) tan a: it slides, it does not roll
    floe::simulation<wall_model<Dim>> sim(floe_test::make_dimension<Dim>());
    sim.add_material(floe_test::ice<typename Dim::scalar>());
    constexpr int up = Dim::dim - 1;
    // the slope rises along +x: normal (-sin a, cos a) in the x-up plane
    floe::field::rigid_wall w;
    w.normal[0] = -std::sin(alpha);
    w.normal[std::size_t(up)] = std::cos(alpha);
    w.material = floe_test::ice<double>();
    auto& ws = sim.template field<walls>();
    ws.set_law(hertz{{.restitution = 0.3, .friction = mu}});
    ws.add(w);
    // the particle resting on the slope (pressed in by about its weight's overlap)
    floe::particle_spec<Dim> p;
    p.radius = r;
    const double rest = r * 0.99999;
    p.position[0] = -std::sin(alpha) * rest + 0.1 * std::cos(alpha);
    p.position[up] = std::cos(alpha) * rest + 0.1 * std::sin(alpha);
    sim.add_particle(p);
    typename Dim::vector grav = Dim::vector::Zero();
    grav[up] = -g;
    sim.set_gravity(grav);
    sim.set_time_step(1e-6);
    sim.step(20000); // let the contact settle
    const double v0 = sim.particles().v(0)[0] * std::cos(alpha) + sim.particles().v(up)[0] * std::sin(alpha);
    const double t0 = sim.time();
    sim.step(100000);
    const double v1 = sim.particles().v(0)[0] * std::cos(alpha) + sim.particles().v(up)[0] * std::sin(alpha);
    const double a = (v1 - v0) / (sim.time() - t0);
    CHECK(-a == doctest::Approx(g * (std::sin(alpha) - mu * std::cos(alpha))).epsilon(0.01));
    CHECK(ws.load(0).contacts == 1);
}

TEST_CASE_TEMPLATE("walls: the load and moment on a wall under resting particles", Dim, floe::disk2d<double>,
                   floe::sphere3d<double>) {
    const double r = 0.01;
    floe::simulation<wall_model<Dim>> sim(floe_test::make_dimension<Dim>());
    sim.add_material(floe_test::ice<typename Dim::scalar>());
    constexpr int up = Dim::dim - 1;
    auto& ws = sim.template field<walls>();
    ws.set_law(hertz{{.restitution = 0.1, .friction = 0.5}});
    ws.add(floor_wall(Dim::dim));
    double weight = 0.0, moment = 0.0;
    for (double x : {0.3, -0.1, 0.05}) {
        floe::particle_spec<Dim> p;
        p.radius = r;
        p.position[0] = x;
        p.position[up] = r;
        sim.add_particle(p);
        const double m = floe_test::analytic_mass<Dim>(920.0, r);
        weight += m * g;
        moment += x * m * g; // the wall is pushed down at x: (x, 0) x (0, -m g) = -x m g about z
    }
    typename Dim::vector grav = Dim::vector::Zero();
    grav[up] = -g;
    sim.set_gravity(grav);
    sim.set_time_step(1e-6);
    sim.step(300000);
    const auto& l = ws.load(0);
    CHECK(l.contacts == 3);
    CHECK(l.force[std::size_t(up)] == doctest::Approx(-weight).epsilon(1e-4));
    if constexpr (Dim::dim == 2) CHECK(l.moment[2] == doctest::Approx(-moment).epsilon(1e-3));
    else CHECK(l.moment[1] == doctest::Approx(moment).epsilon(1e-3)); // (x, 0, 0) x (0, 0, -w) = (0, x w, 0)
    CHECK(ws.statistics(0).peak[std::size_t(up)] >= l.force[std::size_t(up)]);
}

TEST_CASE_TEMPLATE("walls: the ledger closes with a moving wall pushing particles", Dim, floe::disk2d<double>,
                   floe::sphere3d<double>) {
    const double r = 0.01;
    floe::simulation<wall_model<Dim, floe::track_energy>> sim(floe_test::make_dimension<Dim>());
    sim.add_material(floe_test::ice<typename Dim::scalar>());
    auto& ws = sim.template field<walls>();
    ws.set_law(hertz{{.restitution = 0.6, .friction = 0.2}});
    floe::field::rigid_wall pusher;
    pusher.normal[0] = 1.0;
    pusher.point[0] = -0.02;
    pusher.velocity[0] = 0.3;
    pusher.velocity[1] = 0.05; // a sliding push: friction works too
    pusher.material = floe_test::ice<double>();
    ws.add(pusher);
    for (int k = 0; k < 3; ++k) {
        floe::particle_spec<Dim> p;
        p.radius = r;
        p.position[0] = 0.01 + 0.03 * k;
        p.position[1] = 0.002 * k;
        sim.add_particle(p);
    }
    sim.set_time_step(5e-7);
    sim.step(400000);
    const auto e = sim.energy();
    CHECK(e.work_in > 1e-5);
    CHECK(e.field_dissipated > 0.05 * e.work_in);
    CHECK(std::abs(e.residual()) < 2e-3 * e.work_in);
}

TEST_CASE("walls: a sphere bounces off a vertical cylinder along its radius with the law's restitution") {
    using Dim = floe::sphere3d<double>;
    floe::simulation<wall_model<Dim>> sim(Dim{});
    sim.add_material(floe_test::ice<double>());
    auto& ws = sim.field<walls>();
    ws.set_law(hertz{{.restitution = 0.5, .friction = 0.2}});
    floe::field::rigid_wall pile;
    pile.shape = floe::field::wall_shape::cylinder;
    pile.point = {0.0, 0.0, 0.0};
    pile.radius = 0.5;
    pile.material = floe_test::ice<double>();
    ws.add(pile);
    // coming in along the diagonal of the x-y plane, at z = 0.3 (the axis is vertical)
    const double r = 0.01, v = 0.5, s = std::sqrt(0.5);
    floe::particle_spec<Dim> p;
    p.radius = r;
    p.position = {s * (0.5 + 1.001 * r), s * (0.5 + 1.001 * r), 0.3};
    p.velocity = {-s * v, -s * v, 0.0};
    sim.add_particle(p);
    sim.set_time_step(2e-8);
    double peak_x = 0.0;
    for (int k = 0; k < 40; ++k) {
        sim.step(1000);
        peak_x = std::min(peak_x, ws.load(0).force[0]);
    }
    const auto& q = sim.particles();
    CHECK(q.v(0)[0] == doctest::Approx(s * 0.5 * v).epsilon(0.01));
    CHECK(q.v(1)[0] == doctest::Approx(s * 0.5 * v).epsilon(0.01));
    CHECK(q.v(2)[0] == doctest::Approx(0.0).scale(1e-9));
    CHECK(peak_x < 0.0); // the particle pushed the pile towards -x
}

TEST_CASE("walls: a sphere slides down an upward-breaking cone and up under a downward-breaking one") {
    using Dim = floe::sphere3d<double>;
    const double r = 0.01, alpha = pi / 6, mu = 0.1; // mu < (2/7) tan a: it slides
    for (bool down : {false, true}) {
        floe::simulation<wall_model<Dim>> sim(Dim{});
        sim.add_material(floe_test::ice<double>());
        auto& ws = sim.field<walls>();
        ws.set_law(hertz{{.restitution = 0.3, .friction = mu}});
        floe::field::rigid_wall cone;
        cone.shape = floe::field::wall_shape::cone;
        cone.radius = 0.3; // at z = 0
        cone.angle = alpha;
        cone.downward = down;
        cone.material = floe_test::ice<double>();
        ws.add(cone);
        // on the surface above the +x meridian at z = 0 (upward-breaking: on top; downward: under it)
        const double up = down ? -1.0 : 1.0;
        floe::particle_spec<Dim> p;
        p.radius = r;
        p.position = {0.3 + std::sin(alpha) * r * 0.99999, 0.0, up * std::cos(alpha) * r * 0.99999};
        sim.add_particle(p);
        sim.set_gravity({0.0, 0.0, -up * g}); // down onto the upward cone; up (buoyancy) under the downward one
        sim.set_time_step(1e-6);
        sim.step(20000);
        // along the meridian, outwards and away from the water line: (cos a, 0, -up sin a)
        const auto speed = [&] {
            const auto& q = sim.particles();
            return q.v(0)[0] * std::cos(alpha) - up * q.v(2)[0] * std::sin(alpha);
        };
        const double v0 = speed(), t0 = sim.time();
        sim.step(100000);
        const double a = (speed() - v0) / (sim.time() - t0);
        CHECK(a == doctest::Approx(g * (std::sin(alpha) - mu * std::cos(alpha))).epsilon(0.01));
        CHECK(std::abs(sim.particles().x(1)[0]) < 1e-12); // it stays in its meridian plane
    }
}

TEST_CASE("walls: a cylinder in a 2D model is refused") {
    using Dim = floe::disk2d<double>;
    floe::simulation<wall_model<Dim>> sim(floe_test::make_dimension<Dim>());
    sim.add_material(floe_test::ice<double>());
    floe::particle_spec<Dim> p;
    p.radius = 0.01;
    sim.add_particle(p);
    floe::field::rigid_wall pile;
    pile.shape = floe::field::wall_shape::cylinder;
    pile.radius = 0.5;
    pile.material = floe_test::ice<double>();
    sim.field<walls>().add(pile);
    sim.set_time_step(1e-6);
    CHECK_THROWS_WITH_AS(sim.step(1), doctest::Contains("needs a 3D model"), floe::invalid_argument);
    if (floe_test::has_openmp) { // refused before the threads start, not inside them
        sim.set_threads(2);
        CHECK_THROWS_WITH_AS(sim.step(1), doctest::Contains("needs a 3D model"), floe::invalid_argument);
        sim.set_threads(1);
    }
    floe::field::rigid_wall flat = pile;
    flat.radius = 0.0;
    CHECK_THROWS_WITH_AS(sim.field<walls>().add(flat), doctest::Contains("wall radius"), floe::invalid_argument);
    flat.shape = floe::field::wall_shape::cone;
    flat.radius = 1.0;
    flat.angle = 2.0;
    CHECK_THROWS_WITH_AS(sim.field<walls>().add(flat), doctest::Contains("cone angle"), floe::invalid_argument);
}

TEST_CASE("walls: bad walls are refused") {
    walls w;
    floe::field::rigid_wall bad;
    CHECK_THROWS_WITH_AS(w.add(bad), doctest::Contains("normal"), floe::invalid_argument);
    bad.normal = {0.0, 1.0, 0.0};
    bad.point[0] = std::nan("");
    CHECK_THROWS_WITH_AS(w.add(bad), doctest::Contains("wall point"), floe::invalid_argument);
}

TEST_CASE("walls: a velocity change keeps the wall where it was and moves it at the new velocity from then on") {
    // 1e-15: the re-based point and the new velocity times t round to a few ulps of the travel
    constexpr double roundoff = 1e-15;
    walls w;
    auto moving = floor_wall(2, {0.0, -0.002, 0.0});
    moving.normal = {0.0, -1.0, 0.0};
    moving.point = {0.0, 0.3, 0.0};
    w.add(moving);
    const double t1 = 0.37;
    const auto before = w.point_at(0, t1);
    w.set_velocity(0, {0.01, -0.04, 0.0}, t1);
    const auto after = w.point_at(0, t1);
    for (std::size_t k = 0; k < 3; ++k) CHECK(after[k] == doctest::Approx(before[k]).epsilon(roundoff));
    CHECK(w.wall(0).velocity[1] == -0.04);
    const auto later = w.point_at(0, t1 + 0.5);
    CHECK(later[0] - after[0] == doctest::Approx(0.005).epsilon(1e-12));
    CHECK(later[1] - after[1] == doctest::Approx(-0.02).epsilon(1e-12));
    // back to the first velocity: where the two legs put it
    w.set_velocity(0, {0.0, -0.002, 0.0}, t1 + 0.5);
    const auto end = w.point_at(0, t1 + 1.5);
    CHECK(end[1] == doctest::Approx(0.3 - 0.002 * t1 - 0.02 - 0.002).epsilon(roundoff));
    // the same velocity again changes no bit
    const auto kept = w.wall(0);
    w.set_velocity(0, {0.0, -0.002, 0.0}, 2.7);
    CHECK(w.wall(0).point == kept.point);
    CHECK(w.wall(0).velocity == kept.velocity);
    CHECK_THROWS_WITH_AS(w.set_velocity(1, {}, 0.0), doctest::Contains("past the 1 walls"), floe::invalid_argument);
    CHECK_THROWS_WITH_AS(w.set_velocity(0, {std::nan(""), 0.0, 0.0}, 0.0), doctest::Contains("wall velocity"),
                         floe::invalid_argument);
}

TEST_CASE("walls: a platen whose velocity changes mid-run resumes from a checkpoint with every bit") {
    // a wall pressing down on resting disks, slowed to a fifth of its speed after 2000 steps;
    // the run stopped at 3000 steps and resumed must match the run that never stopped
    using Dim = floe::disk2d<double>;
    using Sim = floe::simulation<wall_model<Dim, floe::track_energy>>;
    const auto make = [] {
        auto sim = std::make_unique<Sim>(floe_test::make_dimension<Dim>());
        sim->add_material(floe_test::ice<double>());
        for (int k = 0; k < 20; ++k) {
            floe::particle_spec<Dim> p;
            p.radius = 0.01;
            p.position = {0.02 * k, 0.01};
            sim->add_particle(p);
        }
        auto& ws = sim->field<walls>();
        ws.set_law(hertz{{.restitution = 0.5, .friction = 0.1}});
        ws.add(floor_wall(2));
        auto top = floor_wall(2, {0.0, -0.05, 0.0});
        top.normal = {0.0, -1.0, 0.0};
        top.point = {0.0, 0.02001, 0.0}; // 10 um above the disks' tops
        ws.add(top);
        sim->set_time_step(5e-7);
        return sim;
    };
    const auto run = [](Sim& sim, int from, int to) {
        for (int s = from; s < to; ++s) {
            if (s == 2000) sim.field<walls>().set_velocity(1, {0.0, -0.01, 0.0}, sim.time());
            sim.step(1);
        }
    };
    auto whole = make();
    run(*whole, 0, 5000);
    auto first = make();
    run(*first, 0, 3000);
    const auto path = std::filesystem::temp_directory_path() /
                      ("floe_walls_velocity_" + std::to_string(std::random_device{}()) + ".ckpt");
    floe::io::save_checkpoint(path, *first);
    auto back = make(); // its top wall at the first velocity: the checkpoint holds the changed one
    floe::io::load_checkpoint(path, *back);
    std::filesystem::remove(path);
    CHECK(back->field<walls>().wall(1).velocity[1] == -0.01);
    run(*back, 3000, 5000);
    REQUIRE(whole->field<walls>().load(1).contacts > 0); // it pressed the disks
    CHECK(back->field<walls>().wall(1).point == whole->field<walls>().wall(1).point);
    CHECK(back->field<walls>().load(1).force[1] == whole->field<walls>().load(1).force[1]);
    CHECK(back->particles().x(1)[7] == whole->particles().x(1)[7]);
    CHECK(back->energy().residual() == whole->energy().residual());
    // the ledger counts the work of the changed velocity: it closes
    const auto e = whole->energy();
    CHECK(e.work_in > 0.0);
    CHECK(std::abs(e.residual()) < 2e-3 * e.work_in);
}

TEST_CASE("walls and water: the same bits for any thread count and across a checkpoint") {
    using Dim = floe::disk2d<double>;
    using model = floe::model<Dim, hertz, floe::bond::no_bond, floe::integrate::velocity_verlet, floe::field::water,
                              walls, floe::track_energy>;
    using Sim = floe::simulation<model>;
    const auto make = [] {
        auto sim = std::make_unique<Sim>(floe_test::make_dimension<Dim>());
        sim->add_material(floe_test::ice<double>());
        std::mt19937 rng(7);
        std::uniform_real_distribution<double> u(-1.0, 1.0);
        for (int k = 0; k < 400; ++k) {
            floe::particle_spec<Dim> p;
            p.radius = 0.01;
            p.position = {0.025 * (k % 40) + 0.002 * u(rng), 0.025 * (k / 40) - 0.1};
            p.velocity = {0.3 + 0.1 * u(rng), 0.1 * u(rng)};
            sim->add_particle(p);
        }
        sim->set_gravity({0.0, -g});
        auto& ws = sim->field<walls>();
        ws.set_law(hertz{{.restitution = 0.5, .friction = 0.1}});
        floe::field::rigid_wall slope;
        slope.point = {0.99, -0.1, 0.0}; // the lowest row's last particles reach it at once
        slope.normal = {-1.0, 1.0, 0.0}; // 45 degrees, facing the particles
        slope.material = floe_test::ice<double>();
        ws.add(slope);
        auto bed = floor_wall(2);
        bed.point[1] = -0.2; // a sea bed below them all
        ws.add(bed);
        sim->field<floe::field::water>() = floe::field::water(floe::field::water::parameters{});
        sim->set_time_step(2e-6);
        return sim;
    };
    auto one = make();
    one->step(3000);
    const auto path = std::filesystem::temp_directory_path() /
                      ("floe_walls_water_" + std::to_string(std::random_device{}()) + ".ckpt");
    floe::io::save_checkpoint(path, *one);
    auto back = make();
    floe::io::load_checkpoint(path, *back);
    std::filesystem::remove(path);
    one->step(1000);
    back->step(1000);
    CHECK(one->field<walls>().statistics(0).peak[0] > 1.0); // the slope was hit
    CHECK(back->particles().x(0)[123] == one->particles().x(0)[123]);
    CHECK(back->field<walls>().load(1).force[1] == one->field<walls>().load(1).force[1]);
    CHECK(back->field<walls>().statistics(0).peak[0] == one->field<walls>().statistics(0).peak[0]);
    CHECK(back->energy().residual() == one->energy().residual());
    FLOE_TEST_SKIP_UNLESS(floe_test::has_openmp, "the thread comparison needs OpenMP");
    auto two = make();
    two->set_threads(2);
    two->step(4000);
    CHECK(two->particles().x(0)[123] == one->particles().x(0)[123]);
    CHECK(two->field<walls>().load(0).force[0] == one->field<walls>().load(0).force[0]);
    CHECK(two->field<walls>().statistics(1).sum[1] == one->field<walls>().statistics(1).sum[1]);
}

} // TEST_SUITE
