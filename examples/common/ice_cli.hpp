// SPDX-License-Identifier: MIT
// The command line and the printout of the ice_structure example: its options with their
// defaults (the 2D validation case of docs/ice-structure.md), the checked parameters, the
// record of a run and its text and JSON report, and what a run writes besides (checkpoints
// with the record, ParaView frames, pictures of the sheet and of the load). Exit codes as the
// other examples (guarded_main.hpp): 0 a result, 2 bad input, 3 the run failed, 4 the ice never
// reached the structure within --max-time (no load to report), 130 stopped by SIGINT or SIGTERM
// (the checkpoint written).
#pragma once

#include "guarded_main.hpp"
#include "scene_size.hpp"
#include "snapshots.hpp"
#include "specimen_cli.hpp"

#include <floe/io/break_log.hpp>
#include <floe/io/checkpoint.hpp>
#include <floe/io/json.hpp>
#include <floe/io/vtk.hpp>
#include <floe/measure/ice_sheet.hpp>
#include <floe/measure/particle_stress.hpp>

#include <fmt/format.h>

#include <array>
#include <cmath>
#include <csignal>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <numbers>
#include <optional>
#include <stdexcept>
#include <string>
#include <system_error>
#include <utility>
#include <vector>

namespace ice {

/// The options of ice_structure with their defaults.
inline std::map<std::string, cli::option> option_table() {
    return {
        {"h-ice", {"0.5", "ice thickness h_i, m"}},
        {"length", {"30", "ice sheet length L, m"}},
        {"width", {"1", "3D: sheet width across the structure, m (2D: loads are per metre)"}},
        {"d", {"0.125", "particle diameter, m"}},
        {"angle", {"45", "structure slope alpha to the horizontal, degrees, in (0, 90)"}},
        {"mu-structure", {"0.1", "ice-structure friction mu_s"}},
        {"mu", {"0.1", "ice-ice friction"}},
        {"e", {"0.3", "coefficient of restitution (ice-ice and ice-structure)"}},
        {"speed", {"0.5", "structure speed towards the ice, m/s"}},
        {"gap", {"0.02", "gap between the ice's front and the structure at the start, m"}},
        {"E", {"2e9", "ice Young's modulus E (the lattice's, through floe's bending ratios), Pa"}},
        {"sigma-f", {"0.6e6", "ice flexural strength sigma_f, Pa"}},
        {"nu", {"0.3", "Poisson ratio of ice"}},
        {"rho-i", {"900", "ice density, kg/m^3"}},
        {"rho-w", {"1025", "water density, kg/m^3"}},
        {"drag-form", {"0.5", "water form drag C_f on the submerged frontal area"}},
        {"drag-skin", {"5.5e-3", "water skin drag C_w on the plan area"}},
        {"drag-heave", {"1", "water heave drag C_v on the plan area"}},
        {"dim", {"2", "2: a vertical section (disks 1 m thick); 3: spheres"}},
        {"dt-factor", {"0.4", "time step as a fraction of the stable one"}},
        {"sample", {"0.002", "load sample interval, s of simulated time"}},
        {"window", {"0.05", "the peak loads are of the load averaged over this window, s (the raw peaks too)"}},
        {"max-time", {"8", "simulated time, s"}},
        {"threads", {"0", "threads for the step (0: every core; results do not depend on it)"}},
        {"force-size", {"0", "build a sheet that looks too big for this machine's memory", true}},
        {"csv", {"", "write the load record (t, F_x, F_y per unit width, broken bonds, pieces) to this CSV file"}},
        {"break-log", {"", "write every broken bond to this CSV file"}},
        {"vtk", {"", "write ParaView files (particles and bonds as .vtp, a .pvd series) into this directory"}},
        {"png", {"", "draw the sheet at each crack and at the end (sigma_xx, broken bonds, structure, water line) and "
                     "the load against time as PNG into this directory (gnuplot)"}},
        {"checkpoint", {"", "write the complete state to this file every --checkpoint-every samples and at the end"}},
        {"restart", {"", "resume the run of this checkpoint (its options; outputs, --threads and --max-time may change)"}},
        {"every", {"100", "samples (--sample s each) between VTK frames and between checkpoints"}},
        {"vtk-every", {"0", "samples between VTK frames (0: --every)"}},
        {"checkpoint-every", {"0", "samples between checkpoints (0: --every)"}},
        {"config", {"", "read options from this JSON file (keys as the options); the command line overrides it"}},
        {"json", {"0", "print one JSON object with the results on stdout", true}},
        {"quiet", {"0", "no progress bar", true}},
        {"help", {"0", "this help", true}},
    };
}

/// The checked parameters of a run.
struct params {
    double h_ice, length, width, d, angle_deg, mu_structure, mu, e, speed, gap;
    double youngs, sigma_f, nu, rho_i, rho_w, drag_form, drag_skin, drag_heave;
    int dim;
    double dt_factor, sample, window, max_time;
    unsigned threads;
    [[nodiscard]] double angle() const noexcept { return angle_deg * std::numbers::pi / 180.0; }
};

inline params to_params(const cli::options& o) {
    params p{};
    p.h_ice = o.num("h-ice");
    p.length = o.num("length");
    p.width = o.num("width");
    p.d = o.num("d");
    p.angle_deg = o.num("angle");
    if (!(p.angle_deg < 90.0)) throw cli::usage_error(fmt::format("--angle must be in (0, 90) degrees, got {}", o.str("angle")));
    p.mu_structure = o.num("mu-structure", false, true);
    p.mu = o.num("mu", false, true);
    p.e = o.num("e");
    if (p.e > 1.0) throw cli::usage_error(fmt::format("--e must be in (0, 1], got {}", o.str("e")));
    p.speed = o.num("speed");
    p.gap = o.num("gap", false, true);
    p.youngs = o.num("E");
    p.sigma_f = o.num("sigma-f");
    p.nu = o.num("nu", false, true);
    p.rho_i = o.num("rho-i");
    p.rho_w = o.num("rho-w");
    if (!(p.rho_i < p.rho_w))
        throw cli::usage_error(fmt::format("--rho-i {} is not below --rho-w {}: the ice would not float", o.str("rho-i"),
                                           o.str("rho-w")));
    p.drag_form = o.num("drag-form", false, true);
    p.drag_skin = o.num("drag-skin", false, true);
    p.drag_heave = o.num("drag-heave", false, true);
    const double dim = o.num("dim");
    if (dim != 2.0 && dim != 3.0) throw cli::usage_error(fmt::format("--dim must be 2 or 3, got {}", o.str("dim")));
    p.dim = int(dim);
    p.dt_factor = o.num("dt-factor");
    if (p.dt_factor > 1.0) throw cli::usage_error(fmt::format("--dt-factor must be at most 1, got {}", o.str("dt-factor")));
    p.sample = o.num("sample");
    p.window = o.num("window", false, true);
    p.max_time = o.num("max-time");
    if (p.sample > p.max_time) throw cli::usage_error("--sample is longer than --max-time");
    const double threads = o.num("threads", false, true);
    if (threads != std::floor(threads) || threads > 4096) throw cli::usage_error("--threads must be a whole number");
    p.threads = unsigned(threads);
    // a mistyped size is refused with its numbers before anything is built
    if (!o.flag("force-size")) {
        const double per_row = std::max(2.0, std::round(p.length / p.d));
        const double through = double(p.dim == 2 ? floe::scene::rows_for_height(p.h_ice, p.d)
                                                 : floe::scene::layers_for_thickness(p.h_ice, p.d));
        const double across = p.dim == 2 ? 1.0 : double(floe::scene::rows_for_height(p.width, p.d));
        run::scene_size s;
        s.particles = per_row * through * across;
        s.bonds = s.particles * (p.dim == 2 ? 3.0 : 6.0);
        s.bytes = s.particles * (p.dim == 3 ? run::bytes_per_particle_3d : run::bytes_per_particle_2d);
        run::require_fits(s, run::machine_memory(),
                          fmt::format("--d {:g} with a {:g} m sheet {:g} m thick{}", p.d, p.length, p.h_ice,
                                      p.dim == 3 ? fmt::format(" and {:g} m wide in 3D", p.width) : ""));
    }
    return p;
}

/// One sample of the load record (per unit width).
struct sample {
    double t, fx, fy;
    std::size_t broken, pieces;
};

/// A through-thickness crack: the sheet's front moved back to `front` at time t.
struct crack {
    double t;
    double front;           ///< x of the sheet's new front edge, m
    double breaking_length; ///< from the structure's waterline contact to the new front, m
    std::size_t lost;       ///< particles that left the sheet
};

/// What the run measures as it goes, sample by sample: kept in its checkpoints beside the
/// simulation, so that a resumed run reports the whole run.
struct run_history {
    std::vector<sample> record;
    std::vector<crack> cracks;
    double first_contact = -1.0; ///< s, -1: never
    std::size_t sheet_size = 0;  ///< particles of the piece with the far end at the last sample

    /// For checkpoints (io/checkpoint.hpp), in this order.
    template <class Archive>
    void serialize(Archive& ar) {
        ar(record)(cracks)(first_contact)(sheet_size);
    }
};

/// What a run measured, with the closed-form references of docs/ice-structure.md.
struct report {
    params in;
    std::size_t particles = 0, bonds = 0, rows = 0;
    double h = 0, h_over_d = 0, e_b = 0, sigma_b = 0, dt = 0;
    double wall = 0; ///< s of wall time of this process's part of the run
    run_history history;
    std::vector<floe::bond::break_record> breaks;
    double peak_fx = 0, mean_fx = 0, peak_fy = 0, mean_fy = 0, period = 0;
    double raw_peak_fx = 0, raw_peak_fy = 0;   ///< of the samples themselves
    double step_peak_fx = 0, step_peak_fy = 0; ///< of every force evaluation (the walls' statistics)
    double croasdale = 0, breaking_length_theory = 0;
    bool interrupted = false;       ///< stopped by SIGINT or SIGTERM
    bool resumed = false;           ///< started from a --restart checkpoint
    std::string checkpoint_written; ///< the last checkpoint written ("": none)
};

/// Croasdale's 2D breaking load per width (Croasdale 1980; ISO 19906 A.8.2.4.4.2),
/// H_B = 0.68 xi sigma_f (rho_w g h^5 / E)^(1/4), xi = (sin a + mu cos a) / (cos a - mu sin a), N/m.
[[nodiscard]] inline double croasdale_breaking(double alpha, double mu, double sigma_f, double rho_w, double h, double e) {
    const double xi = (std::sin(alpha) + mu * std::cos(alpha)) / (std::cos(alpha) - mu * std::sin(alpha));
    return 0.68 * xi * sigma_f * std::pow(rho_w * 9.81 * std::pow(h, 5) / e, 0.25);
}

/// pi / (4 beta) of a floating beam, beta = (rho_w g / (4 E h^3 / 12))^(1/4), m.
[[nodiscard]] inline double breaking_length(double rho_w, double h, double e) {
    const double beta = std::pow(rho_w * 9.81 / (4.0 * e * h * h * h / 12.0), 0.25);
    return std::numbers::pi / (4.0 * beta);
}

/// The peak (of the load averaged over --window) and mean loads after the first contact, and
/// the dominant period of F_x. The vertical load on a slope that lifts the ice points down:
/// its peak is the largest downward load, reported positive.
inline void analyse(report& r) {
    std::vector<double> fx, fy;
    for (const auto& s : r.history.record) {
        if (r.history.first_contact < 0.0 || s.t < r.history.first_contact) continue;
        fx.push_back(s.fx);
        fy.push_back(-s.fy);
    }
    const std::size_t n = fx.size();
    const std::size_t w = std::max<std::size_t>(1, std::size_t(std::llround(r.in.window / r.in.sample)));
    double sx = 0, sy = 0, wx = 0, wy = 0;
    for (std::size_t k = 0; k < n; ++k) {
        r.raw_peak_fx = std::max(r.raw_peak_fx, fx[k]);
        r.raw_peak_fy = std::max(r.raw_peak_fy, fy[k]);
        sx += fx[k], sy += fy[k];
        wx += fx[k], wy += fy[k];
        if (k >= w) wx -= fx[k - w], wy -= fy[k - w];
        if (k + 1 >= w || k + 1 == n) {
            const double m = double(std::min(w, k + 1));
            r.peak_fx = std::max(r.peak_fx, wx / m);
            r.peak_fy = std::max(r.peak_fy, wy / m);
        }
    }
    if (n) r.mean_fx = sx / double(n), r.mean_fy = sy / double(n);
    // at most 4096 points for the O(n^2) transform
    const std::size_t step = std::max<std::size_t>(1, (fx.size() + 4095) / 4096);
    std::vector<double> thin;
    for (std::size_t k = 0; k < fx.size(); k += step) thin.push_back(fx[k]);
    r.period = floe::measure::dominant_period(thin, r.in.sample * double(step));
}

inline void write_csv(const std::string& path, const report& r) {
    std::ofstream out(path);
    if (!out) throw std::runtime_error("cannot write " + path);
    out << "t_s,Fx_N_per_m,Fy_N_per_m,broken_bonds,pieces\n";
    for (const auto& s : r.history.record) out << fmt::format("{:.6g},{:.6g},{:.6g},{},{}\n", s.t, s.fx, s.fy, s.broken, s.pieces);
}

inline int print_report(const report& r, bool json) {
    const auto& record = r.history.record;
    const auto& cracks = r.history.cracks;
    if (r.history.first_contact < 0.0) {
        fmt::print(stderr, "error: the ice did not reach the structure within --max-time {} s (gap {} m at {} m/s): no load\n",
                   r.in.max_time, r.in.gap, r.in.speed);
        return 4;
    }
    const double mean_l = [&] {
        double s = 0;
        for (const auto& c : cracks) s += c.breaking_length;
        return cracks.empty() ? 0.0 : s / double(cracks.size());
    }();
    if (json) {
        std::string list = "[";
        for (std::size_t k = 0; k < cracks.size(); ++k) {
            floe::io::json_object c;
            c.add("t", cracks[k].t).add("breaking_length", cracks[k].breaking_length).add("particles", cracks[k].lost);
            if (k) list += ',';
            list += c.str();
        }
        list += "]";
        floe::io::json_object j;
        j.add("dim", r.in.dim)
            .add("h_ice", r.h)
            .add("d", r.in.d)
            .add("h_over_d", r.h_over_d)
            .add("particles", r.particles)
            .add("bonds", r.bonds)
            .add("E_b", r.e_b)
            .add("sigma_b", r.sigma_b)
            .add("angle", r.in.angle_deg)
            .add("speed", r.in.speed)
            .add("dt", r.dt)
            .add("simulated", record.empty() ? 0.0 : record.back().t)
            .add("wall_seconds", r.wall)
            .add("window", r.in.window)
            .add("peak_Fx", r.peak_fx)
            .add("raw_peak_Fx", r.raw_peak_fx)
            .add("step_peak_Fx", r.step_peak_fx)
            .add("mean_Fx", r.mean_fx)
            .add("peak_Fy", r.peak_fy)
            .add("raw_peak_Fy", r.raw_peak_fy)
            .add("step_peak_Fy", r.step_peak_fy)
            .add("mean_Fy", r.mean_fy)
            .add("period", r.period)
            .add("broken_bonds", r.breaks.size())
            .add("pieces", record.empty() ? std::size_t(0) : record.back().pieces)
            .raw("cracks", list)
            .add("mean_breaking_length", mean_l)
            .add("first_breaking_length", cracks.empty() ? std::nan("") : cracks.front().breaking_length)
            .add("croasdale_H_B", r.croasdale)
            .add("peak_over_H_B", r.croasdale > 0 ? r.peak_fx / r.croasdale : std::nan(""))
            .add("breaking_length_theory", r.breaking_length_theory);
        fmt::print("{}\n", j.str());
        return 0;
    }
    fmt::print("ice {:.3g} m (h/d = {:.2f}, {} {}, {} particles, {} bonds) against a {:g} degree slope at {:g} m/s\n", r.h,
               r.h_over_d, r.rows, r.in.dim == 3 ? "layers" : "rows", r.particles, r.bonds, r.in.angle_deg, r.in.speed);
    fmt::print("  E_b = {:.4g} Pa, sigma_b = {:.4g} Pa (E = {:.4g}, sigma_f = {:.4g} by floe's bending ratios), dt = {:.3g} s\n",
               r.e_b, r.sigma_b, r.in.youngs, r.in.sigma_f, r.dt);
    fmt::print("  horizontal load: peak {:.4g} N/m over {:g} s ({:.4g} raw, {:.4g} at any step), mean {:.4g} N/m; "
               "Croasdale H_B = {:.4g} N/m (peak / H_B = {:.2f})\n",
               r.peak_fx, r.in.window, r.raw_peak_fx, r.step_peak_fx, r.mean_fx, r.croasdale,
               r.croasdale > 0 ? r.peak_fx / r.croasdale : 0.0);
    fmt::print("  vertical load (down): peak {:.4g} N/m over {:g} s ({:.4g} raw, {:.4g} at any step), mean {:.4g} N/m\n",
               r.peak_fy, r.in.window, r.raw_peak_fy, r.step_peak_fy, r.mean_fy);
    fmt::print("  cracks through the sheet: {}; mean breaking length {:.3g} m (pi / (4 beta) = {:.3g} m)\n", cracks.size(),
               mean_l, r.breaking_length_theory);
    for (const auto& c : cracks)
        fmt::print("    t = {:7.3f} s  breaking length {:6.3f} m  ({} particles)\n", c.t, c.breaking_length, c.lost);
    fmt::print("  dominant load period {:.3g} s; {} broken bonds, {} pieces; {:.1f} s wall{}\n", r.period, r.breaks.size(),
               record.empty() ? std::size_t(0) : record.back().pieces, r.wall,
               r.resumed ? " (this part of the run: resumed from a checkpoint)" : "");
    return 0;
}

// --- what a run writes besides its report --------------------------------------------------

/// The outputs of a run and where it starts from. Intervals count load samples (--sample s of
/// simulated time each), from the run's start: a resumed run writes at the same samples.
struct outputs {
    std::string checkpoint;  ///< written every `checkpoint_every` samples and at the end ("": only on a stop request)
    std::size_t checkpoint_every = 100;
    std::string interrupted_checkpoint = "interrupted.ckpt"; ///< where a stop request writes without `checkpoint`
    std::string restart;     ///< checkpoint to resume from ("": a new run)
    std::string note;        ///< kept in each checkpoint: the options of the run
    std::string vtk_dir;     ///< ParaView series (io/vtk.hpp) ("": none)
    std::size_t vtk_every = 100;
    std::string png_dir;     ///< pictures at each crack and at the end, the load against time ("": none)
    const volatile std::sig_atomic_t* stop = nullptr; ///< set by a signal: stop after this sample
};

/// A directory an output writes into, created now: one that cannot be is bad input, refused
/// before the run.
inline void require_directory(const std::string& option, const std::string& dir) {
    std::error_code ec;
    std::filesystem::create_directories(dir, ec);
    if (ec || !std::filesystem::is_directory(dir, ec))
        throw cli::usage_error(fmt::format("--{}: cannot create the directory {}{}", option, dir,
                                           ec ? ": " + ec.message() : std::string(": not a directory")));
}

inline outputs to_outputs(const cli::options& o) {
    outputs out;
    out.checkpoint = o.str("checkpoint");
    out.restart = o.str("restart");
    const std::size_t every = cli::samples_option(o, "every");
    if (every == 0) throw cli::usage_error("--every must be at least 1");
    const std::size_t ck = cli::samples_option(o, "checkpoint-every"), vtk = cli::samples_option(o, "vtk-every");
    out.checkpoint_every = ck > 0 ? ck : every;
    out.vtk_every = vtk > 0 ? vtk : every;
    out.note = o.run_note();
    out.vtk_dir = o.str("vtk");
    out.png_dir = o.str("png");
    if (!out.vtk_dir.empty()) require_directory("vtk", out.vtk_dir);
    if (!out.png_dir.empty()) {
        require_directory("png", out.png_dir);
        try {
            snap::require_gnuplot();
        } catch (const std::runtime_error& e) {
            throw cli::usage_error(fmt::format("--png: {}", e.what()));
        }
    }
    if (!out.checkpoint.empty()) {
        const auto parent = std::filesystem::absolute(out.checkpoint).parent_path();
        std::error_code ec;
        if (!std::filesystem::is_directory(parent, ec))
            throw cli::usage_error(fmt::format("--checkpoint: {} is not a directory", parent.string()));
    }
    out.stop = &cli::stop_requested;
    return out;
}

/// What the pictures draw besides the ice: the slope, its waterline point at x0 at t = 0
/// moving at -speed, the fixed wall behind the sheet at x = back, both from `low` to `high`
/// (m, up), the water line, and the magnified window, `detail` m ahead of the slope.
struct structure_lines {
    double x0 = 0, speed = 0, angle = 0, back = 0, low = 0, high = 0, detail = 0;
    std::string title; ///< the run, above each picture
};

/// The sheet now as DIR/TAG_sxx.png (snap::render): the particles coloured by sigma_xx (the
/// Love-Weber stress, measure::particle_stress), the broken bonds as crosses, the slope and the
/// wall behind the sheet as lines, the water line dashed; in metres, x along the sheet and up.
/// In 3D the row of spheres nearest the middle of the width (|y - y_s| < d/2) with the broken
/// bonds of all rows. Throws as snap::render.
template <class Sim>
std::vector<std::filesystem::path> write_sheet_snapshot(const Sim& sim, const structure_lines& v, double d,
                                                        const std::filesystem::path& dir, const std::string& tag,
                                                        const std::string& title) {
    constexpr int D = Sim::dim, up = D - 1;
    const auto& p = sim.particles();
    const auto stress = floe::measure::particle_stress(sim);
    double y_slice = 0.0;
    if constexpr (D == 3) {
        double lo = std::numeric_limits<double>::infinity(), hi = -lo;
        for (std::size_t k = 0; k < p.size(); ++k) lo = std::min(lo, double(p.x(1)[k])), hi = std::max(hi, double(p.x(1)[k]));
        y_slice = lo;
        for (std::size_t k = 0; k < p.size(); ++k)
            if (std::abs(double(p.x(1)[k]) - 0.5 * (lo + hi)) < std::abs(y_slice - 0.5 * (lo + hi))) y_slice = double(p.x(1)[k]);
    }
    snap::picture pic;
    for (std::size_t k = 0; k < p.size(); ++k) {
        if (D == 3 && !(std::abs(double(p.x(1)[k]) - y_slice) < 0.5 * d)) continue;
        pic.body.push_back({double(p.x(0)[k]), double(p.x(up)[k]), double(p.radius()[k]), double(p.v(0)[k]),
                            stress[k][0], stress[k][std::size_t(4 * up)]});
    }
    for (const auto& b : sim.breaks()) pic.breaks.push_back({b.position[0], b.position[std::size_t(up)]});
    // the walls are unbounded: their lines span the picture's height, at least low to high
    const double x_slope = v.x0 - v.speed * sim.time(), cot = 1.0 / std::tan(v.angle);
    double x_lo = std::numeric_limits<double>::infinity(), low = v.low, high = v.high;
    for (const auto& b : pic.body) {
        x_lo = std::min(x_lo, b[0] - b[2]);
        low = std::min(low, b[1] - b[2] - d);
        high = std::max(high, b[1] + b[2] + d);
    }
    pic.lines = {{{{x_lo, 0.0}, {x_slope, 0.0}}, "lw 1.5 dt 2 lc rgb \"#1f78b4\""},
                 {{{x_slope + low * cot, low}, {x_slope + high * cot, high}}, "lw 3 lc rgb \"black\""},
                 {{{v.back, low}, {v.back, high}}, "lw 2 lc rgb \"grey40\""}};
    pic.d = d;
    pic.unit = snap::metres;
    pic.vertical = D == 3 ? "z" : "y";
    pic.title = title;
    pic.legend = fmt::format("{}black: the structure; grey: the wall behind the sheet; dashed: the water line; "
                             "×: broken bonds{} ({})",
                             D == 3 ? fmt::format("the row |y - {:.2f} m| < d/2; ", y_slice) : "",
                             D == 3 ? " of all rows" : "", sim.breaks().size());
    pic.dat_comment = fmt::format("# the ice ({} particles)\n# x (m) {} (m) r (m) vx (m/s) sigma_xx (Pa) sigma_{} (Pa)\n",
                                  pic.body.size(), pic.vertical, D == 3 ? "zz" : "yy");
    pic.breaks_comment = fmt::format("# centre of each broken bond, in the order they broke ({})\n# x (m) {} (m)\n",
                                     sim.breaks().size(), pic.vertical);
    pic.detail = std::array<double, 2>{x_slope - v.detail, x_slope + 0.2 * v.detail};
    pic.colourings = {snap::by_sxx};
    return snap::render(pic, dir, tag);
}

/// Writes DIR/load.csv (as --csv), DIR/load.gp, and renders DIR/load.png: the horizontal load
/// on the slope per unit width against time, Croasdale's H_B dashed, the cracks as points on
/// the load, the broken bonds on the right axis. Throws as snap::render.
inline std::filesystem::path write_load_plot(const report& r, const std::filesystem::path& dir, const std::string& title) {
    snap::detail::prepare_dir(dir);
    write_csv((dir / "load.csv").string(), r);
    std::string gp = fmt::format("# {}\n", title) + snap::detail::terminal(1200, 700, 16);
    gp += "set output \"load.png\"\n";
    gp += fmt::format("set title {} noenhanced\n", snap::detail::gp_string(title));
    gp += "set datafile separator \",\"\nset xlabel \"time (s)\"\nset ylabel \"horizontal load on the slope (kN/m)\"\n"
          "set y2label \"broken bonds\"\nset ytics nomirror\nset y2tics\nset y2range [0:*]\nset tics out\n"
          "set grid lc rgb \"grey85\"\nset key top left box opaque\n";
    gp += "$cracks << EOD\n";
    for (const auto& c : r.history.cracks) {
        double fx = 0.0; // the load at the crack's sample
        for (const auto& s : r.history.record)
            if (s.t == c.t) fx = s.fx;
        gp += fmt::format("{:.9g},{:.9g}\n", c.t, fx);
    }
    gp += "EOD\n";
    gp += "plot \"load.csv\" every ::1 using 1:($2/1000) with lines lw 1.2 lc rgb \"#1f4e9a\" title \"F_x\", \\\n"
          "     \"\" every ::1 using 1:4 axes x1y2 with steps lw 1.2 dt 2 lc rgb \"grey45\" title \"broken bonds\"";
    if (r.croasdale > 0)
        gp += fmt::format(", \\\n     {:.9g} with lines dt 2 lw 2 lc rgb \"#b2182b\" title \"Croasdale H_B\"", r.croasdale / 1000);
    if (!r.history.cracks.empty())
        gp += ", \\\n     $cracks using 1:($2/1000) with points pt 7 ps 1.4 lc rgb \"black\" title \"cracks\"";
    gp += "\nunset output\n";
    snap::detail::write_file(dir / "load.gp", gp);
    const auto png = dir / "load.png";
    snap::detail::run_gnuplot(dir, "load.gp", {png});
    return png;
}

/// The outputs of one run of `sim`: built once the scene and its time step are set, it resumes
/// a --restart checkpoint into `sim` and `history`, opens the ParaView series; `after_sample`
/// writes frames, checkpoints and a picture at each new crack, and stops the run on a stop
/// request; `finish` writes what a run that ended writes last.
template <class Sim>
class recorder {
public:
    recorder(Sim& sim, run_history& history, const outputs& out, structure_lines lines, double d)
        : sim_(sim), h_(history), out_(out), lines_(std::move(lines)), d_(d) {
        if (!out.restart.empty()) {
            floe::io::load_checkpoint(out.restart, sim, history); // keeps the thread count set before
            resumed_ = true;
        }
        cracks_ = history.cracks.size(); // the pictures of these were taken before the checkpoint
        if (!out.vtk_dir.empty()) {
            vtk_.emplace(out.vtk_dir, "ice");
            if (resumed_) vtk_->resume(sim.time()); // continues the series the first part wrote
            else vtk_->write(sim);
            frame_at_ = sim.time();
        }
    }

    /// After each sample (appended to the history): false asks the run to stop (a stop
    /// request; the checkpoint is written).
    bool after_sample() {
        const std::size_t n = h_.record.size();
        if (!out_.png_dir.empty() && h_.cracks.size() > cracks_) {
            cracks_ = h_.cracks.size();
            snapshot(fmt::format("crack_{:02d}", cracks_));
        }
        if (vtk_ && n % out_.vtk_every == 0) {
            vtk_->write(sim_);
            frame_at_ = sim_.time();
        }
        if (out_.stop != nullptr && *out_.stop != 0) {
            stopped_ = true;
            save(out_.checkpoint.empty() ? out_.interrupted_checkpoint : out_.checkpoint);
            return false;
        }
        if (!out_.checkpoint.empty() && n % out_.checkpoint_every == 0) save(out_.checkpoint);
        return true;
    }

    /// A run that ended (not one stopped on request): the last VTK frame, the picture of the
    /// end and the load plot, the checkpoint of the end; in `r` whether it was resumed or
    /// stopped and the last checkpoint written.
    void finish(report& r) {
        if (!stopped_) {
            if (vtk_ && sim_.time() != frame_at_) vtk_->write(sim_);
            if (!out_.png_dir.empty()) {
                snapshot("end");
                (void)write_load_plot(r, out_.png_dir, lines_.title);
            }
            if (!out_.checkpoint.empty() && saved_at_ != sim_.step_count()) save(out_.checkpoint);
        }
        r.interrupted = stopped_;
        r.resumed = resumed_;
        r.checkpoint_written = written_;
    }

private:
    void snapshot(const std::string& tag) {
        const double fx = h_.record.empty() ? 0.0 : h_.record.back().fx;
        write_sheet_snapshot(sim_, lines_, d_, out_.png_dir, tag,
                             fmt::format("{}: {}, t = {:.3f} s, F_x = {:.3g} kN/m, {} broken bonds", lines_.title, tag,
                                         sim_.time(), fx / 1000, sim_.breaks().size()));
    }
    void save(const std::string& path) {
        floe::io::save_checkpoint(path, floe::io::checkpoint_note{out_.note}, sim_, h_);
        written_ = path;
        saved_at_ = sim_.step_count();
    }

    Sim& sim_;
    run_history& h_;
    const outputs& out_;
    structure_lines lines_;
    double d_;
    bool resumed_ = false, stopped_ = false;
    std::size_t cracks_ = 0;
    std::optional<floe::io::vtk_series> vtk_;
    double frame_at_ = -1.0;
    std::uint64_t saved_at_ = std::uint64_t(-1);
    std::string written_;
};

/// Writes what the options ask of a finished or stopped run (the load record, the break log)
/// and prints its report; returns the exit code: a stopped run writes its record so far (to
/// --csv, or beside the checkpoint) and ends with 130.
inline int write_and_report(const cli::options& o, const report& r) {
    if (r.interrupted) {
        const std::string csv = o.str("csv").empty() ? r.checkpoint_written + ".csv" : o.str("csv");
        write_csv(csv, r);
        if (!o.str("break-log").empty()) floe::io::write_break_log_csv(o.str("break-log"), r.breaks);
        fmt::print(stderr, "stopped at t = {:.6g} s: checkpoint {}, load record {}; resume with --restart {}\n",
                   r.history.record.empty() ? 0.0 : r.history.record.back().t, r.checkpoint_written, csv,
                   r.checkpoint_written);
        return 130;
    }
    if (!o.str("csv").empty()) write_csv(o.str("csv"), r);
    if (!o.str("break-log").empty()) floe::io::write_break_log_csv(o.str("break-log"), r.breaks);
    return print_report(r, o.flag("json"));
}

} // namespace ice
