// SPDX-License-Identifier: MIT
// What each speed knob costs in accuracy (issue 5 item 4). Runs the paper's three-point bending
// and uniaxial compression scenes (2D) at a base setting, at a converged reference, and with one
// knob changed at a time (time step fraction, loading speed, particle size, float/double,
// integrator, Cundall local damping, contacts between bonded pairs), then runs and verifies the
// fastest combination within 1 % and 5 %. Writes docs/trade-offs.md, docs/trade-offs/runs.csv,
// the plot data (*.dat), gnuplot scripts (*.gp) and, where gnuplot is installed, PNG plots.
// Every run is on one thread, one after the other, timed by its CPU time (std::clock).
//   trade_study [--quick] [--out docs] [--sizes 0.02,0.01,0.005,0.0025] [--reuse docs/trade-offs/runs.csv]
// --quick leaves out d = 2.5 mm (the size errors are then against d = 5 mm): about 40 min on one
// core, the full study about two hours. --reuse rewrites the page from an earlier study's CSV
// without running anything (runs it lacks are run). Each run is also appended to
// trade-offs/runs.journal.csv as it ends: a study cut short goes on with --reuse of that file. The page ends with extra_sections(): the
// markdown files given with --append (scripts/trade_study.sh: "Stability at the extremes").
#include "common/guarded_main.hpp"
#include "common/specimen_run.hpp"

#include <floe/floe.hpp>

#include <fmt/format.h>

#include <algorithm>
#include <charconv>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <map>
#include <set>
#include <sstream>
#include <stdexcept>
#include <string>
#include <string_view>
#include <tuple>
#include <utility>
#include <vector>

namespace {

using floe::scene::test_kind;
constexpr double no_value = std::numeric_limits<double>::quiet_NaN();

struct usage_error : std::invalid_argument {
    using std::invalid_argument::invalid_argument;
};

// --- settings and runs -----------------------------------------------------------------------

/// The knobs of one run; the defaults are the base setting.
struct setting {
    double dt_factor = 0.5;  ///< of the critical step
    double speed = 0.002;    ///< m/s
    double d = 0.01;         ///< m
    bool single = false;     ///< float instead of double
    bool euler = false;      ///< symplectic Euler instead of velocity Verlet
    double alpha = 0.0;      ///< Cundall local damping
    bool contacts = true;    ///< contacts between bonded pairs
};

bool operator==(const setting& a, const setting& b) {
    return a.dt_factor == b.dt_factor && a.speed == b.speed && a.d == b.d && a.single == b.single &&
           a.euler == b.euler && a.alpha == b.alpha && a.contacts == b.contacts;
}

std::string key(test_kind k, const setting& s) {
    return fmt::format("{}|{}|{}|{}|{}|{}|{}|{}", int(k), s.dt_factor, s.speed, s.d, s.single, s.euler, s.alpha,
                       s.contacts);
}

const char* scene_name(test_kind k) { return k == test_kind::bending ? "bending" : "compression"; }
const char* strength_name(test_kind k) { return k == test_kind::bending ? "sigma_f" : "sigma_c"; }

std::string mm(double d) { return fmt::format("{:g} mm", 1000 * d); }

/// Every knob of `s` that differs from `base`, or "base".
std::string describe(const setting& s, const setting& base) {
    std::vector<std::string> parts;
    if (s.dt_factor != base.dt_factor) parts.push_back(fmt::format("dt {:g} crit", s.dt_factor));
    if (s.speed != base.speed) parts.push_back(fmt::format("{:g} m/s", s.speed));
    if (s.d != base.d) parts.push_back("d " + mm(s.d));
    if (s.single != base.single) parts.push_back(s.single ? "float" : "double");
    if (s.euler != base.euler) parts.push_back(s.euler ? "symplectic Euler" : "velocity Verlet");
    if (s.alpha != base.alpha) parts.push_back(s.alpha > 0 ? fmt::format("alpha {:g}", s.alpha) : "no local damping");
    if (s.contacts != base.contacts) parts.push_back(s.contacts ? "bonded contacts on" : "bonded contacts off");
    if (parts.empty()) return "base";
    std::string out = parts.front();
    for (std::size_t k = 1; k < parts.size(); ++k) out += ", " + parts[k];
    return out;
}

/// What one run gave.
struct outcome {
    std::string status = "ok"; ///< "ok", "refused: ..." or "failed: ..."
    double e_s = no_value, strength = no_value, wall = 0.0 /* CPU s */, dt = 0.0, dt_critical = 0.0, residual = no_value;
    std::uint64_t steps = 0;
    std::size_t broken = 0, particles = 0, bonds = 0;
    int repeats = 1; ///< runs timed (wall holds the shortest CPU time)
    [[nodiscard]] bool ok() const { return status == "ok"; }
};

/// Options that shape every run (not knobs).
struct study_options {
    double max_time = 5.0;        ///< s of simulated time at the base speed; scaled with 1/speed
    double sample_interval = 1e-4; ///< s at the base speed; scaled with 1/speed (same travel a sample)
};

template <class Integ, class Dim>
run::report run_one(const run::params& p, Dim dim, const std::string& label) {
    const auto start = std::chrono::steady_clock::now();
    auto last = start;
    return run::run_with<Integ>(p, dim, [&](double t, double load, std::size_t broken) {
        const auto now = std::chrono::steady_clock::now();
        if (now - last < std::chrono::seconds(60)) return;
        last = now;
        fmt::print(stderr, "      {}: t = {:.4f} s simulated, P = {:.1f} N, {} broken ({:.0f} s wall)\n", label, t,
                   load, broken, std::chrono::duration<double>(now - start).count());
    });
}

/// Runs one case; a refusal by the library or a failed run is a result, not an error.
outcome run_case(test_kind kind, const setting& s, const study_options& o, const std::string& label) {
    run::params p;
    p.kind = kind;
    p.d = s.d;
    p.dt_rule = "auto";
    p.dt_factor = s.dt_factor;
    p.speed = s.speed;
    p.local_damping = s.alpha;
    p.contact_bonded = s.contacts;
    p.threads = 1;
    const double scale = 0.002 / s.speed; // the same tool travel per sample and at max_time
    p.test.sample_interval = o.sample_interval * scale;
    p.test.max_time = o.max_time * scale;
    p.fill_geometry();
    outcome out;
    try {
        run::report r;
        if (s.single) {
            const floe::disk2d<float> dim{float(p.thickness)};
            r = s.euler ? run_one<floe::integrate::symplectic_euler>(p, dim, label)
                        : run_one<floe::integrate::velocity_verlet>(p, dim, label);
        } else {
            const floe::disk2d<double> dim{p.thickness};
            r = s.euler ? run_one<floe::integrate::symplectic_euler>(p, dim, label)
                        : run_one<floe::integrate::velocity_verlet>(p, dim, label);
        }
        out.e_s = r.outcome.result.modulus;
        out.strength = r.outcome.result.strength;
        out.wall = r.cpu;
        out.steps = r.steps;
        out.dt = r.dt;
        out.dt_critical = r.dt_critical;
        out.broken = r.broken;
        out.residual = 100.0 * r.energy.relative_residual();
        out.particles = r.specimen.specimen_particles;
        out.bonds = r.bonds;
        if (!r.outcome.error.empty()) out.status = "failed: " + r.outcome.error;
        else if (!(std::isfinite(out.e_s) && out.e_s > 0.0))
            out.status = fmt::format("failed: no rising branch to measure E_s on ({} steps)", r.steps);
        else if (!r.outcome.failed)
            out.status = fmt::format("failed: the specimen did not fail within {:g} s simulated", p.test.max_time);
    } catch (const floe::unstable_time_step& e) {
        out.status = std::string("refused: ") + e.what();
    } catch (const std::invalid_argument& e) { // floe::invalid_argument
        out.status = std::string("refused: ") + e.what();
    } catch (const std::exception& e) {
        out.status = std::string("failed: ") + e.what();
    }
    return out;
}

/// The runs, each done once.
class runner {
public:
    explicit runner(study_options o) : o_(o) {}

    /// The run of `s` in scene `k`, run on first use. A run shorter than `short_run` seconds of
    /// CPU time is repeated (the results are the same to the bit) until `short_run` seconds
    /// have passed, at most `max_repeats` times, and its shortest CPU time is kept.
    const outcome& get(test_kind k, const setting& s, const setting& base) {
        const std::string id = key(k, s);
        if (const auto it = done_.find(id); it != done_.end()) return it->second;
        const std::string label = fmt::format("{} [{}]", scene_name(k), describe(s, base));
        ++count_;
        fmt::print(stderr, "[{}{}] {} ...\n", count_, count_ <= planned_ ? fmt::format("/{}", planned_) : "", label);
        outcome r = run_case(k, s, o_, label);
        elapsed_ += r.wall;
        if (r.ok() && r.wall < short_run) {
            double spent = r.wall;
            int reps = 1;
            for (; spent < short_run && reps < max_repeats; ++reps) {
                const outcome again = run_case(k, s, o_, label);
                spent += again.wall;
                r.wall = std::min(r.wall, again.wall);
            }
            elapsed_ += spent - r.wall;
            r.repeats = reps;
        }
        const auto& out = done_.emplace(id, r).first->second;
        if (on_run) on_run(k, s, out);
        if (out.ok())
            fmt::print(stderr, "      E_s = {:.4g} GPa, {} = {:.4g} MPa, {} steps, {:.2f} s CPU{} ({:.0f} s so far)\n",
                       out.e_s / 1e9, strength_name(k), out.strength / 1e6, out.steps, out.wall,
                       out.repeats > 1 ? fmt::format(" (shortest of {})", out.repeats) : "", elapsed_);
        else fmt::print(stderr, "      {}\n", out.status);
        return out;
    }
    /// Runs `s` once more and keeps the shorter CPU time (for the base, whose time every
    /// speed-up divides).
    const outcome& retime(test_kind k, const setting& s, const setting& base) {
        outcome& r = done_.at(key(k, s));
        if (!r.ok() || preloaded_.count(key(k, s)) > 0) return r; // read with --reuse: timed when it ran
        fmt::print(stderr, "[again] {} [{}] ...\n", scene_name(k), describe(s, base));
        const outcome again = run_case(k, s, o_, scene_name(k));
        elapsed_ += again.wall;
        fmt::print(stderr, "      {:.2f} s CPU (first {:.2f} s)\n", again.wall, r.wall);
        r.wall = std::min(r.wall, again.wall);
        r.repeats += 1;
        return r;
    }
    /// A run read from an earlier study's CSV (`--reuse`); the first one of a setting counts.
    void preload(test_kind k, const setting& s, const outcome& r) {
        done_.emplace(key(k, s), r);
        preloaded_.insert(key(k, s));
    }
    [[nodiscard]] std::size_t size() const noexcept { return done_.size(); }
    /// The runs run here (not read with --reuse).
    [[nodiscard]] std::size_t count() const noexcept { return count_; }
    void plan(std::size_t n) { planned_ = n; }
    [[nodiscard]] double elapsed() const noexcept { return elapsed_; }
    static constexpr double short_run = 3.0;
    static constexpr int max_repeats = 200;
    /// Called after each run done here (the journal).
    std::function<void(test_kind, const setting&, const outcome&)> on_run;

private:
    study_options o_;
    std::map<std::string, outcome> done_;
    std::set<std::string> preloaded_;
    std::size_t count_ = 0, planned_ = 0;
    double elapsed_ = 0.0;
};

// --- the study -------------------------------------------------------------------------------

double rel(double x, double ref) { return 100.0 * (x / ref - 1.0); }

/// One row of a knob's table.
struct row {
    test_kind kind;
    std::string knob;  ///< "dt", "speed", "size", "precision", "integrator", "damping", "contacts", ...
    std::string value; ///< the knob's value, as written in the tables
    setting s;
    outcome r;
    double err_e = no_value, err_f = no_value; ///< % against the knob's reference
    double speedup = no_value;            ///< base wall / this wall
    double pair_e = no_value, pair_f = no_value; ///< float rows: % against double at the same speed
    bool reference = false;          ///< the error is zero by definition
};

struct knob_spec {
    std::string id, title;
};

const std::vector<knob_spec> knobs = {
    {"dt", "Time step (fraction of the critical step)"},
    {"speed", "Loading speed"},
    {"size", "Particle size"},
    {"precision", "Scalar: float against double"},
    {"integrator", "Integrator"},
    {"damping", "Cundall local damping"},
    {"contacts", "Contacts between bonded pairs"},
};

/// A candidate value of a knob for the recommendation.
struct candidate {
    std::string value;
    std::function<void(setting&)> apply;
    double error = no_value;   ///< max(|err E_s|, |err strength|), %, of its single-knob run
    double speedup = no_value; ///< over the base value of the knob
    bool base = false;
};

struct combo_try {
    setting s;
    outcome r;
    double err_e = no_value, err_f = no_value, speedup = no_value;
    std::string note;
};

struct recommendation {
    test_kind kind;
    double tol;
    std::vector<combo_try> tries;
    bool verified = false;
};

std::string fmt_pct(double v) { return std::isfinite(v) ? fmt::format("{:+.2f} %", v) : std::string("-"); }
std::string fmt_num(double v, const char* spec) {
    return std::isfinite(v) ? fmt::vformat(spec, fmt::make_format_args(v)) : std::string("-");
}

/// Wall seconds: three significant digits below 10 s, one decimal above.
std::string fmt_wall(double v) {
    if (!std::isfinite(v)) return "-";
    return v < 10.0 ? fmt::format("{:.3g}", v) : fmt::format("{:.1f}", v);
}

std::string csv_quote(const std::string& s) {
    std::string out = "\"";
    for (char c : s) out += c == '"' ? std::string("\"\"") : std::string(1, c);
    return out + "\"";
}

/// A status short enough for a table cell.
std::string short_status(const outcome& r) {
    std::string s = r.status; // the reason's first clause; the CSV keeps all of it
    if (const auto semi = s.find("; "); semi != std::string::npos) s.resize(semi);
    if (s.size() > 200) s = s.substr(0, 197) + "...";
    for (char& c : s)
        if (c == '|' || c == '\n') c = ' ';
    return s;
}

/// Parses a comma-separated list of sizes, m.
std::vector<double> parse_sizes(std::string_view list) {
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

/// The fields of one CSV line ("" quotes, "" escapes inside them).
std::vector<std::string> csv_fields(const std::string& line) {
    std::vector<std::string> out(1);
    bool quoted = false;
    for (std::size_t i = 0; i < line.size(); ++i) {
        const char c = line[i];
        if (quoted) {
            if (c == '"' && i + 1 < line.size() && line[i + 1] == '"') {
                out.back() += '"';
                ++i;
            } else if (c == '"') {
                quoted = false;
            } else {
                out.back() += c;
            }
        } else if (c == '"') {
            quoted = true;
        } else if (c == ',') {
            out.emplace_back();
        } else if (c != '\r') {
            out.back() += c;
        }
    }
    return out;
}

/// The runs of an earlier study's runs.csv, by scene and setting (`--reuse`).
std::vector<std::tuple<test_kind, setting, outcome>> read_runs(const std::filesystem::path& file) {
    std::ifstream f(file);
    if (!f) throw usage_error("--reuse: cannot read " + file.string());
    std::string line;
    if (!std::getline(f, line)) throw usage_error("--reuse: " + file.string() + " is empty");
    const auto names = csv_fields(line);
    auto column = [&](const std::string& name, bool required = true) -> std::ptrdiff_t {
        const auto it = std::find(names.begin(), names.end(), name);
        if (it == names.end()) {
            if (required) throw usage_error("--reuse: " + file.string() + " has no column " + name);
            return -1;
        }
        return it - names.begin();
    };
    const auto c_scene = column("scene"), c_dt = column("dt_factor"), c_speed = column("speed"), c_d = column("d"),
               c_scalar = column("scalar"), c_integ = column("integrator"), c_alpha = column("local_damping"),
               c_contacts = column("contact_bonded"), c_status = column("status"), c_e = column("E_s"),
               c_f = column("strength"), c_wall = column("cpu_s"), c_steps = column("steps"), c_step = column("dt"),
               c_crit = column("dt_critical"), c_broken = column("broken_bonds"), c_res = column("energy_residual_pct"),
               c_part = column("particles"), c_bonds = column("bonds"), c_reps = column("timed_runs", false);
    std::vector<std::tuple<test_kind, setting, outcome>> out;
    for (int n = 2; std::getline(f, line); ++n) {
        if (line.empty()) continue;
        const auto v = csv_fields(line);
        if (v.size() != names.size())
            throw usage_error(fmt::format("--reuse: {} line {} has {} fields, the header {}", file.string(), n, v.size(),
                                          names.size()));
        auto number = [&](std::ptrdiff_t c) {
            if (c < 0 || v[std::size_t(c)].empty()) return no_value;
            const std::string& t = v[std::size_t(c)];
            double x = 0;
            const auto [end, ec] = std::from_chars(t.data(), t.data() + t.size(), x);
            if (ec != std::errc() || end != t.data() + t.size())
                throw usage_error(fmt::format("--reuse: {} line {}: '{}' is not a number", file.string(), n, t));
            return x;
        };
        const std::string& scene = v[std::size_t(c_scene)];
        if (scene != "bending" && scene != "compression")
            throw usage_error(fmt::format("--reuse: {} line {}: unknown scene '{}'", file.string(), n, scene));
        setting s;
        s.dt_factor = number(c_dt);
        s.speed = number(c_speed);
        s.d = number(c_d);
        s.single = v[std::size_t(c_scalar)] == "float";
        s.euler = v[std::size_t(c_integ)] == "symplectic_euler";
        s.alpha = number(c_alpha);
        s.contacts = number(c_contacts) != 0.0;
        outcome r;
        r.status = v[std::size_t(c_status)];
        r.e_s = number(c_e);
        r.strength = number(c_f);
        r.wall = number(c_wall);
        r.steps = std::uint64_t(number(c_steps));
        r.dt = number(c_step);
        r.dt_critical = number(c_crit);
        r.broken = std::size_t(number(c_broken));
        r.residual = number(c_res);
        r.particles = std::size_t(number(c_part));
        r.bonds = std::size_t(number(c_bonds));
        if (const double reps = number(c_reps); std::isfinite(reps)) r.repeats = int(reps);
        out.emplace_back(scene == "bending" ? test_kind::bending : test_kind::compression, s, r);
    }
    return out;
}

double parse_positive(const std::string& opt, const std::string& s) {
    double v = 0;
    const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
    if (s.empty() || ec != std::errc() || end != s.data() + s.size() || !std::isfinite(v) || !(v > 0))
        throw usage_error(fmt::format("{} must be a positive number, got '{}'", opt, s));
    return v;
}

std::string cpu_model() {
    std::ifstream f("/proc/cpuinfo");
    for (std::string line; std::getline(f, line);)
        if (line.rfind("model name", 0) == 0)
            if (const auto colon = line.find(':'); colon != std::string::npos) return line.substr(colon + 2);
    return "unknown CPU";
}

/// Writes the page: `body`, then `appendix` (the sections other tools add, e.g. "Stability at
/// the extremes"; empty where none is given), one blank line between them.
void write_page(const std::filesystem::path& file, std::string body, const std::string& appendix) {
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
std::string extra_sections(const std::vector<std::string>& files) {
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

void print_help(const char* prog) {
    fmt::print("usage: {} [--quick] [--out DIR] [--sizes LIST] [--d D] [--max-time T] [--scene S] [--reuse FILE]\n"
               "       [--append FILE]...\n"
               "  --quick        leave out d = 2.5 mm (the particle-size errors are then against 5 mm)\n"
               "  --out DIR      write DIR/trade-offs.md and DIR/trade-offs/ [docs]\n"
               "  --sizes LIST   particle sizes of the size knob, m, comma-separated [0.02,0.01,0.005,0.0025]\n"
               "  --d D          particle size of the base setting, m (for quick checks of the pipeline) [0.01]\n"
               "  --max-time T   simulated time limit at 0.002 m/s, s, scaled with 1/speed [5]\n"
               "  --scene S      bending, compression or both [both]\n"
               "  --reuse FILE   take the runs from the runs.csv of an earlier study with the same options\n"
               "                 (the runs it lacks are run) and rewrite the page, CSV and plots\n"
               "  --append FILE  append FILE (markdown) to the page as its last section(s); may be repeated\n"
               "  --help         this help\n"
               "Every run uses one thread, one after the other: --quick takes about 40 min, the full study about\n"
               "two hours (d = 2.5 mm is some 70 min of it).\n",
               prog);
}

} // namespace

int main(int argc, char** argv) {
    return cli::guarded_main([&] {
        std::string out_dir = "docs";
        bool quick = false, sizes_given = false;
        std::vector<double> sizes{0.02, 0.01, 0.005, 0.0025};
        study_options so;
        double base_d = 0.01;
        std::vector<test_kind> scenes{test_kind::bending, test_kind::compression};
        std::string command = "build/release/examples/trade_study";
        std::string reuse;               // runs.csv of an earlier study
        std::vector<std::string> append; // markdown files appended to the page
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
                return 0;
            }
            if (k == "--quick") {
                if (has_value) throw usage_error("--quick takes no value");
                quick = true;
                command += " --quick";
                continue;
            }
            if (k != "--out" && k != "--sizes" && k != "--d" && k != "--max-time" && k != "--scene" && k != "--reuse" &&
                k != "--append")
                throw usage_error(fmt::format("unknown option '{}' (see --help)", k));
            if (!has_value) {
                if (i + 1 >= argc) throw usage_error(fmt::format("option {} needs a value", k));
                v = argv[++i];
            }
            if (k == "--out") {
                if (v.empty()) throw usage_error("--out needs a directory");
                out_dir = v;
                if (v != "docs") command += " --out " + v;
            } else if (k == "--sizes") {
                sizes = parse_sizes(v);
                sizes_given = true;
                command += " --sizes " + v;
            } else if (k == "--d") {
                base_d = parse_positive(k, v);
                if (base_d > 0.035) throw usage_error("--d must not exceed 0.035 m");
                command += " --d " + v;
            } else if (k == "--max-time") {
                so.max_time = parse_positive(k, v);
                command += " --max-time " + v;
            } else if (k == "--append") {
                if (v.empty()) throw usage_error("--append needs a file");
                if (!std::ifstream(v)) throw usage_error("--append: cannot read " + v);
                append.push_back(v);
            } else if (k == "--reuse") {
                if (v.empty()) throw usage_error("--reuse needs a file");
                reuse = v;
            } else if (k == "--scene") {
                if (v == "bending") scenes = {test_kind::bending};
                else if (v == "compression") scenes = {test_kind::compression};
                else if (v == "both") scenes = {test_kind::bending, test_kind::compression};
                else throw usage_error(fmt::format("--scene must be bending, compression or both, got '{}'", v));
                command += " --scene " + v;
            }
        }
        if (quick && !sizes_given) sizes.erase(std::remove(sizes.begin(), sizes.end(), 0.0025), sizes.end());
        if (std::find(sizes.begin(), sizes.end(), base_d) == sizes.end()) {
            sizes.push_back(base_d);
            std::sort(sizes.begin(), sizes.end(), std::greater<>());
        }
        const std::filesystem::path top(out_dir);
        const std::filesystem::path dir = top / "trade-offs";
        std::filesystem::create_directories(dir);
        const auto study_start = std::chrono::steady_clock::now();

        setting base;
        base.d = base_d;
        setting reference = base;
        reference.dt_factor = 0.05;
        const std::vector<double> dt_values{0.05, 0.1, 0.2, 0.5, 0.7, 0.9};
        const std::vector<double> speed_values{0.002, 0.02, 0.2, 2.0};
        const std::vector<double> alpha_values{0.0, 0.2, 0.7};

        // the single-knob settings, in the order they run
        struct planned {
            std::string knob, value;
            setting s;
        };
        std::vector<planned> plan;
        auto with = [&](auto&& f) {
            setting s = base;
            f(s);
            return s;
        };
        plan.push_back({"base", "base", base});
        plan.push_back({"reference", "reference", reference});
        for (double f : dt_values)
            plan.push_back({"dt", fmt::format("{:g}", f), with([&](setting& s) { s.dt_factor = f; })});
        for (double v : speed_values)
            plan.push_back({"speed", fmt::format("{:g} m/s", v), with([&](setting& s) { s.speed = v; })});
        for (double d : sizes) plan.push_back({"size", mm(d), with([&](setting& s) { s.d = d; })});
        plan.push_back({"precision", "double, 0.002 m/s", base});
        plan.push_back({"precision", "float, 0.002 m/s", with([](setting& s) { s.single = true; })});
        plan.push_back({"integrator", "velocity Verlet", base});
        plan.push_back({"integrator", "symplectic Euler", with([](setting& s) { s.euler = true; })});
        for (double a : alpha_values)
            plan.push_back({"damping", a > 0 ? fmt::format("alpha {:g}", a) : std::string("off"),
                            with([&](setting& s) { s.alpha = a; })});
        plan.push_back({"contacts", "on", base});
        plan.push_back({"contacts", "off", with([](setting& s) { s.contacts = false; })});

        runner runs(so);
        if (!reuse.empty()) {
            for (const auto& [k, s, r] : read_runs(reuse)) runs.preload(k, s, r);
            fmt::print(stderr, "read {} runs from {}\n", runs.size(), reuse);
        }
        // the journal: each run as it ends, in the columns --reuse reads, so that a study cut
        // short is resumed with `--reuse <out>/trade-offs/runs.journal.csv`
        const std::filesystem::path journal = dir / "runs.journal.csv";
        const bool continues = !reuse.empty() && std::filesystem::exists(journal) &&
                               std::filesystem::equivalent(std::filesystem::path(reuse), journal);
        if (!continues) {
            std::ofstream j(journal, std::ios::trunc);
            j << "scene,dt_factor,speed,d,scalar,integrator,local_damping,contact_bonded,status,E_s,strength,cpu_s,"
                 "steps,dt,dt_critical,broken_bonds,energy_residual_pct,particles,bonds,timed_runs\n";
        }
        runs.on_run = [&journal](test_kind k, const setting& s, const outcome& r) {
            std::ofstream j(journal, std::ios::app);
            const auto full = [](double v) { return std::isfinite(v) ? fmt::format("{:.10g}", v) : std::string(); };
            j << fmt::format("{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{}\n", scene_name(k), s.dt_factor,
                             s.speed, s.d, s.single ? "float" : "double",
                             s.euler ? "symplectic_euler" : "velocity_verlet", s.alpha, s.contacts ? 1 : 0,
                             csv_quote(r.status), full(r.e_s), full(r.strength), full(r.wall), r.steps, full(r.dt),
                             full(r.dt_critical), r.broken, full(r.residual), r.particles, r.bonds, r.repeats);
        };
        {
            std::map<std::string, int> distinct;
            for (const auto k : scenes)
                for (const auto& p : plan) distinct[key(k, p.s)] = 1;
            runs.plan(distinct.size());
        }
        std::vector<row> rows;
        for (const auto k : scenes) {
            const outcome& base_r = runs.get(k, base, base);
            const outcome& ref_r = runs.get(k, reference, base);
            auto add = [&](const std::string& knob, const std::string& value, const setting& s, const outcome& ref,
                           bool is_ref) -> row& {
                row w{k, knob, value, s, runs.get(k, s, base)};
                if (w.r.ok() && ref.ok()) {
                    w.err_e = rel(w.r.e_s, ref.e_s);
                    w.err_f = rel(w.r.strength, ref.strength);
                }
                w.reference = is_ref;
                rows.push_back(w);
                return rows.back();
            };
            // the finest size is the size knob's reference: run it first so its errors are known
            setting finest = with([&](setting& s) { s.d = sizes.back(); });
            const outcome& finest_r = runs.get(k, finest, base);
            for (const auto& p : plan) {
                if (p.knob == "base" || p.knob == "reference") continue;
                if (p.knob == "size") add(p.knob, p.value, p.s, finest_r, p.s.d == sizes.back());
                else add(p.knob, p.value, p.s, ref_r, p.s == reference);
                // float refused at the base speed: run it where the drive is resolved, beside
                // double at the same speed
                if (p.knob == "precision" && p.s.single && !rows.back().r.ok()) {
                    for (double v : speed_values) {
                        if (v == base.speed) continue;
                        setting f = with([&](setting& s) {
                            s.single = true;
                            s.speed = v;
                        });
                        setting dbl = with([&](setting& s) { s.speed = v; });
                        row& fr = add("precision", fmt::format("float, {:g} m/s", v), f, ref_r, false);
                        if (fr.r.status.rfind("refused", 0) == 0) continue;
                        row dr = add("precision", fmt::format("double, {:g} m/s", v), dbl, ref_r, false);
                        row& fr2 = rows[rows.size() - 2];
                        if (fr2.r.ok() && dr.r.ok()) {
                            fr2.pair_e = rel(fr2.r.e_s, dr.r.e_s);
                            fr2.pair_f = rel(fr2.r.strength, dr.r.strength);
                        }
                        break;
                    }
                } else if (p.knob == "precision" && p.s.single && base_r.ok()) {
                    row& fr = rows.back();
                    fr.pair_e = rel(fr.r.e_s, base_r.e_s);
                    fr.pair_f = rel(fr.r.strength, base_r.strength);
                }
            }
            // the base once more, at the end: every speed-up divides its CPU time
            runs.retime(k, base, base);
        }
        for (auto& w : rows) {
            w.r = runs.get(w.kind, w.s, base); // with the base's final CPU time
            const outcome& b = runs.get(w.kind, base, base);
            if (w.r.ok() && b.ok()) w.speedup = b.wall / w.r.wall;
        }
        runs.plan(0);

        // --- recommendation -------------------------------------------------------------
        auto find_row = [&](test_kind k, const std::string& knob, const setting& s) -> const row* {
            for (const auto& w : rows)
                if (w.kind == k && w.knob == knob && w.s == s) return &w;
            return nullptr;
        };
        auto max_err = [](double a, double b) {
            return std::isfinite(a) && std::isfinite(b) ? std::max(std::abs(a), std::abs(b)) : no_value;
        };
        // candidates of every knob but particle size (a modelling choice)
        auto candidates = [&](test_kind k, const std::string& knob) {
            std::vector<candidate> out;
            auto add_row = [&](const row* w, std::function<void(setting&)> apply, bool is_base) {
                if (w == nullptr) return;
                candidate c{w->value, std::move(apply), max_err(w->err_e, w->err_f), w->speedup, is_base};
                if (!w->r.ok()) c.error = no_value;
                // time step and speed change the number of steps, not the work of one: their cost
                // is the step count (exact), where the CPU time would add noise
                const outcome& b = runs.get(k, base, base);
                if ((knob == "dt" || knob == "speed") && w->r.ok() && b.ok())
                    c.speedup = double(b.steps) / double(w->r.steps);
                out.push_back(std::move(c));
            };
            if (knob == "dt")
                for (double f : dt_values)
                    add_row(find_row(k, "dt", with([&](setting& s) { s.dt_factor = f; })),
                            [f](setting& s) { s.dt_factor = f; }, f == base.dt_factor);
            if (knob == "speed")
                for (double v : speed_values)
                    add_row(find_row(k, "speed", with([&](setting& s) { s.speed = v; })),
                            [v](setting& s) { s.speed = v; }, v == base.speed);
            if (knob == "integrator") {
                add_row(find_row(k, "integrator", base), [](setting& s) { s.euler = false; }, true);
                add_row(find_row(k, "integrator", with([](setting& s) { s.euler = true; })),
                        [](setting& s) { s.euler = true; }, false);
            }
            if (knob == "damping")
                for (double a : alpha_values)
                    add_row(find_row(k, "damping", with([&](setting& s) { s.alpha = a; })),
                            [a](setting& s) { s.alpha = a; }, a == base.alpha);
            if (knob == "contacts") {
                add_row(find_row(k, "contacts", base), [](setting& s) { s.contacts = true; }, true);
                add_row(find_row(k, "contacts", with([](setting& s) { s.contacts = false; })),
                        [](setting& s) { s.contacts = false; }, false);
            }
            if (knob == "precision") {
                add_row(find_row(k, "precision", base), [](setting& s) { s.single = false; }, true);
                if (!out.empty()) out.back().value = "double";
                // float's own cost: against double at the speed where float ran
                for (const auto& w : rows) {
                    if (w.kind != k || w.knob != "precision" || !w.s.single || !w.r.ok()) continue;
                    const row* d = find_row(k, "precision", with([&](setting& s) { s.speed = w.s.speed; }));
                    candidate c{"float", [](setting& s) { s.single = true; }, max_err(w.pair_e, w.pair_f), no_value, false};
                    if (d != nullptr && d->r.ok()) c.speedup = d->r.wall / w.r.wall;
                    out.push_back(std::move(c));
                }
            }
            return out;
        };
        const std::vector<std::string> combo_knobs{"dt", "speed", "precision", "integrator", "damping", "contacts"};
        constexpr double min_gain = 1.10; // a value off the base must be faster than this, beyond timing noise
        std::vector<recommendation> recs;
        for (const auto k : scenes) {
            const outcome& base_r = runs.get(k, base, base);
            const outcome& ref_r = runs.get(k, reference, base);
            for (const double tol : {1.0, 5.0}) {
                recommendation rec{k, tol, {}, false};
                // per knob: the candidates within the tolerance, fastest first
                std::map<std::string, std::vector<candidate>> ok_values;
                std::map<std::string, std::size_t> pick;
                for (const auto& knob : combo_knobs) {
                    auto c = candidates(k, knob);
                    std::vector<candidate> within;
                    for (auto& x : c)
                        if (x.base || (std::isfinite(x.error) && x.error <= tol && std::isfinite(x.speedup) &&
                                       x.speedup >= min_gain))
                            within.push_back(x);
                    // the base value only where it is itself within the tolerance, or nothing is
                    const bool base_ok = std::any_of(within.begin(), within.end(), [&](const candidate& x) {
                        return x.base && std::isfinite(x.error) && x.error <= tol;
                    });
                    if (!base_ok && within.size() > 1)
                        within.erase(std::remove_if(within.begin(), within.end(), [](const candidate& x) { return x.base; }),
                                     within.end());
                    if (!base_ok && knob == "dt") { // slower than the base but within tolerance
                        within.clear();
                        for (auto& x : c)
                            if (std::isfinite(x.error) && x.error <= tol) within.push_back(x);
                        if (within.empty())
                            for (auto& x : c)
                                if (x.base) within.push_back(x);
                    }
                    std::stable_sort(within.begin(), within.end(), [](const candidate& a, const candidate& b) {
                        const double sa = a.base ? 1.0 : a.speedup, sb = b.base ? 1.0 : b.speedup;
                        return sa > sb;
                    });
                    ok_values[knob] = within;
                    pick[knob] = 0;
                }
                std::string note;
                for (int iteration = 0; iteration < 6; ++iteration) {
                    setting s = base;
                    for (const auto& knob : combo_knobs)
                        if (!ok_values[knob].empty()) ok_values[knob][pick[knob]].apply(s);
                    combo_try t{s, runs.get(k, s, base), no_value, no_value, no_value, note};
                    note.clear();
                    if (t.r.ok() && ref_r.ok()) {
                        t.err_e = rel(t.r.e_s, ref_r.e_s);
                        t.err_f = rel(t.r.strength, ref_r.strength);
                    }
                    if (t.r.ok() && base_r.ok()) t.speedup = base_r.wall / t.r.wall;
                    rec.tries.push_back(t);
                    const double err = max_err(t.err_e, t.err_f);
                    if (std::isfinite(err) && err <= tol) {
                        rec.verified = true;
                        break;
                    }
                    // back off: float where the combination is refused, else the knob with the
                    // largest single error one step towards its base value
                    std::string worst;
                    if (t.r.status.rfind("refused", 0) == 0 && s.single) worst = "precision";
                    else {
                        double w = -1;
                        for (const auto& knob : combo_knobs) {
                            const auto& v = ok_values[knob];
                            if (v.empty() || v[pick[knob]].base) continue;
                            const double e = std::isfinite(v[pick[knob]].error) ? v[pick[knob]].error : 1e9;
                            if (e > w) {
                                w = e;
                                worst = knob;
                            }
                        }
                    }
                    if (worst.empty()) break; // nothing left to back off
                    auto& v = ok_values[worst];
                    const std::string from = v[pick[worst]].value;
                    if (worst == "precision" || worst == "integrator" || worst == "damping" || worst == "contacts") {
                        // straight back to the base value
                        for (std::size_t j = 0; j < v.size(); ++j)
                            if (v[j].base) pick[worst] = j;
                        if (!v[pick[worst]].base) v.clear();
                    } else if (pick[worst] + 1 < v.size()) {
                        ++pick[worst];
                    } else {
                        v.clear();
                    }
                    note = fmt::format("backed off {} from {}{}", worst, from,
                                       v.empty() ? std::string() : " to " + v[pick[worst]].value);
                }
                recs.push_back(rec);
            }
        }
        const double study_wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - study_start).count();

        // --- raw results --------------------------------------------------------------------
        {
            std::ofstream csv(dir / "runs.csv");
            csv << "scene,knob,value,dt_factor,speed,d,scalar,integrator,local_damping,contact_bonded,status,E_s,"
                   "strength,err_E_s_pct,err_strength_pct,err_E_s_vs_double_pct,err_strength_vs_double_pct,"
                   "cpu_s,steps,dt,dt_critical,speedup,broken_bonds,energy_residual_pct,particles,bonds,timed_runs\n";
            auto line = [&](test_kind k, const std::string& knob, const std::string& value, const setting& s,
                            const outcome& r, double ee, double ef, double pe, double pf, double su) {
                auto num = [](double v) { return std::isfinite(v) ? fmt::format("{:.6g}", v) : std::string(); };
                auto full = [](double v) { return std::isfinite(v) ? fmt::format("{:.10g}", v) : std::string(); };
                csv << fmt::format("{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{}\n",
                                   scene_name(k), knob, csv_quote(value), s.dt_factor, s.speed, s.d,
                                   s.single ? "float" : "double", s.euler ? "symplectic_euler" : "velocity_verlet",
                                   s.alpha, s.contacts ? 1 : 0, csv_quote(r.status), full(r.e_s), full(r.strength),
                                   num(ee), num(ef), num(pe), num(pf), full(r.wall), r.steps, full(r.dt),
                                   full(r.dt_critical), num(su), r.broken, full(r.residual), r.particles, r.bonds,
                                   r.repeats);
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

        // --- plots --------------------------------------------------------------------------
        constexpr double floor_pct = 1e-3;
        auto clamp = [&](double v) { return std::max(std::abs(v), floor_pct); };
        const std::map<std::string, std::string> style = {
            {"dt", "lc rgb '#1f77b4' pt 7"},        {"speed", "lc rgb '#ff7f0e' pt 5"},
            {"size", "lc rgb '#2ca02c' pt 9"},      {"precision", "lc rgb '#d62728' pt 11"},
            {"integrator", "lc rgb '#9467bd' pt 13"}, {"damping", "lc rgb '#8c564b' pt 15"},
            {"contacts", "lc rgb '#e377c2' pt 4"},
        };
        const std::map<std::string, std::string> series_title = {
            {"dt", "dt fraction"},          {"speed", "loading speed (m/s)"},
            {"size", "d (vs the finest)"},  {"precision", "float (vs double, same speed)"},
            {"integrator", "integrator"},   {"damping", "local damping"},
            {"contacts", "bonded contacts"},
        };
        std::vector<std::string> pngs;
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
            pngs.push_back(sc);
        }
        const bool have_gnuplot = std::system("command -v gnuplot > /dev/null 2>&1") == 0;
        bool plotted = have_gnuplot;
        if (have_gnuplot)
            for (const auto& p : pngs)
                if (std::system(fmt::format("cd '{}' && gnuplot {}.gp", dir.string(), p).c_str()) != 0) {
                    fmt::print(stderr, "warning: gnuplot failed on {}.gp\n", p);
                    plotted = false;
                }
        if (!have_gnuplot) fmt::print(stderr, "warning: gnuplot not found; wrote the .gp scripts only\n");

        // --- the page -----------------------------------------------------------------------
        // timing noise: the time-step runs do the same work per step, so their CPU time per step
        // would be one number without it
        std::string noise;
        for (const auto k : scenes) {
            double lo = std::numeric_limits<double>::infinity(), hi = 0.0;
            for (const auto& w : rows)
                if (w.kind == k && w.knob == "dt" && w.r.ok() && w.r.steps > 0) {
                    const double us = 1e6 * w.r.wall / double(w.r.steps);
                    lo = std::min(lo, us);
                    hi = std::max(hi, us);
                }
            if (hi > 0.0)
                noise += fmt::format("{}{:.1f} to {:.1f} us ({})", noise.empty() ? "" : ", ", lo, hi, scene_name(k));
        }
        noise = noise.empty() ? std::string("not measured")
                              : "the CPU time per step of the time-step runs below, which do the same work per step, "
                                "ranges from " + noise;
        std::ostringstream md;
        md << "# Trade-offs: what each speed knob costs in accuracy\n\n"
           << "> Generated by `" << command << "` (this file, `" << (dir / "runs.csv").string()
           << "`, the plot data and plots in `" << dir.string() << "/`); do not edit by hand, rerun it. "
           << (reuse.empty() ? fmt::format("The study took {:.0f} min; `--reuse {}` added to the command rewrites "
                                           "the page from that CSV without running anything.",
                                           study_wall / 60.0, (dir / "runs.csv").string())
                             : fmt::format("This page was rewritten from the runs of an earlier study, read from its "
                                           "CSV (the command above with `--reuse {}`){}.",
                                           reuse, runs.count() > 0 ? fmt::format("; {} runs it lacked were run now",
                                                                                 runs.count())
                                                                   : std::string()))
           << (append.empty() ? std::string()
                              : " The last section comes from `--append` (scripts/trade_study.sh regenerates the page "
                                "with it).")
           << "\n\n";
        md << "The paper's two 2D scenes, three-point bending and uniaxial compression (E_b = 1 GPa, sigma_b = 1 MPa, "
              "Hertz contacts, E_s from the specimen gauge), run "
           << fmt::format("at a **base** setting: d = {}, dt = 0.5 of the critical step (`--dt auto --dt-factor 0.5`), "
                          "double, velocity Verlet, 0.002 m/s, no local damping, contacts between bonded pairs on "
                          "(the paper's). ",
                          mm(base.d))
           << "Each knob is then changed alone, and each run's E_s and strength (sigma_f, sigma_c) are compared with "
              "the **reference**: the base setting with dt = 0.05 of the critical step, taken as converged in the "
              "time step. Particle size is the exception: it changes the model (h/d, the lattice), not only its "
              "numerical error, so each size is compared with the finest size run ("
           << mm(sizes.back()) << (quick ? ", `--quick`" : "")
           << ") at the base setting, and its row says how far the model at that size is from the finest model.\n\n"
           << fmt::format("Every run uses one thread{}, and the runs of a scene go one after the other (the two "
                          "scenes may run side by side, one `--scene` process each, their runs.journal.csv files "
                          "joined for `--reuse`); the machine has two cores, and a run's time is its process's "
                          "CPU time (std::clock): that leaves out the time it "
                          "waited while other work ran, not the slow-down of sharing caches and memory bandwidth "
                          "with it, so times carry noise ({}). Speed-up is the "
                          "base run's CPU time over the run's. The energy residual is the ledger's |work in - stored "
                          "- dissipated| over the energy that went through it ([model.md](model.md)). A run shorter "
                          "than {:.0f} s is repeated (the results are the same to the bit) until {:.0f} s have passed, "
                          "at most {} times, and its shortest CPU time is kept; the base runs twice, its shorter time "
                          "kept. The tool travel per load-curve sample (0.2 um) and the simulated time limit (10 mm "
                          "of travel) are the same at every speed. A run the library refuses (for example float where "
                          "a drive step is below float's coordinate resolution) or one that fails is a result: its "
                          "status says why.\n\n",
                          reuse.empty() ? " (CPU: " + cpu_model() + ")" : std::string(), noise, runner::short_run,
                          runner::short_run, runner::max_repeats);
        auto scene_ref_line = [&](test_kind k) {
            const outcome& b = runs.get(k, base, base);
            const outcome& rf = runs.get(k, reference, base);
            return fmt::format("| {} | {} | {} | {} | {} | {} | {} | {} | {} |\n", scene_name(k),
                               rf.ok() ? fmt::format("{:.4g}", rf.e_s / 1e9) : short_status(rf),
                               fmt_num(rf.strength / 1e6, "{:.4g}"), fmt_wall(rf.wall), rf.steps,
                               fmt_num(b.e_s / 1e9, "{:.4g}"), fmt_num(b.strength / 1e6, "{:.4g}"),
                               fmt_wall(b.wall), b.steps);
        };
        md << "## Reference and base\n\n"
           << "| scene | reference E_s (GPa) | reference strength (MPa) | CPU (s) | steps | base E_s (GPa) | "
              "base strength (MPa) | CPU (s) | steps |\n| --- | --- | --- | --- | --- | --- | --- | --- | --- |\n";
        for (const auto k : scenes) md << scene_ref_line(k);
        md << "\n";

        // at a glance: per knob and scene, the cheapest value within 1 % and within 5 %
        md << "## At a glance\n\n"
           << "Per knob, the fastest single-knob run whose E_s and strength errors both stay within 1 % (and 5 %), "
              "with its speed-up over the base (CPU time); \"base\" where no other value is both within the "
              "tolerance and at least "
           << fmt::format("{:.0f}", 100 * (min_gain - 1))
           << " % faster. Float against double at its speed; particle size: the coarsest size within the tolerance "
              "of the finest one.\n\n"
           << "| knob |";
        for (const auto k : scenes) md << " " << scene_name(k) << ", within 1 % | " << scene_name(k) << ", within 5 % |";
        md << "\n| --- |";
        for (std::size_t j = 0; j < scenes.size(); ++j) md << " --- | --- |";
        md << "\n";
        for (const auto& kn : knobs) {
            md << "| " << kn.title << " |";
            for (const auto k : scenes)
                for (const double tol : {1.0, 5.0}) {
                    const row* best = nullptr;
                    const row* slow = nullptr; // within the tolerance and faster, but not by min_gain
                    double best_su = 1.0, slow_su = 0.0;
                    if (kn.id == "size") { // a model, not a knob: the coarsest size within the tolerance of the finest
                        for (const auto& w : rows) {
                            if (w.kind != k || w.knob != "size" || !w.r.ok()) continue;
                            const double e = max_err(w.err_e, w.err_f);
                            if (std::isfinite(e) && e <= tol && (best == nullptr || w.speedup > best->speedup)) best = &w;
                        }
                        md << (best == nullptr ? std::string(" - |")
                                               : fmt::format(" {}{}: {:.2f} times as fast |", best->value,
                                                             best->reference ? " (the finest)" : "", best->speedup));
                        continue;
                    }
                    for (const auto& w : rows) {
                        if (w.kind != k || w.knob != kn.id || !w.r.ok() || w.s == base) continue;
                        double e = max_err(w.err_e, w.err_f), su = w.speedup;
                        if (kn.id == "precision") {
                            if (!w.s.single) continue;
                            e = max_err(w.pair_e, w.pair_f);
                            const row* d = find_row(k, "precision", with([&](setting& x) { x.speed = w.s.speed; }));
                            su = d != nullptr && d->r.ok() ? d->r.wall / w.r.wall : no_value;
                        }
                        if (!(std::isfinite(e) && e <= tol && std::isfinite(su))) continue;
                        if (su >= min_gain && su > best_su) {
                            best = &w;
                            best_su = su;
                        } else if (su < min_gain && su > slow_su) {
                            slow = &w;
                            slow_su = su;
                        }
                    }
                    const auto name = [&](const row* w) { return kn.id == "precision" ? std::string("float") : w->value; };
                    if (best != nullptr) md << fmt::format(" {}: {:.2f} times as fast |", name(best), best_su);
                    else if (slow != nullptr)
                        md << fmt::format(" base (best other within: {}, {:.2f} times as fast) |", name(slow), slow_su);
                    else md << " base |";
                }
            md << "\n";
        }
        md << "\n";

        md << "## Error against CPU time\n\n"
           << "Each point is one run with one knob changed from the base (its label the knob's value), joined "
              "to the base run (the circle) of the same knob; the dashed lines are 1 % and 5 %, the crosses the "
              "verified recommended combinations (below). Particle size is plotted against the finest size, float "
              "against double at the same speed, everything else against the reference. Log scales; an error below "
           << floor_pct << " % is drawn at " << floor_pct
           << " %; the reference itself and the finest size (error 0 by definition) are left out.\n\n";
        for (const auto& p : pngs) {
            if (plotted) md << "![" << p << "](trade-offs/" << p << ".png)\n\n";
            else
                md << "(gnuplot was not found: `" << p << ".png` was not drawn; run `cd " << dir.string()
                   << " && gnuplot " << p << ".gp`.)\n\n";
        }

        const std::map<std::string, std::string> knob_text = {
            {"dt", "The time step as a fraction of the critical step (`--dt auto --dt-factor f`): the number of "
                   "steps goes as 1/f. f = 0.05 is the reference."},
            {"speed", "The drive's speed (`--speed`): the simulated time to failure, and so the number of steps, goes "
                      "as 1/speed. Faster drives load the specimen before it settles (inertia, stress waves), which "
                      "shows in E_s and in the peak load."},
            {"size", "The particle diameter d. This is a modelling choice more than a numerical knob: h/d and the "
                     "lattice change with d, and the critical step goes with d, so the cost grows roughly as d^-3 in "
                     "2D (d^-2 particles, d^-1 steps). The errors are against the finest size run, not against the "
                     "reference, and say how far each size's model is from the finest one; the particle size is left "
                     "out of the recommendation."},
            {"precision", "float (`floe::disk2d<float>`) against double. The library refuses float where a driven "
                          "particle's step |v| dt is under 100 coordinate spacings of float at its position (the "
                          "drive would be distorted by round-off, or stand still); where it refuses float at the base "
                          "speed, float runs at the slowest speed of the speed knob it accepts, beside double at the "
                          "same speed, and the last column gives float's error against that double run (its own "
                          "cost, without the speed's). Where that speed is far from quasi-static (see the loading "
                          "speed table), the test is dynamic and small differences of round-off grow more than they "
                          "would at the base speed, so the comparison is a harsh one for float."},
            {"integrator", "Symplectic Euler (`floe::integrate::symplectic_euler`) against velocity Verlet at the "
                           "same time step fraction."},
            {"damping", "Cundall's local damping (`--local-damping alpha`): each force and torque component on a "
                        "free particle becomes F - alpha |F| sign(v), which drains kinetic energy whatever its speed. "
                        "It changes neither the time step nor the travel to failure, so at a given speed it cannot "
                        "shorten a run (it adds a little work per step, and a run that fails later takes more steps); "
                        "it is meant to let a faster drive stay near quasi-static, and it acts on the fracture itself "
                        "too, since a crack opens by motion."},
            {"contacts", "Contacts between bonded pairs on (the paper's) or off (`--contact-bonded 0`): off, a bonded "
                         "pair's Hertz contact is skipped until its bond breaks."},
        };
        for (const auto& kn : knobs) {
            md << "## " << kn.title << "\n\n" << knob_text.at(kn.id) << "\n\n";
            const bool pair = kn.id == "precision";
            md << "| scene | value | status | E_s (GPa) | error E_s | strength (MPa) | error strength | CPU (s) | steps "
                  "| speed-up | broken bonds | energy residual |"
               << (pair ? " float against double at its speed (E_s, strength; CPU time) |" : "") << "\n"
               << "| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |" << (pair ? " --- |" : "")
               << "\n";
            for (const auto& w : rows) {
                if (w.knob != kn.id) continue;
                const bool ok = w.r.ok(), ran = w.r.steps > 0;
                std::string tag;
                if (w.s == base) tag = " (base)";
                else if (kn.id != "size" && w.s == reference) tag = " (reference)";
                else if (kn.id == "size" && w.reference) tag = " (finest)";
                md << fmt::format("| {} | {}{} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} |", scene_name(w.kind),
                                  w.value, tag, short_status(w.r), ok ? fmt_num(w.r.e_s / 1e9, "{:.4g}") : "-",
                                  ok ? fmt_pct(w.err_e) : "-", ok ? fmt_num(w.r.strength / 1e6, "{:.4g}") : "-",
                                  ok ? fmt_pct(w.err_f) : "-", ran ? fmt_wall(w.r.wall) : "-",
                                  ran ? std::to_string(w.r.steps) : "-", ok ? fmt_num(w.speedup, "{:.2f}") : "-",
                                  ran ? std::to_string(w.r.broken) : "-",
                                  ran ? fmt_num(w.r.residual, "{:.2f} %") : "-");
                if (pair) {
                    const row* dbl = find_row(w.kind, "precision", with([&](setting& x) { x.speed = w.s.speed; }));
                    const double su = dbl != nullptr && dbl->r.ok() && ok ? dbl->r.wall / w.r.wall : no_value;
                    md << (w.s.single && std::isfinite(w.pair_e)
                               ? fmt::format(" {}, {}; {} times as fast |", fmt_pct(w.pair_e), fmt_pct(w.pair_f),
                                             fmt_num(su, "{:.2f}"))
                               : std::string(" |"));
                }
                md << "\n";
            }
            // one line per scene: the largest error and the fastest run off the base
            md << "\n";
            for (const auto k : scenes) {
                const row* worst = nullptr;
                const row* fastest = nullptr;
                int refused = 0, failed = 0;
                for (const auto& w : rows) {
                    if (w.kind != k || w.knob != kn.id || w.s == base || (kn.id != "size" && w.s == reference))
                        continue;
                    if (w.r.status.rfind("refused", 0) == 0) ++refused;
                    else if (!w.r.ok()) ++failed;
                    if (!w.r.ok() || !std::isfinite(w.err_e)) continue;
                    if (kn.id == "precision" && !w.s.single) continue;
                    if (worst == nullptr || max_err(w.err_e, w.err_f) > max_err(worst->err_e, worst->err_f)) worst = &w;
                    if (fastest == nullptr || w.speedup > fastest->speedup) fastest = &w;
                }
                const std::string tail = fmt::format("{}{}", refused > 0 ? fmt::format("; {} refused", refused) : "",
                                                     failed > 0 ? fmt::format("; {} failed", failed) : "");
                if (worst == nullptr) {
                    md << fmt::format("- {}: no run off the base gave a result{}.\n", scene_name(k), tail);
                    continue;
                }
                if (kn.id == "precision") {
                    const row* dbl = find_row(k, "precision", with([&](setting& x) { x.speed = worst->s.speed; }));
                    const double su = dbl != nullptr && dbl->r.ok() ? dbl->r.wall / worst->r.wall : no_value;
                    md << fmt::format("- {}: float against double, both at {:g} m/s: E_s {}, strength {}, float "
                                      "{:.2f} times as fast{}.\n",
                                      scene_name(k), worst->s.speed, fmt_pct(worst->pair_e), fmt_pct(worst->pair_f),
                                      su, tail);
                    continue;
                }
                md << fmt::format("- {}: the largest error off the base is {:.2f} % ({}); {} {}, speed-up {:.2f}, "
                                  "errors {} (E_s) and {} (strength){}.\n",
                                  scene_name(k), max_err(worst->err_e, worst->err_f), worst->value,
                                  fastest->speedup >= 1.0 ? "the fastest run is" : "no run is faster than the base; the "
                                                                                   "fastest is",
                                  fastest->value, fastest->speedup, fmt_pct(fastest->err_e), fmt_pct(fastest->err_f),
                                  tail);
            }
            md << "\n";
        }

        // the recommendation
        md << "## Recommendation\n\n"
           << "For each scene and tolerance: per knob (all but particle size, a modelling choice) the cheapest value "
              "whose own run kept both the E_s and the strength error within the tolerance. The cost of a time step "
              "fraction or a speed is its run's step count (they change the number of steps, not the work of one, "
              "and the count has no timing noise); that of the other knobs is the CPU time, and a value other than "
              "the base one is taken only where its run was at least "
           << fmt::format("{:.0f}", 100 * (min_gain - 1))
           << " % faster than the base run (beyond the timing noise; a knob that does not speed a run up stays at "
              "its base value). For float, its own error and speed-up are those against double at the same speed. "
              "The combination "
              "was then run and its errors measured against the reference; where it exceeded the tolerance, the knob "
              "with the largest single error was backed off one step towards its base value and the combination run "
              "again (a refused combination drops float first). The errors and speed-up below are those measured on "
              "the final combination, at d = "
           << mm(base.d) << ".\n\n"
           << "| scene | within | settings (changes from the base) | error E_s | error strength | CPU (s) | steps | "
              "speed-up | verified |\n| --- | --- | --- | --- | --- | --- | --- | --- | --- |\n";
        for (const auto& rec : recs) {
            const auto& t = rec.tries.back();
            md << fmt::format("| {} | {:g} % | {} | {} | {} | {} | {} | {} | {} |\n", scene_name(rec.kind), rec.tol,
                              describe(t.s, base), fmt_pct(t.err_e), fmt_pct(t.err_f),
                              t.r.steps > 0 ? fmt_wall(t.r.wall) : "-", t.r.steps,
                              fmt_num(t.speedup, "{:.2f}"),
                              rec.verified ? fmt::format("yes, after {} run{}", rec.tries.size(),
                                                         rec.tries.size() == 1 ? "" : "s")
                                           : "no: " + short_status(t.r));
        }
        // where the looser tolerance changed nothing, say what stopped it
        for (const auto k : scenes) {
            const recommendation* tight = nullptr;
            const recommendation* loose = nullptr;
            for (const auto& rec : recs)
                if (rec.kind == k) (rec.tol == 1.0 ? tight : loose) = &rec;
            if (tight == nullptr || loose == nullptr || !(tight->tries.back().s == loose->tries.back().s)) continue;
            const double v = loose->tries.back().s.speed;
            const auto next = std::upper_bound(speed_values.begin(), speed_values.end(), v);
            std::string why;
            if (next != speed_values.end())
                if (const row* w = find_row(k, "speed", with([&](setting& x) { x.speed = *next; }));
                    w != nullptr && w->r.ok())
                    why = fmt::format(": the next loading speed, {:g} m/s, is off by {} (E_s) and {} (strength) on "
                                      "its own",
                                      *next, fmt_pct(w->err_e), fmt_pct(w->err_f));
            md << fmt::format("\n{}: within 5 % the same combination comes out as within 1 %; no knob has a cheaper "
                              "value whose own error stays within 5 %{}.\n",
                              scene_name(k), why);
        }
        // the same settings as options of the examples
        md << "\nAs options of `three_point_bending` and `uniaxial_compression` (float and the integrator are chosen "
              "at compile time, `run::run_with` in examples/common/specimen_run.hpp):\n\n";
        for (const auto& rec : recs) {
            const auto& t = rec.tries.back();
            const double scale = 0.002 / t.s.speed; // as run_case: the same travel per sample and at the limit
            std::string opts = fmt::format("--d {:g} --dt auto --dt-factor {:g} --speed {:g} --sample {:g} --max-time {:g}",
                                           t.s.d, t.s.dt_factor, t.s.speed, so.sample_interval * scale,
                                           so.max_time * scale);
            if (t.s.alpha > 0) opts += fmt::format(" --local-damping {:g}", t.s.alpha);
            if (!t.s.contacts) opts += " --contact-bonded 0";
            std::string extra;
            if (t.s.single) extra += ", float";
            if (t.s.euler) extra += ", symplectic Euler";
            md << fmt::format("- {}, within {:g} %: `{} {}`{}\n",
                              scene_name(rec.kind), rec.tol,
                              rec.kind == test_kind::bending ? "three_point_bending" : "uniaxial_compression", opts,
                              extra.empty() ? "" : " (and" + extra.substr(1) + ")");
        }
        md << "\nEvery combination tried, in order:\n\n"
           << "| scene | within | try | settings | status | error E_s | error strength | CPU (s) | speed-up | note |\n"
           << "| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |\n";
        for (const auto& rec : recs)
            for (std::size_t j = 0; j < rec.tries.size(); ++j) {
                const auto& t = rec.tries[j];
                md << fmt::format("| {} | {:g} % | {} | {} | {} | {} | {} | {} | {} | {} |\n", scene_name(rec.kind),
                                  rec.tol, j + 1, describe(t.s, base), short_status(t.r), fmt_pct(t.err_e),
                                  fmt_pct(t.err_f), t.r.steps > 0 ? fmt_wall(t.r.wall) : "-",
                                  fmt_num(t.speedup, "{:.2f}"), t.note.empty() ? "-" : t.note);
            }
        md << "\n";
        std::string body = md.str();
        // >>> sections appended after the recommendation ("Stability at the extremes"): extra_sections() <<<
        write_page(top / "trade-offs.md", body, extra_sections(append));
        fmt::print(stderr, "wrote {} ({:.0f} s)\n", (top / "trade-offs.md").string(), study_wall);
        return 0;
    });
}
