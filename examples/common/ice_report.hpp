// SPDX-License-Identifier: MIT
// The record of an ice_structure run (the load per unit width sample by sample, the cracks), what
// it measured with the closed-form references beside it (measure/ice_load.hpp), and its text
// and JSON report.
#pragma once

#include "ice_cli.hpp"

#include <floe/core/simd.hpp>
#include <floe/io/json.hpp>
#include <floe/measure/ice_load.hpp>
#include <floe/measure/ice_sheet.hpp>

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <fstream>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

namespace ice {

/// One sample of the load record (per unit width; 3D with a cone: the whole load).
struct sample {
    double t, fx, fy;
    std::size_t broken, pieces;
    double ride_up; ///< m of sheet lying on the face above the water line (measure::ride_up_mass over the mass per length)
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

/// One breaking cycle: the load from the last breaking event (or the first contact) up to the
/// next, whose peak the sloping-structure model predicts as H_B + H_R with the ride-up z of the
/// moment (measure/ice_load.hpp).
struct cycle {
    double t_break = 0;  ///< the first crack of the event that ends it, s
    double t_peak = 0;   ///< when the load averaged over --window peaked, s
    double peak = 0;     ///< that peak
    double ride_up = 0;  ///< z at the peak, m
    double theory = 0;   ///< H_B + H_R(z)
};

/// What a run measured, with the closed-form references of docs/ice-structure.md.
struct report {
    params in;
    std::size_t particles = 0, bonds = 0, rows = 0;
    double h = 0, h_over_d = 0, e_b = 0, sigma_b = 0, dt = 0;
    double wall = 0; ///< s of wall time of this process's part of the run
    run_history history;
    std::vector<floe::bond::break_record> breaks;
    double peak_fx = 0, mean_fx = 0, peak_fy = 0, mean_fy = 0;
    double period = std::nan(""); ///< the load's dominant period, s (NaN: the record holds under two)
    double raw_peak_fx = 0, raw_peak_fy = 0;   ///< of the samples themselves
    double step_peak_fx = 0, step_peak_fy = 0; ///< of every force evaluation (the walls' statistics)
    double croasdale = 0;        ///< H_B in the loads' unit (per metre; with a cone the whole load)
    double ride_up_factor = 0;   ///< H_R / z in that unit per m: xi g times the sheet's mass per length across the face
    double breaking_length_theory = 0;
    double mean_ride_up_load = 0; ///< H_R(z(t)) averaged over the record after the first contact
    double max_ride_up = 0;       ///< m
    std::vector<cycle> cycles;    ///< complete breaking cycles, the first included
    double mean_event_spacing = std::nan(""); ///< s between breaking events (NaN: fewer than two)
    bool per_width = true;        ///< loads per metre of width (false: a cone's whole load, N)
    bool short_sheet = false;     ///< shorter than two pi / (4 beta): not the semi-infinite sheet of the theory
    bool interrupted = false;       ///< stopped by SIGINT or SIGTERM
    bool resumed = false;           ///< started from a --restart checkpoint
    std::string checkpoint_written; ///< the last checkpoint written ("": none)
    bool writes = true;             ///< this process writes and prints (over MPI ranks: rank 0)
    [[nodiscard]] const char* unit() const noexcept { return per_width ? "N/m" : "N"; }
};

/// Cracks closer together than this are one breaking event (the first break of a cycle cuts the
/// sheet in two or three places within milliseconds), s.
[[nodiscard]] inline double event_gap(const params& in) { return std::max(2.0 * in.window, 0.05); }

/// The peak (of the load averaged over --window) and mean loads after the first contact, the
/// breaking cycles and the ride-up load, and the dominant period of F_x where the record holds
/// two periods. The vertical load on a slope that lifts the ice points down: its peak is the
/// largest downward load, reported positive.
inline void analyse(report& r) {
    std::vector<double> fx, fy, t, z;
    for (const auto& s : r.history.record) {
        if (r.history.first_contact < 0.0 || s.t < r.history.first_contact) continue;
        fx.push_back(s.fx);
        fy.push_back(-s.fy);
        t.push_back(s.t);
        z.push_back(s.ride_up);
    }
    const std::size_t n = fx.size();
    const std::size_t w = std::max<std::size_t>(1, std::size_t(std::llround(r.in.window / r.in.sample)));
    std::vector<double> avg(n, 0.0); // F_x over the window ending at each sample
    double sx = 0, sy = 0, wx = 0, wy = 0, hr = 0;
    for (std::size_t k = 0; k < n; ++k) {
        r.raw_peak_fx = std::max(r.raw_peak_fx, fx[k]);
        r.raw_peak_fy = std::max(r.raw_peak_fy, fy[k]);
        r.max_ride_up = std::max(r.max_ride_up, z[k]);
        sx += fx[k], sy += fy[k], hr += r.ride_up_factor * z[k];
        wx += fx[k], wy += fy[k];
        if (k >= w) wx -= fx[k - w], wy -= fy[k - w];
        const double m = double(std::min(w, k + 1));
        avg[k] = wx / m;
        if (k + 1 >= w || k + 1 == n) {
            r.peak_fx = std::max(r.peak_fx, wx / m);
            r.peak_fy = std::max(r.peak_fy, wy / m);
        }
    }
    if (n) r.mean_fx = sx / double(n), r.mean_fy = sy / double(n), r.mean_ride_up_load = hr / double(n);

    // breaking events (cracks within event_gap of each other are one) and the cycles they end
    std::vector<double> events;
    for (const auto& c : r.history.cracks)
        if (events.empty() || c.t - events.back() > event_gap(r.in)) events.push_back(c.t);
    // a cycle's peak: of the window averages that hold none of the last event's samples
    std::size_t k = 0;
    double after = -std::numeric_limits<double>::infinity();
    for (double te : events) {
        cycle c;
        c.t_break = te;
        c.peak = -std::numeric_limits<double>::infinity();
        for (; k < n && t[k] <= te; ++k)
            if (t[k] > after && avg[k] > c.peak) c.peak = avg[k], c.t_peak = t[k], c.ride_up = z[k];
        after = te + r.in.window;
        if (!std::isfinite(c.peak)) continue; // a crack before the first contact, or right after the last event
        c.theory = r.croasdale + r.ride_up_factor * c.ride_up;
        r.cycles.push_back(c);
    }
    if (events.size() >= 2) r.mean_event_spacing = (events.back() - events.front()) / double(events.size() - 1);

    // at most 4096 points for the O(n^2) transform; a period is one the record holds twice
    const std::size_t step = std::max<std::size_t>(1, (n + 4095) / 4096);
    std::vector<double> thin;
    for (std::size_t j = 0; j < n; j += step) thin.push_back(fx[j]);
    const double period = floe::measure::dominant_period(thin, r.in.sample * double(step));
    if (period > 0.0 && 2.0 * period <= double(n) * r.in.sample) r.period = period;
}

inline void write_csv(const std::string& path, const report& r) {
    std::ofstream out(path);
    if (!out) throw std::runtime_error("cannot write " + path);
    const std::string u = r.per_width ? "_N_per_m" : "_N";
    out << "t_s,Fx" << u << ",Fy" << u << ",broken_bonds,pieces,ride_up_m\n";
    for (const auto& s : r.history.record)
        out << fmt::format("{:.6g},{:.6g},{:.6g},{},{},{:.6g}\n", s.t, s.fx, s.fy, s.broken, s.pieces, s.ride_up);
}

/// The exit code of a run that ended: 130 stopped on request, 4 the ice never reached the
/// structure (no load to report), 0 done.
inline int exit_code(const report& r) {
    if (r.interrupted) return 130;
    return r.history.first_contact < 0.0 ? 4 : 0;
}

inline int print_report(const report& r, bool json) {
    const auto& record = r.history.record;
    const auto& cracks = r.history.cracks;
    if (exit_code(r) == 4) {
        fmt::print(stderr, "error: the ice did not reach the structure within --max-time {} s (gap {} m at {} m/s): no load\n",
                   r.in.max_time, r.in.gap, r.in.speed);
        return 4;
    }
    const double nan = std::nan("");
    const double mean_l = [&] {
        double s = 0;
        for (const auto& c : cracks) s += c.breaking_length;
        return cracks.empty() ? nan : s / double(cracks.size());
    }();
    const double peak_over_hb = r.croasdale > 0 ? r.peak_fx / r.croasdale : nan;
    const char* face = r.in.cone ? "cone" : "slope";
    if (json) {
        std::string list = "[";
        for (std::size_t k = 0; k < cracks.size(); ++k) {
            floe::io::json_object c;
            c.add("t", cracks[k].t).add("breaking_length", cracks[k].breaking_length).add("particles", cracks[k].lost);
            if (k) list += ',';
            list += c.str();
        }
        list += "]";
        std::string cyc = "[";
        for (std::size_t k = 0; k < r.cycles.size(); ++k) {
            const auto& c = r.cycles[k];
            floe::io::json_object o;
            o.add("t_break", c.t_break).add("t_peak", c.t_peak).add("peak", c.peak).add("ride_up", c.ride_up);
            o.add("H_B_plus_H_R", c.theory).add("peak_over_theory", c.theory > 0 ? c.peak / c.theory : nan);
            if (k) cyc += ',';
            cyc += o.str();
        }
        cyc += "]";
        floe::io::json_object j;
        j.add("dim", r.in.dim)
            .add("structure", std::string(face))
            .add("precision", std::string(r.in.single ? "float" : "double"))
            .add("load_unit", std::string(r.unit()))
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
            .add("simd", floe::simd_level)
            .add("simd_lanes_double", floe::simd_lanes<double>)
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
            .add("mean_event_spacing", r.mean_event_spacing)
            .add("broken_bonds", r.breaks.size())
            .add("pieces", record.empty() ? std::size_t(0) : record.back().pieces)
            .raw("cracks", list)
            .raw("cycles", cyc)
            .add("mean_breaking_length", mean_l)
            .add("first_breaking_length", cracks.empty() ? nan : cracks.front().breaking_length)
            .add("croasdale_H_B", r.croasdale)
            .add("peak_over_H_B", peak_over_hb)
            .add("ride_up_per_m", r.ride_up_factor)
            .add("max_ride_up", r.max_ride_up)
            .add("mean_H_R", r.mean_ride_up_load)
            .add("breaking_length_theory", r.breaking_length_theory)
            .add("semi_infinite", !r.short_sheet);
        fmt::print("{}\n", j.str());
        return 0;
    }
    const char* u = r.unit();
    fmt::print("ice {:.3g} m (h/d = {:.2f}, {} {}, {} particles, {} bonds{}) against a {:g} degree {}{} at {:g} m/s\n", r.h,
               r.h_over_d, r.rows, r.in.dim == 3 ? "layers" : "rows", r.particles, r.bonds, r.in.single ? ", float" : "",
               r.in.angle_deg, face, r.in.cone ? fmt::format(" {:g} m across at the water line", r.in.cone_diameter) : "",
               r.in.speed);
    fmt::print("  E_b = {:.4g} Pa, sigma_b = {:.4g} Pa (E = {:.4g}, sigma_f = {:.4g} by floe's bending ratios), dt = {:.3g} s\n",
               r.e_b, r.sigma_b, r.in.youngs, r.in.sigma_f, r.dt);
    fmt::print("  horizontal load: peak {:.4g} {} over {:g} s ({:.4g} raw, {:.4g} at any step), mean {:.4g} {}; "
               "Croasdale H_B = {:.4g} {} (peak / H_B = {:.2f})\n",
               r.peak_fx, u, r.in.window, r.raw_peak_fx, r.step_peak_fx, r.mean_fx, u, r.croasdale, u, peak_over_hb);
    fmt::print("  vertical load (down): peak {:.4g} {} over {:g} s ({:.4g} raw, {:.4g} at any step), mean {:.4g} {}\n",
               r.peak_fy, u, r.in.window, r.raw_peak_fy, r.step_peak_fy, r.mean_fy, u);
    fmt::print("  ride-up: up to {:.3g} m along the face; H_R = {:.4g} {} per m, {:.4g} {} on average after the first contact\n",
               r.max_ride_up, r.ride_up_factor, u, r.mean_ride_up_load, u);
    if (cracks.empty())
        fmt::print("  no crack through the sheet (pi / (4 beta) = {:.3g} m)\n", r.breaking_length_theory);
    else
        fmt::print("  cracks through the sheet: {}; mean breaking length {:.3g} m (pi / (4 beta) = {:.3g} m)\n", cracks.size(),
                   mean_l, r.breaking_length_theory);
    for (const auto& c : cracks)
        fmt::print("    t = {:7.3f} s  breaking length {:6.3f} m  ({} particles)\n", c.t, c.breaking_length, c.lost);
    for (std::size_t k = 0; k < r.cycles.size(); ++k) {
        const auto& c = r.cycles[k];
        fmt::print("  cycle {}: broke at {:.3f} s; peak {:.4g} {} at {:.3f} s with {:.3g} m ridden up; H_B + H_R = {:.4g} "
                   "(peak / theory = {:.2f})\n",
                   k + 1, c.t_break, c.peak, u, c.t_peak, c.ride_up, c.theory, c.theory > 0 ? c.peak / c.theory : nan);
    }
    if (std::isfinite(r.mean_event_spacing))
        fmt::print("  breaking events every {:.3g} s on average; mean breaking length / speed = {:.3g} s\n",
                   r.mean_event_spacing, mean_l / r.in.speed);
    if (std::isfinite(r.period)) fmt::print("  dominant load period {:.3g} s\n", r.period);
    else fmt::print("  no load period: the record after the first contact holds fewer than two of any\n");
    if (r.short_sheet)
        fmt::print("  note: the sheet is shorter than two pi / (4 beta): Croasdale's semi-infinite sheet does not apply\n");
    fmt::print("  {} broken bonds, {} pieces; {:.1f} s wall{}\n", r.breaks.size(),
               record.empty() ? std::size_t(0) : record.back().pieces, r.wall,
               r.resumed ? " (this part of the run: resumed from a checkpoint)" : "");
    return 0;
}

} // namespace ice
