// SPDX-License-Identifier: MIT
// The command line and the printout of the ice_structure example: its options with their
// defaults (the 2D validation case of docs/ice-structure.md), the checked parameters, the
// record of a run and its text and JSON report. Exit codes as the other examples
// (guarded_main.hpp): 0 a result, 2 bad input, 3 the run failed, 4 the ice never reached the
// structure within --max-time (no load to report).
#pragma once

#include "guarded_main.hpp"
#include "scene_size.hpp"
#include "specimen_cli.hpp"

#include <floe/io/json.hpp>
#include <floe/measure/ice_sheet.hpp>

#include <fmt/format.h>

#include <cmath>
#include <cstddef>
#include <fstream>
#include <map>
#include <numbers>
#include <string>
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

/// What a run measured, with the closed-form references of docs/ice-structure.md.
struct report {
    params in;
    std::size_t particles = 0, bonds = 0, rows = 0;
    double h = 0, h_over_d = 0, e_b = 0, sigma_b = 0, dt = 0, wall = 0;
    std::vector<sample> record;
    std::vector<crack> cracks;
    std::vector<floe::bond::break_record> breaks;
    double first_contact = -1.0; ///< s, -1: never
    double peak_fx = 0, mean_fx = 0, peak_fy = 0, mean_fy = 0, period = 0;
    double raw_peak_fx = 0, raw_peak_fy = 0; ///< of the samples themselves
    double croasdale = 0, breaking_length_theory = 0;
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
    for (const auto& s : r.record) {
        if (r.first_contact < 0.0 || s.t < r.first_contact) continue;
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
    for (const auto& s : r.record) out << fmt::format("{:.6g},{:.6g},{:.6g},{},{}\n", s.t, s.fx, s.fy, s.broken, s.pieces);
}

inline int print_report(const report& r, bool json) {
    if (r.first_contact < 0.0) {
        fmt::print(stderr, "error: the ice did not reach the structure within --max-time {} s (gap {} m at {} m/s): no load\n",
                   r.in.max_time, r.in.gap, r.in.speed);
        return 4;
    }
    const double mean_l = [&] {
        double s = 0;
        for (const auto& c : r.cracks) s += c.breaking_length;
        return r.cracks.empty() ? 0.0 : s / double(r.cracks.size());
    }();
    if (json) {
        floe::io::json_object cr;
        std::string list = "[";
        for (std::size_t k = 0; k < r.cracks.size(); ++k) {
            floe::io::json_object c;
            c.add("t", r.cracks[k].t).add("breaking_length", r.cracks[k].breaking_length).add("particles", r.cracks[k].lost);
            list += (k ? "," : "") + c.str();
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
            .add("simulated", r.record.empty() ? 0.0 : r.record.back().t)
            .add("wall_seconds", r.wall)
            .add("window", r.in.window)
            .add("peak_Fx", r.peak_fx)
            .add("raw_peak_Fx", r.raw_peak_fx)
            .add("mean_Fx", r.mean_fx)
            .add("peak_Fy", r.peak_fy)
            .add("raw_peak_Fy", r.raw_peak_fy)
            .add("mean_Fy", r.mean_fy)
            .add("period", r.period)
            .add("broken_bonds", r.breaks.size())
            .add("pieces", r.record.empty() ? std::size_t(0) : r.record.back().pieces)
            .raw("cracks", list)
            .add("mean_breaking_length", mean_l)
            .add("first_breaking_length", r.cracks.empty() ? std::nan("") : r.cracks.front().breaking_length)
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
    fmt::print("  horizontal load: peak {:.4g} N/m over {:g} s ({:.4g} raw), mean {:.4g} N/m; Croasdale H_B = {:.4g} N/m "
               "(peak / H_B = {:.2f})\n",
               r.peak_fx, r.in.window, r.raw_peak_fx, r.mean_fx, r.croasdale, r.croasdale > 0 ? r.peak_fx / r.croasdale : 0.0);
    fmt::print("  vertical load (down): peak {:.4g} N/m over {:g} s ({:.4g} raw), mean {:.4g} N/m\n", r.peak_fy, r.in.window,
               r.raw_peak_fy, r.mean_fy);
    fmt::print("  cracks through the sheet: {}; mean breaking length {:.3g} m (pi / (4 beta) = {:.3g} m)\n", r.cracks.size(),
               mean_l, r.breaking_length_theory);
    for (const auto& c : r.cracks)
        fmt::print("    t = {:7.3f} s  breaking length {:6.3f} m  ({} particles)\n", c.t, c.breaking_length, c.lost);
    fmt::print("  dominant load period {:.3g} s; {} broken bonds, {} pieces; {:.1f} s wall\n", r.period, r.breaks.size(),
               r.record.empty() ? std::size_t(0) : r.record.back().pieces, r.wall);
    return 0;
}

} // namespace ice
