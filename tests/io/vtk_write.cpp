// SPDX-License-Identifier: MIT
/// @file
/// Writes a two-frame vtk_series of a small bonded 2D lattice pulled apart until bonds break,
/// into the directory argv[1], with `expected.txt` beside it: the counts and a few values
/// worked out from the simulation's state (not from the writer), at full precision, for
/// tests/io/vtk_readback.py to compare with what VTK's reader finds in the files.
///
/// expected.txt: one entry a line, `key value...`, doubles with 17 significant digits.
#include <floe/floe.hpp>
#include <floe/io/vtk.hpp>
#include <floe/measure/particle_stress.hpp>

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

namespace {

using sim_type =
    floe::simulation<floe::model<floe::disk2d<double>, floe::contact::hertz, floe::bond::parallel_bond>>;

constexpr double d = 0.01; // m

/// 4 rows of 8 disks, bonded; the left column fixed, the right one driven outwards.
sim_type pulled_lattice() {
    floe::bond::parallel_bond::parameters bp;
    bp.tensile_strength = 2e5;
    sim_type sim(floe::disk2d<double>(0.07), floe::contact::hertz(), floe::bond::parallel_bond(bp));
    sim.add_material({});
    const auto sites = floe::scene::hex_sites(4, 8, 1, d);
    double x_max = 0.0;
    for (const auto& s : sites) x_max = std::max(x_max, s.x);
    for (const auto& s : sites) {
        floe::particle_spec<floe::disk2d<double>> p;
        p.position = floe::vec2<double>(s.x, s.y);
        p.radius = d / 2;
        if (s.x < d) p.motion = floe::motion::fixed;
        if (s.x > x_max - d / 4) {
            p.motion = floe::motion::driven;
            p.velocity = floe::vec2<double>(0.2, 0.02);
            p.angular_velocity[0] = 3.0;
        }
        sim.add_particle(p);
    }
    floe::scene::bond_touching(sim);
    sim.set_time_step_fraction(0.3);
    return sim;
}

void line(std::FILE* f, const std::string& key, const std::vector<double>& values) {
    fmt::print(f, "{}", key);
    for (double v : values) fmt::print(f, " {:.17g}", v);
    fmt::print(f, "\n");
}

/// The entries of particle i: id, radius, velocity, angular_velocity, force, stress, motion.
void particle_entries(std::FILE* f, const sim_type& sim, const std::vector<floe::measure::stress_tensor>& sigma,
                      std::size_t i) {
    const auto& p = sim.particles();
    const std::string k = fmt::format("particle {} ", i);
    line(f, k + "id", {double(p.ids()[i])});
    line(f, k + "radius", {p.radius()[i]});
    line(f, k + "velocity", {p.v(0)[i], p.v(1)[i], 0.0});
    line(f, k + "angular_velocity", {0.0, 0.0, p.omega(0)[i]});
    line(f, k + "force", {p.f(0)[i], p.f(1)[i], 0.0});
    line(f, k + "stress", std::vector<double>(sigma[i].begin(), sigma[i].end()));
    line(f, k + "motion", {double(static_cast<int>(p.motions()[i]))});
}

/// The entries of bond b: intact, normal_force, shear_force, moment, utilisation (the larger
/// of sigma_max / sigma_b = (F_n / S_b + |M| R_b / I) / sigma_b and tau_max / tau_b =
/// (|F_t| / S_b) / tau_b).
void bond_entries(std::FILE* f, const sim_type& sim, std::size_t b) {
    const auto& bs = sim.bonds();
    const std::string k = fmt::format("bond {} ", b);
    const bool intact = bs.alive()[b] != 0;
    using pb = floe::bond::parallel_bond;
    using F = pb::history_fields<2>;
    const double fn = intact ? bs.history(F::normal)[b] : 0.0;
    const double ft = intact ? std::abs(bs.history(F::shear)[b]) : 0.0;
    const double m = intact ? std::abs(bs.history(F::moment)[b]) : 0.0;
    const double area = bs.constant(pb::area)[b];
    const double sigma = (fn / area + m / bs.constant(pb::bend_modulus)[b]) / bs.constant(pb::sigma_max)[b];
    const double tau = (ft / area) / bs.constant(pb::tau_max)[b];
    line(f, k + "intact", {intact ? 1.0 : 0.0});
    line(f, k + "normal_force", {fn});
    line(f, k + "shear_force", {ft});
    line(f, k + "moment", {m});
    line(f, k + "utilisation", {intact ? std::max(sigma, tau) : 0.0});
}

} // namespace

int main(int argc, char** argv) try {
    if (argc != 2) {
        std::fprintf(stderr, "usage: %s <output directory>\n", argv[0]);
        return 2;
    }
    const std::filesystem::path dir = argv[1];
    auto sim = pulled_lattice();
    floe::io::vtk_series series(dir, "lattice");
    sim.step(2);
    if (!sim.breaks().empty()) {
        std::fprintf(stderr, "a bond broke before the first frame\n");
        return 1;
    }
    series.write(sim);
    const double t0 = sim.time();
    for (int k = 0; k < 1000 && sim.breaks().empty(); ++k) sim.step(5);
    if (sim.breaks().empty()) {
        std::fprintf(stderr, "no bond broke\n");
        return 1;
    }
    sim.step(5);
    series.write(sim);

    const auto& bs = sim.bonds();
    std::size_t broken = bs.size(), loaded = bs.size();
    for (std::size_t b = 0; b < bs.size(); ++b) {
        if (!bs.alive()[b] && broken == bs.size()) broken = b;
        if (!bs.alive()[b]) continue;
        const auto fn = bs.history(floe::bond::parallel_bond::history_fields<2>::normal);
        if (loaded == bs.size() || std::abs(fn[b]) > std::abs(fn[loaded])) loaded = b;
    }
    if (broken == bs.size() || loaded == bs.size()) {
        std::fprintf(stderr, "need a broken and an intact bond\n");
        return 1;
    }

    const auto path = (dir / "expected.txt").string();
    std::unique_ptr<std::FILE, int (*)(std::FILE*)> f(std::fopen(path.c_str(), "w"), &std::fclose);
    if (!f) throw std::runtime_error("cannot write " + path);
    fmt::print(f.get(), "collection lattice.pvd\n");
    fmt::print(f.get(), "frames 2\n");
    line(f.get(), "times", {t0, sim.time()});
    fmt::print(f.get(), "particles_file lattice_particles_000001.vtp\n");
    fmt::print(f.get(), "bonds_file lattice_bonds_000001.vtp\n");
    fmt::print(f.get(), "points {}\nverts {}\nlines {}\nintact {}\n", sim.particles().size(), sim.particles().size(),
               bs.size(), bs.intact());
    const auto sigma = floe::measure::particle_stress(sim);
    for (std::size_t i : {std::size_t(0), std::size_t(5), sim.particles().size() - 1})
        particle_entries(f.get(), sim, sigma, i);
    bond_entries(f.get(), sim, broken);
    bond_entries(f.get(), sim, loaded);
    fmt::print(f.get(), "first_point {:.17g} {:.17g} 0\n", sim.particles().x(0)[0], sim.particles().x(1)[0]);
    if (std::ferror(f.get()) || std::fclose(f.release()) != 0) throw std::runtime_error("error writing " + path);
    fmt::print("wrote 2 frames to {} ({} of {} bonds intact, t = {:.6g} s)\n", dir.string(), bs.intact(), bs.size(),
               sim.time());
    return 0;
} catch (const std::exception& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 1;
}
