// SPDX-License-Identifier: MIT
// The command line shared by the three_point_bending and uniaxial_compression examples
// (DESIGN section 8): `--key value` options with the paper's Table 1 defaults, SI units.
// Bad input ends with a one-line error and exit code 2; a run that blows up, with exit code 3.
#pragma once

#include <floe/floe.hpp>
#include <floe/io/csv.hpp>
#include <floe/io/json.hpp>
#include <floe/measure/specimen_test.hpp>
#include <floe/scene/specimen.hpp>

#include <fmt/format.h>

#include <algorithm>
#include <charconv>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <exception>
#include <map>
#include <stdexcept>
#include <string>
#include <string_view>
#include <unistd.h>
#include <vector>

namespace cli {

struct usage_error : std::runtime_error {
    using std::runtime_error::runtime_error;
};

/// Every option with its default; flags have "0"/"1".
struct option {
    std::string value;
    const char* help;
    bool flag = false;
};

class options {
public:
    explicit options(floe::scene::test_kind kind) : kind_(kind) {
        const bool bend = kind == floe::scene::test_kind::bending;
        o_ = {
            {"d", {"0.01", "particle diameter, m"}},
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
            {"speed", {"0.002", "loading speed, m/s"}},
            {"dim", {"2", "2: disks of thickness b; 3: HCP spheres filling b"}},
            {"contact-bonded", {"1", "contacts act between bonded particles too (0/1)"}},
            {"length", {bend ? "0.7" : "0.25", bend ? "beam length L, m" : "specimen height, m"}},
            {"height", {bend ? "0.07" : "0.1", bend ? "nominal beam height h, m" : "specimen width h, m"}},
            {"thickness", {bend ? "0.07" : "0.1", "thickness b, m"}},
            {"span", {"0.5", "support distance l, m (bending)"}},
            {"tool-radius", {"0.01", "pin and support radius, m (bending)"}},
            {"tool-E", {"0", "Young's modulus of pin, supports, plates, Pa (0: = particle E)"}},
            {"modulus-from", {"gauge", "E_s from 'gauge' (on the specimen) or 'tool' (pin/plate travel)"}},
            {"sample", {"1e-4", "curve sample interval, s of simulated time"}},
            {"stop-drop", {"0.5", "stop when the load falls below this fraction of P_max"}},
            {"max-time", {"5", "simulated time limit, s"}},
            {"csv", {"", "write the load curve to this CSV file"}},
            {"json", {"0", "print one JSON object with the results on stdout", true}},
            {"quiet", {"0", "no progress bar", true}},
            {"help", {"0", "this help", true}},
        };
    }

    void parse(int argc, char** argv) {
        for (int a = 1; a < argc; ++a) {
            std::string_view arg = argv[a];
            if (arg.substr(0, 2) != "--") throw usage_error(fmt::format("unexpected argument '{}' (options start with --)", arg));
            std::string key(arg.substr(2));
            std::string value;
            if (const auto eq = key.find('='); eq != std::string::npos) {
                value = key.substr(eq + 1);
                key = key.substr(0, eq);
            }
            auto it = o_.find(key);
            if (it == o_.end()) throw usage_error(fmt::format("unknown option --{} (see --help)", key));
            if (it->second.flag) {
                it->second.value = value.empty() ? "1" : value;
                continue;
            }
            if (value.empty()) {
                if (a + 1 >= argc) throw usage_error(fmt::format("option --{} needs a value", key));
                value = argv[++a];
            }
            it->second.value = value;
        }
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

private:
    floe::scene::test_kind kind_;
    std::map<std::string, option> o_;
};

/// Builds, runs and reports one specimen test for dimension policy `Dim`.
template <class Dim>
int run(const options& o, Dim dim) {
    using model = floe::model<Dim, floe::contact::hertz, floe::bond::parallel_bond, floe::integrate::velocity_verlet>;
    using S = typename Dim::scalar;
    const double e_b = o.num("E-b");
    const double e_particle = o.num("E", false, true) > 0 ? o.num("E") : e_b;
    const double e_tool = o.num("tool-E", false, true) > 0 ? o.num("tool-E") : e_particle;

    floe::contact::hertz contact{{.restitution = o.num("e"), .friction = o.num("mu", false, true)}};
    floe::bond::parallel_bond bond{{.youngs_modulus = e_b,
                                    .stiffness_ratio = o.num("lambda-ns"),
                                    .radius_factor = o.num("lambda-r"),
                                    .tensile_strength = o.num("sigma-b"),
                                    .shear_strength = o.num("tau-b", false, true)}};
    floe::simulation<model> sim{dim, contact, bond};
    floe::scene::specimen_spec spec;
    spec.kind = o.kind();
    spec.d = o.num("d");
    spec.length = o.num("length");
    spec.height = o.num("height");
    spec.thickness = o.num("thickness");
    spec.span = o.num("span");
    spec.tool_radius = o.num("tool-radius");
    spec.speed = o.num("speed");
    spec.material = sim.add_material({S(o.num("rho")), S(e_particle), S(o.num("nu", false, true))});
    spec.tool_material = sim.add_material({S(o.num("rho")), S(e_tool), S(o.num("nu", false, true))});
    const auto sp = floe::scene::build_specimen(sim, spec);
    const std::size_t bonds = floe::scene::bond_specimen(sim, sp);
    sim.set_contact_between_bonded(o.flag("contact-bonded"));

    // time step: DESIGN section 5 (the paper's 2e-6 s is above the stable limit at small d)
    const double dt_crit = sim.critical_time_step();
    const double factor = o.num("dt-factor");
    if (factor > 1.0) throw usage_error("--dt-factor must not exceed 1");
    std::string rule = o.str("dt");
    double dt = 0;
    if (rule == "paper") {
        dt = std::min(2e-6, factor * dt_crit);
        rule = dt < 2e-6 ? "stable" : "paper";
    } else if (rule == "auto") {
        dt = factor * dt_crit;
    } else {
        dt = o.num("dt");
        rule = "given";
    }
    sim.set_time_step(dt, o.flag("force-dt") ? floe::time_step_check::force : floe::time_step_check::enforce);

    floe::measure::test_options topt;
    topt.sample_interval = o.num("sample");
    topt.stop_fraction = o.num("stop-drop");
    topt.max_time = o.num("max-time");
    const std::string from = o.str("modulus-from");
    if (from != "gauge" && from != "tool") throw usage_error("--modulus-from must be 'gauge' or 'tool'");
    topt.modulus_from = from == "gauge" ? floe::measure::deformation::gauge : floe::measure::deformation::tool;

    const bool bar = !o.flag("quiet") && isatty(fileno(stderr));
    const auto start = std::chrono::steady_clock::now();
    auto outcome = floe::measure::run_specimen_test(sim, sp, topt, [&](double t, double load) {
        if (!bar) return;
        static int last = -1;
        const int pct = int(100.0 * std::min(1.0, t / topt.max_time));
        if (pct == last && sim.breaks().empty()) return;
        last = pct;
        fmt::print(stderr, "\r t = {:8.4f} s  P = {:10.2f} N  broken {:6}", t, load, sim.breaks().size());
    });
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    if (bar) fmt::print(stderr, "\n");

    if (!o.str("csv").empty()) floe::io::write_curve_csv(o.str("csv"), sp, outcome.curve);

    const bool bend = o.kind() == floe::scene::test_kind::bending;
    const auto& r = outcome.result;
    // the modulus from the other deformation measure, for comparison
    const auto other = floe::measure::analyse(sp, outcome.curve,
                                              topt.modulus_from == floe::measure::deformation::gauge
                                                  ? floe::measure::deformation::tool
                                                  : floe::measure::deformation::gauge,
                                              outcome.gauge_length);
    const double e_s_gauge = topt.modulus_from == floe::measure::deformation::gauge ? r.modulus : other.modulus;
    const double e_s_tool = topt.modulus_from == floe::measure::deformation::tool ? r.modulus : other.modulus;
    const double sigma_b = o.num("sigma-b");
    if (o.flag("json")) {
        floe::io::json_object j;
        j.add("test", bend ? "three_point_bending" : "uniaxial_compression")
            .add("dim", int(Dim::dim))
            .add("d", spec.d)
            .add("h", sp.h)
            .add("b", sp.b)
            .add("h_over_d", sp.h_over_d)
            .add("rows", sp.rows)
            .add("layers", sp.layers)
            .add("particles", sp.specimen_particles)
            .add("tool_particles", sim.particles().size() - sp.specimen_particles)
            .add("bonds", bonds)
            .add("E_b", e_b)
            .add("sigma_b", sigma_b)
            .add("speed", spec.speed)
            .add("steps", sim.step_count())
            .add("dt", dt)
            .add("dt_rule", rule)
            .add("dt_critical", dt_crit)
            .add("simulated_seconds", sim.time())
            .add("wall_seconds", wall)
            .add("failed", outcome.failed)
            .add("P_max", r.p_max)
            .add("U_at_P_max", r.u_at_p_max)
            .add("t_at_P_max", r.t_at_p_max)
            .add(bend ? "sigma_f" : "sigma_c", r.strength)
            .add(bend ? "sigma_f_over_sigma_b" : "sigma_c_over_sigma_b", r.strength / sigma_b)
            .add("E_s", r.modulus)
            .add("E_s_over_E_b", r.modulus / e_b)
            .add("E_s_from", from)
            .add("E_s_gauge", e_s_gauge)
            .add("E_s_tool", e_s_tool)
            .add("points_A_B", fmt::format("{:.0f}% and {:.0f}% of P_max", 100 * r.point_a, 100 * r.point_b))
            .add("broken_bonds", sim.breaks().size())
            .add("first_break_time", outcome.first_break);
        fmt::print("{}\n", j.str());
    } else {
        fmt::print("{} ({}D), d = {} m: {} particles, {} bonds, h = {:.4f} m, h/d = {:.2f}\n",
                   bend ? "three-point bending" : "uniaxial compression", Dim::dim, spec.d, sp.specimen_particles,
                   bonds, sp.h, sp.h_over_d);
        fmt::print("dt = {:.3g} s ({}; stable limit {:.3g} s), {} steps, {:.3f} s simulated, {:.1f} s wall\n", dt,
                   rule, dt_crit, sim.step_count(), sim.time(), wall);
        fmt::print("P_max = {:.1f} N   {} = {:.4g} MPa ({} / sigma_b = {:.3f})\n", r.p_max,
                   bend ? "sigma_f" : "sigma_c", r.strength / 1e6, bend ? "sigma_f" : "sigma_c", r.strength / sigma_b);
        fmt::print("E_s = {:.4g} GPa (E_s / E_b = {:.3f}; from the {}, points A, B at {:.0f}%, {:.0f}% of P_max; "
                   "from the {}: {:.4g} GPa)\n",
                   r.modulus / 1e9, r.modulus / e_b, from == "gauge" ? "specimen gauge" : "tool travel",
                   100 * r.point_a, 100 * r.point_b, from == "gauge" ? "tool travel" : "specimen gauge",
                   other.modulus / 1e9);
        fmt::print("broken bonds: {}, first at t = {:.4f} s{}\n", sim.breaks().size(), outcome.first_break,
                   outcome.failed ? "" : " (no failure before --max-time)");
    }
    return 0;
}

/// main() of both examples.
inline int main(int argc, char** argv, floe::scene::test_kind kind) {
    try {
        options o(kind);
        o.parse(argc, argv);
        if (o.flag("help")) {
            o.print_help(argv[0]);
            return 0;
        }
        const double dim = o.num("dim");
        if (dim == 2) return run(o, floe::disk2d<double>{o.num("thickness")});
        if (dim == 3) return run(o, floe::sphere3d<double>{});
        throw usage_error("--dim must be 2 or 3");
    } catch (const usage_error& e) {
        fmt::print(stderr, "error: {}\n", e.what());
        return 2;
    } catch (const floe::invalid_argument& e) {
        fmt::print(stderr, "error: {}\n", e.what());
        return 2;
    } catch (const floe::unstable_time_step& e) {
        fmt::print(stderr, "error: {} (--force-dt to run anyway)\n", e.what());
        return 2;
    } catch (const std::exception& e) {
        fmt::print(stderr, "error: the run failed: {}\n", e.what());
        return 3;
    }
}

} // namespace cli
