// SPDX-License-Identifier: MIT
/// @file
/// The trade study's runs on disk, so that a study is resumed or rewritten without running
/// again. The journal (`<out>/trade-offs/runs.journal.csv`) gets one line per run as the run
/// ends, in the columns `--reuse` reads: a study cut short goes on with `--reuse` of its journal,
/// and the journals of two `--scene` processes, joined, give the page from both. `read_runs`
/// reads a journal or the study's runs.csv (extra columns are ignored) with every digit the
/// file holds, so a `--reuse` rewrite loses none.
#pragma once

#include "runner.hpp"
#include "settings.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <functional>
#include <string>
#include <system_error>
#include <tuple>
#include <vector>

namespace trade_study {

/// `s` as one quoted CSV field ("" for a quote inside).
inline std::string csv_quote(const std::string& s) {
    std::string out = "\"";
    for (char c : s) out += c == '"' ? std::string("\"\"") : std::string(1, c);
    return out + "\"";
}

/// The fields of one CSV line ("" quotes, "" escapes inside them).
inline std::vector<std::string> csv_fields(const std::string& line) {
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
inline std::vector<std::tuple<test_kind, setting, outcome>> read_runs(const std::filesystem::path& file) {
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
               c_part = column("particles"), c_bonds = column("bonds"), c_reps = column("timed_runs", false),
               c_drive = column("drive", false); // absent before the drive knob: constant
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
        s.adaptive = c_drive >= 0 && v[std::size_t(c_drive)] == "adaptive";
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

/// Starts the journal in `dir` (its header, unless the study goes on from this very journal
/// with `--reuse`) and returns what appends a run to it, for `runner::on_run`.
inline std::function<void(test_kind, const setting&, const outcome&)> open_journal(const std::filesystem::path& dir,
                                                                                   const std::string& reuse) {
    const std::filesystem::path journal = dir / "runs.journal.csv";
    const bool continues = !reuse.empty() && std::filesystem::exists(journal) &&
                           std::filesystem::equivalent(std::filesystem::path(reuse), journal);
    if (!continues) {
        std::ofstream j(journal, std::ios::trunc);
        j << "scene,dt_factor,speed,d,scalar,integrator,local_damping,contact_bonded,status,E_s,strength,cpu_s,"
             "steps,dt,dt_critical,broken_bonds,energy_residual_pct,particles,bonds,timed_runs,drive\n";
    }
    return [journal](test_kind k, const setting& s, const outcome& r) {
        std::ofstream j(journal, std::ios::app);
        const auto full = [](double v) { return std::isfinite(v) ? fmt::format("{:.10g}", v) : std::string(); };
        j << fmt::format("{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{}\n", scene_name(k), s.dt_factor,
                         s.speed, s.d, s.single ? "float" : "double", s.euler ? "symplectic_euler" : "velocity_verlet",
                         s.alpha, s.contacts ? 1 : 0, csv_quote(r.status), full(r.e_s), full(r.strength), full(r.wall),
                         r.steps, full(r.dt), full(r.dt_critical), r.broken, full(r.residual), r.particles, r.bonds,
                         r.repeats, s.adaptive ? "adaptive" : "constant");
    };
}

} // namespace trade_study
