// SPDX-License-Identifier: MIT
/// @file
/// The trade study's options and sweep. A `setting` is the knobs of one run (time step fraction,
/// loading speed, particle size, float/double, integrator, Cundall local damping, contacts
/// between bonded pairs), its defaults the base setting. `parse_options` reads the command line
/// and writes it back as the command the page names; `make_sweep` lays out the base, the
/// reference (dt = 0.05 of the critical step) and the single-knob settings in the order they run.
#pragma once

#include <floe/scene/specimen.hpp>

#include <fmt/format.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstddef>
#include <fstream>
#include <functional>
#include <limits>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <system_error>
#include <vector>

namespace trade_study {

using floe::scene::test_kind;
inline constexpr double no_value = std::numeric_limits<double>::quiet_NaN();

/// Bad command-line input: one "error: ..." line and exit code 2 (cli::guarded_main).
struct usage_error : std::invalid_argument {
    using std::invalid_argument::invalid_argument;
};

/// The knobs of one run; the defaults are the base setting.
struct setting {
    double dt_factor = 0.5;  ///< of the critical step
    double speed = 0.002;    ///< m/s
    double d = 0.01;         ///< m
    bool single = false;     ///< float instead of double
    bool euler = false;      ///< symplectic Euler instead of velocity Verlet
    double alpha = 0.0;      ///< Cundall local damping
    bool contacts = true;    ///< contacts between bonded pairs
    bool adaptive = false;   ///< the adaptive drive (measure/quasi_static_drive.hpp) instead of the constant one
};

inline bool operator==(const setting& a, const setting& b) {
    return a.dt_factor == b.dt_factor && a.speed == b.speed && a.d == b.d && a.single == b.single &&
           a.euler == b.euler && a.alpha == b.alpha && a.contacts == b.contacts && a.adaptive == b.adaptive;
}

/// One string per scene and setting: a run is done once per key (the constant drive's keys are
/// those of the studies before the drive knob).
inline std::string key(test_kind k, const setting& s) {
    return fmt::format("{}|{}|{}|{}|{}|{}|{}|{}{}", int(k), s.dt_factor, s.speed, s.d, s.single, s.euler, s.alpha,
                       s.contacts, s.adaptive ? "|adaptive" : "");
}

inline const char* scene_name(test_kind k) { return k == test_kind::bending ? "bending" : "compression"; }
inline const char* strength_name(test_kind k) { return k == test_kind::bending ? "sigma_f" : "sigma_c"; }

inline std::string mm(double d) { return fmt::format("{:g} mm", 1000 * d); }

/// Every knob of `s` that differs from `base`, or "base".
inline std::string describe(const setting& s, const setting& base) {
    std::vector<std::string> parts;
    if (s.dt_factor != base.dt_factor) parts.push_back(fmt::format("dt {:g} crit", s.dt_factor));
    if (s.speed != base.speed) parts.push_back(fmt::format("{:g} m/s", s.speed));
    if (s.d != base.d) parts.push_back("d " + mm(s.d));
    if (s.single != base.single) parts.push_back(s.single ? "float" : "double");
    if (s.euler != base.euler) parts.push_back(s.euler ? "symplectic Euler" : "velocity Verlet");
    if (s.alpha != base.alpha) parts.push_back(s.alpha > 0 ? fmt::format("alpha {:g}", s.alpha) : "no local damping");
    if (s.contacts != base.contacts) parts.push_back(s.contacts ? "bonded contacts on" : "bonded contacts off");
    if (s.adaptive != base.adaptive) parts.push_back(s.adaptive ? "adaptive drive" : "constant drive");
    if (parts.empty()) return "base";
    std::string out = parts.front();
    for (std::size_t k = 1; k < parts.size(); ++k) out += ", " + parts[k];
    return out;
}

/// Options that shape every run (not knobs).
struct study_options {
    double max_time = 5.0;        ///< s of simulated time at the base speed; scaled with 1/speed
    double sample_interval = 1e-4; ///< s at the base speed; scaled with 1/speed (same travel a sample)
};

struct knob_spec {
    std::string id, title;
};

/// The knobs, in the order of the page's tables and plots.
inline const std::vector<knob_spec> knobs = {
    {"dt", "Time step (fraction of the critical step)"},
    {"speed", "Loading speed"},
    {"size", "Particle size"},
    {"precision", "Scalar: float against double"},
    {"integrator", "Integrator"},
    {"damping", "Cundall local damping"},
    {"contacts", "Contacts between bonded pairs"},
    {"drive", "Adaptive drive"},
};

/// Parses a comma-separated list of sizes, m.
inline std::vector<double> parse_sizes(std::string_view list) {
    std::vector<double> out;
    while (!list.empty()) {
        const auto comma = list.find(',');
        const std::string_view item = list.substr(0, comma);
        double v = 0;
        const auto [end, ec] = std::from_chars(item.data(), item.data() + item.size(), v);
        if (item.empty() || ec != std::errc() || end != item.data() + item.size() || !std::isfinite(v) || !(v > 0))
            throw usage_error(fmt::format("--sizes takes positive sizes in m separated by commas, got '{}'", item));
        if (v > 0.035) throw usage_error(fmt::format("--sizes: {} m is larger than half the beam height", v));
        out.push_back(v);
        if (comma == std::string_view::npos) break;
        list.remove_prefix(comma + 1);
        if (list.empty()) throw usage_error("--sizes: empty entry after a comma");
    }
    if (out.empty()) throw usage_error("--sizes needs at least one size");
    std::sort(out.begin(), out.end(), std::greater<>());
    out.erase(std::unique(out.begin(), out.end()), out.end());
    return out;
}

inline double parse_positive(const std::string& opt, const std::string& s) {
    double v = 0;
    const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
    if (s.empty() || ec != std::errc() || end != s.data() + s.size() || !std::isfinite(v) || !(v > 0))
        throw usage_error(fmt::format("{} must be a positive number, got '{}'", opt, s));
    return v;
}

inline void print_help(const char* prog) {
    fmt::print("usage: {} [--quick] [--out DIR] [--sizes LIST] [--drive-sizes LIST] [--d D] [--max-time T] [--scene S]\n"
               "       [--reuse FILE] [--append FILE]...\n"
               "  --quick        leave out d = 2.5 mm (the particle-size errors are then against 5 mm)\n"
               "  --out DIR      write DIR/trade-offs.md and DIR/trade-offs/ [docs]\n"
               "  --sizes LIST   particle sizes of the size knob, m, comma-separated [0.02,0.01,0.005,0.0025]\n"
               "  --drive-sizes LIST  sizes at which the adaptive drive runs beside the constant one [the --sizes]\n"
               "  --drive-sizes-compression LIST  the same for compression alone [the --drive-sizes]\n"
               "  --d D          particle size of the base setting, m (for quick checks of the pipeline) [0.01]\n"
               "  --max-time T   simulated time limit at 0.002 m/s, s, scaled with 1/speed [5]\n"
               "  --scene S      bending, compression or both [both]\n"
               "  --reuse FILE   take the runs from the runs.csv of an earlier study with the same options\n"
               "                 (the runs it lacks are run) and rewrite the page, CSV and plots\n"
               "  --append FILE  append FILE (markdown) to the page as its last section(s); may be repeated\n"
               "  --help         this help\n"
               "Every run uses one thread, one after the other: --quick takes about 40 min, the full study about\n"
               "two hours (d = 2.5 mm is some 80 min of it).\n",
               prog);
}

/// The command line, read.
struct options {
    std::string out_dir = "docs";
    bool quick = false;
    std::vector<double> sizes{0.02, 0.01, 0.005, 0.0025}; ///< of the size knob, largest first, with the base's
    std::vector<double> drive_sizes; ///< of the drive knob, largest first (empty: `sizes`)
    /// The drive knob's in compression (empty: `drive_sizes`); the constant runs are the size
    /// knob's, so the finer sizes add only the adaptive runs.
    std::vector<double> drive_sizes_compression;
    study_options study;
    double base_d = 0.01;
    std::vector<test_kind> scenes{test_kind::bending, test_kind::compression};
    std::string command = "build/release/tools/trade_study"; ///< the command that regenerates the page
    std::string reuse;               ///< runs.csv of an earlier study
    std::vector<std::string> append; ///< markdown files appended to the page
};

/// The options of `argv`, or none after `--help` printed the usage.
inline std::optional<options> parse_options(int argc, char** argv) {
    options o;
    bool sizes_given = false;
    for (int i = 1; i < argc; ++i) {
        std::string k = argv[i], v;
        bool has_value = false;
        if (const auto eq = k.find('='); eq != std::string::npos) {
            v = k.substr(eq + 1);
            k = k.substr(0, eq);
            has_value = true;
        }
        if (k == "--help" || k == "-h") {
            print_help(argv[0]);
            return std::nullopt;
        }
        if (k == "--quick") {
            if (has_value) throw usage_error("--quick takes no value");
            o.quick = true;
            o.command += " --quick";
            continue;
        }
        if (k != "--out" && k != "--sizes" && k != "--drive-sizes" && k != "--drive-sizes-compression" && k != "--d" && k != "--max-time" &&
            k != "--scene" && k != "--reuse" && k != "--append")
            throw usage_error(fmt::format("unknown option '{}' (see --help)", k));
        if (!has_value) {
            if (i + 1 >= argc) throw usage_error(fmt::format("option {} needs a value", k));
            v = argv[++i];
        }
        if (k == "--out") {
            if (v.empty()) throw usage_error("--out needs a directory");
            o.out_dir = v;
            if (v != "docs") o.command += " --out " + v;
        } else if (k == "--sizes") {
            o.sizes = parse_sizes(v);
            sizes_given = true;
            o.command += " --sizes " + v;
        } else if (k == "--drive-sizes-compression") {
            o.drive_sizes_compression = parse_sizes(v);
            o.command += " --drive-sizes-compression " + v;
        } else if (k == "--drive-sizes") {
            o.drive_sizes = parse_sizes(v);
            o.command += " --drive-sizes " + v;
        } else if (k == "--d") {
            o.base_d = parse_positive(k, v);
            if (o.base_d > 0.035) throw usage_error("--d must not exceed 0.035 m");
            o.command += " --d " + v;
        } else if (k == "--max-time") {
            o.study.max_time = parse_positive(k, v);
            o.command += " --max-time " + v;
        } else if (k == "--append") {
            if (v.empty()) throw usage_error("--append needs a file");
            if (!std::ifstream(v)) throw usage_error("--append: cannot read " + v);
            o.append.push_back(v);
        } else if (k == "--reuse") {
            if (v.empty()) throw usage_error("--reuse needs a file");
            o.reuse = v;
        } else if (k == "--scene") {
            if (v == "bending") o.scenes = {test_kind::bending};
            else if (v == "compression") o.scenes = {test_kind::compression};
            else if (v == "both") o.scenes = {test_kind::bending, test_kind::compression};
            else throw usage_error(fmt::format("--scene must be bending, compression or both, got '{}'", v));
            o.command += " --scene " + v;
        }
    }
    if (o.quick && !sizes_given) o.sizes.erase(std::remove(o.sizes.begin(), o.sizes.end(), 0.0025), o.sizes.end());
    if (std::find(o.sizes.begin(), o.sizes.end(), o.base_d) == o.sizes.end()) {
        o.sizes.push_back(o.base_d);
        std::sort(o.sizes.begin(), o.sizes.end(), std::greater<>());
    }
    if (o.drive_sizes.empty()) o.drive_sizes = o.sizes;
    if (o.drive_sizes_compression.empty()) o.drive_sizes_compression = o.drive_sizes;
    return o;
}

/// One single-knob setting of the sweep.
struct planned {
    std::string knob, value; ///< value as written in the tables
    setting s;
};

/// The settings the study runs: the base, the reference and each knob's values.
struct sweep {
    setting base, reference;
    std::vector<double> sizes; ///< of the size knob, largest first; the finest is its reference
    std::vector<double> drive_sizes; ///< of the drive knob: the adaptive drive against the constant one at each
    std::vector<double> drive_sizes_compression; ///< the drive knob's sizes in compression

    /// Whether the drive knob runs at size d in scene k.
    [[nodiscard]] bool drive_at(test_kind k, double d) const {
        const auto& list = k == test_kind::compression ? drive_sizes_compression : drive_sizes;
        return std::find(list.begin(), list.end(), d) != list.end();
    }
    std::vector<double> dt_values{0.05, 0.1, 0.2, 0.5, 0.7, 0.9};
    std::vector<double> speed_values{0.002, 0.02, 0.2, 2.0};
    std::vector<double> alpha_values{0.0, 0.2, 0.7};
    std::vector<planned> plan; ///< the single-knob settings, in the order they run

    /// The base setting changed by `f`.
    template <class F>
    [[nodiscard]] setting with(F&& f) const {
        setting s = base;
        f(s);
        return s;
    }
};

inline sweep make_sweep(const options& o) {
    sweep w;
    w.base.d = o.base_d;
    w.reference = w.base;
    w.reference.dt_factor = 0.05;
    w.sizes = o.sizes;
    w.drive_sizes = o.drive_sizes;
    w.drive_sizes_compression = o.drive_sizes_compression;
    auto& plan = w.plan;
    plan.push_back({"base", "base", w.base});
    plan.push_back({"reference", "reference", w.reference});
    for (double f : w.dt_values)
        plan.push_back({"dt", fmt::format("{:g}", f), w.with([&](setting& s) { s.dt_factor = f; })});
    for (double v : w.speed_values)
        plan.push_back({"speed", fmt::format("{:g} m/s", v), w.with([&](setting& s) { s.speed = v; })});
    for (double d : w.sizes) plan.push_back({"size", mm(d), w.with([&](setting& s) { s.d = d; })});
    plan.push_back({"precision", "double, 0.002 m/s", w.base});
    plan.push_back({"precision", "float, 0.002 m/s", w.with([](setting& s) { s.single = true; })});
    plan.push_back({"integrator", "velocity Verlet", w.base});
    plan.push_back({"integrator", "symplectic Euler", w.with([](setting& s) { s.euler = true; })});
    for (double a : w.alpha_values)
        plan.push_back({"damping", a > 0 ? fmt::format("alpha {:g}", a) : std::string("off"),
                        w.with([&](setting& s) { s.alpha = a; })});
    plan.push_back({"contacts", "on", w.base});
    plan.push_back({"contacts", "off", w.with([](setting& s) { s.contacts = false; })});
    std::vector<double> drive_all = w.drive_sizes; // either scene's; run_knobs picks the scene's
    for (double d : w.drive_sizes_compression)
        if (std::find(drive_all.begin(), drive_all.end(), d) == drive_all.end()) drive_all.push_back(d);
    std::sort(drive_all.begin(), drive_all.end(), std::greater<>());
    for (double d : drive_all) {
        plan.push_back({"drive", "constant, " + mm(d), w.with([&](setting& s) { s.d = d; })});
        plan.push_back({"drive", "adaptive, " + mm(d), w.with([&](setting& s) {
                            s.d = d;
                            s.adaptive = true;
                        })});
    }
    return w;
}

} // namespace trade_study
