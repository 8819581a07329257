// SPDX-License-Identifier: MIT
/// @file
/// Linear spring-dashpot contact with elastic-plastic rolling resistance (contact/linear_rolling.hpp):
/// a disk and a sphere rolling on a fixed flat body stop where the rolling couple says; with
/// mu_r = 0 the law is `hooke`; the couple never passes its cap; energy is conserved without
/// dissipation and the ledger closes with it.
#include "../support/test_support.hpp"

#include <floe/floe.hpp>

#include <doctest/doctest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <random>

namespace {

using floe::contact::linear_rolling;
using floe_test::rel_err;

/// The rolling distance is predicted to 0.2 % (the spring's elastic part, the arm r - delta/2 and
/// the floor's curvature are each below 1e-3); the bound for the test.
constexpr double stop_tol = 0.02;
/// With mu_r = 0 the rolling law adds +-0 couples and the same spring-dashpot: round-off only.
constexpr double same_tol = 1e-12;
/// Velocity Verlet at a fortieth to a hundredth of the contact time: the ledger's residual is
/// second order in dt.
constexpr double ledger_tol = 2e-3;

constexpr double g = 9.81;
constexpr double radius = 0.01;
constexpr double floor_radius = 100.0; // 10^4 r: flat over the rolling distance

template <class Dim>
struct rolling_ball {
    using S = typename Dim::scalar;
    using Sim = floe::simulation<floe::model<Dim, linear_rolling, floe::bond::no_bond, floe::integrate::velocity_verlet,
                                             floe::track_energy>>;
    Sim sim;
    double m = 0, inertia = 0, m_max = 0, r_eff = 0;

    rolling_ball(const linear_rolling& law, double v0) : sim(floe_test::make_dimension<Dim>(), law) {
        sim.add_material(floe_test::ice<S>());
        sim.set_gravity(floe_test::axis_vector<Dim>(1, -g));
        floe::particle_spec<Dim> p;
        p.radius = S(floor_radius);
        p.position = floe_test::axis_vector<Dim>(1, -floor_radius);
        p.motion = floe::motion::fixed;
        sim.add_particle(p);
        p.radius = S(radius);
        p.motion = floe::motion::free;
        sim.add_particle(p);
        m = double(sim.particles().mass()[1]);
        inertia = 1.0 / double(sim.particles().inv_inertia()[1]);
        // resting on the floor at its equilibrium overlap, rolling along +x without slip
        const double delta = m * g / law.params().normal_stiffness;
        auto& ps = sim.particles();
        ps.x(1)[1] = S(radius - delta);
        ps.v(0)[1] = S(v0);
        const double spin = -v0 / (radius - 0.5 * delta);
        ps.omega(Dim::rot_dim == 1 ? 0 : 2)[1] = S(spin);
        r_eff = radius * floor_radius / (radius + floor_radius);
        m_max = law.params().rolling_friction * r_eff * m * g;
    }

    /// Steps until the ball first stops (v_x crosses zero); returns the distance rolled, m, with
    /// the crossing interpolated; -1 if it never stops.
    double roll_until_stop(std::size_t max_steps, double& max_couple_ratio) {
        const auto& ps = sim.particles();
        double x_prev = double(ps.position(1)[0]), v_prev = double(ps.v(0)[1]);
        for (std::size_t n = 0; n < max_steps; ++n) {
            sim.step();
            const double x = double(ps.position(1)[0]), v = double(ps.v(0)[1]);
            // the couple on the ball: its torque less the tangential force's moment
            const double fx = double(ps.f(0)[1]);
            const double t = double(ps.torque(Dim::rot_dim == 1 ? 0 : 2)[1]);
            // T = r x F + C with r = -a_j n the arm to the contact point, n from the floor up
            const double dist = double((ps.position(1) - ps.position(0)).norm());
            const double arm = radius - 0.5 * (radius + floor_radius - dist);
            const double nx = double(ps.position(1)[0] - ps.position(0)[0]) / dist;
            const double ny = double(ps.position(1)[1] - ps.position(0)[1]) / dist;
            const double fy = double(ps.f(1)[1]) + m * g; // less the weight
            const double couple = t - arm * (ny * fx - nx * fy);
            max_couple_ratio = std::max(max_couple_ratio, std::abs(couple) / m_max);
            if (v <= 0.0) return x_prev + (x - x_prev) * v_prev / (v_prev - v);
            x_prev = x;
            v_prev = v;
        }
        return -1.0;
    }
};

template <class Dim>
void check_stop_distance(double beta) {
    const double kn = 1e5, v0 = 0.1;
    const linear_rolling law{{.normal_stiffness = kn,
                              .tangential_stiffness = kn,
                              .restitution = 0.5,
                              .friction = 0.5,
                              .rolling_friction = 0.05,
                              .rolling_stiffness = 0.0,
                              .rolling_damping = 0.3}};
    rolling_ball<Dim> ball(law, v0);
    CHECK(rel_err(ball.inertia, beta * ball.m * radius * radius) < 1e-12);
    const double dt = 0.025 * std::acos(-1.0) * std::sqrt(ball.m / kn);
    ball.sim.set_time_step(dt);
    const double e0 = 0.5 * (ball.m + ball.inertia / (radius * radius)) * v0 * v0;
    // the couple does M_max theta minus half its elastic start, theta_e = M_max / k_r
    const double kr = 2.25 * kn * 0.05 * 0.05 * ball.r_eff * ball.r_eff;
    const double theta = e0 / ball.m_max + 0.5 * ball.m_max / kr;
    const double expected = theta * radius;
    double ratio = 0.0;
    const double rolled = ball.roll_until_stop(std::size_t(5.0 * expected / v0 * 2.0 / dt), ratio);
    REQUIRE(rolled > 0.0);
    MESSAGE("rolled " << rolled << " m, predicted " << expected << " m, couple/cap up to " << ratio);
    CHECK(rel_err(rolled, expected) < stop_tol);
    // the ball rolled: the tangential spring held (no slip) and the couple sat at its cap
    CHECK(ratio <= 1.0 + 1e-3); // F_n = m g to a few 1e-4: the cap itself is tested below
    CHECK(ratio > 0.99);
}

} // namespace

TEST_SUITE("contact") {

TEST_CASE("linear_rolling: a rolling disk stops where the rolling couple predicts") {
    check_stop_distance<floe::disk2d<double>>(0.5);
}

TEST_CASE("linear_rolling: a rolling sphere stops where the rolling couple predicts") {
    check_stop_distance<floe::sphere3d<double>>(0.4);
}

TEST_CASE_TEMPLATE("linear_rolling: with mu_r = 0 it is hooke with the same stiffnesses", Dim, floe::disk2d<double>,
                   floe::sphere3d<double>) {
    using S = typename Dim::scalar;
    const double kn = 2e5, kt = 2e5 * 0.75;
    const linear_rolling rolling{{.normal_stiffness = kn,
                                  .tangential_stiffness = kt,
                                  .restitution = 0.4,
                                  .friction = 0.3,
                                  .rolling_friction = 0.0,
                                  .rolling_stiffness = 0.0,
                                  .rolling_damping = 0.3}};
    const floe::contact::hooke hooke{{.stiffness = kn, .kt_ratio = 0.75, .restitution = 0.4, .friction = 0.3}};
    floe::simulation<floe::model<Dim, linear_rolling, floe::bond::no_bond>> a(floe_test::make_dimension<Dim>(), rolling);
    floe::simulation<floe::model<Dim, floe::contact::hooke, floe::bond::no_bond>> b(floe_test::make_dimension<Dim>(),
                                                                                     hooke);
    std::mt19937 rng(7);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    const auto fill = [&](auto& sim, std::mt19937 gen) {
        sim.add_material(floe_test::ice<S>());
        sim.set_gravity(floe_test::axis_vector<Dim>(1, -g));
        floe::particle_spec<Dim> p;
        p.radius = S(floor_radius);
        p.position = floe_test::axis_vector<Dim>(1, -floor_radius);
        p.motion = floe::motion::fixed;
        sim.add_particle(p);
        p.motion = floe::motion::free;
        for (int k = 0; k < 6; ++k) { // a column of spinning grains dropped on the floor
            p.radius = S(0.01 * (1.0 + 0.3 * u(gen)));
            for (int c = 0; c < Dim::dim; ++c) p.position[c] = S(c == 1 ? 0.02 + 0.03 * k : 0.004 * u(gen));
            for (int c = 0; c < Dim::dim; ++c) p.velocity[c] = S(0.1 * u(gen));
            for (int c = 0; c < Dim::rot_dim; ++c) p.angular_velocity[c] = S(20.0 * u(gen));
            sim.add_particle(p);
        }
        sim.set_time_step(2e-5);
    };
    fill(a, rng);
    fill(b, rng);
    std::size_t touched = 0;
    for (int n = 0; n < 1000; ++n) {
        a.step(10);
        b.step(10);
        touched += a.contact_count();
    }
    REQUIRE(touched > 100); // grain on grain and on the floor, sliding, rolling and bouncing
    const auto& pa = a.particles();
    const auto& pb = b.particles();
    for (std::size_t i = 0; i < pa.size(); ++i) {
        for (int c = 0; c < Dim::dim; ++c) {
            CHECK(std::abs(double(pa.x(c)[i] - pb.x(c)[i])) <= same_tol);
            CHECK(std::abs(double(pa.v(c)[i] - pb.v(c)[i])) <= same_tol);
        }
        for (int c = 0; c < Dim::rot_dim; ++c) CHECK(std::abs(double(pa.omega(c)[i] - pb.omega(c)[i])) <= 1e3 * same_tol);
    }
}

TEST_CASE_TEMPLATE("linear_rolling: the rolling couple never exceeds mu_r R* F_n", Dim, floe::disk2d<double>,
                   floe::sphere3d<double>) {
    constexpr int D = Dim::dim, R = Dim::rot_dim;
    const linear_rolling law{{.normal_stiffness = 1e5,
                              .tangential_stiffness = 5e4,
                              .restitution = 0.2,
                              .friction = 0.4,
                              .rolling_friction = 0.2,
                              .rolling_stiffness = 0.0,
                              .rolling_damping = 1.0}};
    std::mt19937 rng(11);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    std::array<double, D + R> h{};
    std::size_t capped = 0, damped_over = 0;
    for (int n = 0; n < 20000; ++n) {
        floe::contact::kinematics<double, D, R> k{};
        const double a = 0.3 * u(rng);
        k.n[0] = std::cos(a);
        k.n[1] = std::sin(a);
        k.delta = 1e-4 * (1.0 + u(rng));
        k.v_n = 0.2 * u(rng); // strong damping: F_n may pass through zero
        for (int c = 0; c < D; ++c) k.v_t[c] = 0.1 * u(rng);
        for (int c = 0; c < R; ++c) k.w_rel[c] = 50.0 * u(rng);
        k.a_i = k.a_j = 0.01;
        k.props = {0.005, 0.01, 1e9, 4e8};
        k.dt = 1e-5;
        const auto f = law.force(k, h.data());
        double m2 = 0.0;
        for (int c = 0; c < R; ++c) m2 += f.couple[c] * f.couple[c];
        const double cap = 0.2 * 0.005 * std::max(f.normal, 0.0);
        CHECK(std::sqrt(m2) <= cap * (1.0 + 1e-12));
        if (std::sqrt(m2) > 0.999 * cap && cap > 0.0) ++capped;
        // the spring alone is within its cap too
        const double kr = law.rolling_stiffness(k.props);
        double th2 = 0.0;
        for (int c = D; c < D + R; ++c) th2 += h[std::size_t(c)] * h[std::size_t(c)];
        if (kr * std::sqrt(th2) > cap * (1.0 + 1e-12)) ++damped_over;
    }
    CHECK(capped > 100); // the cap was reached, often
    CHECK(damped_over == 0);
}

TEST_CASE_TEMPLATE("linear_rolling: scalar and packed lanes give the same bits", Dim, floe::disk2d<double>,
                   floe::sphere3d<double>) {
    constexpr int D = Dim::dim, R = Dim::rot_dim;
    using P = floe::detail::pack2<double>;
    const linear_rolling law{{.normal_stiffness = 1e5, .rolling_friction = 0.1}};
    std::mt19937 rng(3);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    for (int n = 0; n < 200; ++n) {
        floe::contact::kinematics<double, D, R> k[2]{};
        floe::contact::kinematics<P, D, R> kp{};
        double h[2][D + R];
        P hp[D + R];
        for (int l = 0; l < 2; ++l) {
            const double a = u(rng);
            k[l].n[0] = std::cos(a);
            k[l].n[1] = std::sin(a);
            k[l].delta = 1e-4 * (1.0 + u(rng));
            k[l].v_n = 0.1 * u(rng);
            for (int c = 0; c < D; ++c) k[l].v_t[c] = 0.1 * u(rng) - 0.1 * u(rng) * k[l].n[c];
            for (int c = 0; c < R; ++c) k[l].w_rel[c] = 30.0 * u(rng);
            k[l].a_i = k[l].a_j = 0.01;
            k[l].props = {0.005, 0.01 * (1.0 + 0.5 * u(rng)), 1e9, 4e8};
            k[l].dt = 1e-5;
            for (int c = 0; c < D + R; ++c) h[l][c] = 1e-4 * u(rng);
        }
        const auto pk = [&](auto get) { return P(get(k[0]), get(k[1])); };
        for (int c = 0; c < D; ++c) {
            kp.n[c] = pk([&](const auto& q) { return q.n[c]; });
            kp.v_t[c] = pk([&](const auto& q) { return q.v_t[c]; });
        }
        for (int c = 0; c < R; ++c) kp.w_rel[c] = pk([&](const auto& q) { return q.w_rel[c]; });
        kp.delta = pk([](const auto& q) { return q.delta; });
        kp.v_n = pk([](const auto& q) { return q.v_n; });
        kp.a_i = kp.a_j = P(0.01);
        kp.props = {P(0.005), pk([](const auto& q) { return q.props.m_eff; }), P(1e9), P(4e8)};
        kp.dt = P(1e-5);
        for (int c = 0; c < D + R; ++c) hp[c] = P(h[0][c], h[1][c]);
        const auto fp = law.force(kp, hp);
        for (int l = 0; l < 2; ++l) {
            const auto f = law.force(k[l], h[l]);
            CHECK(f.normal == fp.normal.lane(l));
            for (int c = 0; c < D; ++c) CHECK(f.tangential[c] == fp.tangential[c].lane(l));
            for (int c = 0; c < R; ++c) CHECK(f.couple[c] == fp.couple[c].lane(l));
            for (int c = 0; c < D + R; ++c) CHECK(h[l][c] == hp[c].lane(l));
        }
    }
}

TEST_CASE_TEMPLATE("linear_rolling: energy is conserved without dissipation and the ledger closes with it", Dim,
                   floe::disk2d<double>, floe::sphere3d<double>) {
    SUBCASE("e = 1, mu = 0, mu_r = 0: kinetic plus elastic energy is constant") {
        const linear_rolling law{{.normal_stiffness = 1e5,
                                  .tangential_stiffness = 1e5,
                                  .restitution = 1.0,
                                  .friction = 0.0,
                                  .rolling_friction = 0.0,
                                  .rolling_stiffness = 0.0,
                                  .rolling_damping = 0.0}};
        rolling_ball<Dim> ball(law, 0.1);
        ball.sim.particles().v(1)[1] = -0.05; // and bouncing
        ball.sim.set_time_step(0.01 * std::acos(-1.0) * std::sqrt(ball.m / 1e5));
        ball.sim.step(10000);
        const auto e = ball.sim.energy();
        CHECK(e.damping == 0.0);
        CHECK(e.friction == 0.0);
        CHECK(e.relative_residual() < ledger_tol);
    }
    SUBCASE("mu_r > 0: the rolling loss is booked and the ledger closes") {
        const linear_rolling law{{.normal_stiffness = 1e5,
                                  .tangential_stiffness = 1e5,
                                  .restitution = 0.5,
                                  .friction = 0.5,
                                  .rolling_friction = 0.05,
                                  .rolling_stiffness = 0.0,
                                  .rolling_damping = 0.3}};
        rolling_ball<Dim> ball(law, 0.1);
        ball.sim.set_time_step(0.025 * std::acos(-1.0) * std::sqrt(ball.m / 1e5));
        const double e0 = 0.5 * (ball.m + ball.inertia / (radius * radius)) * 0.01;
        double ratio = 0.0;
        REQUIRE(ball.roll_until_stop(200000, ratio) > 0.0);
        const auto e = ball.sim.energy();
        CHECK(e.relative_residual() < ledger_tol);
        // nearly all the rolling energy went through the rolling couple at its cap: friction
        CHECK(rel_err(e.friction + e.damping, e0) < 0.02);
        CHECK(e.friction > 0.9 * e0);
    }
}
}
