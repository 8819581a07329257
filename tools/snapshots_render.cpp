// SPDX-License-Identifier: MIT
/// @file
/// Renders crack-pattern snapshots and the load curve into DIR (argv[1]) and checks the files
/// (examples/common/snapshots.hpp; ctest runs it as tools.snapshots.render where gnuplot is found).
///
/// A three-point bending run of the paper's 2D beam (700 x 70 mm) at d = 20 mm with the pin at
/// 0.05 m/s, 25 times the paper's speed, so that it breaks within a second of wall time; the
/// snapshots are taken at the `snap::moments` of the run (first_break, peak, post_peak, failed).
/// The stress drawn is the bonds' part of the particle stress (a virial sum, contacts left out),
/// which is enough to show the beam's tension and compression sides. Then single frames at
/// t = 0: the 2D compression block (a tall picture) and the 3D beam (a mid-plane slice), and the
/// error paths: an unwritable directory, gnuplot missing, gnuplot failing.
///
/// Checks: every PNG starts with the PNG signature and its IHDR is at least 600 x 600 px; every
/// TAG.dat has one row per drawn particle, every TAG_breaks.dat one row per broken bond at that
/// moment; load_curve.dat has one row per sample and one per mark. Exit 0 when all hold.
#include "common/specimen_snapshots.hpp"

#include <floe/floe.hpp>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <fstream>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace {

template <class Dim>
using model = floe::model<Dim, floe::contact::hertz, floe::bond::parallel_bond>;

int failures = 0;

void expect(bool ok, const std::string& what) {
    if (!ok) {
        ++failures;
        fmt::print(stderr, "FAIL: {}\n", what);
    }
}

/// The bonds' part of each particle's stress: sigma_i = (1/V_i) sum_b l_ib (x) f_ib, l the
/// branch from the centre to the bond's middle and f the bond's force on the particle, tension
/// positive. 2D only: the normal force along n and the shear force along t = z x n.
template <class Sim>
std::vector<snap::stress_tensor> bond_stress(const Sim& sim) {
    const auto& p = sim.particles();
    const auto& b = sim.bonds();
    std::vector<snap::stress_tensor> s(p.size(), snap::stress_tensor{});
    const double h_d = double(p.dimension().thickness);
    for (std::size_t k = 0; k < b.size(); ++k) {
        if (!b.alive()[k]) continue;
        const std::size_t i = b.first()[k], j = b.second()[k];
        const double rx = double(p.x(0)[j] - p.x(0)[i]), ry = double(p.x(1)[j] - p.x(1)[i]);
        const double len = std::hypot(rx, ry), nx = rx / len, ny = ry / len, tx = -ny, ty = nx;
        using fields = floe::bond::parallel_bond::history_fields<2>;
        const double fn = double(b.history(fields::normal)[k]), ft = double(b.history(fields::shear)[k]);
        // l (x) f, the same for both ends: (n L/2) (x) (fn n - ft t)
        const std::array<double, 4> lf{0.5 * len * nx * (fn * nx - ft * tx), 0.5 * len * nx * (fn * ny - ft * ty),
                                       0.5 * len * ny * (fn * nx - ft * tx), 0.5 * len * ny * (fn * ny - ft * ty)};
        for (const std::size_t q : {i, j}) {
            const double r = double(p.radius()[q]), v = std::acos(-1.0) * r * r * h_d;
            s[q][0] += lf[0] / v;
            s[q][1] += lf[1] / v;
            s[q][3] += lf[2] / v;
            s[q][4] += lf[3] / v;
        }
    }
    return s;
}

/// 2D disks as thick as the paper's specimen of `kind` (its thickness does not depend on d).
floe::disk2d<double> paper_disks(floe::scene::test_kind kind) {
    return floe::disk2d<double>{floe::scene::paper_specimen(kind, 0.01).thickness};
}

/// The paper's specimen at diameter d, tools touching, bonded, time step set.
template <class Sim>
floe::scene::specimen build(Sim& sim, floe::scene::test_kind kind, double d, double speed) {
    using S = typename Sim::scalar;
    auto spec = floe::scene::paper_specimen(kind, d);
    spec.speed = speed;
    spec.material = sim.add_material({S(920), S(1e9), S(0.3)});
    spec.tool_material = spec.material;
    auto sp = floe::scene::build_specimen(sim, spec);
    floe::scene::bond_specimen(sim, sp);
    sim.set_contact_between_bonded(true);
    sim.set_time_step(floe::scene::paper_time_step(sim));
    return sp;
}

floe::contact::hertz contact_law() { return floe::contact::hertz{{.restitution = 0.3, .friction = 0.015}}; }
floe::bond::parallel_bond bond_law() {
    return floe::bond::parallel_bond{{.youngs_modulus = 1e9,
                                      .stiffness_ratio = 2.0,
                                      .radius_factor = 1.0,
                                      .tensile_strength = 1e6,
                                      .shear_strength = 0.0}};
}

/// Rows of a gnuplot data file that are neither comments nor blank.
std::size_t data_rows(const std::filesystem::path& file) {
    std::ifstream in(file);
    std::size_t n = 0;
    std::string line;
    while (std::getline(in, line))
        if (line.find_first_not_of(" \t\r") != std::string::npos && line[line.find_first_not_of(" \t\r")] != '#') ++n;
    return n;
}

/// Checks the PNG signature and that the IHDR chunk (the first, by the format) is >= 600 x 600.
void check_png(const std::filesystem::path& file) {
    std::ifstream in(file, std::ios::binary);
    std::array<unsigned char, 24> h{};
    in.read(reinterpret_cast<char*>(h.data()), std::streamsize(h.size()));
    if (!in) {
        expect(false, file.string() + ": missing or shorter than a PNG header");
        return;
    }
    static constexpr std::array<unsigned char, 8> signature{0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
    expect(std::equal(signature.begin(), signature.end(), h.begin()), file.string() + ": no PNG signature");
    expect(h[12] == 'I' && h[13] == 'H' && h[14] == 'D' && h[15] == 'R', file.string() + ": first chunk is not IHDR");
    auto be32 = [&](std::size_t at) {
        return std::uint32_t(h[at]) << 24 | std::uint32_t(h[at + 1]) << 16 | std::uint32_t(h[at + 2]) << 8 |
               std::uint32_t(h[at + 3]);
    };
    const auto w = be32(16), ht = be32(20);
    expect(w >= 600 && ht >= 600, fmt::format("{}: {} x {} px, want at least 600 x 600", file.string(), w, ht));
    fmt::print("{}: {} x {} px\n", file.string(), w, ht);
}

/// What a snapshot drew, to check its files against.
struct drawn {
    std::size_t particles = 0, breaks = 0;
};

void check_snapshot(const std::filesystem::path& dir, const std::string& tag, const drawn& want) {
    for (const char* f : {"_vx.png", "_sxx.png", "_syy.png"}) check_png(dir / (tag + f));
    const auto rows = data_rows(dir / (tag + ".dat")), brk = data_rows(dir / (tag + "_breaks.dat"));
    expect(rows == want.particles, fmt::format("{}.dat: {} particle rows, {} drawn", tag, rows, want.particles));
    expect(brk == want.breaks, fmt::format("{}_breaks.dat: {} rows, {} broken bonds", tag, brk, want.breaks));
}

/// Runs `body`, which must throw std::runtime_error whose message contains each of `words`.
template <class Body>
void expect_error(const std::string& what, std::initializer_list<std::string> words, Body&& body) {
    try {
        body();
        expect(false, what + ": no error");
    } catch (const std::runtime_error& e) {
        const std::string msg = e.what();
        fmt::print("{}: {}\n", what, msg);
        expect(msg.find('\n') == std::string::npos, what + ": the message is not one line");
        for (const auto& w : words) expect(msg.find(w) != std::string::npos, what + ": '" + w + "' not in the message");
    }
}

void set_env(const char* name, const std::optional<std::string>& value) {
    if (value) ::setenv(name, value->c_str(), 1);
    else ::unsetenv(name);
}

} // namespace

/// The moments of a made-up load history: rising, first break, rising on to the peak, falling.
void check_moments() {
    snap::moments m;
    const std::vector<std::pair<double, std::size_t>> samples{{1, 0},   {3, 0},   {2.5, 0}, {4, 1}, {5, 2},
                                                              {4.6, 2}, {4.4, 3}, {6, 4},   {2, 9}};
    const std::vector<std::vector<std::string>> want{{},       {},          {}, {"first_break", "peak"}, {"peak"},
                                                     {},       {"post_peak"}, {}, {}};
    for (std::size_t k = 0; k < samples.size(); ++k) {
        const auto tags = m.after_sample(double(k), samples[k].first, samples[k].second);
        expect(tags == want[k], fmt::format("moments at sample {}: [{}]", k, fmt::join(tags, ", ")));
    }
    expect(m.finished() == std::optional<std::string>("failed") && !m.finished(), "finished: not 'failed' once");
    const std::vector<std::pair<double, std::string>> marks{{3, "first_break"}, {4, "peak"}, {6, "post_peak"}, {8, "failed"}};
    expect(m.marks() == marks, "moments: wrong marks");
    // the load falls at the first break: the maximum came before it, no "peak"
    snap::moments brittle;
    (void)brittle.after_sample(0, 10, 0);
    expect(brittle.after_sample(1, 8, 3) == std::vector<std::string>{"first_break", "post_peak"},
           "brittle moments: not first_break and post_peak together");
}

int main(int argc, char** argv) {
    if (argc != 2) {
        fmt::print(stderr, "usage: {} DIR\n", argv[0]);
        return 2;
    }
    const std::filesystem::path dir = argv[1];
    try {
        check_moments();

        // --- the bending run, snapshots at its moments -----------------------------------------
        floe::simulation<model<floe::disk2d<double>>> sim{paper_disks(floe::scene::test_kind::bending), contact_law(),
                                                          bond_law()};
        const auto sp = build(sim, floe::scene::test_kind::bending, 0.02, 0.05);
        const std::size_t all_drawn = sp.specimen_particles + sp.loaded.size() + sp.fixed.size();
        snap::moments m;
        std::map<std::string, drawn> taken;
        auto shoot = [&](const std::string& tag, double t, double load) {
            const auto stress = bond_stress(sim);
            const auto title = fmt::format("three-point bending, d = 20 mm, pin at 0.05 m/s: {}, t = {:.4f} s, "
                                           "P = {:.0f} N, {} broken bonds",
                                           tag, t, load, sim.breaks().size());
            snap::write_snapshot(sim, std::span<const snap::stress_tensor>(stress), sp, dir, tag, title);
            taken[tag] = {all_drawn, sim.breaks().size()};
        };
        floe::measure::test_options opt;
        opt.max_time = 0.5;
        opt.sample_interval = 1e-5; // fine enough to see the load still rise after the first break
        double last_load = 0.0;
        const auto out = floe::measure::run_specimen_test(sim, sp, opt, [&](double t, double load) {
            last_load = load;
            for (const auto& tag : m.after_sample(t, load, sim.breaks().size())) shoot(tag, t, load);
        });
        if (auto tag = m.finished()) shoot(*tag, sim.time(), last_load);
        fmt::print("bending: {} samples, P_max = {:.0f} N, {} broken bonds, failed: {}{}\n", out.curve.size(),
                   out.result.p_max, sim.breaks().size(), out.failed, out.error.empty() ? "" : ", " + out.error);
        expect(out.failed, "the beam did not fail within the run");
        const auto marks = m.marks();
        const auto curve_png = snap::write_load_curve(out.curve, dir, marks,
                                                      fmt::format("three-point bending, d = 20 mm, pin at 0.05 m/s: "
                                                                  "P_max = {:.0f} N",
                                                                  out.result.p_max));
        check_png(curve_png);
        expect(data_rows(dir / "load_curve.dat") == out.curve.size() + marks.size(),
               "load_curve.dat: not one row per sample and per mark");
        for (const char* tag : {"first_break", "peak", "post_peak", "failed"})
            expect(taken.count(tag) == 1, std::string("no ") + tag + " snapshot");
        expect(marks.size() == taken.size(), "not one mark per snapshot tag");
        for (const auto& [time, tag] : marks) {
            expect(taken.count(tag) == 1, "a mark without a snapshot: " + tag);
            if (taken.count(tag)) check_snapshot(dir, tag, taken[tag]);
        }

        // --- the compression block at the start: a tall picture ----------------------------------
        {
            floe::simulation<model<floe::disk2d<double>>> block{paper_disks(floe::scene::test_kind::compression),
                                                                contact_law(), bond_law()};
            const auto bp = build(block, floe::scene::test_kind::compression, 0.01, 0.002);
            const std::vector<snap::stress_tensor> zero(block.particles().size(), snap::stress_tensor{});
            snap::write_snapshot(block, std::span<const snap::stress_tensor>(zero), bp, dir, "block_start",
                                 "uniaxial compression, d = 10 mm, t = 0 s");
            check_snapshot(dir, "block_start", {bp.specimen_particles + bp.loaded.size() + bp.fixed.size(), 0});
        }

        // --- the 3D beam at the start: the mid-plane slice ------------------------------------
        {
            floe::simulation<model<floe::sphere3d<double>>> beam{floe::sphere3d<double>{}, contact_law(), bond_law()};
            const auto bp = build(beam, floe::scene::test_kind::bending, 0.02, 0.05);
            const auto& p = beam.particles();
            double lo = 1e300, hi = -1e300;
            for (std::size_t n = 0; n < bp.specimen_particles; ++n) {
                const double z = p.x(2)[p.index_of(floe::particle_id(bp.first_specimen + n))];
                lo = std::min(lo, z);
                hi = std::max(hi, z);
            }
            double z_s = lo; // the layer nearest the mid-plane
            for (std::size_t n = 0; n < bp.specimen_particles; ++n) {
                const double z = p.x(2)[p.index_of(floe::particle_id(bp.first_specimen + n))];
                if (std::abs(z - 0.5 * (lo + hi)) < std::abs(z_s - 0.5 * (lo + hi))) z_s = z;
            }
            std::size_t in_slice = 0;
            auto count = [&](floe::particle_id id) { in_slice += std::abs(p.x(2)[p.index_of(id)] - z_s) < 0.01; };
            for (std::size_t n = 0; n < bp.specimen_particles; ++n) count(floe::particle_id(bp.first_specimen + n));
            for (const auto id : bp.loaded) count(id);
            for (const auto id : bp.fixed) count(id);
            std::vector<snap::stress_tensor> s(p.size(), snap::stress_tensor{});
            for (std::size_t k = 0; k < p.size(); ++k) {
                s[k][0] = p.x(0)[k] * 1e6;
                s[k][4] = -p.x(1)[k] * 1e6;
            }
            snap::write_snapshot(beam, std::span<const snap::stress_tensor>(s), bp, dir, "beam3d_start",
                                 "three-point bending, 3D, d = 20 mm, t = 0 s, stress made up");
            expect(in_slice > 0 && in_slice < p.size(), "the 3D slice is empty or everything");
            check_snapshot(dir, "beam3d_start", {in_slice, 0});
        }

        // --- errors ----------------------------------------------------------------------------
        const auto stress = bond_stress(sim);
        const std::span<const snap::stress_tensor> st(stress);
        const auto blocked = dir / "load_curve.png" / "sub"; // under a regular file
        expect_error("unwritable directory", {blocked.string()},
                     [&] { snap::write_snapshot(sim, st, sp, blocked, "x", "x"); });
        const char* env = std::getenv("FLOE_GNUPLOT");
        const std::optional<std::string> saved = env ? std::optional<std::string>(env) : std::nullopt;
        set_env("FLOE_GNUPLOT", "/nonexistent/gnuplot");
        expect_error("gnuplot missing", {"/nonexistent/gnuplot", (dir / "missing.gp").string()},
                     [&] { snap::write_snapshot(sim, st, sp, dir, "missing", "x"); });
        set_env("FLOE_GNUPLOT", "false");
        expect_error("gnuplot failing", {"false", (dir / "load_curve.gp").string(), "exit status 1"},
                     [&] { snap::write_load_curve(out.curve, dir, marks, "x"); });
        set_env("FLOE_GNUPLOT", saved);
        for (const char* f : {"missing.dat", "missing_breaks.dat", "missing.gp", "missing.gp.log"})
            std::filesystem::remove(dir / f);
        snap::write_load_curve(out.curve, dir, marks, fmt::format("three-point bending, d = 20 mm, pin at 0.05 m/s: "
                                                                  "P_max = {:.0f} N",
                                                                  out.result.p_max));
    } catch (const std::exception& e) {
        fmt::print(stderr, "FAIL: {}\n", e.what());
        return 1;
    }
    if (failures > 0) return 1;
    fmt::print("all snapshot files check out\n");
    return 0;
}
