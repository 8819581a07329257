// SPDX-License-Identifier: MIT
// floe's side of the peer comparison (scripts/peers.sh): the same scenes that
// bench/peers/yade_bending.py runs in Yade and bench/peers/lammps_box.in in LAMMPS, timed the
// same way, printed as one machine-readable line.
//
//   --scene bending  the paper's three-point-bending beam as the examples build it
//                    (floe::scene::paper_specimen: 2D disks 0.07 m thick; Hertz contacts,
//                    parallel bonds, velocity Verlet, floe::scene::paper_time_step:
//                    dt = min(2e-6 s, 0.5 dt_crit)), pin driven at --speed.
//                    Prints bonds, particles, steps, seconds, bond_steps_per_s and, at the end,
//                    the pin force (the load P the specimen test reads) and the sum of the
//                    vertical forces on the supports.
//   --scene box      the dense granular box of bench/dense_pack.hpp (3D spheres, Hertz, no
//                    bonds, closed by fixed wall particles, dt = 0.2 dt_crit) with about --n
//                    free particles. Prints particle_steps_per_s over the free particles and
//                    the translational kinetic energy at the end (LAMMPS' thermo ke).
//
// --export FILE writes the scene before the first step, so that the peer runs the identical
// particle set: bending a CSV (kind,x,y,z,radius,mass,inertia,vx,vy,vz with "# key=value"
// header lines), box a LAMMPS data file for atom_style sphere (type 1 free, type 2 wall).
// Warm-up steps (--warmup) run first and are not timed.
#include <floe/floe.hpp>

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <exception>
#include <memory>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace {

struct options {
    std::string scene = "bending";
    double d = 0.01;
    double speed = 0.02;
    std::uint64_t steps = 2000, warmup = 100;
    std::int64_t n = 10000;
    unsigned threads = 1;
    std::string export_file;
};

void usage() {
    fmt::print(
        "usage: floe_twin [--scene bending|box] [--d D] [--speed V] [--n N] [--steps N] [--warmup W]\n"
        "                 [--threads T] [--export FILE]\n");
}

options parse(int argc, char** argv) {
    options o;
    for (int k = 1; k < argc; ++k) {
        const std::string_view a = argv[k];
        if (a == "--help" || a == "-h") {
            usage();
            std::exit(0);
        }
        if (k + 1 >= argc) throw std::invalid_argument(fmt::format("option {} needs a value", a));
        const std::string v = argv[++k];
        if (a == "--scene") o.scene = v;
        else if (a == "--d") o.d = std::stod(v);
        else if (a == "--speed") o.speed = std::stod(v);
        else if (a == "--n") o.n = std::stoll(v);
        else if (a == "--steps") o.steps = std::stoull(v);
        else if (a == "--warmup") o.warmup = std::stoull(v);
        else if (a == "--threads") o.threads = static_cast<unsigned>(std::stoul(v));
        else if (a == "--export") o.export_file = v;
        else throw std::invalid_argument(fmt::format("unknown option {}", a));
    }
    if (o.scene != "bending" && o.scene != "box") throw std::invalid_argument("--scene must be bending or box");
    if (!(o.d > 0.0) || o.n < 1 || o.steps < 1) throw std::invalid_argument("--d, --n and --steps must be positive");
    return o;
}

struct file_closer {
    void operator()(std::FILE* f) const noexcept { std::fclose(f); }
};
using file_ptr = std::unique_ptr<std::FILE, file_closer>;

file_ptr open_out(const std::string& path) {
    file_ptr f{std::fopen(path.c_str(), "w")};
    if (!f) throw std::runtime_error("cannot write " + path);
    return f;
}

/// LAMMPS' `damping tsuji` turns its coefficient e into alpha(e), a polynomial fit, and damps
/// with alpha sqrt(m* k) where k = (4/3) E* a is the secant stiffness of hertz/material. floe
/// damps with c sqrt(m* S_n), S_n = 2 E* a (contact/hertz.hpp). The e that gives LAMMPS floe's
/// normal damping solves alpha(e) = c sqrt(3/2) (bisection: alpha falls monotonically on [0, 1]).
double tsuji_equivalent(double c) {
    const auto alpha = [](double e) {
        return 1.2728 - 4.2783 * e + 11.087 * e * e - 22.348 * std::pow(e, 3) + 27.467 * std::pow(e, 4) -
               18.022 * std::pow(e, 5) + 4.8218 * std::pow(e, 6);
    };
    const double target = c * std::sqrt(1.5);
    double lo = 0.0, hi = 1.0;
    for (int k = 0; k < 60; ++k) {
        const double mid = 0.5 * (lo + hi);
        (alpha(mid) > target ? lo : hi) = mid;
    }
    return 0.5 * (lo + hi);
}

template <class Fn>
double timed(Fn&& fn) {
    const auto t0 = std::chrono::steady_clock::now();
    fn();
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

int bending(const options& o) {
    using dim = floe::disk2d<double>;
    using model = floe::model<dim, floe::contact::hertz, floe::bond::parallel_bond, floe::integrate::velocity_verlet>;
    auto spec = floe::scene::paper_specimen(floe::scene::test_kind::bending, o.d);
    spec.speed = o.speed;
    const double thickness = spec.thickness;
    floe::simulation<model> sim{dim{thickness}, floe::contact::hertz{{.restitution = 0.3, .friction = 0.015}},
                                floe::bond::parallel_bond{{.youngs_modulus = 1e9,
                                                           .stiffness_ratio = 2.0,
                                                           .radius_factor = 1.0,
                                                           .tensile_strength = 1e6,
                                                           .shear_strength = 0.0}}};
    spec.material = sim.add_material({920.0, 1e9, 0.3});
    spec.tool_material = sim.add_material({920.0, 1e9, 0.3});
    const auto sp = floe::scene::build_specimen(sim, spec);
    const std::size_t bonds = floe::scene::bond_specimen(sim, sp);
    sim.set_contact_between_bonded(true);
    sim.set_threads(o.threads);
    const double critical = sim.critical_time_step();
    const double dt = floe::scene::paper_time_step(critical);
    sim.set_time_step(dt);

    const auto& p = sim.particles();
    if (!o.export_file.empty()) {
        const auto f = open_out(o.export_file);
        fmt::print(f.get(), "# floe three-point-bending scene, SI units\n");
        fmt::print(f.get(), "# d={:.17g}\n# thickness={:.17g}\n# dt={:.17g}\n# speed={:.17g}\n", o.d, thickness, dt,
                   o.speed);
        fmt::print(f.get(), "# youngs_modulus_bond=1e9\n# stiffness_ratio=2\n# radius_factor=1\n");
        fmt::print(f.get(), "# tensile_strength=1e6\n# shear_strength=1e6\n");
        fmt::print(f.get(), "# density=920\n# youngs_modulus=1e9\n# poisson=0.3\n# restitution=0.3\n# friction=0.015\n");
        fmt::print(f.get(), "# span={:.17g}\n# h={:.17g}\n# rows={}\n# bonds={}\n", sp.spec.span, sp.h, sp.rows, bonds);
        fmt::print(f.get(), "kind,x,y,z,radius,mass,inertia,vx,vy,vz\n");
        const auto kind_of = [&](floe::particle_id id) -> const char* {
            if (std::find(sp.loaded.begin(), sp.loaded.end(), id) != sp.loaded.end()) return "pin";
            if (std::find(sp.fixed.begin(), sp.fixed.end(), id) != sp.fixed.end()) return "support";
            return "beam";
        };
        for (std::size_t i = 0; i < p.size(); ++i) {
            const auto x = p.position(i);
            const auto v = p.velocity(i);
            fmt::print(f.get(), "{},{:.17g},{:.17g},0,{:.17g},{:.17g},{:.17g},{:.17g},{:.17g},0\n", kind_of(p.ids()[i]),
                       x[0], x[1], p.radius()[i], p.mass()[i], p.inertia()[i], v[0], v[1]);
        }
    }

    sim.step(o.warmup);
    const double seconds = timed([&] { sim.step(o.steps); });
    const double pin_force = floe::measure::group_force(p, sp.loaded, 1);
    const double support_force = floe::measure::group_force(p, sp.fixed, 1);
    const double rate = double(bonds) * double(o.steps) / seconds;
    fmt::print("floe scene=bending d={} particles={} bonds={} broken={} threads={} dt={:.6g} warmup={} steps={} "
               "seconds={:.6g} bond_steps_per_s={:.6g} sim_time={:.6g} pin_force={:.6g} support_force={:.6g}\n",
               o.d, p.size(), bonds, sim.breaks().size(), sim.threads(), dt, o.warmup, o.steps, seconds, rate,
               sim.time(), pin_force, support_force);
    return 0;
}

int box(const options& o) {
    using dim = floe::sphere3d<double>;
    using model = floe::model<dim, floe::contact::hertz, floe::bond::no_bond, floe::integrate::velocity_verlet>;
    floe::simulation<model> sim{dim{}};
    sim.add_material({});
    // the scene of bench/dense_pack.hpp's add_dense_pack (walls on, squeeze 0.005)
    floe::scene::granular_box_spec spec;
    spec.per_side = static_cast<std::size_t>(std::max(1LL, std::llround(std::cbrt(double(o.n)))));
    spec.radius = 0.005;
    spec.size_ratio = 1.0;
    spec.gap = 0.0;
    spec.walls = true;
    const std::size_t free = floe::scene::add_granular_box(sim, spec);
    auto& p = sim.particles();
    const double squeeze = 0.005;
    for (int k = 0; k < 3; ++k)
        for (double& c : p.x(k)) c *= 1.0 - squeeze;
    sim.refresh();
    sim.set_threads(o.threads);
    const double dt = sim.set_time_step_fraction(0.2);
    const double skin = 0.1 * 2.0 * spec.radius; // floe's default skin: 0.1 of the mean diameter

    if (!o.export_file.empty()) {
        const auto f = open_out(o.export_file);
        double lo = 1e300, hi = -1e300;
        for (int k = 0; k < 3; ++k)
            for (double c : p.x(k)) {
                lo = std::min(lo, c);
                hi = std::max(hi, c);
            }
        const double margin = 4.0 * spec.radius;
        const auto& mat = p.materials().front();
        // floe's damping in LAMMPS' terms: the Tsuji coefficient, and the tangential factor
        // x_gamma_t = sqrt(S_t / S_n) = sqrt(4 G* / E*) = sqrt(2 (1 - nu) / (2 - nu))
        const double c = 2.0 * sim.contact().damping_ratio();
        const double nu = double(mat.poisson);
        fmt::print(f.get(), "floe dense granular box: {} free, {} wall particles, dt={:.17g}, skin={:.17g}, E={:.17g}, "
                            "nu={:.17g}, mu={:.17g}, lammps_tsuji_e={:.17g}, lammps_x_gamma_t={:.17g}\n\n",
                   free, p.size() - free, dt, skin, double(mat.youngs_modulus), nu, sim.contact().params().friction,
                   tsuji_equivalent(c), std::sqrt(2.0 * (1.0 - nu) / (2.0 - nu)));
        fmt::print(f.get(), "{} atoms\n2 atom types\n\n", p.size());
        for (const char* ax : {"x", "y", "z"})
            fmt::print(f.get(), "{:.17g} {:.17g} {}lo {}hi\n", lo - margin, hi + margin, ax, ax);
        fmt::print(f.get(), "\nAtoms # sphere\n\n");
        const double pi = std::acos(-1.0);
        for (std::size_t i = 0; i < p.size(); ++i) {
            const double r = p.radius()[i];
            // the mass floe uses, as a density of LAMMPS' sphere (4/3 pi r^3)
            const double rho = p.mass()[i] > 0 ? p.mass()[i] / (4.0 / 3.0 * pi * r * r * r) : double(mat.density);
            const int type = p.motions()[i] == floe::motion::free ? 1 : 2;
            fmt::print(f.get(), "{} {} {:.17g} {:.17g} {:.17g} {:.17g} {:.17g}\n", i + 1, type, 2 * r, rho,
                       p.x(0)[i], p.x(1)[i], p.x(2)[i]);
        }
        fmt::print(f.get(), "\nVelocities\n\n");
        for (std::size_t i = 0; i < p.size(); ++i)
            fmt::print(f.get(), "{} {:.17g} {:.17g} {:.17g} 0 0 0\n", i + 1, p.v(0)[i], p.v(1)[i], p.v(2)[i]);
    }

    sim.step(o.warmup);
    const auto builds = sim.neighbors().builds();
    const double seconds = timed([&] { sim.step(o.steps); });
    const double rate = double(free) * double(o.steps) / seconds;
    double ke = 0.0; // translational, as LAMMPS' thermo keyword ke
    for (std::size_t i = 0; i < p.size(); ++i)
        if (p.motions()[i] == floe::motion::free) ke += 0.5 * p.mass()[i] * p.velocity(i).squaredNorm();
    fmt::print("floe scene=box particles={} walls={} contacts={} rebuilds={} threads={} dt={:.6g} warmup={} steps={} "
               "seconds={:.6g} particle_steps_per_s={:.6g} ke={:.6g}\n",
               free, p.size() - free, sim.contact_count(), sim.neighbors().builds() - builds, sim.threads(), dt,
               o.warmup, o.steps, seconds, rate, ke);
    return 0;
}

} // namespace

int main(int argc, char** argv) {
    try {
        const options o = parse(argc, argv);
        return o.scene == "bending" ? bending(o) : box(o);
    } catch (const std::invalid_argument& e) {
        fmt::print(stderr, "error: {}\n", e.what());
        return 2;
    } catch (const std::exception& e) {
        fmt::print(stderr, "error: {}\n", e.what());
        return 3;
    }
}
