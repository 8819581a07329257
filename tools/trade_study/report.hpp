// SPDX-License-Identifier: MIT
/// @file
/// The trade study's data files in `<out>/trade-offs/`: runs.csv (every run: the base, the
/// reference, each knob's rows, each combination tried, with every digit `--reuse` needs to
/// rewrite the study), and per scene the plot data (`<scene>_<knob>.dat`: CPU time, |error of
/// E_s| and |error of the strength| in %, label; `<scene>_combination.dat`: the verified
/// recommendations), a gnuplot script (`<scene>.gp`, |error| against CPU time on log scales)
/// and, where gnuplot is installed, its PNG. Also the page's file (`<out>/trade-offs.md`, the
/// `--append` sections after it) and the number formats of its tables.
#pragma once

#include "journal.hpp"
#include "recommendation.hpp"
#include "runner.hpp"
#include "settings.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace trade_study {

/// Errors below this (%) are drawn at it, on the log scales.
inline constexpr double floor_pct = 1e-3;

inline std::string fmt_pct(double v) { return std::isfinite(v) ? fmt::format("{:+.2f} %", v) : std::string("-"); }
inline std::string fmt_num(double v, const char* spec) {
    return std::isfinite(v) ? fmt::vformat(spec, fmt::make_format_args(v)) : std::string("-");
}

/// Wall seconds: three significant digits below 10 s, one decimal above.
inline std::string fmt_wall(double v) {
    if (!std::isfinite(v)) return "-";
    return v < 10.0 ? fmt::format("{:.3g}", v) : fmt::format("{:.1f}", v);
}

/// A status short enough for a table cell.
inline std::string short_status(const outcome& r) {
    std::string s = r.status; // the reason's first clause; the CSV keeps all of it
    if (const auto semi = s.find("; "); semi != std::string::npos) s.resize(semi);
    if (s.size() > 200) s = s.substr(0, 197) + "...";
    for (char& c : s)
        if (c == '|' || c == '\n') c = ' ';
    return s;
}

/// Writes `dir`/runs.csv.
inline void write_runs_csv(const std::filesystem::path& dir, runner& runs, const sweep& sw,
                           const std::vector<test_kind>& scenes, const std::vector<row>& rows,
                           const std::vector<recommendation>& recs) {
    const setting& base = sw.base;
    const setting& reference = sw.reference;
    std::ofstream csv(dir / "runs.csv");
    csv << "scene,knob,value,dt_factor,speed,d,scalar,integrator,local_damping,contact_bonded,status,E_s,"
           "strength,err_E_s_pct,err_strength_pct,err_E_s_vs_double_pct,err_strength_vs_double_pct,"
           "cpu_s,steps,dt,dt_critical,speedup,broken_bonds,energy_residual_pct,particles,bonds,timed_runs,drive\n";
    auto line = [&](test_kind k, const std::string& knob, const std::string& value, const setting& s,
                    const outcome& r, double ee, double ef, double pe, double pf, double su) {
        auto num = [](double v) { return std::isfinite(v) ? fmt::format("{:.6g}", v) : std::string(); };
        auto full = [](double v) { return std::isfinite(v) ? fmt::format("{:.10g}", v) : std::string(); };
        csv << fmt::format("{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{}\n",
                           scene_name(k), knob, csv_quote(value), s.dt_factor, s.speed, s.d,
                           s.single ? "float" : "double", s.euler ? "symplectic_euler" : "velocity_verlet",
                           s.alpha, s.contacts ? 1 : 0, csv_quote(r.status), full(r.e_s), full(r.strength),
                           num(ee), num(ef), num(pe), num(pf), full(r.wall), r.steps, full(r.dt),
                           full(r.dt_critical), num(su), r.broken, full(r.residual), r.particles, r.bonds,
                           r.repeats, s.adaptive ? "adaptive" : "constant");
    };
    for (const auto k : scenes) {
        const outcome& b = runs.get(k, base, base);
        const outcome& rf = runs.get(k, reference, base);
        line(k, "base", "base", base, b, rel(b.e_s, rf.e_s), rel(b.strength, rf.strength), no_value, no_value, 1.0);
        line(k, "reference", "dt 0.05", reference, rf, 0.0, 0.0, no_value, no_value, b.wall / rf.wall);
    }
    for (const auto& w : rows)
        line(w.kind, w.knob, w.value, w.s, w.r, w.err_e, w.err_f, w.pair_e, w.pair_f, w.speedup);
    for (const auto& rec : recs)
        for (const auto& t : rec.tries)
            line(rec.kind, fmt::format("combination within {:g} %", rec.tol), describe(t.s, base), t.s, t.r,
                 t.err_e, t.err_f, no_value, no_value, t.speedup);
}

/// The plots written: one per scene, named by the scene.
struct plots {
    std::vector<std::string> pngs;
    bool plotted = false; ///< gnuplot drew every PNG
};

/// Writes the plot data and gnuplot scripts into `dir` and, where gnuplot is found, draws them.
inline plots write_plots(const std::filesystem::path& dir, runner& runs, const sweep& sw,
                         const std::vector<test_kind>& scenes, const std::vector<row>& rows,
                         const std::vector<recommendation>& recs) {
    const setting& base = sw.base;
    const setting& reference = sw.reference;
    auto clamp = [&](double v) { return std::max(std::abs(v), floor_pct); };
    const std::map<std::string, std::string> style = {
        {"dt", "lc rgb '#1f77b4' pt 7"},        {"speed", "lc rgb '#ff7f0e' pt 5"},
        {"size", "lc rgb '#2ca02c' pt 9"},      {"precision", "lc rgb '#d62728' pt 11"},
        {"integrator", "lc rgb '#9467bd' pt 13"}, {"damping", "lc rgb '#8c564b' pt 15"},
        {"contacts", "lc rgb '#e377c2' pt 4"},     {"drive", "lc rgb '#17becf' pt 6"},
    };
    const std::map<std::string, std::string> series_title = {
        {"dt", "dt fraction"},          {"speed", "loading speed (m/s)"},
        {"size", "d (vs the finest)"},  {"precision", "float (vs double, same speed)"},
        {"integrator", "integrator"},   {"damping", "local damping"},
        {"contacts", "bonded contacts"},     {"drive", "adaptive drive (vs constant, same d)"},
    };
    plots out;
    for (const auto k : scenes) {
        const std::string sc = scene_name(k);
        std::vector<std::function<std::string(int)>> series; // one plot clause per knob, for a column
        for (const auto& kn : knobs) {
            std::vector<const row*> pts;
            for (const auto& w : rows) {
                if (w.kind != k || w.knob != kn.id || !w.r.ok() || w.reference || !std::isfinite(w.err_e)) continue;
                if (kn.id == "precision" && !(w.s.single && std::isfinite(w.pair_e))) continue;
                pts.push_back(&w);
            }
            if (pts.empty()) continue;
            std::sort(pts.begin(), pts.end(), [](const row* a, const row* b) { return a->r.wall < b->r.wall; });
            const std::string file = fmt::format("{}_{}.dat", sc, kn.id);
            std::ofstream f(dir / file);
            f << "# " << series_title.at(kn.id) << ": cpu_s |err_E_s|_pct |err_strength|_pct label\n";
            for (const row* w : pts) {
                const bool pair = kn.id == "precision";
                std::string label = w->s == base ? std::string() : w->value;
                if (kn.id == "speed") label = w->s == base ? "" : fmt::format("{:g}", w->s.speed);
                if (kn.id == "size") label = fmt::format("{:g} mm", 1000 * w->s.d); // not the base's error
                f << fmt::format("{:.4g} {:.4g} {:.4g} \"{}\"\n", w->r.wall, clamp(pair ? w->pair_e : w->err_e),
                                 clamp(pair ? w->pair_f : w->err_f), label);
            }
            series.push_back([file, title = series_title.at(kn.id), st = style.at(kn.id)](int col) {
                return fmt::format("'{0}' u 1:{1} w lp {3} ps 0.9 t '{2}', '{0}' u 1:{1}:4 w labels font ',7' "
                                   "offset 0,0.8 notitle",
                                   file, col, title, st);
            });
        }
        {
            const std::string file = sc + "_combination.dat";
            std::ofstream f(dir / file);
            f << "# recommended combinations (verified): cpu_s |err_E_s|_pct |err_strength|_pct label\n";
            bool any = false;
            std::vector<const recommendation*> mine;
            for (const auto& rec : recs)
                if (rec.kind == k && rec.verified) mine.push_back(&rec);
            for (std::size_t j = 0; j < mine.size(); ++j) {
                const auto& t = mine[j]->tries.back();
                // one point for tolerances that led to the same combination
                if (j > 0 && mine[j - 1]->tries.back().s == t.s) continue;
                std::string label = fmt::format("within {:g}", mine[j]->tol);
                for (std::size_t i = j + 1; i < mine.size() && mine[i]->tries.back().s == t.s; ++i)
                    label += fmt::format(" and {:g}", mine[i]->tol);
                f << fmt::format("{:.4g} {:.4g} {:.4g} \"{} %\"\n", t.r.wall, clamp(t.err_e), clamp(t.err_f),
                                 label);
                any = true;
            }
            if (any)
                series.push_back([file](int col) {
                    return fmt::format("'{0}' u 1:{1} w p pt 3 ps 2.5 lc rgb 'black' t 'recommended (verified)', "
                                       "'{0}' u 1:{1}:4 w labels font ',8' offset 0,-1.1 notitle",
                                       file, col);
                });
        }
        const outcome& base_r = runs.get(k, base, base);
        const outcome& ref_r = runs.get(k, reference, base);
        const double base_e = base_r.ok() && ref_r.ok() ? clamp(rel(base_r.e_s, ref_r.e_s)) : no_value;
        const double base_f = base_r.ok() && ref_r.ok() ? clamp(rel(base_r.strength, ref_r.strength)) : no_value;
        auto panel = [&](int col, const std::string& what, bool key) {
            std::string plot = fmt::format("set title \"{}: |error of {}| against CPU time\"\n"
                                           "set ylabel \"|error of {}| (%)\"\n{}\n",
                                           sc, what, what,
                                           key ? "set key at screen 0.81, screen 0.9 left top Left reverse" : "unset key");
            plot += "plot ";
            for (const auto& line : series) plot += line(col) + ", ";
            const double b = col == 2 ? base_e : base_f;
            if (std::isfinite(b))
                plot += fmt::format("'+' u ({0:.4g}):({1:.4g}) every ::0::0 w p pt 6 ps 2.5 lc rgb 'black' t 'base', "
                                    "'+' u ({0:.4g}):({1:.4g}):(\"base\") every ::0::0 w labels font ',8' offset "
                                    "0,1.3 notitle, ",
                                    base_r.wall, b);
            plot += "NaN w l dt 2 lc rgb 'red' t '1 %', NaN w l dt 2 lc rgb 'orange' t '5 %'\n";
            return plot;
        };
        std::ofstream gp(dir / (sc + ".gp"));
        gp << "# " << sc << ": |error| against CPU time per knob, log scales (written by trade_study; the data "
           << "in " << sc << "_*.dat)\n"
           << "set terminal pngcairo size 1400,560 font \",10\"\nset output '" << sc << ".png'\n"
           << "set grid\nset logscale xy\nset format y '%g'\nset format x '%g'\n"
           << "set xlabel \"CPU time (s, one thread)\"\nset yrange [" << floor_pct / 2 << ":*]\n"
           << "set arrow 1 from graph 0, first 1 to graph 1, first 1 nohead dt 2 lc rgb 'red'\n"
           << "set arrow 2 from graph 0, first 5 to graph 1, first 5 nohead dt 2 lc rgb 'orange'\n"
           << "set multiplot layout 1,2 margins 0.05, 0.8, 0.1, 0.92 spacing 0.07\n"
           << panel(2, "E_s", false) << panel(3, strength_name(k), true) << "unset multiplot\n";
        out.pngs.push_back(sc);
    }
    const bool have_gnuplot = std::system("command -v gnuplot > /dev/null 2>&1") == 0;
    out.plotted = have_gnuplot;
    if (have_gnuplot)
        for (const auto& p : out.pngs)
            if (std::system(fmt::format("cd '{}' && gnuplot {}.gp", dir.string(), p).c_str()) != 0) {
                fmt::print(stderr, "warning: gnuplot failed on {}.gp\n", p);
                out.plotted = false;
            }
    if (!have_gnuplot) fmt::print(stderr, "warning: gnuplot not found; wrote the .gp scripts only\n");
    return out;
}

/// Writes the page: `body`, then `appendix` (the sections other tools add, e.g. "Stability at
/// the extremes"; empty where none is given), one blank line between them.
inline void write_page(const std::filesystem::path& file, std::string body, const std::string& appendix) {
    std::ofstream md(file);
    if (!appendix.empty()) {
        while (!body.empty() && body.back() == '\n') body.pop_back();
        body += "\n\n" + appendix;
    }
    md << body;
    if (!md) throw std::runtime_error("cannot write " + file.string());
}

/// The sections appended to the generated page after the recommendation: the markdown files
/// given with `--append` (scripts/trade_study.sh writes the "Stability at the extremes" section
/// from the stability tests), each as it is, in the order given.
/// >>> The place of the "Stability at the extremes" section. <<<
inline std::string extra_sections(const std::vector<std::string>& files) {
    std::string out;
    for (const auto& name : files) {
        std::ifstream f(name);
        if (!f) throw usage_error("--append: cannot read " + name);
        std::ostringstream text;
        text << f.rdbuf();
        if (!out.empty() && out.back() != '\n') out += '\n';
        if (!out.empty()) out += '\n';
        out += text.str();
    }
    return out;
}

} // namespace trade_study
