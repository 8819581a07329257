// SPDX-License-Identifier: MIT
/// @file
/// The parallel bond (bond/parallel_bond.hpp, detail/bond_loop.hpp): stiffness in tension,
/// shear, bending and twist against the paper's formulas with the torque bookkeeping of the
/// arms; the longitudinal wave speed of a free chain; the symmetry under swapping the two
/// particles of every bond; a cantilever against the discrete and the continuum Timoshenko beam;
/// breakage in the predicted step and mode.
///
/// Two-particle tests drive the particles (fixed or driven particles ignore forces), so the bond
/// state follows from the imposed motion alone and the force read on the particles is the
/// bond's. With velocity Verlet the bond loop sees the half-step velocity, which for a driven
/// particle is its prescribed one, so the increments sum to exactly the imposed relative
/// motion.
#include "bond_support.hpp"

#include <floe/floe.hpp>

#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <utility>
#include <vector>

namespace {

using namespace floe_bond_test;
using floe::motion;
using floe_test::rel_err;

/// The forces of an imposed axial motion or rotation are sums of a few hundred exact increments:
/// round-off, amplified by the cancellation in |d| - l_b (extensions of 2e-4 l_b lose 4 digits).
constexpr double formula_tol = 1e-9;
/// A shear displacement delta tilts the bond axis by delta / l_b = 2.2e-4: the shear force is
/// k_bt S_b delta cos(tilt) and a normal force k_bn S_b delta^2 / (2 l_b) appears, both
/// (delta / l_b)^2 = 5e-8 relative.
constexpr double tilt_tol = 1e-6;
/// Forces that must vanish, relative to the scale of the loaded components (round-off of the
/// zero-shear condition a_i w_i + a_j w_j = 0 of counter-rotated particles).
constexpr double zero_tol = 1e-9;

constexpr double r_first = 0.005;  // m, the first particle
constexpr double r_second = 0.004; // m: unequal radii, so R_b = min, l_b = sum and a_i != a_j show
constexpr double pair_dt = 1e-6;   // s (fixed and driven particles only: no stability limit)
constexpr std::size_t pair_steps = 200;

/// Two bonded particles along the oblique axis e at their touching distance l_b: the first at the
/// origin, the second at l_b e; both with a given motion, velocity and angular velocity.
template <class Dim>
struct bonded_pair {
    bonded_sim<Dim> sim;
    floe::particle_id a = 0, b = 0;
    std::size_t ia = 0, ib = 0;
    analytic_bond bond;
    Eigen::Vector3d e = bond_axis<Dim>();

    bonded_pair(motion ma, const Eigen::Vector3d& va, const Eigen::Vector3d& wa, motion mb, const Eigen::Vector3d& vb,
                const Eigen::Vector3d& wb, double tensile = unbreakable, double shear = 0.0,
                double ratio = stiffness_ratio)
        : sim(make_sim<Dim>(tensile, shear, ratio)), bond(bond_of<Dim>(r_first, r_second, ratio)) {
        a = add(sim, vec<Dim>(0, 0, 0), r_first, ma, from3<Dim>(va), ang_from3<Dim>(wa));
        b = add(sim, from3<Dim>(bond.lb * e), r_second, mb, from3<Dim>(vb), ang_from3<Dim>(wb));
        sim.add_bond(a, b);
        ia = sim.particles().index_of(a);
        ib = sim.particles().index_of(b);
        sim.set_time_step(pair_dt);
    }
    [[nodiscard]] Eigen::Vector3d x(std::size_t i) const { return vector3(sim.particles().position(i)); }
    [[nodiscard]] Eigen::Vector3d f(std::size_t i) const { return vector3(sim.particles().force(i)); }
    [[nodiscard]] Eigen::Vector3d tq(std::size_t i) const { return angular3(sim.particles().torque_of(i)); }
    /// The moment the bond puts on its second particle (2D: about z).
    [[nodiscard]] Eigen::Vector3d stored_moment() const {
        const auto& bs = sim.bonds();
        if constexpr (Dim::dim == 2) return {0.0, 0.0, double(floe_test::bond_history(bs, floe_test::bond_field::moment, 0)[0])};
        else return {double(floe_test::bond_history(bs, floe_test::bond_field::moment, 0)[0]), double(floe_test::bond_history(bs, floe_test::bond_field::moment, 1)[0]), double(floe_test::bond_history(bs, floe_test::bond_field::moment, 2)[0])};
    }
    /// Total angular momentum balance about the origin: sum of torques plus x cross f.
    [[nodiscard]] Eigen::Vector3d angular_imbalance() const {
        return tq(ia) + tq(ib) + x(ia).cross(f(ia)) + x(ib).cross(f(ib));
    }
};

/// The rotation axis of an in-plane bending: z in 2D; in 3D a vector perpendicular to the bond.
template <class Dim>
[[nodiscard]] Eigen::Vector3d bending_axis() {
    if constexpr (Dim::dim == 2) return Eigen::Vector3d::UnitZ();
    else return bond_normal<Dim>();
}

const Eigen::Vector3d zero3 = Eigen::Vector3d::Zero();

/// Largest relative difference of two fields over the particles, relative to `scale`.
double max_diff(const std::vector<Eigen::Vector3d>& a, const std::vector<Eigen::Vector3d>& b, double scale) {
    double m = 0.0;
    for (std::size_t k = 0; k < a.size(); ++k) m = std::max(m, (a[k] - b[k]).norm());
    return m / scale;
}

} // namespace

TEST_SUITE("bond") {

TEST_CASE_TEMPLATE("parallel bond: constants are the paper's section and stiffness", Dim, floe::disk2d<double>,
                   floe::sphere3d<double>) {
    auto sim = make_sim<Dim>(1.5e6, 0.0);
    const auto a = add(sim, vec<Dim>(0, 0, 0), r_first);
    const auto b = add(sim, vec<Dim>(r_first + r_second, 0, 0), r_second);
    // the bond index is returned, and the particles are stored in index order whatever the call
    CHECK(sim.add_bond(b, a) == 0);
    const auto& bs = sim.bonds();
    const auto ref = bond_of<Dim>(r_first, r_second);
    REQUIRE(bs.size() == 1);
    CHECK(bs.intact() == 1);
    CHECK(bs.first()[0] == 0);
    CHECK(bs.second()[0] == 1);
    CHECK(rel_err(bs.constant(floe::bond::parallel_bond::kn_area)[0], ref.kn_area()) < formula_tol);
    CHECK(rel_err(bs.constant(floe::bond::parallel_bond::kt_area)[0], ref.kt_area()) < formula_tol);
    CHECK(rel_err(bs.constant(floe::bond::parallel_bond::kn_inertia)[0], ref.kn_inertia()) < formula_tol);
    CHECK(rel_err(bs.constant(floe::bond::parallel_bond::area)[0], ref.area) < formula_tol);
    CHECK(rel_err(bs.constant(floe::bond::parallel_bond::bend_modulus)[0], ref.inertia / ref.rb) < formula_tol);
    // tau_b = 0 means tau_b = sigma_b (paper section 2.3)
    CHECK(bs.constant(floe::bond::parallel_bond::sigma_max)[0] == doctest::Approx(1.5e6).epsilon(formula_tol));
    CHECK(bs.constant(floe::bond::parallel_bond::tau_max)[0] == doctest::Approx(1.5e6).epsilon(formula_tol));
    // twisting (3D; in 2D J = I_y + I_z of the cuboid is kept but never loaded)
    CHECK(rel_err(bs.constant(floe::bond::parallel_bond::kt_polar)[0], ref.kt_polar()) < formula_tol);
    CHECK(rel_err(bs.constant(floe::bond::parallel_bond::polar_modulus)[0], ref.polar / ref.rb) < formula_tol);
}

TEST_CASE("parallel bond: the bond energy of a const 3D simulation compiles") {
    // simulation::bond_energy() const reads the axis from the const store's history
    CHECK(bond_energy_compiles<bonded_sim<floe::sphere3d<double>>>);
}

TEST_CASE_TEMPLATE("parallel bond: axial stiffness is k_bn S_b", Dim, floe::disk2d<double>, floe::sphere3d<double>) {
    const double v = 0.01; // m/s: 2 um in 200 steps, 2.2e-4 l_b
    bonded_pair<Dim> p(motion::fixed, zero3, zero3, motion::driven, v * bond_axis<Dim>(), zero3);
    p.sim.step(pair_steps);

    const Eigen::Vector3d d = p.x(p.ib) - p.x(p.ia);
    const double ext = d.norm() - p.bond.lb;
    CHECK(rel_err(ext, double(pair_steps) * v * pair_dt) < formula_tol);
    const double f_expected = p.bond.kn_area() * ext;
    const Eigen::Vector3d fb = p.f(p.ib);
    // the bond pulls the second particle back along the axis, the first one forward
    CHECK(rel_err(-fb.dot(p.e), f_expected) < formula_tol);
    CHECK((fb - fb.dot(p.e) * p.e).norm() < zero_tol * f_expected);
    CHECK((p.f(p.ia) + fb).norm() < zero_tol * f_expected);
    CHECK(p.tq(p.ia).norm() < zero_tol * f_expected * p.bond.lb);
    CHECK(p.tq(p.ib).norm() < zero_tol * f_expected * p.bond.lb);
    CHECK(rel_err(floe_test::bond_history(p.sim.bonds(), floe_test::bond_field::normal)[0], f_expected) < formula_tol);
    CHECK(rel_err(bond_energy(p.sim), 0.5 * p.bond.kn_area() * ext * ext) < formula_tol);
}

TEST_CASE_TEMPLATE("parallel bond: shear stiffness is k_bt S_b and the torques use the arms", Dim,
                   floe::disk2d<double>, floe::sphere3d<double>) {
    const double v = 0.01; // m/s: delta = 2 um = 2.2e-4 l_b
    const Eigen::Vector3d u = bond_normal<Dim>();
    bonded_pair<Dim> p(motion::fixed, zero3, zero3, motion::driven, v * u, zero3);
    p.sim.step(pair_steps);

    const double delta = double(pair_steps) * v * pair_dt;
    const double ft = p.bond.kt_area() * delta;
    const Eigen::Vector3d fa = p.f(p.ia), fb = p.f(p.ib);
    // the shear force resists the motion of the driven particle, and only it: no bending moment
    CHECK(rel_err(-fb.dot(u), ft) < tilt_tol);
    CHECK((fa + fb).norm() < zero_tol * ft);
    CHECK(p.stored_moment().norm() == 0.0);
    // torques: each particle's arm runs from its centre to the bond centre, a = r s, so
    // tau_a = (r_a / l_b) d x f_a, tau_b = (r_b / l_b) (-d) x f_b (the normal force has no arm)
    const Eigen::Vector3d d = p.x(p.ib) - p.x(p.ia);
    const Eigen::Vector3d ta = p.tq(p.ia), tb = p.tq(p.ib);
    const double t_scale = ft * p.bond.lb;
    CHECK((ta - r_first / p.bond.lb * d.cross(fa)).norm() < zero_tol * t_scale);
    CHECK((tb - r_second / p.bond.lb * (-d).cross(fb)).norm() < zero_tol * t_scale);
    // ... which is the shear force times r_a (resp. r_b), about e x u, on both particles
    const Eigen::Vector3d axis = p.e.cross(u);
    CHECK(rel_err(ta.dot(axis), r_first * ft) < tilt_tol);
    CHECK(rel_err(tb.dot(axis), r_second * ft) < tilt_tol);
    CHECK(p.angular_imbalance().norm() < zero_tol * t_scale);
    // the stored shear force: 2D the component along t = z x n on the second particle
    if constexpr (Dim::dim == 2) {
        CHECK(rel_err(-floe_test::bond_history(p.sim.bonds(), floe_test::bond_field::shear, 0)[0], ft) < tilt_tol);
    } else {
        const Eigen::Vector3d fs(floe_test::bond_history(p.sim.bonds(), floe_test::bond_field::shear, 0)[0], floe_test::bond_history(p.sim.bonds(), floe_test::bond_field::shear, 1)[0],
                                 floe_test::bond_history(p.sim.bonds(), floe_test::bond_field::shear, 2)[0]);
        CHECK(rel_err(-fs.dot(u), ft) < tilt_tol);
    }
    CHECK(rel_err(bond_energy(p.sim), 0.5 * ft * ft / p.bond.kt_area()) < tilt_tol);
}

TEST_CASE_TEMPLATE("parallel bond: bending stiffness is k_bn I", Dim, floe::disk2d<double>, floe::sphere3d<double>) {
    const double w = 0.5; // rad/s: 1e-4 rad in 200 steps
    const Eigen::Vector3d u = bending_axis<Dim>();
    const double t_end = double(pair_steps) * pair_dt;

    SUBCASE("pure bending: counter-rotation with a_i w_i + a_j w_j = 0 moves the bond centre of neither") {
        const double wa = -r_second / r_first * w;
        bonded_pair<Dim> p(motion::driven, zero3, wa * u, motion::driven, zero3, w * u);
        p.sim.step(pair_steps);
        const double theta = (w - wa) * t_end;
        const double m = p.bond.kn_inertia() * theta;
        CHECK(rel_err(-p.stored_moment().dot(u), m) < formula_tol);
        CHECK(rel_err(-p.tq(p.ib).dot(u), m) < formula_tol);
        CHECK(rel_err(p.tq(p.ia).dot(u), m) < formula_tol);
        CHECK((p.tq(p.ia) + p.tq(p.ib)).norm() < zero_tol * m);
        // no shear: the contact points of the bond centre did not move
        CHECK(p.f(p.ia).norm() < zero_tol * m / p.bond.lb);
        CHECK(p.f(p.ib).norm() < zero_tol * m / p.bond.lb);
        CHECK(rel_err(bond_energy(p.sim), 0.5 * m * theta) < formula_tol);
        if constexpr (Dim::dim == 2) {
            // the 2D orientation angle integrates the same rotation
            CHECK(rel_err(p.sim.particles().orientation(0)[p.ib] - p.sim.particles().orientation(0)[p.ia], theta) <
                  formula_tol);
        }
    }
    SUBCASE("one particle fixed: the rotation also shears the bond through the arm a_j") {
        bonded_pair<Dim> p(motion::fixed, zero3, zero3, motion::driven, zero3, w * u);
        p.sim.step(pair_steps);
        const double theta = w * t_end;
        const double m = p.bond.kn_inertia() * theta;
        const double aj = r_second, ai = r_first; // s = 1: the particles keep their distance
        const double ft = p.bond.kt_area() * aj * theta;
        CHECK(rel_err(-p.stored_moment().dot(u), m) < formula_tol);
        // the bond centre on the driven particle moved by -a_j theta (u x e): the shear force
        // pushes it back, and the two torques are the moment plus the shear force on the arms
        CHECK(rel_err(p.f(p.ib).dot(u.cross(p.e)), ft) < formula_tol);
        CHECK(rel_err(-p.tq(p.ib).dot(u), m + aj * ft) < formula_tol);
        CHECK(rel_err(p.tq(p.ia).dot(u), m - ai * ft) < formula_tol);
        CHECK(p.angular_imbalance().norm() < zero_tol * m);
        CHECK(rel_err(bond_energy(p.sim), 0.5 * m * theta + 0.5 * ft * ft / p.bond.kt_area()) < formula_tol);
    }
}

/// In 3D k_bt J = (k_bn / 2)(2 I) = k_bn I at the paper's lambda_ns = 2: the twist tests use
/// lambda_ns = 3, so that twisting with the bending stiffness would show.
constexpr double twist_ratio = 3.0;

TEST_CASE("parallel bond: twisting stiffness is k_bt J in 3D") {
    using Dim = floe::sphere3d<double>;
    const double w = 0.5; // rad/s about the bond axis
    const Eigen::Vector3d e = bond_axis<Dim>();
    bonded_pair<Dim> p(motion::fixed, zero3, zero3, motion::driven, zero3, w * e, unbreakable, 0.0, twist_ratio);
    p.sim.step(pair_steps);
    const double theta = w * double(pair_steps) * pair_dt;
    const double m = p.bond.kt_polar() * theta;
    CHECK(rel_err(-p.stored_moment().dot(e), m) < formula_tol);
    CHECK(rel_err(-p.tq(p.ib).dot(e), m) < formula_tol);
    CHECK(rel_err(p.tq(p.ia).dot(e), m) < formula_tol);
    // twisting moves no bond centre point: no force, no bending
    CHECK(p.f(p.ib).norm() < zero_tol * m / p.bond.lb);
    CHECK((p.stored_moment() - p.stored_moment().dot(e) * e).norm() < zero_tol * m);
    CHECK(rel_err(bond_energy(p.sim), 0.5 * m * theta) < formula_tol);
}

/// The incremental update is objective only to first order in the rotation per step phi_s: a
/// rigid rotation stretches the bond by |d| (1 - cos phi_s) a step, phi_total phi_s / 2 of |d|
/// in all (2e-5 of |d| here, 0.2 % of the preload); the stored vectors turn by the swing to the
/// new axis and the mean spin about it, exact to O(phi_total phi_s).
constexpr double objectivity_tol = 0.01;

TEST_CASE_TEMPLATE("parallel bond: the stored forces and moments turn with a rigidly rotating pair", Dim,
                   floe::disk2d<double>, floe::sphere3d<double>) {
    const Eigen::Vector3d e = bond_axis<Dim>(), u = bond_normal<Dim>();
    // preload: stretch, shear, bend (and twist in 3D) in 200 steps
    Eigen::Vector3d wb = 20.0 * bending_axis<Dim>();
    if constexpr (Dim::dim == 3) wb += 20.0 * e;
    bonded_pair<Dim> p(motion::driven, zero3, zero3, motion::driven, 0.5 * e + 0.3 * u, wb);
    p.sim.step(pair_steps);
    const auto& bs = p.sim.bonds();
    auto shear = [&] {
        if constexpr (Dim::dim == 2) {
            const Eigen::Vector3d d = p.x(p.ib) - p.x(p.ia), n = d / d.norm();
            return Eigen::Vector3d(double(floe_test::bond_history(bs, floe_test::bond_field::shear, 0)[0]) * Eigen::Vector3d::UnitZ().cross(n));
        } else {
            return Eigen::Vector3d(floe_test::bond_history(bs, floe_test::bond_field::shear, 0)[0], floe_test::bond_history(bs, floe_test::bond_field::shear, 1)[0], floe_test::bond_history(bs, floe_test::bond_field::shear, 2)[0]);
        }
    };
    const double fn0 = floe_test::bond_history(bs, floe_test::bond_field::normal)[0];
    const Eigen::Vector3d ft0 = shear(), m0 = p.stored_moment();
    REQUIRE(fn0 > 0.0);
    REQUIRE(ft0.norm() > 0.0);
    REQUIRE(m0.norm() > 0.0);

    // rotate both rigidly by 60 degrees about their midpoint: each step the velocities are the
    // chords of the exact rotation by phi_s, the angular velocities Omega
    const Eigen::Vector3d axis =
        Dim::dim == 2 ? Eigen::Vector3d::UnitZ() : Eigen::Vector3d(0.3, 0.5, 0.8).normalized();
    const double omega = 200.0, dt = 1e-7, phi_total = pi / 3.0;
    const auto steps = std::size_t(std::lround(phi_total / (omega * dt)));
    const Eigen::Matrix3d rs = Eigen::AngleAxisd(omega * dt, axis).toRotationMatrix();
    const Eigen::Vector3d c = 0.5 * (p.x(p.ia) + p.x(p.ib));
    p.sim.set_time_step(dt);
    auto& ps = p.sim.particles();
    for (std::size_t s = 0; s < steps; ++s) {
        for (std::size_t i : {p.ia, p.ib}) {
            const Eigen::Vector3d x = p.x(i);
            ps.set_velocity(i, from3<Dim>((c + rs * (x - c) - x) / dt));
            ps.set_angular_velocity(i, ang_from3<Dim>(omega * axis));
        }
        p.sim.step();
    }
    const Eigen::Matrix3d r = Eigen::AngleAxisd(omega * dt * double(steps), axis).toRotationMatrix();
    CHECK(rel_err(floe_test::bond_history(bs, floe_test::bond_field::normal)[0], fn0) < objectivity_tol);
    CHECK((shear() - r * ft0).norm() < objectivity_tol * ft0.norm());
    CHECK((p.stored_moment() - r * m0).norm() < objectivity_tol * m0.norm());
}

// --- a free chain: longitudinal waves --------------------------------------------------------

/// The lowest longitudinal mode of a free-free chain of N equal masses m joined by N - 1 springs
/// k is u_n = cos(pi (n + 1/2) / N) with omega_1 = 2 sqrt(k / m) sin(pi / (2 N)) (exact for the
/// discrete chain); for N -> infinity that is pi c / L with L = N l_b and the wave speed
/// c = l_b sqrt(k / m). Starting the chain with the mode's velocities excites that mode alone
/// (an axial motion along a straight chain keeps every bond axis fixed, so the bond is exactly a
/// linear spring k = k_bn S_b), and the period is read from the zero crossings of the end
/// particle's velocity, cleaner than a front arrival time, which dispersion smears.
/// Velocity Verlet's phase error (omega dt)^2 / 24 is 5e-5 at dt = dt_crit / 2 (190 steps a
/// period); the crossings are interpolated linearly between steps.
constexpr double mode_tol = 1e-3;
/// The discrete chain's dispersion: omega_1 N l_b / pi differs from c by (pi / 2N)^2 / 6 = 5e-4.
constexpr double wave_speed_tol = 0.02;

TEST_CASE_TEMPLATE("parallel bond: a free chain carries longitudinal waves at l_b sqrt(k_bn S_b / m)", Dim,
                   floe::disk2d<double>, floe::sphere3d<double>) {
    constexpr std::size_t n = 30;
    constexpr double r = 0.005, v0 = 0.01;
    auto sim = make_sim<Dim>();
    std::vector<floe::particle_id> ids;
    for (std::size_t k = 0; k < n; ++k) {
        const double shape = std::cos(pi * (double(k) + 0.5) / double(n));
        ids.push_back(add(sim, vec<Dim>(2.0 * r * double(k), 0, 0), r, motion::free, vec<Dim>(v0 * shape, 0, 0),
                          ang<Dim>(0, 0, 0)));
    }
    for (std::size_t k = 0; k + 1 < n; ++k) sim.add_bond(ids[k], ids[k + 1]);
    const double dt = sim.set_time_step_fraction(0.5);

    const auto ref = bond_of<Dim>(r, r);
    const double m = floe_test::analytic_mass<Dim>(920.0, r);
    const double omega_chain = 2.0 * std::sqrt(ref.kn_area() / m) * std::sin(pi / (2.0 * double(n)));
    const double c = ref.lb * std::sqrt(ref.kn_area() / m);

    // v_0(t) = v0 cos(pi / 2N) cos(omega t): crossings at (k + 1/2) pi / omega
    std::vector<double> crossings;
    const std::size_t i0 = sim.particles().index_of(ids[0]);
    double prev = double(sim.particles().velocity(i0)[0]);
    const auto max_steps = std::size_t(4.0 * 2.0 * pi / omega_chain / dt);
    for (std::size_t s = 0; s < max_steps && crossings.size() < 5; ++s) {
        sim.step();
        const double now = double(sim.particles().velocity(i0)[0]);
        if ((prev > 0.0) != (now > 0.0)) crossings.push_back(sim.time() - dt * now / (now - prev));
        prev = now;
    }
    REQUIRE(crossings.size() == 5);
    const double omega = 4.0 * pi / (crossings[4] - crossings[0]);
    CAPTURE(omega);
    CAPTURE(omega_chain);
    CHECK(rel_err(omega, omega_chain) < mode_tol);
    CHECK(rel_err(omega * double(n) * ref.lb / pi, c) < wave_speed_tol);
    // the first crossing is a quarter period in: the chain started in the mode
    CHECK(rel_err(crossings[0], 0.5 * pi / omega_chain) < 10 * mode_tol);
    // no transverse motion appeared
    for (std::size_t k = 0; k < n; ++k) CHECK(sim.particles().position(k)[1] == 0.0);
}

// --- symmetry ---------------------------------------------------------------------------

/// Swapping the two particles of a bond only flips signs in the bond loop (n -> -n, t -> -t,
/// V -> -V), and a particle of the chain sums at most two bond forces (a + b = b + a in IEEE):
/// the runs should agree to round-off. 1e-12 of the displacement leaves room for a
/// reassociated sum.
constexpr double symmetry_tol = 1e-12;

/// A zig-zag chain of alternating radii (so a_i != a_j), spinning as a whole and perturbed, so
/// every bond sees tension or compression, shear, bending (and twist in 3D) and the bond axes
/// turn by a few tenths of a radian (50 rad/s for 3000 steps of 2.5 us). `reverse`: particles
/// added last to first; `swap`: add_bond(b, a); `bonds_backwards`: bonds added last to first.
template <class Dim>
struct chain_run {
    std::vector<Eigen::Vector3d> x0, x, v, w; ///< by position along the chain
    double energy = 0, max_fn = 0, max_ft = 0, max_m = 0;
};

template <class Dim>
chain_run<Dim> run_chain(bool reverse, bool swap, bool bonds_backwards) {
    constexpr std::size_t n = 8;
    std::vector<double> r(n);
    std::vector<Eigen::Vector3d> x(n);
    for (std::size_t k = 0; k < n; ++k) r[k] = k % 2 == 0 ? 0.005 : 0.004;
    x[0] = Eigen::Vector3d::Zero();
    for (std::size_t k = 0; k + 1 < n; ++k) {
        const double alpha = (k % 2 == 0 ? 25.0 : -15.0) * pi / 180.0, beta = 0.7 * double(k);
        Eigen::Vector3d dir(std::cos(alpha), std::sin(alpha), 0.0);
        if constexpr (Dim::dim == 3)
            dir = {std::cos(alpha), std::sin(alpha) * std::cos(beta), std::sin(alpha) * std::sin(beta)};
        x[k + 1] = x[k] + (r[k] + r[k + 1]) * dir;
    }
    Eigen::Vector3d c = Eigen::Vector3d::Zero();
    for (const auto& p : x) c += p / double(n);
    const Eigen::Vector3d spin = Dim::dim == 2 ? Eigen::Vector3d(0, 0, 50.0) : Eigen::Vector3d(10.0, -20.0, 40.0);

    auto sim = make_sim<Dim>();
    std::vector<floe::particle_id> id(n);
    for (std::size_t q = 0; q < n; ++q) {
        const std::size_t k = reverse ? n - 1 - q : q;
        const double kk = double(k);
        const Eigen::Vector3d dv(0.05 * std::sin(1.7 * kk + 0.3), 0.05 * std::cos(2.3 * kk),
                                 0.04 * std::sin(0.9 * kk + 1.0));
        const Eigen::Vector3d dw(8.0 * std::cos(1.1 * kk), 6.0 * std::sin(2.9 * kk), 10.0 * std::sin(1.3 * kk + 0.5));
        id[k] = add(sim, from3<Dim>(x[k]), r[k], motion::free, from3<Dim>(spin.cross(x[k] - c) + dv),
                    ang_from3<Dim>(spin + dw));
    }
    for (std::size_t q = 0; q + 1 < n; ++q) {
        const std::size_t k = bonds_backwards ? n - 2 - q : q;
        if (swap) sim.add_bond(id[k + 1], id[k]);
        else sim.add_bond(id[k], id[k + 1]);
    }
    sim.set_time_step_fraction(0.5);
    sim.step(3000);

    chain_run<Dim> out;
    out.x0 = x;
    const auto& ps = sim.particles();
    for (std::size_t k = 0; k < n; ++k) {
        const std::size_t i = ps.index_of(id[k]);
        out.x.push_back(vector3(ps.position(i)));
        out.v.push_back(vector3(ps.velocity(i)));
        out.w.push_back(angular3(ps.angular_velocity(i)));
    }
    // (where bond_energy() does not compile, the stiffness tests report it)
    if constexpr (bond_energy_compiles<bonded_sim<Dim>>) out.energy = sim.bond_energy();
    const auto& bs = sim.bonds();
    for (std::size_t b = 0; b < bs.size(); ++b) {
        out.max_fn = std::max(out.max_fn, std::abs(double(floe_test::bond_history(bs, floe_test::bond_field::normal)[b])));
        double ft = 0, m = 0;
        for (int k = 0; k < floe::bond::shear_dim<Dim::dim>; ++k) ft += double(floe_test::bond_history(bs, floe_test::bond_field::shear, k)[b]) * double(floe_test::bond_history(bs, floe_test::bond_field::shear, k)[b]);
        for (int k = 0; k < Dim::rot_dim; ++k) m += double(floe_test::bond_history(bs, floe_test::bond_field::moment, k)[b]) * double(floe_test::bond_history(bs, floe_test::bond_field::moment, k)[b]);
        out.max_ft = std::max(out.max_ft, std::sqrt(ft));
        out.max_m = std::max(out.max_m, std::sqrt(m));
    }
    return out;
}

TEST_CASE_TEMPLATE("parallel bond: swapping the particles of every bond changes nothing", Dim, floe::disk2d<double>,
                   floe::sphere3d<double>) {
    const auto ref = run_chain<Dim>(false, false, false);
    // the reference run is loaded in every mode, and the chain turned
    CHECK(ref.max_fn > 1.0);
    CHECK(ref.max_ft > 1.0);
    CHECK(ref.max_m > 1e-3);
    double disp = 0.0, vel = 0.0, rot = 0.0;
    for (std::size_t k = 0; k < ref.x.size(); ++k) {
        disp = std::max(disp, (ref.x[k] - ref.x0[k]).norm());
        vel = std::max(vel, ref.v[k].norm());
        rot = std::max(rot, ref.w[k].norm());
    }
    CHECK(disp > 1e-3);

    struct variant {
        const char* name;
        bool reverse, swap, backwards;
    };
    for (const variant var : {variant{"add_bond(b, a)", false, true, false},
                              variant{"particles in reverse order, add_bond(b, a)", true, true, false},
                              variant{"particles and bonds in reverse order", true, true, true},
                              variant{"particles in reverse order, add_bond(a, b)", true, false, false}}) {
        CAPTURE(var.name);
        const auto run = run_chain<Dim>(var.reverse, var.swap, var.backwards);
        CHECK(max_diff(run.x, ref.x, disp) < symmetry_tol);
        CHECK(max_diff(run.v, ref.v, vel) < symmetry_tol);
        CHECK(max_diff(run.w, ref.w, rot) < symmetry_tol);
        CHECK(rel_err(run.energy, ref.energy) < symmetry_tol);
    }
}

// --- cantilever -------------------------------------------------------------------------

/// A straight chain of N disks of radius r (bond length l = 2r) along x. Particle 0 is fixed:
/// a fixed particle neither moves nor rotates, and the bond sees the particles' rotations, so
/// one fixed particle is a full clamp. The tip particle N-1 is driven: it moves down by delta
/// and its rotation is held at zero. The boundary conditions are therefore clamped (x = 0) -
/// guided (x = L = (N-1) l: deflection delta, slope zero), and the tip force is
/// P = K delta with, for the Timoshenko beam, 1/K = L^3 / (12 EI) + L / (kGA).
///
/// The chain is a discrete Timoshenko beam. Linearised, bond b between particles b and b+1 has
/// the shear strain gamma_b = u_{b+1} - u_b - (l/2)(theta_b + theta_{b+1}) with the force
/// F = -k_s gamma_b on b+1 (k_s = k_bt S_b), and the moment M_b = -k_m (theta_{b+1} - theta_b)
/// (k_m = k_bn I_z). Equilibrium of the free particles: F is the same in every bond and
/// M_b = M_0 - b l F. With theta_0 = theta_{N-1} = 0, sum_b M_b = 0, so M_0 = l F (n_b - 1) / 2
/// (n_b = N - 1 bonds), and summing gamma_b gives
///   delta = -F [ n_b / k_s + l^2 n_b (n_b^2 - 1) / (12 k_m) ].
/// For N -> infinity that is the continuum with L = n_b l, EI = k_m l and kGA = k_s l (each bond
/// a beam segment of length l): n_b^3 l^2 / (12 k_m) = L^3 / (12 EI), n_b / k_s = L / (kGA). The
/// discrete and continuum compliances differ by n_b l^2 / (12 k_m) in bending, 1 / n_b^2 of it.
struct cantilever_result {
    double k_sim, k_discrete, k_timoshenko;
};

cantilever_result cantilever(std::size_t n) {
    using Dim = floe::disk2d<double>;
    constexpr double r = 0.005, l = 2.0 * r;
    auto sim = make_sim<Dim>();
    std::vector<floe::particle_id> ids;
    for (std::size_t k = 0; k < n; ++k)
        ids.push_back(add(sim, vec<Dim>(l * double(k), 0), r,
                          k == 0 ? motion::fixed : (k + 1 == n ? motion::driven : motion::free)));
    for (std::size_t k = 0; k + 1 < n; ++k) sim.add_bond(ids[k], ids[k + 1]);
    const double dt = sim.set_time_step_fraction(0.5);

    const auto ref = bond_of<Dim>(r, r);
    const double ks = ref.kt_area(), km = ref.kn_inertia(), nb = double(n - 1), L = nb * l;
    cantilever_result out{};
    out.k_discrete = 1.0 / (nb / ks + l * l * nb * (nb * nb - 1.0) / (12.0 * km));
    out.k_timoshenko = 1.0 / (L * L * L / (12.0 * km * l) + L / (ks * l));

    // Without damping the static answer is the time average. The tip moves with a smooth
    // velocity profile (1 - cos) over 5 periods of the clamped-clamped fundamental
    // (omega_1 = 22.37 sqrt(EI / (rho A L^4)), rho A = m / l), which leaves a residual vibration
    // of order (2 pi / (omega_1 T_ramp))^2 = 0.04 of the deflection, then holds still while the
    // reaction is averaged over 10 periods.
    const double m = floe_test::analytic_mass<Dim>(920.0, r);
    const double omega1 = 22.37 * std::sqrt(km * l / (m / l * std::pow(L, 4)));
    const double period = 2.0 * pi / omega1;
    const double t_ramp = 5.0 * period, t_hold = 10.0 * period, delta = 1e-6;
    const std::size_t tip = sim.particles().index_of(ids.back());
    const double y0 = double(sim.particles().position(tip)[1]);
    double sum_f = 0.0;
    std::size_t samples = 0;
    const auto steps = std::size_t((t_ramp + t_hold) / dt);
    for (std::size_t s = 0; s < steps; ++s) {
        const double t = (double(s) + 0.5) * dt;
        const double vy = t < t_ramp ? -delta / t_ramp * (1.0 - std::cos(2.0 * pi * t / t_ramp)) : 0.0;
        sim.particles().set_velocity(tip, vec<Dim>(0.0, vy));
        sim.step();
        if (t > t_ramp) {
            sum_f += double(sim.particles().force(tip)[1]);
            ++samples;
        }
    }
    const double deflection = y0 - double(sim.particles().position(tip)[1]);
    // the chain pushes the tip back up: P = K deflection
    out.k_sim = sum_f / double(samples) / deflection;
    return out;
}

/// The tip load against the discrete beam, exact for the statics: what is left is the residual
/// vibration after the ramp, averaged over 10 periods (below 0.07 % seen).
constexpr double discrete_beam_tol = 0.01;
/// The discrete beam against the continuum Timoshenko beam: 1/n_b^2 of the bending compliance,
/// 0.3 % at 20 particles.
constexpr double continuum_beam_tol = 0.05;

TEST_CASE("parallel bond: a clamped-guided chain is a Timoshenko beam with EI = k_bn I_z l_b") {
    double prev_err = 1.0;
    for (std::size_t n : {5u, 10u, 20u}) {
        CAPTURE(n);
        const auto c = cantilever(n);
        CAPTURE(c.k_sim);
        CAPTURE(c.k_discrete);
        CAPTURE(c.k_timoshenko);
        CHECK(rel_err(c.k_sim, c.k_discrete) < discrete_beam_tol);
        const double err = rel_err(c.k_sim, c.k_timoshenko);
        CHECK(err < prev_err);
        prev_err = err;
        if (n == 20) CHECK(err < continuum_beam_tol);
    }
}

// --- breakage ---------------------------------------------------------------------------

/// Paper's strength scale, Pa.
constexpr double strength = 1e6;
/// The imposed motion per step is chosen so that the stress crosses the strength at 100.5 steps
/// (150.75 under compression): half a step away from the integer, far beyond round-off.
constexpr double steps_to_break = 100.5;

/// Steps the pair to one step before `step` (intact), then one step (broken, with the record),
/// then on (no second record).
template <class Dim>
void run_to_break(bonded_pair<Dim>& p, std::uint64_t step, floe::bond::break_mode mode, double strength_of_mode,
                  double stress_per_step) {
    p.sim.step(std::size_t(step - 1));
    REQUIRE(p.sim.breaks().empty());
    CHECK(p.sim.bonds().intact() == 1);
    p.sim.step();
    REQUIRE(p.sim.breaks().size() == 1);
    const auto rec = p.sim.breaks()[0];
    CHECK(rec.step == step);
    CHECK(rec.mode == mode);
    CHECK(rel_err(rec.time, double(step) * pair_dt) < formula_tol);
    const double s = mode == floe::bond::break_mode::tension ? rec.sigma : rec.tau;
    CHECK(s > strength_of_mode);
    CHECK(s < strength_of_mode + 1.01 * stress_per_step);
    CHECK(p.sim.bonds().intact() == 0);
    CHECK(p.sim.bonds().alive()[0] == 0);
    // in the step it broke, none of its force, shear or moment was applied
    for (std::size_t i : {p.ia, p.ib}) {
        CHECK(p.f(i).norm() == 0.0);
        CHECK(p.tq(i).norm() == 0.0);
    }
    p.sim.step(50);
    CHECK(p.sim.breaks().size() == 1);
}

TEST_CASE_TEMPLATE("parallel bond: breaks in tension in the step the tensile stress passes sigma_b", Dim,
                   floe::disk2d<double>, floe::sphere3d<double>) {
    const auto ref = bond_of<Dim>(r_first, r_second);
    // sigma = F_n / S_b = k_bn x n e after n steps of e each
    const double e = strength / (ref.kn * steps_to_break);
    bonded_pair<Dim> p(motion::fixed, zero3, zero3, motion::driven, e / pair_dt * bond_axis<Dim>(), zero3, strength);
    run_to_break(p, 101, floe::bond::break_mode::tension, strength, ref.kn * e);
    CHECK(p.sim.breaks()[0].tau < 1e-6 * strength);
}

TEST_CASE_TEMPLATE("parallel bond: breaks in shear in the step the shear stress passes tau_b", Dim,
                   floe::disk2d<double>, floe::sphere3d<double>) {
    const auto ref = bond_of<Dim>(r_first, r_second);
    // a shear strength of its own, so a mix-up with sigma_b shows; tau = k_bt delta (tilt
    // corrections (delta / l_b)^2 = 5e-6 of a step); the tensile stress of the tilt,
    // k_bn delta^2 / (2 l_b), stays 1e-3 of sigma_b
    const double tau_b = 0.8 * strength;
    const double e = tau_b / (ref.kt * steps_to_break);
    bonded_pair<Dim> p(motion::fixed, zero3, zero3, motion::driven, e / pair_dt * bond_normal<Dim>(), zero3, strength,
                       tau_b);
    run_to_break(p, 101, floe::bond::break_mode::shear, tau_b, ref.kt * e);
    CHECK(p.sim.breaks()[0].sigma < 1e-2 * strength);
}

TEST_CASE_TEMPLATE("parallel bond: bending breaks by the outer-fibre tensile stress", Dim, floe::disk2d<double>,
                   floe::sphere3d<double>) {
    const auto ref = bond_of<Dim>(r_first, r_second);
    const Eigen::Vector3d u = bending_axis<Dim>();
    // pure bending: sigma = |M| R_b / I = k_bn R_b theta; counter-rotation, no shear (tau = 0)
    const double dtheta = strength / (ref.kn * ref.rb * steps_to_break); // per step
    const double w = dtheta / pair_dt / (1.0 + r_second / r_first);
    const double wa = -r_second / r_first * w;

    SUBCASE("bending alone") {
        bonded_pair<Dim> p(motion::driven, zero3, wa * u, motion::driven, zero3, w * u, strength);
        run_to_break(p, 101, floe::bond::break_mode::tension, strength, ref.kn * ref.rb * dtheta);
        CHECK(p.sim.breaks()[0].tau < 1e-6 * strength);
    }
    SUBCASE("compression lowers the tensile stress") {
        // closing by e_c = R_b dtheta / 3 a step: sigma = k_bn n (R_b dtheta - e_c) crosses at
        // 150.75 steps (with |F_n| it would be at 75.4)
        const double ec = ref.rb * dtheta / 3.0;
        bonded_pair<Dim> p(motion::driven, zero3, wa * u, motion::driven, -ec / pair_dt * bond_axis<Dim>(), w * u,
                           strength);
        run_to_break(p, 151, floe::bond::break_mode::tension, strength, ref.kn * (ref.rb * dtheta - ec));
    }
}

TEST_CASE_TEMPLATE("parallel bond: twisting breaks in shear in 3D", Dim, floe::sphere3d<double>) {
    const auto ref = bond_of<Dim>(r_first, r_second, twist_ratio);
    // tau = |M_tw| R_b / J = k_bt R_b theta
    const double dtheta = strength / (ref.kt * ref.rb * steps_to_break);
    bonded_pair<Dim> p(motion::fixed, zero3, zero3, motion::driven, zero3, dtheta / pair_dt * bond_axis<Dim>(),
                       strength, 0.0, twist_ratio);
    run_to_break(p, 101, floe::bond::break_mode::shear, strength, ref.kt * ref.rb * dtheta);
}

TEST_CASE_TEMPLATE("parallel bond: compression alone never breaks a bond", Dim, floe::disk2d<double>,
                   floe::sphere3d<double>) {
    const auto ref = bond_of<Dim>(r_first, r_second);
    // close the pair by half the bond length in 500 steps: |sigma| = E_b / 2 = 500 sigma_b
    const double closing = 0.5 * ref.lb;
    bonded_pair<Dim> p(motion::fixed, zero3, zero3, motion::driven, -closing / (500.0 * pair_dt) * bond_axis<Dim>(),
                       zero3, strength);
    p.sim.step(500);
    CHECK(p.sim.breaks().empty());
    CHECK(p.sim.bonds().intact() == 1);
    const double fn = floe_test::bond_history(p.sim.bonds(), floe_test::bond_field::normal)[0];
    CHECK(rel_err(fn, -ref.kn_area() * closing) < formula_tol);
    CHECK(-fn / ref.area > 100.0 * strength);
    // the bond pushes the particles apart
    CHECK(p.f(p.ib).dot(p.e) > 0.0);
}

TEST_CASE("parallel bond: a broken bond carries no force and its record names the particles") {
    using Dim = floe::disk2d<double>;
    const auto ref = bond_of<Dim>(r_first, r_second);
    const double e = strength / (ref.kn * steps_to_break);
    const Eigen::Vector3d ax = bond_axis<Dim>();
    auto sim = make_sim<Dim>(strength);
    // a spectator between them in the arrays, so ids and indices of the pair are not 0, 1
    const auto a = add(sim, vec<Dim>(0, 0), r_first, motion::fixed);
    const auto spectator = add(sim, vec<Dim>(1.0, 1.0), r_first, motion::free);
    const auto b = add(sim, from3<Dim>(ref.lb * ax), r_second, motion::driven, from3<Dim>(e / pair_dt * ax),
                       ang<Dim>(0, 0, 0));
    sim.add_bond(b, a);
    sim.set_time_step(pair_dt);
    sim.step(101);
    REQUIRE(sim.breaks().size() == 1);
    const auto& rec = sim.breaks()[0];
    CHECK(rec.step == 101);
    CHECK(rec.first == a);
    CHECK(rec.second == b);
    CHECK(rec.first != spectator);
    // recorded at the bond centre, r_b x_a + r_a x_b over l_b, at the break
    const auto& ps = sim.particles();
    const Eigen::Vector3d centre =
        (r_second * vector3(ps.position(ps.index_of(a))) + r_first * vector3(ps.position(ps.index_of(b)))) / ref.lb;
    CHECK((Eigen::Vector3d(rec.position[0], rec.position[1], rec.position[2]) - centre).norm() < 1e-12);
    // in the step it broke, its force was not applied
    CHECK(vector3(ps.force(ps.index_of(a))).norm() == 0.0);
    CHECK(vector3(ps.force(ps.index_of(b))).norm() == 0.0);
    // push the pair back together, into a deep overlap: no bond, no contact (no_contact), no force
    sim.particles().set_velocity(ps.index_of(b), from3<Dim>(-0.5 * ref.lb / (200 * pair_dt) * ax));
    for (int s = 0; s < 200; ++s) {
        sim.step();
        CHECK(vector3(ps.force(ps.index_of(a))).norm() == 0.0);
        CHECK(vector3(ps.force(ps.index_of(b))).norm() == 0.0);
    }
    CHECK(sim.breaks().size() == 1);
    CHECK(sim.bonds().size() == 1);
    CHECK(sim.bonds().intact() == 0);
    CHECK(floe_test::bond_history(sim.bonds(), floe_test::bond_field::normal)[0] == 0.0);
    CHECK(sim.bond_energy() == 0.0);
}

// --- contacts after a break -------------------------------------------------------------

/// Hertz with e = 1 (no damping) and no friction: the contact force is the elastic
/// (4/3) E* sqrt(R* delta) delta along n, round-off apart.
constexpr double contact_tol = 1e-9;

template <class Dim>
using hertz_bonded_sim =
    floe::simulation<floe::model<Dim, floe::contact::hertz, floe::bond::parallel_bond,
                                 floe::integrate::velocity_verlet>>;

/// A fixed particle and a free one overlapping it by delta0, bonded, the free one spinning so that
/// the bond breaks by bending within a few steps while they still overlap.
template <class Sim>
struct overlapping_pair {
    using Dim = typename Sim::dimension;
    static constexpr double r = 0.005, delta0 = 2e-6, spin = 400.0; // m, m, rad/s
    Sim sim;
    std::size_t ia = 0, ib = 0;
    Eigen::Vector3d e = bond_axis<Dim>();

    explicit overlapping_pair(Sim s, bool contact_between_bonded) : sim(std::move(s)) {
        sim.add_material(floe_test::ice<double>());
        const auto a = add(sim, vec<Dim>(0, 0, 0), r, motion::fixed);
        const auto b = add(sim, from3<Dim>((2 * r - delta0) * e), r, motion::free, vec<Dim>(0, 0, 0),
                           ang_from3<Dim>(spin * bending_axis<Dim>()));
        sim.set_contact_between_bonded(contact_between_bonded);
        sim.add_bond(a, b);
        ia = sim.particles().index_of(a);
        ib = sim.particles().index_of(b);
    }
    [[nodiscard]] Eigen::Vector3d f(std::size_t i) const { return vector3(sim.particles().force(i)); }
    [[nodiscard]] Eigen::Vector3d x(std::size_t i) const { return vector3(sim.particles().position(i)); }
    /// The force of the bond on b (its second particle) from the stored state: -F_n n + F_t.
    [[nodiscard]] Eigen::Vector3d bond_force_on_b() const {
        const auto& bs = sim.bonds();
        const Eigen::Vector3d d = x(ib) - x(ia), n = d / d.norm();
        Eigen::Vector3d ft;
        if constexpr (Dim::dim == 2) ft = double(floe_test::bond_history(bs, floe_test::bond_field::shear, 0)[0]) * Eigen::Vector3d::UnitZ().cross(n);
        else ft = {double(floe_test::bond_history(bs, floe_test::bond_field::shear, 0)[0]), double(floe_test::bond_history(bs, floe_test::bond_field::shear, 1)[0]), double(floe_test::bond_history(bs, floe_test::bond_field::shear, 2)[0])};
        return -double(floe_test::bond_history(bs, floe_test::bond_field::normal)[0]) * n + ft;
    }
    /// The Hertz force on b at the current overlap, E* from ice on ice (E = 1 GPa, nu = 0.3).
    [[nodiscard]] Eigen::Vector3d hertz_on_b() const {
        const Eigen::Vector3d d = x(ib) - x(ia);
        const double delta = 2 * r - d.norm(), e_star = 1e9 / (2.0 * (1.0 - 0.09)), r_star = r / 2;
        return 4.0 / 3.0 * e_star * std::sqrt(r_star * delta) * delta * d / d.norm();
    }
};

TEST_CASE_TEMPLATE("parallel bond: a broken pair interacts by contact only", Dim, floe::disk2d<double>,
                   floe::sphere3d<double>) {
    const floe::bond::parallel_bond law(floe::bond::parallel_bond::parameters{.tensile_strength = strength});
    const floe::contact::hertz hertz(floe::contact::hertz::parameters{.restitution = 1.0, .friction = 0.0});
    using nc_sim = bonded_sim<Dim>;
    using hz_sim = hertz_bonded_sim<Dim>;
    const auto dim = floe_test::make_dimension<Dim>();
    overlapping_pair<nc_sim> plain(nc_sim(dim, {}, law), true);
    const double dt = 0.2 * plain.sim.critical_time_step();
    plain.sim.set_time_step(dt);

    SUBCASE("contact off between bonded particles: the bond alone until it breaks, then the contact alone") {
        overlapping_pair<hz_sim> p(hz_sim(dim, hertz, law), false);
        p.sim.set_time_step(dt);
        std::size_t steps = 0;
        while (p.sim.breaks().empty() && steps < 1000) {
            p.sim.step();
            plain.sim.step();
            ++steps;
            // until the break the overlapping pair moves as without any contact law
            if (p.sim.breaks().empty()) CHECK((p.f(p.ib) - plain.f(plain.ib)).norm() < contact_tol * p.f(p.ib).norm());
        }
        REQUIRE(p.sim.breaks().size() == 1);
        CHECK(p.sim.breaks()[0].mode == floe::bond::break_mode::tension);
        CHECK(steps > 1);
        REQUIRE(plain.sim.breaks().size() == 1);
        // from the next step on the pair, still overlapping, feels the Hertz contact and nothing else
        p.sim.step();
        plain.sim.step();
        REQUIRE(2 * overlapping_pair<hz_sim>::r - (p.x(p.ib) - p.x(p.ia)).norm() > 0.0);
        const Eigen::Vector3d fh = p.hertz_on_b();
        CHECK((p.f(p.ib) - fh).norm() < contact_tol * fh.norm());
        CHECK(plain.f(plain.ib).norm() == 0.0);
    }
    SUBCASE("contact on between bonded particles (default): the contact acts beside the intact bond") {
        overlapping_pair<hz_sim> p(hz_sim(dim, hertz, law), true);
        p.sim.set_time_step(dt);
        p.sim.step();
        REQUIRE(p.sim.breaks().empty());
        REQUIRE(floe_test::bond_history(p.sim.bonds(), floe_test::bond_field::normal)[0] != 0.0);
        const Eigen::Vector3d fh = p.hertz_on_b();
        CHECK((p.f(p.ib) - p.bond_force_on_b() - fh).norm() < contact_tol * fh.norm());
    }
}

} // TEST_SUITE
