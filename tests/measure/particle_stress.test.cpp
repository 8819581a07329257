// SPDX-License-Identifier: MIT
/// @file
/// measure::particle_stress against forces worked out here: one stretched bond (analytic), a
/// jostled bonded packing with contacts (every pair's force rebuilt by brute force and anchored
/// to the forces the step applied), and a hexagonal lattice under uniaxial strain (the lattice's
/// elastic constants, see tests/bond/lattice.test.cpp).
#include "../support/test_support.hpp"

#include <floe/floe.hpp>
#include <floe/measure/particle_stress.hpp>
#include <floe/scene/lattice.hpp>

#include <Eigen/Geometry>
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <numbers>
#include <type_traits>
#include <vector>

namespace {

using floe::motion;
using floe_test::rel_err;
using floe::measure::stress_tensor;
constexpr double pi = std::numbers::pi;

/// Round-off of a few operations on values of one magnitude, with a wide margin.
constexpr double roundoff_tol = 1e-9;

constexpr double bond_modulus = 1e9; ///< E_b, Pa
constexpr double unbreakable = 1e15; ///< Pa

template <class Dim, class Integ = floe::integrate::velocity_verlet, class Contact = floe::contact::hertz>
using bonded_model = floe::model<Dim, Contact, floe::bond::parallel_bond, Integ>;

template <class Model>
floe::simulation<Model> make_sim(double strength = unbreakable, floe::contact::hertz::parameters contact = {}) {
    floe::bond::parallel_bond law(floe::bond::parallel_bond::parameters{.youngs_modulus = bond_modulus,
                                                                        .stiffness_ratio = 2.0,
                                                                        .radius_factor = 1.0,
                                                                        .tensile_strength = strength,
                                                                        .shear_strength = 0.0});
    auto sim = [&] {
        const auto dim = floe_test::make_dimension<typename Model::dimension>();
        if constexpr (Model::contact_law::enabled) return floe::simulation<Model>(dim, floe::contact::hertz(contact), law);
        else return floe::simulation<Model>(dim, {}, law);
    }();
    sim.add_material(floe_test::ice<typename Model::scalar>());
    return sim;
}

/// The dimension's vector from 3 components (z dropped in 2D), and back.
template <class Dim>
typename Dim::vector from3(const Eigen::Vector3d& a) {
    typename Dim::vector v;
    for (int k = 0; k < Dim::dim; ++k) v[k] = a[k];
    return v;
}
template <class V>
Eigen::Vector3d to3(const V& v) {
    Eigen::Vector3d a = Eigen::Vector3d::Zero();
    for (int k = 0; k < V::RowsAtCompileTime; ++k) a[k] = double(v[k]);
    return a;
}
/// An angular vector as a 3-vector (2D: along z), and back.
template <class A>
Eigen::Vector3d spin3(const A& w) {
    if constexpr (A::RowsAtCompileTime == 1) return {0.0, 0.0, double(w[0])};
    else return {double(w[0]), double(w[1]), double(w[2])};
}
template <class Dim>
typename Dim::angular spin_from3(const Eigen::Vector3d& a) {
    typename Dim::angular w;
    if constexpr (Dim::dim == 2) w[0] = a[2];
    else w = a;
    return w;
}

template <class Sim>
floe::particle_id add(Sim& sim, const Eigen::Vector3d& x, double r, motion m = motion::free,
                      const Eigen::Vector3d& v = Eigen::Vector3d::Zero(),
                      const Eigen::Vector3d& w = Eigen::Vector3d::Zero()) {
    using Dim = typename Sim::dimension;
    floe::particle_spec<Dim> s;
    s.position = from3<Dim>(x);
    s.velocity = from3<Dim>(v);
    s.angular_velocity = spin_from3<Dim>(w);
    s.radius = r;
    s.motion = m;
    return sim.add_particle(s);
}

/// pi r^2 h_d (disk) or (4/3) pi r^3 (sphere), m^3.
template <int D>
double volume(double r) {
    return D == 2 ? pi * r * r * floe_test::thickness : 4.0 / 3.0 * pi * r * r * r;
}

Eigen::Matrix3d as_matrix(const stress_tensor& t) {
    Eigen::Matrix3d m;
    for (int a = 0; a < 3; ++a)
        for (int b = 0; b < 3; ++b) m(a, b) = t[std::size_t(3 * a + b)];
    return m;
}
Eigen::Matrix3d sym(const Eigen::Matrix3d& m) { return 0.5 * (m + m.transpose()); }

/// A value in [-1, 1] from (i, salt) (splitmix64): reproducible jitter for the packings.
double jitter(std::size_t i, std::uint64_t salt) {
    std::uint64_t z = std::uint64_t(i) * 0x9e3779b97f4a7c15ull + salt * 0xbf58476d1ce4e5b9ull + 1;
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
    z ^= z >> 31;
    return double(z >> 11) / double(1ull << 52) - 1.0;
}

/// One interaction as worked out by the brute force: the force on i, the point where it acts.
struct pair_force {
    std::size_t i, j;
    Eigen::Vector3d f_on_i, point;
    bool contact, sliding;
};

/// The velocity and spin of particle i at the last force evaluation: velocity Verlet's half
/// step v_{n+1} - (dt/2) F / m for free particles, symplectic Euler's stored ones.
template <class Sim>
std::pair<Eigen::Vector3d, Eigen::Vector3d> force_velocity(const Sim& sim, std::size_t i) {
    const auto& p = sim.particles();
    Eigen::Vector3d v = to3(p.velocity(i)), w = spin3(p.angular_velocity(i));
    if (std::is_same_v<typename Sim::integrator, floe::integrate::velocity_verlet> &&
        p.motions()[i] == motion::free) {
        const double h = 0.5 * sim.time_step();
        v -= h * to3(p.force(i)) / double(p.mass()[i]);
        w -= h * spin3(p.torque_of(i)) / double(p.inertia()[i]);
    }
    return {v, w};
}

/// Every interaction of the scene, from all pairs (not the library's loops): contacts from the
/// overlap, the force-evaluation velocities, the stored spring of the pair's list slot and the
/// law's coefficients; intact bonds from their stored forces.
template <class Sim>
std::vector<pair_force> brute_force(const Sim& sim) {
    using S = typename Sim::scalar;
    constexpr int D = Sim::dim;
    const auto& p = sim.particles();
    const auto& bs = sim.bonds();
    std::vector<pair_force> out;
    const auto bonded = [&](std::size_t i, std::size_t j) {
        for (std::size_t b = 0; b < bs.size(); ++b)
            if (bs.alive()[b] && std::min(bs.first()[b], bs.second()[b]) == std::min(i, j) &&
                std::max(bs.first()[b], bs.second()[b]) == std::max(i, j))
                return true;
        return false;
    };
    const auto off = sim.neighbors().offsets();
    const auto nb = sim.neighbors().partners();
    const double mu = sim.contact().params().friction;
    for (std::size_t i = 0; i < p.size(); ++i)
        for (std::size_t j = i + 1; j < p.size(); ++j) {
            const double ri = p.radius()[i], rj = p.radius()[j];
            const Eigen::Vector3d xi = to3(p.position(i)), xj = to3(p.position(j));
            const Eigen::Vector3d d = xj - xi;
            const double dist = d.norm();
            if (!(dist < ri + rj)) continue;
            if (p.inv_mass()[i] == 0 && p.inv_mass()[j] == 0) continue; // no force moves either
            if (!sim.contact_between_bonded() && bonded(i, j)) continue;
            std::size_t slot = nb.size();
            for (std::uint32_t k = off[i]; k < off[i + 1]; ++k)
                if (nb[k] == j) slot = k;
            REQUIRE(slot < nb.size()); // a touching pair the list does not hold
            const Eigen::Vector3d n = d / dist;
            const double delta = ri + rj - dist;
            const double ai = ri - delta / 2, aj = rj - delta / 2;
            const double mi = p.mass()[i], mj = p.mass()[j];
            const double m_eff = p.motions()[i] != motion::free   ? mj
                                 : p.motions()[j] != motion::free ? mi
                                                                  : mi * mj / (mi + mj);
            const auto mod = floe::combine(p.materials()[p.material_index()[i]], p.materials()[p.material_index()[j]]);
            const floe::contact::pair_props<S> props{S(ri * rj / (ri + rj)), S(m_eff), mod.e_eff, mod.g_eff};
            const auto cf = sim.contact().coefficients(S(delta), props);
            const auto [vi, wi] = force_velocity(sim, i);
            const auto [vj, wj] = force_velocity(sim, j);
            const Eigen::Vector3d vrel = (vj + wj.cross(-aj * n)) - (vi + wi.cross(ai * n));
            const double vn = vrel.dot(n);
            const Eigen::Vector3d vt = vrel - vn * n;
            const double fn = cf.f_elastic - cf.gamma_n * vn;
            const auto hist = sim.history_at(slot); // hertz: the tangential spring, m
            Eigen::Vector3d xi_t = Eigen::Vector3d::Zero();
            for (int c = 0; c < D; ++c) xi_t[c] = double(hist[std::size_t(c)]);
            const Eigen::Vector3d spring = -double(cf.k_t) * xi_t;
            const double cap = mu * std::max(fn, 0.0);
            const bool sliding = spring.norm() >= cap * (1.0 - 1e-10);
            const Eigen::Vector3d ft = sliding ? spring : Eigen::Vector3d(spring - cf.gamma_t * vt);
            out.push_back({i, j, -(fn * n + ft), xi + ai * n, true, sliding});
        }
    for (std::size_t b = 0; b < bs.size(); ++b) {
        if (!bs.alive()[b]) continue;
        const std::size_t i = bs.first()[b], j = bs.second()[b];
        const double ri = p.radius()[i], rj = p.radius()[j];
        const Eigen::Vector3d xi = to3(p.position(i)), xj = to3(p.position(j));
        const Eigen::Vector3d n = (xj - xi).normalized();
        Eigen::Vector3d f_on_j = -double(floe_test::bond_history(bs, floe_test::bond_field::normal)[b]) * n;
        if constexpr (D == 2) f_on_j += double(floe_test::bond_history(bs, floe_test::bond_field::shear, 0)[b]) * Eigen::Vector3d::UnitZ().cross(n);
        else f_on_j += Eigen::Vector3d(floe_test::bond_history(bs, floe_test::bond_field::shear, 0)[b], floe_test::bond_history(bs, floe_test::bond_field::shear, 1)[b], floe_test::bond_history(bs, floe_test::bond_field::shear, 2)[b]);
        out.push_back({i, j, -f_on_j, (rj * xi + ri * xj) / (ri + rj), false, false});
    }
    return out;
}

/// A small bonded packing, jostled: a hexagonal lattice (two close-packed layers in 3D) with
/// radii jittered by 1 % (so some neighbours overlap and some do not touch), every neighbour
/// bonded but every third bond broken at the start (those pairs meet by contact alone), moved
/// by a compression, random velocities and spins for `steps` steps.
template <class Model>
floe::simulation<Model> jostled_packing(bool contact_between_bonded, std::size_t steps) {
    using Dim = typename Model::dimension;
    auto sim = make_sim<Model>(2e5, {.restitution = 0.5, .friction = 0.1, .impact_velocity = 1.0});
    constexpr double d = 0.01;
    const auto sites = floe::scene::hex_sites(5, 6, Dim::dim == 2 ? 1 : 2, d);
    Eigen::Vector3d centre = Eigen::Vector3d::Zero();
    for (const auto& s : sites) centre += Eigen::Vector3d(s.x, s.y, Dim::dim == 2 ? 0.0 : s.z) / double(sites.size());
    constexpr double rate = 5.0, speed = 0.05; // 1/s, m/s
    for (std::size_t k = 0; k < sites.size(); ++k) {
        const Eigen::Vector3d x(sites[k].x, sites[k].y, Dim::dim == 2 ? 0.0 : sites[k].z);
        Eigen::Vector3d v = -rate * (x - centre) + speed * Eigen::Vector3d(jitter(k, 1), jitter(k, 2), jitter(k, 3));
        Eigen::Vector3d w = speed / (d / 2) * Eigen::Vector3d(jitter(k, 4), jitter(k, 5), jitter(k, 6));
        if constexpr (Dim::dim == 2) {
            v[2] = 0.0;
            w[0] = w[1] = 0.0;
        }
        add(sim, x, d / 2 * (1.0 + 0.01 * jitter(k, 0)), motion::free, v, w);
    }
    floe::scene::bond_touching(sim, 0.03);
    for (std::size_t b = 0; b < sim.bonds().size(); b += 3) sim.bonds().break_bond(b);
    sim.set_contact_between_bonded(contact_between_bonded);
    sim.set_time_step_fraction(0.2);
    sim.step(steps);
    return sim;
}

/// The scenes of the brute-force case, named (a test name must not hold the commas of the
/// model's template arguments: ctest filters by it).
template <class Model>
struct scene_of {
    using model = Model;
};
using verlet_2d = scene_of<bonded_model<floe::disk2d<double>>>;
using verlet_3d = scene_of<bonded_model<floe::sphere3d<double>>>;
using euler_2d = scene_of<bonded_model<floe::disk2d<double>, floe::integrate::symplectic_euler>>;

} // namespace

TYPE_TO_STRING_AS("2D velocity Verlet", verlet_2d);
TYPE_TO_STRING_AS("3D velocity Verlet", verlet_3d);
TYPE_TO_STRING_AS("2D symplectic Euler", euler_2d);

TEST_SUITE("measure") {

TEST_CASE_TEMPLATE("particle stress: a stretched bond gives F a_i n n / V_i at both ends", Dim, floe::disk2d<double>,
                   floe::sphere3d<double>) {
    using Model = bonded_model<Dim>;
    constexpr int D = Dim::dim;
    constexpr double r0 = 0.005, u = 1e-3, dt = 1e-6; // m, m/s, s
    constexpr std::size_t steps = 20;
    // the axis off the coordinate axes, so a mix-up of components shows
    const Eigen::Vector3d n = D == 2 ? Eigen::Vector3d(3.0, 4.0, 0.0) / 5.0 : Eigen::Vector3d(2.0, 3.0, 6.0) / 7.0;
    for (double ratio : {1.0, 0.7}) {
        CAPTURE(ratio);
        const double r1 = ratio * r0;
        auto sim = make_sim<Model>();
        add(sim, Eigen::Vector3d::Zero(), r0, motion::fixed);
        add(sim, (r0 + r1) * n, r1, motion::driven, u * n);
        sim.add_bond(0, 1);
        sim.set_time_step(dt);
        sim.step(steps);

        // F = k_bn S_b x stretch, k_bn = E_b / (r0 + r1), S_b = 2 R_b h_d (2D) or pi R_b^2 (3D)
        const double stretch = double(steps) * u * dt;
        const double rb = std::min(r0, r1);
        const double area = D == 2 ? 2.0 * rb * floe_test::thickness : pi * rb * rb;
        const double force = bond_modulus / (r0 + r1) * area * stretch;
        REQUIRE(rel_err(floe_test::bond_history(sim.bonds(), floe_test::bond_field::normal)[0], force) < roundoff_tol);

        // the bond centre divides the stretched length (r0 + r1 + stretch) in the ratio of the radii
        const double s = (r0 + r1 + stretch) / (r0 + r1);
        const auto sigma = floe::measure::particle_stress(sim);
        REQUIRE(sigma.size() == 2);
        for (std::size_t k = 0; k < 2; ++k) {
            CAPTURE(k);
            const double r = k == 0 ? r0 : r1;
            const double expected_xx = force * r * s / volume<D>(r); // along n: tension, positive
            const Eigen::Matrix3d expected = expected_xx * n * n.transpose();
            const Eigen::Matrix3d got = as_matrix(sigma[k]);
            CHECK(expected_xx > 0.0);
            CHECK(rel_err(n.dot(got * n), expected_xx) < roundoff_tol);
            CHECK((got - expected).norm() < roundoff_tol * expected_xx);
        }
    }
}

TEST_CASE_TEMPLATE("particle stress: sum of V sigma is the virial of every interacting pair (brute force)", Scene,
                   verlet_2d, verlet_3d, euler_2d) {
    using Model = typename Scene::model;
    constexpr int D = Model::dimension::dim;
    for (bool contact_between_bonded : {true, false}) {
        CAPTURE(contact_between_bonded);
        const auto sim = jostled_packing<Model>(contact_between_bonded, 300);
        const auto& p = sim.particles();
        const auto pairs = brute_force(sim);

        // the scene exercises every kind of interaction
        std::size_t contacts = 0, sliding = 0, bonded_contacts = 0;
        for (const auto& c : pairs) {
            contacts += c.contact;
            sliding += c.sliding;
            if (c.contact)
                for (const auto& o : pairs) bonded_contacts += !o.contact && o.i == c.i && o.j == c.j;
        }
        CAPTURE(contacts);
        CAPTURE(sliding);
        CAPTURE(bonded_contacts);
        CAPTURE(sim.bonds().intact());
        REQUIRE(contacts >= 5);
        REQUIRE(sliding >= 1);
        REQUIRE(contacts - sliding >= 1);
        REQUIRE(sim.bonds().intact() >= 5);
        REQUIRE(sim.breaks().size() >= 1);
        if (contact_between_bonded) REQUIRE(bonded_contacts >= 1);
        else REQUIRE(bonded_contacts == 0);

        // the brute force is the step's: each particle's summed interaction forces are the force
        // the step left on it (no gravity, no local damping)
        std::vector<Eigen::Vector3d> sum(p.size(), Eigen::Vector3d::Zero());
        double f_scale = 0.0;
        for (const auto& c : pairs) {
            sum[c.i] += c.f_on_i;
            sum[c.j] -= c.f_on_i;
            f_scale = std::max(f_scale, c.f_on_i.norm());
        }
        REQUIRE(f_scale > 0.0);
        double worst_force = 0.0;
        for (std::size_t i = 0; i < p.size(); ++i)
            worst_force = std::max(worst_force, (sum[i] - to3(p.force(i))).norm());
        CHECK(worst_force < roundoff_tol * f_scale);

        // per particle: sigma_i = (1 / V_i) sum sym((x_c - x_i) (x) f_ic)
        std::vector<Eigen::Matrix3d> expected(p.size(), Eigen::Matrix3d::Zero());
        Eigen::Matrix3d virial = Eigen::Matrix3d::Zero();
        for (const auto& c : pairs) {
            const Eigen::Vector3d xi = to3(p.position(c.i)), xj = to3(p.position(c.j));
            expected[c.i] += (c.point - xi) * c.f_on_i.transpose();
            expected[c.j] -= (c.point - xj) * c.f_on_i.transpose();
            virial += (xj - xi) * c.f_on_i.transpose(); // d_ij (x) f_ij
        }
        const auto sigma = floe::measure::particle_stress(sim);
        REQUIRE(sigma.size() == p.size());
        Eigen::Matrix3d total = Eigen::Matrix3d::Zero();
        double s_scale = 0.0, worst_stress = 0.0;
        for (std::size_t i = 0; i < p.size(); ++i) {
            const double v = volume<D>(p.radius()[i]);
            expected[i] = sym(expected[i]) / v;
            s_scale = std::max(s_scale, expected[i].norm());
        }
        for (std::size_t i = 0; i < p.size(); ++i) {
            const Eigen::Matrix3d got = as_matrix(sigma[i]);
            worst_stress = std::max(worst_stress, (got - expected[i]).norm());
            total += volume<D>(p.radius()[i]) * got;
            CHECK(got == got.transpose());
            if constexpr (D == 2) CHECK(got.col(2).norm() + got.row(2).norm() == 0.0);
        }
        CHECK(worst_stress < roundoff_tol * s_scale);
        CAPTURE(total);
        CAPTURE(sym(virial));
        CHECK((total - sym(virial)).norm() < roundoff_tol * sym(virial).norm());
    }
}

TEST_CASE("particle stress: a hexagonal lattice under uniaxial strain carries the lattice's C11 and C12") {
    // bonds alone (every particle is driven, so no contact would act anyway)
    using Model = bonded_model<floe::disk2d<double>, floe::integrate::velocity_verlet, floe::contact::no_contact>;
    constexpr double d = 0.01, strain = 1e-5, dt = 1e-6;
    constexpr std::size_t rows = 10, per_row = 10, steps = 10;
    auto sim = make_sim<Model>();
    const auto sites = floe::scene::hex_sites(rows, per_row, 1, d);
    Eigen::Vector3d centre = Eigen::Vector3d::Zero();
    for (const auto& s : sites) centre += Eigen::Vector3d(s.x, s.y, 0.0) / double(sites.size());
    // every particle driven along the affine field of eps_xx = strain at the end
    const double rate = strain / (double(steps) * dt);
    for (const auto& s : sites) {
        const Eigen::Vector3d x(s.x, s.y, 0.0);
        add(sim, x, d / 2, motion::driven, Eigen::Vector3d(rate * (x - centre)[0], 0.0, 0.0));
    }
    floe::scene::bond_touching(sim);
    sim.set_time_step(dt);
    sim.step(steps);

    // interior particles: all six bonds
    const auto& bs = sim.bonds();
    std::vector<int> degree(sim.particles().size(), 0);
    for (std::size_t b = 0; b < bs.size(); ++b) ++degree[bs.first()[b]], ++degree[bs.second()[b]];
    const auto sigma = floe::measure::particle_stress(sim);
    double sxx = 0.0, syy = 0.0, sxy = 0.0;
    std::size_t interior = 0;
    for (std::size_t i = 0; i < sigma.size(); ++i) {
        CHECK(sigma[i][1] == sigma[i][3]);
        if (degree[i] != 6) continue;
        ++interior;
        sxx += sigma[i][0];
        syy += sigma[i][4];
        sxy += sigma[i][1];
    }
    REQUIRE(interior > 40);
    sxx /= double(interior);
    syy /= double(interior);
    sxy /= double(interior);

    // sigma_i V_i is the stress of the lattice (N/m) times its cell area A = (sqrt 3 / 2) d^2,
    // so sigma_xx = C11 eps A / (pi r^2 h_d) and sigma_yy = C12 eps A / (pi r^2 h_d), with
    // C11 = (3 k_n + k_s) sqrt 3 / 4, C12 = (k_n - k_s) sqrt 3 / 4, k_n = E_b h_d, k_s = k_n / 2
    // (tests/bond/lattice.test.cpp)
    const double kn = bond_modulus * floe_test::thickness, ks = kn / 2.0;
    const double s3 = std::sqrt(3.0);
    const double cell = s3 / 2.0 * d * d;
    const double c11 = (3.0 * kn + ks) * s3 / 4.0, c12 = (kn - ks) * s3 / 4.0;
    const double disk = pi * d * d / 4.0 * floe_test::thickness; // V_i
    // the strain is 1e-5: geometric nonlinearity is of that order relative
    constexpr double strain_tol = 1e-4;
    CAPTURE(sxx);
    CAPTURE(syy);
    CHECK(sxx > 0.0);
    CHECK(syy > 0.0); // the lateral constraint pulls too: sigma_yy / sigma_xx = nu = 1/7 here
    CHECK(rel_err(sxx, c11 * strain * cell / disk) < strain_tol);
    CHECK(rel_err(syy, c12 * strain * cell / disk) < strain_tol);
    CHECK(rel_err(syy / sxx, 1.0 / 7.0) < strain_tol);
    CHECK(std::abs(sxy) < strain_tol * sxx);
}

} // TEST_SUITE
