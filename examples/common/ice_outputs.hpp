// SPDX-License-Identifier: MIT
// What an ice_structure run writes besides its report: checkpoints that keep its record, ParaView
// frames, pictures of the sheet at each crack and at the end, the load against time; and the
// last step of main, which writes the record and prints the report.
#pragma once

#include "ice_cli.hpp"
#include "ice_report.hpp"
#include "snapshots.hpp"

#include <floe/io/break_log.hpp>
#include <floe/io/checkpoint.hpp>
#include <floe/io/vtk.hpp>
#include <floe/measure/particle_stress.hpp>

#include <fmt/format.h>

#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <limits>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace ice {

/// What the pictures draw besides the ice: the slope, its waterline point at x0 at t = 0
/// moving at -speed, the fixed wall behind the sheet at x = back, both from `low` to `high`
/// (m, up), the water line, and the magnified window, `detail` m ahead of the slope.
struct structure_lines {
    double x0 = 0, speed = 0, angle = 0, back = 0, low = 0, high = 0, detail = 0;
    std::string title; ///< the run, above each picture
    std::string load_unit = "kN/m"; ///< of F_x in the pictures' titles (a cone's whole load: kN)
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
/// on the structure (per unit width; a cone's whole load) against time, Croasdale's H_B dashed,
/// H_B + H_R with the ride-up of each sample dotted, the cracks as points on the load, the
/// broken bonds on the right axis. Throws as snap::render.
inline std::filesystem::path write_load_plot(const report& r, const std::filesystem::path& dir, const std::string& title) {
    snap::detail::prepare_dir(dir);
    write_csv((dir / "load.csv").string(), r);
    std::string gp = fmt::format("# {}\n", title) + snap::detail::terminal(1200, 700, 16);
    gp += "set output \"load.png\"\n";
    gp += fmt::format("set title {} noenhanced\n", snap::detail::gp_string(title));
    gp += fmt::format("set datafile separator \",\"\nset xlabel \"time (s)\"\nset ylabel \"horizontal load on the {} ({})\"\n",
                      r.in.cone ? "cone" : "slope", r.per_width ? "kN/m" : "kN");
    gp += "set y2label \"broken bonds\"\nset ytics nomirror\nset y2tics\nset y2range [0:*]\nset tics out\n"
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
    if (r.croasdale > 0) {
        gp += fmt::format(", \\\n     {:.9g} with lines dt 2 lw 2 lc rgb \"#b2182b\" title \"Croasdale H_B\"", r.croasdale / 1000);
        gp += fmt::format(", \\\n     \"\" every ::1 using 1:(({:.9g} + {:.9g} * $6) / 1000) with lines dt 3 lw 2 lc rgb \"#e08214\" "
                          "title \"H_B + H_R (ride-up)\"",
                          r.croasdale, r.ride_up_factor);
    }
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
        if (!out.vtk_dir.empty() && out.writes) {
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
            if (out_.writes) snapshot(fmt::format("crack_{:02d}", cracks_));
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
            if (!out_.png_dir.empty() && out_.writes) {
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
                             fmt::format("{}: {}, t = {:.3f} s, F_x = {:.3g} {}, {} broken bonds", lines_.title, tag,
                                         sim_.time(), fx / 1000, lines_.load_unit, sim_.breaks().size()));
    }
    void save(const std::string& path) {
        if (out_.writes) floe::io::save_checkpoint(path, floe::io::checkpoint_note{out_.note}, sim_, h_);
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
    if (!r.writes) return exit_code(r); // another MPI rank than 0: rank 0 writes and prints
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
