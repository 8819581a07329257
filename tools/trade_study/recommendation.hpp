// SPDX-License-Identifier: MIT
/// @file
/// The trade study's recommendation: per scene and tolerance (1 %, 5 %), the fastest
/// combination of knob values whose errors stay within the tolerance, verified by running it.
/// Per knob (all but particle size, a modelling choice) the candidates are the values whose own
/// single-knob run kept max(|error of E_s|, |error of the strength|) within the tolerance and was
/// at least `min_gain` times as fast as the base; the cost of a time step fraction or a speed is
/// the step count (exact), that of the others the CPU time (float against double at the same
/// speed). The fastest candidates are combined and run; where the combination misses the
/// tolerance, the knob with the largest single error backs off one step towards its base value
/// (a refused combination drops float first), at most six tries.
#pragma once

#include "runner.hpp"
#include "settings.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <functional>
#include <map>
#include <string>
#include <utility>
#include <vector>

namespace trade_study {

/// A value other than the base must be at least this much faster, beyond timing noise.
inline constexpr double min_gain = 1.10;

/// A candidate value of a knob for the recommendation.
struct candidate {
    std::string value;
    std::function<void(setting&)> apply;
    double error = no_value;   ///< max(|err E_s|, |err strength|), %, of its single-knob run
    double speedup = no_value; ///< over the base value of the knob
    bool base = false;
};

/// One combination run.
struct combo_try {
    setting s;
    outcome r;
    double err_e = no_value, err_f = no_value, speedup = no_value;
    std::string note; ///< how it came from the try before
};

struct recommendation {
    test_kind kind;
    double tol; ///< %
    std::vector<combo_try> tries; ///< the last one is the recommendation
    bool verified = false;        ///< the last try is within the tolerance
};

/// The candidate values of `knob` in scene `k`, from the rows of its single-knob runs.
inline std::vector<candidate> candidates(runner& runs, const sweep& sw, const std::vector<row>& rows, test_kind k,
                                         const std::string& knob) {
    const setting& base = sw.base;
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
        for (double f : sw.dt_values)
            add_row(find_row(rows, k, "dt", sw.with([&](setting& s) { s.dt_factor = f; })),
                    [f](setting& s) { s.dt_factor = f; }, f == base.dt_factor);
    if (knob == "speed")
        for (double v : sw.speed_values)
            add_row(find_row(rows, k, "speed", sw.with([&](setting& s) { s.speed = v; })),
                    [v](setting& s) { s.speed = v; }, v == base.speed);
    if (knob == "integrator") {
        add_row(find_row(rows, k, "integrator", base), [](setting& s) { s.euler = false; }, true);
        add_row(find_row(rows, k, "integrator", sw.with([](setting& s) { s.euler = true; })),
                [](setting& s) { s.euler = true; }, false);
    }
    if (knob == "damping")
        for (double a : sw.alpha_values)
            add_row(find_row(rows, k, "damping", sw.with([&](setting& s) { s.alpha = a; })),
                    [a](setting& s) { s.alpha = a; }, a == base.alpha);
    if (knob == "contacts") {
        add_row(find_row(rows, k, "contacts", base), [](setting& s) { s.contacts = true; }, true);
        add_row(find_row(rows, k, "contacts", sw.with([](setting& s) { s.contacts = false; })),
                [](setting& s) { s.contacts = false; }, false);
    }
    if (knob == "precision") {
        add_row(find_row(rows, k, "precision", base), [](setting& s) { s.single = false; }, true);
        if (!out.empty()) out.back().value = "double";
        // float's own cost: against double at the speed where float ran
        for (const auto& w : rows) {
            if (w.kind != k || w.knob != "precision" || !w.s.single || !w.r.ok()) continue;
            const row* d = find_row(rows, k, "precision", sw.with([&](setting& s) { s.speed = w.s.speed; }));
            candidate c{"float", [](setting& s) { s.single = true; }, max_err(w.pair_e, w.pair_f), no_value, false};
            if (d != nullptr && d->r.ok()) c.speedup = d->r.wall / w.r.wall;
            out.push_back(std::move(c));
        }
    }
    return out;
}

/// The recommendations of each scene, within 1 % and within 5 %, running the combinations.
inline std::vector<recommendation> recommend(runner& runs, const sweep& sw, const std::vector<row>& rows,
                                             const std::vector<test_kind>& scenes) {
    const setting& base = sw.base;
    const std::vector<std::string> combo_knobs{"dt", "speed", "precision", "integrator", "damping", "contacts"};
    std::vector<recommendation> recs;
    for (const auto k : scenes) {
        const outcome& base_r = runs.get(k, base, base);
        const outcome& ref_r = runs.get(k, sw.reference, base);
        for (const double tol : {1.0, 5.0}) {
            recommendation rec{k, tol, {}, false};
            // per knob: the candidates within the tolerance, fastest first
            std::map<std::string, std::vector<candidate>> ok_values;
            std::map<std::string, std::size_t> pick;
            for (const auto& knob : combo_knobs) {
                auto c = candidates(runs, sw, rows, k, knob);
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
    return recs;
}

} // namespace trade_study
