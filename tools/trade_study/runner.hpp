// SPDX-License-Identifier: MIT
/// @file
/// Running the trade study's cases. `run_case` runs one scene at one setting on one thread
/// (run::run_with in examples/common/specimen_run.hpp) and turns a refusal by the library or a
/// failed run into a result; `runner` does each run once, repeats short ones for a steadier CPU
/// time, and reports each run to the journal as it ends; `run_knobs` runs the single-knob sweep
/// and measures each run's errors: E_s and strength in % against the reference (the base at
/// dt = 0.05 of the critical step), particle sizes against the finest size, float also against
/// double at the same speed, the adaptive drive against the constant one at the same size.
#pragma once

#include "settings.hpp"

#include "common/specimen_run.hpp"

#include <floe/floe.hpp>

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <exception>
#include <functional>
#include <map>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

namespace trade_study {

/// What one run gave.
struct outcome {
    std::string status = "ok"; ///< "ok", "refused: ..." or "failed: ..."
    double e_s = no_value, strength = no_value, wall = 0.0 /* CPU s */, dt = 0.0, dt_critical = 0.0, residual = no_value;
    std::uint64_t steps = 0;
    std::size_t broken = 0, particles = 0, bonds = 0;
    int repeats = 1; ///< runs timed (wall holds the shortest CPU time)
    [[nodiscard]] bool ok() const { return status == "ok"; }
};

/// One run, with a progress line on stderr each minute of wall time.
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
inline outcome run_case(test_kind kind, const setting& s, const study_options& o, const std::string& label) {
    run::params p;
    p.kind = kind;
    p.d = s.d;
    p.dt_rule = "auto";
    p.dt_factor = s.dt_factor;
    p.speed = s.speed;
    p.local_damping = s.alpha;
    p.contact_bonded = s.contacts;
    p.threads = 1;
    if (s.adaptive) p.test.drive.mode = floe::measure::drive_mode::adaptive; // its default parameters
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

/// `x` against `ref`, %.
inline double rel(double x, double ref) { return 100.0 * (x / ref - 1.0); }

/// The larger of two errors' magnitudes, or none where either is missing.
inline double max_err(double a, double b) {
    return std::isfinite(a) && std::isfinite(b) ? std::max(std::abs(a), std::abs(b)) : no_value;
}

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

/// The row of knob `knob` at setting `s` in scene `k`, or null.
inline const row* find_row(const std::vector<row>& rows, test_kind k, const std::string& knob, const setting& s) {
    for (const auto& w : rows)
        if (w.kind == k && w.knob == knob && w.s == s) return &w;
    return nullptr;
}

/// Runs the base, the reference and every single-knob setting of `sw` in each scene, the base
/// once more at the end of a scene (every speed-up divides its CPU time), and returns the rows
/// of the knobs' tables with their errors and speed-ups.
inline std::vector<row> run_knobs(runner& runs, const sweep& sw, const std::vector<test_kind>& scenes) {
    const setting& base = sw.base;
    const setting& reference = sw.reference;
    {
        std::map<std::string, int> distinct;
        for (const auto k : scenes)
            for (const auto& p : sw.plan)
                if (p.knob != "drive" || sw.drive_at(k, p.s.d)) distinct[key(k, p.s)] = 1;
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
        setting finest = sw.with([&](setting& s) { s.d = sw.sizes.back(); });
        const outcome& finest_r = runs.get(k, finest, base);
        for (const auto& p : sw.plan) {
            if (p.knob == "base" || p.knob == "reference") continue;
            if (p.knob == "drive" && !sw.drive_at(k, p.s.d)) continue;
            if (p.knob == "size") add(p.knob, p.value, p.s, finest_r, p.s.d == sw.sizes.back());
            else if (p.knob == "drive") // against the constant drive at the same size
                add(p.knob, p.value, p.s, runs.get(k, sw.with([&](setting& s) { s.d = p.s.d; }), base), !p.s.adaptive);
            else add(p.knob, p.value, p.s, ref_r, p.s == reference);
            // float refused at the base speed: run it where the drive is resolved, beside
            // double at the same speed
            if (p.knob == "precision" && p.s.single && !rows.back().r.ok()) {
                for (double v : sw.speed_values) {
                    if (v == base.speed) continue;
                    setting f = sw.with([&](setting& s) {
                        s.single = true;
                        s.speed = v;
                    });
                    setting dbl = sw.with([&](setting& s) { s.speed = v; });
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
        // the drive's rows: against the constant drive at the same size
        const outcome& b = w.knob == "drive" ? runs.get(w.kind, sw.with([&](setting& s) { s.d = w.s.d; }), base)
                                             : runs.get(w.kind, base, base);
        if (w.r.ok() && b.ok()) w.speedup = b.wall / w.r.wall;
    }
    return rows;
}

} // namespace trade_study
