// SPDX-License-Identifier: MIT
// The command line shared by the three_point_bending and uniaxial_compression examples
// (DESIGN section 8): `--key value` options with the paper's Table 1 defaults, SI units, and
// `specimen_main`, which parses them, runs the example's test and prints its report. Bad input
// ends with a one-line error and exit code 2; a run that blows up, with exit code 3; a specimen
// that did not fail within the limit, 4; a run stopped by SIGINT or SIGTERM, 130.
#pragma once

#include "config_file.hpp"
#include "guarded_main.hpp"
#include "launch.hpp"
#include "scene_size.hpp"
#include "specimen_report.hpp"
#include "specimen_run.hpp"

#include <floe/floe.hpp>
#include <floe/io/break_log.hpp>
#include <floe/io/checkpoint.hpp>
#include <floe/io/csv.hpp>
#include <floe/io/json.hpp>
#include <floe/measure/specimen_test.hpp>
#include <floe/scene/specimen.hpp>

#include <fmt/format.h>

#include <algorithm>
#include <charconv>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <map>
#include <stdexcept>
#include <string>
#include <string_view>
#include <unistd.h>
#include <utility>
#include <vector>

namespace cli {

struct usage_error : std::invalid_argument {
    using std::invalid_argument::invalid_argument;
};

/// Every option with its default; flags have "0"/"1".
struct option {
    std::string value;
    std::string help;
    bool flag = false;
};

class options {
public:
    /// The options of another example: its name (the first line of its checkpoints' note) and
    /// its table of options with their defaults.
    options(std::string example, std::map<std::string, option> table) : example_(std::move(example)), o_(std::move(table)) {
        for (const auto& [k, o] : o_) defaults_[k] = o.value;
    }

    /// The options of the specimen test `kind`.
    explicit options(floe::scene::test_kind kind) : kind_(kind), example_(example_name(kind)) {
        const bool bend = kind == floe::scene::test_kind::bending;
        const auto paper = floe::scene::paper_specimen(kind, 0.01); // the defaults: the paper's at d = 10 mm
        const auto value = [](double v) { return fmt::format("{:g}", v); };
        o_ = {
            {"d", {value(paper.d), "particle diameter, m"}},
            {"E-b", {"1e9", "bond Young's modulus E_b, Pa"}},
            {"sigma-b", {"1e6", "bond tensile strength sigma_b, Pa"}},
            {"tau-b", {"0", "bond shear strength tau_b, Pa (0: = sigma_b)"}},
            {"lambda-ns", {"2", "bond normal-to-shear stiffness ratio"}},
            {"lambda-r", {"1", "bond radius factor lambda_R"}},
            {"E", {"0", "particle Young's modulus for contacts, Pa (0: = E_b)"}},
            {"nu", {"0.3", "particle Poisson ratio"}},
            {"mu", {"0.015", "friction coefficient"}},
            {"rho", {"920", "density, kg/m^3"}},
            {"e", {"0.3", "coefficient of restitution"}},
            {"dt", {"paper", "time step, s; 'paper' = min(2e-6, dt-factor x stable), 'auto' = dt-factor x stable"}},
            {"dt-factor", {"0.5", "fraction of the stable time step for 'paper' and 'auto'"}},
            {"force-dt", {"0", "accept a --dt above the stable limit", true}},
            {"speed", {value(paper.speed), "loading speed, m/s"}},
            {"dim", {"2", "2: disks of thickness b; 3: close-packed spheres filling b"}},
            {"packing", {"hcp", "3D stacking of the layers: hcp or fcc"}},
            {"contact-bonded", {"1", "contacts act between bonded particles too (0/1)"}},
            {"local-damping", {"0", "Cundall local damping alpha in [0, 1) (0: off)"}},
            // the long side and the section h (bending: along x and y; compression: along y and x)
            {"length",
             {value(bend ? paper.width : paper.height), bend ? "beam length L, m" : "specimen height, m"}},
            {"height",
             {value(bend ? paper.height : paper.width), bend ? "nominal beam height h, m" : "specimen width h, m"}},
            {"thickness", {value(paper.thickness), "thickness b, m"}},
            {"span", {value(paper.span), "support distance l, m (bending)"}},
            {"tool-radius", {value(paper.tool_radius), "pin and support radius, m (bending)"}},
            {"tool-E", {"0", bend ? "Young's modulus of pin and supports, Pa (0: = particle E)"
                                  : "Young's modulus of the plates, Pa (0: particle E for particle plates, steel's "
                                    "200 GPa for platens)"}},
            {"drive", {"constant", "how the tool moves: 'constant' at --speed throughout (the paper's), 'adaptive' "
                                   "up to --drive-max-factor x --speed while no bond is near its strength, back at "
                                   "--speed before each break (measure/quasi_static_drive.hpp)"}},
            {"drive-max-factor", {value(floe::measure::drive_options{}.max_factor),
                                  "adaptive drive: top speed over --speed (>= 1)"}},
            {"drive-ramp", {value(floe::measure::drive_options{}.ramp_time),
                            "adaptive drive: s a change between --speed and the top speed takes (raised cosine)"}},
            {"drive-slow-at", {value(floe::measure::drive_options{}.slow_at),
                               "adaptive drive: the most loaded bond's sigma/sigma_b (or tau/tau_b) by which the tool "
                               "is back at --speed, in (0, 1]"}},
            {"drive-margin", {value(floe::measure::drive_options{}.margin),
                              "adaptive drive: safety factor (>= 1) on the predicted rise of that ratio while slowing down"}},
            {"drive-resume-below", {value(floe::measure::drive_options{}.resume_below),
                                    "adaptive drive: after a break, speed up again once that ratio is below this and no "
                                    "bond broke for --drive-settle, in [0, --drive-slow-at) (0: --speed from the first "
                                    "break on)"}},
            {"drive-settle", {value(floe::measure::drive_options{}.settle_time),
                              "adaptive drive: s without a new break before it speeds up again"}},
            {"modulus-from", {"gauge", "E_s from 'gauge' (on the specimen) or 'tool' (pin/plate travel)"}},
            {"sample", {"1e-4", "curve sample interval, s of simulated time"}},
            {"stop-drop", {"0.5", "stop when the load falls below this fraction of P_max"}},
            {"max-time", {"none", "simulated time limit, s ('none': the tool travel limit ends a run that does not fail)"}},
            {"max-travel", {"auto", fmt::format("tool travel limit, m; 'auto': where the load would reach {:g} x the larger "
                                                "of sigma_b and tau_b at the compliance measured so far (travel per "
                                                "newton at the largest load), at most {}",
                                                bend ? run::params::strength_bound_bending
                                                     : run::params::strength_bound_compression,
                                                bend ? "the beam height" : "20% of the specimen height")}},
            {"force-size", {"0", fmt::format("build a scene that looks too big for this machine's memory (about "
                                             "{:.2g} particles per GB in 2D, {:.2g} in 3D)",
                                             run::particles_per_gb(2), run::particles_per_gb(3)), true}},
            {"threads", {"0", "threads for the step (0: every core; results do not depend on it)"}},
            {"csv", {"", "write the load curve to this CSV file"}},
            {"break-log", {"", "write every broken bond (time, step, ids, position, mode, stresses) to this CSV file"}},
            {"vtk", {"", "write ParaView files (particles and bonds as .vtp, a .pvd series) into this directory"}},
            {"png", {"", "render crack snapshots around failure and the load curve as PNG into this directory"}},
            {"checkpoint", {"", "write the complete state to this file every --checkpoint-every samples"}},
            {"restart", {"", "resume the run of this checkpoint (its options; outputs, --threads, --max-time and --max-travel may change)"}},
            {"every", {"100", "samples (--sample s each) between VTK frames and between checkpoints"}},
            {"vtk-every", {"0", "samples between VTK frames (0: --every)"}},
            {"checkpoint-every", {"0", "samples between checkpoints (0: --every)"}},
            {"config", {"", "read options from this JSON file (keys as the options); the command line overrides it"}},
            {"json", {"0", "print one JSON object with the results on stdout", true}},
            {"quiet", {"0", "no progress bar", true}},
            {"help", {"0", "this help", true}},
        };
        if (!bend) {
            o_["plates"] = {"particles",
                            "'particles': a row of unbonded particles under and over the block, as in the paper (the "
                            "default: it reproduces the paper's set-up and numbers); 'platen': two flat rigid steel "
                            "platens (walls), as in a lab press"};
            o_["platen-mu"] = {value(run::params{}.platen_mu),
                               "friction between the block and the platens (default: the paper's contact friction)"};
        }
        for (const auto& [k, o] : o_) defaults_[k] = o.value;
    }

    /// The command line, after the options of a `--restart` checkpoint and of a `--config`
    /// file (in that order: each later source overrides the earlier).
    void parse(int argc, char** argv) {
        const std::vector<std::string> args(argv + 1, argv + argc);
        parse_tokens(args, "");
        std::vector<std::string> tokens;
        if (const std::string from = o_.contains("restart") ? str("restart") : ""; !from.empty()) {
            restart_ = read_restart_note(from);
            tokens = restart_;
        }
        const std::string file = o_.contains("config") ? str("config") : "";
        if (!file.empty()) {
            const auto more = config_tokens(file);
            for (std::size_t k = 0; k + 1 < more.size(); k += 2) {
                if (more[k] == "--config" || more[k] == "--restart")
                    throw usage_error(fmt::format("in {}: {} belongs on the command line", file, more[k].substr(2)));
                tokens.push_back(more[k] + "=" + more[k + 1]);
            }
        }
        for (auto& [k, o] : o_) o.value = defaults_.at(k);
        parse_tokens(tokens, file.empty() ? "" : "in " + file + ": ");
        parse_tokens(args, "");
        // a restart continues the run it was written by: only outputs and the time limit change
        for (const auto& t : restart_) {
            const auto eq = t.find('=');
            const std::string key = t.substr(2, eq - 2);
            if (o_.at(key).value != t.substr(eq + 1))
                throw usage_error(fmt::format("--{} is {} in the checkpoint {}; a restart continues that run, so "
                                              "only its outputs, --threads, --max-time and --max-travel may change",
                                              key, t.substr(eq + 1), str("restart")));
        }
    }

    /// The options that define the run (all but outputs, threads and the time limit), as
    /// "--key=value" tokens: what a checkpoint keeps for `--restart`.
    [[nodiscard]] std::string run_note() const {
        std::string note = "example=" + example_ + "\n";
        for (const auto& [k, o] : o_)
            if (!is_output(k)) note += "--" + k + "=" + o.value + "\n";
        return note;
    }

    /// Options that do not change the physics of a run.
    [[nodiscard]] static bool is_output(const std::string& key) {
        static const char* const keys[] = {"csv", "break-log", "vtk", "png", "checkpoint", "restart", "every",
                                           "vtk-every", "checkpoint-every", "config", "json", "quiet", "help",
                                           "threads", "max-time", "max-travel", "force-size"};
        return std::find(std::begin(keys), std::end(keys), key) != std::end(keys);
    }

    [[nodiscard]] std::string str(const std::string& key) const { return o_.at(key).value; }
    [[nodiscard]] bool flag(const std::string& key) const { return o_.at(key).value != "0"; }
    /// A finite number; `positive` also requires > 0, `non_negative` >= 0.
    [[nodiscard]] double num(const std::string& key, bool positive = true, bool non_negative = false) const {
        const std::string& s = o_.at(key).value;
        double v = 0;
        const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
        if (ec != std::errc() || end != s.data() + s.size() || !std::isfinite(v))
            throw usage_error(fmt::format("--{} must be a finite number, got '{}'", key, s));
        if (positive && !(v > 0)) throw usage_error(fmt::format("--{} must be positive, got {}", key, s));
        if (non_negative && v < 0) throw usage_error(fmt::format("--{} must not be negative, got {}", key, s));
        return v;
    }

    void print_help(const char* prog) const {
        fmt::print("usage: {} [--key value ...]\n", prog);
        for (const auto& [k, o] : o_) fmt::print("  --{:<15} {}{}\n", k, o.help, o.flag ? "" : fmt::format(" [{}]", o.value));
    }

    [[nodiscard]] floe::scene::test_kind kind() const noexcept { return kind_; }

    /// The example that runs a test of `kind`.
    [[nodiscard]] static std::string example_name(floe::scene::test_kind kind) {
        return kind == floe::scene::test_kind::bending ? "three_point_bending" : "uniaxial_compression";
    }

private:
    /// `--key value`, `--key=value` and bare flags; `where` prefixes errors (a config file).
    void parse_tokens(const std::vector<std::string>& args, const std::string& where) {
        for (std::size_t a = 0; a < args.size(); ++a) {
            std::string_view arg = args[a];
            if (arg.substr(0, 2) != "--")
                throw usage_error(fmt::format("{}unexpected argument '{}' (options start with --)", where, arg));
            std::string key(arg.substr(2));
            std::string value;
            const auto eq = key.find('=');
            if (eq != std::string::npos) {
                value = key.substr(eq + 1);
                key = key.substr(0, eq);
            }
            auto it = o_.find(key);
            if (it == o_.end()) throw usage_error(fmt::format("{}unknown option --{} (see --help)", where, key));
            if (it->second.flag) {
                it->second.value = value.empty() ? "1" : value;
                continue;
            }
            if (eq == std::string::npos) {
                if (a + 1 >= args.size()) throw usage_error(fmt::format("{}option --{} needs a value", where, key));
                value = args[++a];
            }
            it->second.value = value;
        }
    }

    /// The run options kept in a checkpoint (`run_note`), as tokens.
    [[nodiscard]] std::vector<std::string> read_restart_note(const std::string& path) const {
        const auto [signature, note] = floe::io::read_checkpoint_note(path);
        std::vector<std::string> tokens;
        std::size_t at = 0;
        while (at < note.text.size()) {
            const auto end = note.text.find('\n', at);
            tokens.push_back(note.text.substr(at, end - at));
            at = end == std::string::npos ? note.text.size() : end + 1;
        }
        // the first line names the example (and so the test) that wrote the checkpoint
        const std::string& mine = example_;
        const std::string head = tokens.empty() ? "" : tokens.front();
        if (head.rfind("example=", 0) != 0)
            throw floe::io::checkpoint_error(fmt::format("checkpoint {} does not say which example wrote it; {} "
                                                         "resumes only its own checkpoints",
                                                         path, mine));
        if (const std::string theirs = head.substr(8); theirs != mine)
            throw floe::io::checkpoint_error(fmt::format("checkpoint {} was written by {}, not by {}: resume it with {}",
                                                         path, theirs, mine, theirs));
        tokens.erase(tokens.begin());
        for (const auto& t : tokens) {
            const auto eq = t.find('=');
            if (t.substr(0, 2) != "--" || eq == std::string::npos || !o_.contains(t.substr(2, eq - 2)) ||
                is_output(t.substr(2, eq - 2)))
                throw floe::io::checkpoint_error(fmt::format("checkpoint {} was not written by this example "
                                                             "(its options: '{}')", path, t));
        }
        if (tokens.empty())
            throw floe::io::checkpoint_error(fmt::format("checkpoint {} holds no options of this example", path));
        return tokens;
    }

    floe::scene::test_kind kind_ = floe::scene::test_kind::bending;
    std::string example_;
    std::map<std::string, option> o_;
    std::map<std::string, std::string> defaults_;
    std::vector<std::string> restart_; ///< the options of the --restart checkpoint
};

/// The options as run parameters.
inline run::params to_params(const options& o) {
    run::params p;
    p.kind = o.kind();
    const double dim = o.num("dim");
    if (dim != 2 && dim != 3) throw usage_error("--dim must be 2 or 3");
    p.dim = int(dim);
    const std::string packing = o.str("packing");
    if (packing != "hcp" && packing != "fcc") throw usage_error("--packing must be 'hcp' or 'fcc'");
    p.packing = packing == "hcp" ? floe::scene::stacking::hcp : floe::scene::stacking::fcc;
    p.d = o.num("d");
    p.e_b = o.num("E-b");
    p.sigma_b = o.num("sigma-b");
    p.tau_b = o.num("tau-b", false, true);
    p.lambda_ns = o.num("lambda-ns");
    p.lambda_r = o.num("lambda-r");
    p.e_particle = o.num("E", false, true);
    p.e_tool = o.num("tool-E", false, true);
    p.nu = o.num("nu", false, true);
    p.mu = o.num("mu", false, true);
    p.rho = o.num("rho");
    p.restitution = o.num("e");
    p.dt_rule = o.str("dt");
    if (p.dt_rule != "paper" && p.dt_rule != "auto") {
        p.dt = o.num("dt");
        p.dt_rule = "given";
    }
    p.dt_factor = o.num("dt-factor");
    if (p.dt_factor > 1.0) throw usage_error("--dt-factor must not exceed 1");
    p.force_dt = o.flag("force-dt");
    p.speed = o.num("speed");
    p.contact_bonded = o.flag("contact-bonded");
    p.local_damping = o.num("local-damping", false, true);
    if (p.local_damping >= 1.0) throw usage_error("--local-damping must be below 1");
    const bool bend = p.kind == floe::scene::test_kind::bending;
    const double length = o.num("length"), height = o.num("height");
    p.width = bend ? length : height;
    p.height = bend ? height : length;
    p.thickness = o.num("thickness");
    p.span = o.num("span");
    p.tool_radius = o.num("tool-radius");
    const double threads = o.num("threads", false, true);
    if (threads != std::floor(threads) || threads > 1024) throw usage_error("--threads must be a whole number from 0 to 1024");
    p.threads = unsigned(threads);
    p.test.sample_interval = o.num("sample");
    p.test.stop_fraction = o.num("stop-drop");
    if (o.str("max-time") != "none") p.test.max_time = o.num("max-time");
    if (o.str("max-travel") != "auto") p.test.max_travel = o.num("max-travel");
    p.force_size = o.flag("force-size");
    const std::string drive = o.str("drive");
    if (drive != "constant" && drive != "adaptive")
        throw usage_error(fmt::format("--drive must be 'constant' or 'adaptive', got '{}'", drive));
    auto& dr = p.test.drive;
    dr.mode = drive == "adaptive" ? floe::measure::drive_mode::adaptive : floe::measure::drive_mode::constant;
    dr.max_factor = o.num("drive-max-factor");
    if (dr.max_factor < 1.0) throw usage_error(fmt::format("--drive-max-factor must be at least 1, got {}", o.str("drive-max-factor")));
    dr.ramp_time = o.num("drive-ramp");
    dr.slow_at = o.num("drive-slow-at");
    if (dr.slow_at > 1.0) throw usage_error(fmt::format("--drive-slow-at must lie in (0, 1], got {}", o.str("drive-slow-at")));
    dr.margin = o.num("drive-margin");
    if (dr.margin < 1.0) throw usage_error(fmt::format("--drive-margin must be at least 1, got {}", o.str("drive-margin")));
    dr.resume_below = o.num("drive-resume-below", false, true);
    if (!(dr.resume_below < dr.slow_at))
        throw usage_error(fmt::format("--drive-resume-below must lie in [0, --drive-slow-at), got {}",
                                      o.str("drive-resume-below")));
    dr.settle_time = o.num("drive-settle");
    const std::string from = o.str("modulus-from");
    if (from != "gauge" && from != "tool") throw usage_error("--modulus-from must be 'gauge' or 'tool'");
    p.test.modulus_from = from == "gauge" ? floe::measure::deformation::gauge : floe::measure::deformation::tool;
    if (!bend) {
        const std::string plates = o.str("plates");
        if (plates != "particles" && plates != "platen") throw usage_error("--plates must be 'particles' or 'platen'");
        p.plates = plates == "platen" ? floe::scene::plate_kind::platens : floe::scene::plate_kind::particles;
        p.platen_mu = o.num("platen-mu", false, true);
    }
    p.test = p.test_options();
    return p;
}

/// Set by SIGINT and SIGTERM: the run stops after its current sample, writes a checkpoint and
/// the curve so far, and the example exits with code 130.
inline volatile std::sig_atomic_t stop_requested = 0;
extern "C" inline void request_stop(int) { stop_requested = 1; }

/// A whole number of samples from option `key` (0 allowed).
inline std::size_t samples_option(const options& o, const std::string& key) {
    const double v = o.num(key, false, true);
    if (v != std::floor(v) || v > 1e12) throw usage_error(fmt::format("--{} must be a whole number of samples", key));
    return std::size_t(v);
}

/// The run's outputs and its start from the options.
inline run::outputs to_outputs(const options& o) {
    run::outputs out;
    out.checkpoint = o.str("checkpoint");
    out.restart = o.str("restart");
    const std::size_t every = samples_option(o, "every");
    if (every == 0) throw usage_error("--every must be at least 1");
    const std::size_t ck = samples_option(o, "checkpoint-every");
    out.checkpoint_every = ck > 0 ? ck : every;
    out.note = o.run_note();
    out.vtk_dir = o.str("vtk");
    const std::size_t vtk_every = samples_option(o, "vtk-every");
    out.vtk_every = vtk_every > 0 ? vtk_every : every;
    out.png_dir = o.str("png");
    out.stop = &stop_requested;
    return out;
}

/// The progress line on a terminal: time, load and broken bonds, a few times a second.
class progress_bar {
public:
    explicit progress_bar(bool on) : on_(on) {}

    void operator()(double t, double load, std::size_t broken) {
        if (!on_) return;
        const auto now = std::chrono::steady_clock::now();
        if (now - last_ < std::chrono::milliseconds(200)) return; // a few updates a second
        last_ = now;
        fmt::print(stderr, "\r t = {:8.4f} s  P = {:10.2f} N  broken {:6}", t, load, broken);
    }
    /// Ends the line.
    void done() const {
        if (on_) fmt::print(stderr, "\n");
    }

private:
    bool on_;
    std::chrono::steady_clock::time_point last_ = std::chrono::steady_clock::now() - std::chrono::seconds(1);
};

/// Writes what the options ask of a finished or stopped run (the curve, the break log; where
/// `writes`, as rank 0 of several does) and prints its report; returns the exit code.
inline int write_and_report(const options& o, const run::report& r, bool writes = true) {
    if (r.outcome.interrupted) {
        // the curve so far: to --csv, or beside the checkpoint
        const std::string csv = o.str("csv").empty() ? r.checkpoint_written + ".csv" : o.str("csv");
        if (writes) floe::io::write_curve_csv(csv, r.specimen, r.outcome.curve);
        if (writes && !o.str("break-log").empty()) floe::io::write_break_log_csv(o.str("break-log"), r.breaks);
        fmt::print(stderr, "stopped at t = {:.6g} s (step {}): checkpoint {}, curve {}; resume with --restart {}\n",
                   r.simulated, r.steps, r.checkpoint_written, csv, r.checkpoint_written);
        return 130;
    }
    if (writes && !o.str("csv").empty()) floe::io::write_curve_csv(o.str("csv"), r.specimen, r.outcome.curve);
    if (writes && !o.str("break-log").empty()) floe::io::write_break_log_csv(o.str("break-log"), r.breaks);
    return print_report(r, o.flag("json"));
}

/// main() of both examples: parses the command line of the test `kind` (--help prints it),
/// refuses a scene too big for the machine, runs `test(params, outputs, progress)`, which
/// returns the run::report, writes the outputs and prints the report. Returns the exit code;
/// what `test` throws ends as guarded_main says. Under `mpirun -np N` (built with floe::mpi) every
/// rank runs the test over the ranks (run::run_test); rank 0 alone prints and writes.
template <class Test>
int specimen_main(int argc, char** argv, floe::scene::test_kind kind, Test&& test) {
    const launch ranks(argc, argv);
    if (const int code = ranks.start(options::example_name(kind).c_str())) return code;
    const bool writes = ranks.rank() == 0; // rank 0 prints and writes; the others run silently
    return guarded_main([&] {
        options o(kind);
        o.parse(argc, argv);
        if (o.flag("help")) {
            o.print_help(argv[0]);
            return 0;
        }
        const run::params p = to_params(o);
        run::outputs out = to_outputs(o);
        out.writes = writes;
        progress_bar bar(!o.flag("quiet") && isatty(fileno(stderr)));
        std::signal(SIGINT, request_stop);
        std::signal(SIGTERM, request_stop);
        run::check_size(p);
        const run::report r = test(p, out, bar);
        std::signal(SIGINT, SIG_DFL);
        std::signal(SIGTERM, SIG_DFL);
        bar.done();
        return write_and_report(o, r, writes);
    });
}

} // namespace cli
