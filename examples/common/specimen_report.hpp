// SPDX-License-Identifier: MIT
// What the specimen examples print about a finished run: the text summary, the --json object,
// and for a run that measured nothing, the cause the run itself shows. Exit codes
// (guarded_main.hpp): 0 a result, 3 the run failed, 4 the specimen did not fail within the limit.
#pragma once

#include "guarded_main.hpp"
#include "specimen_run.hpp"

#include <floe/core/simd.hpp>
#include <floe/io/json.hpp>
#include <floe/measure/load_curve.hpp>

#include <fmt/format.h>

#include <cmath>
#include <cstddef>
#include <cstdio>
#include <stdexcept>
#include <string>

namespace cli {

/// Exit code of a run that ended at its time or travel limit before the specimen failed.
inline constexpr int exit_no_failure = 4;

[[nodiscard]] inline bool is_bending(const run::report& r) { return r.in.kind == floe::scene::test_kind::bending; }

/// The energy ledger at the end of a run, J (floe/core/energy.hpp; the fields' terms: the
/// platens', zero with particle plates).
inline floe::io::json_object energy_json(const floe::energy_balance& e) {
    floe::io::json_object j;
    j.add("start", e.start)
        .add("work_in", e.work_in)
        .add("kinetic", e.kinetic)
        .add("bond_strain", e.bond_strain)
        .add("contact_elastic", e.contact_elastic)
        .add("gravity_potential", e.gravity_potential)
        .add("damping", e.damping)
        .add("friction", e.friction)
        .add("breakage", e.breakage)
        .add("local_damping", e.local_damping)
        .add("field_stored", e.field_stored)
        .add("field_dissipated", e.field_dissipated)
        .add("residual", e.residual())
        .add("relative_residual", e.relative_residual());
    return j;
}

[[nodiscard]] inline const char* end_name(floe::measure::test_end e) {
    using floe::measure::test_end;
    switch (e) {
    case test_end::failed: return "failed";
    case test_end::time_limit: return "time_limit";
    case test_end::travel_limit: return "travel_limit";
    case test_end::guard: return "guard";
    case test_end::interrupted: return "interrupted";
    }
    return "unknown";
}

/// The stress at the largest load of a run that did not fail: the strength is at least this, Pa.
[[nodiscard]] inline double strength_lower_bound(const run::report& r) {
    return floe::measure::stress(r.specimen, r.outcome.result.p_max);
}

/// The JSON summary of a run (DESIGN section 8). A run that did not fail has null strength and
/// E_s, and the lower bound of the strength under its own key.
inline std::string to_json(const run::report& r) {
    const bool bend = is_bending(r);
    const auto& res = r.outcome.result;
    const auto& sp = r.specimen;
    const bool failed = r.outcome.failed;
    const double nan = std::nan("");
    const double strength = failed ? res.strength : nan, modulus = failed ? res.modulus : nan;
    const std::string sigma = bend ? "sigma_f" : "sigma_c";
    floe::io::json_object j;
    j.add("test", bend ? "three_point_bending" : "uniaxial_compression")
        .add("dim", r.in.dim)
        .add("d", r.in.d)
        .add("h", sp.h)
        .add("b", sp.b)
        .add("h_over_d", sp.h_over_d)
        .add("rows", sp.rows)
        .add("layers", sp.layers)
        .add("packing", r.in.dim == 3 ? (r.in.packing == floe::scene::stacking::hcp ? "hcp" : "fcc") : "hexagonal")
        .add("particles", sp.specimen_particles)
        .add("tool_particles", r.all_particles - sp.specimen_particles)
        .add("bonds", r.bonds)
        .add("E_b", r.in.e_b)
        .add("sigma_b", r.in.sigma_b)
        .add("speed", r.in.speed)
        .add("drive", r.in.adaptive() ? "adaptive" : "constant")
        .add("drive_max_factor", r.in.adaptive() ? r.in.test.drive.max_factor : 1.0)
        .add("drive_top_speed", r.outcome.drive.top_reached)
        .add("drive_base_from", r.in.adaptive() && r.outcome.drive.base_since >= 0.0 ? r.outcome.drive.base_since : nan)
        .add("drive_resumes", r.in.adaptive() ? double(r.outcome.drive.resumes) : 0.0)
        .add("drive_base_utilisation", r.in.adaptive() && r.outcome.drive.base_since >= 0.0
                                           ? r.outcome.drive.base_utilisation
                                           : nan)
        .add("speed_at_first_break", r.outcome.speed_at_first_break > 0.0 ? r.outcome.speed_at_first_break : nan)
        .add("steps", r.steps)
        .add("dt", r.dt)
        .add("dt_rule", r.time_step_rule())
        .add("dt_critical", r.dt_critical)
        .add("simulated_seconds", r.simulated)
        .add("wall_seconds", r.wall)
        .add("threads", r.threads)
        .add("simd", floe::simd_level)
        .add("simd_lanes_double", floe::simd_lanes<double>)
        .add("failed", failed)
        .add("end", end_name(r.outcome.end))
        .add("tool_travel", r.outcome.curve.empty() ? 0.0 : r.outcome.curve.back().deflection)
        .add("travel_limit", r.outcome.travel_limit)
        .add("P_max", res.p_max)
        .add("P_end", r.outcome.curve.empty() ? 0.0 : r.outcome.curve.back().load)
        .add("U_at_P_max", res.u_at_p_max)
        .add("t_at_P_max", res.t_at_p_max)
        .add(sigma, strength)
        .add(sigma + "_over_sigma_b", strength / r.in.sigma_b)
        .add(sigma + "_lower_bound", failed ? nan : strength_lower_bound(r))
        .add("E_s", modulus)
        .add("E_s_over_E_b", modulus / r.in.e_b)
        .add("E_s_from", r.in.test.modulus_from == floe::measure::deformation::gauge ? "gauge" : "tool")
        .add("E_s_gauge", failed ? r.e_s_gauge() : nan)
        .add("E_s_tool", failed ? r.e_s_tool() : nan)
        .add("points_A_B", fmt::format("{:.0f}% and {:.0f}% of P_max", 100 * res.point_a, 100 * res.point_b))
        .add("broken_bonds", r.broken)
        .add("broken_in_tension", r.modes.tension)
        .add("broken_in_shear", r.modes.shear)
        .add("first_break_time", r.outcome.first_break >= 0.0 ? r.outcome.first_break : nan)
        .add("local_damping", r.in.local_damping)
        .raw("energy", energy_json(r.energy).str())
        .add("error", r.outcome.error);
    if (!bend) // which plates, and the platens' friction and modulus (null and the plate particles' with particles)
        j.add("plates", r.in.platens() ? "platen" : "particles")
            .add("platen_mu", r.in.platens() ? r.in.platen_mu : nan)
            .add("tool_E", r.in.tool_modulus());
    return j.str();
}

/// Why a run that failed gave no E_s, from what its curve shows, with the option that helps.
[[nodiscard]] inline std::string no_modulus_reason(const run::report& r) {
    const auto& c = r.outcome.curve;
    const auto& res = r.outcome.result;
    const double sample = r.in.test.sample_interval;
    const char* tool = is_bending(r) ? "pin" : "top plate";
    std::string why;
    if (c.empty()) {
        why = "the run ended before its first sample";
    } else if (!(res.p_max > 0.0)) {
        why = fmt::format("the load on the {} stayed at zero over {} samples and {:.3g} mm of travel: the tool never "
                          "pressed on the specimen",
                          tool, c.size(), 1e3 * c.back().deflection);
    } else if (c.front().load >= res.point_a * res.p_max) {
        why = fmt::format("the load was already {:.0f}% of P_max at the first sample ({:.3g} mm of travel): "
                          "--sample {:g} s is too coarse for the rising branch; a smaller --sample, e.g. {:g}",
                          100 * c.front().load / res.p_max, 1e3 * c.front().deflection, sample, sample / 10);
    } else if (res.fit_points < 2) {
        why = fmt::format("only {} sample{} between {:.0f}% and {:.0f}% of P_max to fit E_s on: a smaller --sample than "
                          "{:g} s, e.g. {:g}",
                          res.fit_points, res.fit_points == 1 ? "" : "s", 100 * res.point_a, 100 * res.point_b, sample,
                          sample / 10);
    } else {
        why = fmt::format("the load does not rise between {:.0f}% and {:.0f}% of P_max ({} samples)", 100 * res.point_a,
                          100 * res.point_b, res.fit_points);
    }
    if (!c.empty() && c.front().broken > 0)
        why += fmt::format("; {} bonds broke before the first sample", c.front().broken);
    if (r.dt > r.dt_critical)
        why += fmt::format("; the time step {:.3g} s is above the stable limit {:.3g} s (--force-dt)", r.dt, r.dt_critical);
    return "no E_s: " + why;
}

/// For a run that failed: why its load drop is not a fracture, or "" when it is. A specimen
/// fractures by breaking bonds; a load that fell the last stretch to the stop fraction (from
/// midway between P_max and the stop level) with no bond breaking on the way was not carried off
/// by a crack but by particles sliding against the tools (deep Hertz contacts: at sigma_b / E_b
/// of a few 1e-3 the plates of the compression test press a third of a diameter into the end
/// rows), and its peak is not the specimen's strength.
[[nodiscard]] inline std::string slip_reason(const run::report& r) {
    const auto& c = r.outcome.curve;
    if (!r.outcome.failed || c.empty()) return "";
    const double p_max = r.outcome.result.p_max;
    const double midway = 0.5 * (1.0 + r.in.test.stop_fraction) * p_max;
    std::size_t from = 0; // the last sample at or above midway
    for (std::size_t k = 0; k < c.size(); ++k)
        if (c[k].load >= midway) from = k;
    if (c.back().broken > c[from].broken) return "";
    return fmt::format("the load fell from {:.1f} N to {:.1f} N (P_max {:.1f} N) with no bond breaking ({} broken "
                       "before): the specimen slid against the {}, it did not fracture, so P_max is not its "
                       "strength; stiffer tools (--tool-E) or a smaller sigma_b / E_b",
                       c[from].load, c.back().load, p_max, c[from].broken, is_bending(r) ? "pin or supports" : "plates");
}

/// The limit a run that did not fail ended at, in words.
[[nodiscard]] inline std::string limit_text(const run::report& r) {
    const double travel = r.outcome.curve.empty() ? 0.0 : r.outcome.curve.back().deflection;
    if (r.outcome.end == floe::measure::test_end::time_limit)
        return fmt::format("--max-time {:g} s ({:.3g} mm of tool travel)", r.in.test.max_time, 1e3 * travel);
    if (r.in.test.max_travel > 0.0) return fmt::format("--max-travel {:g} m", r.in.test.max_travel);
    return fmt::format("the automatic tool travel limit of {:.3g} mm", 1e3 * r.outcome.travel_limit);
}

/// Why the run measured nothing ("" when it measured its strength and E_s, or ended at a limit
/// before the specimen failed): the guard tripped, the curve gave no E_s, or the specimen slid.
[[nodiscard]] inline std::string failure_of(const run::report& r) {
    using floe::measure::test_end;
    if (!r.outcome.error.empty()) return r.outcome.error;
    if (r.outcome.end == test_end::time_limit || r.outcome.end == test_end::travel_limit) return "";
    if (!r.outcome.failed) return "it ended before the specimen failed";
    if (!(std::isfinite(r.outcome.result.modulus) && r.outcome.result.modulus > 0.0)) return no_modulus_reason(r);
    return slip_reason(r);
}

/// Why the run gave no strength and E_s, a run that ended at a limit included ("" when it did).
[[nodiscard]] inline std::string unmeasured_reason(const run::report& r) {
    std::string why = failure_of(r);
    if (why.empty() && !r.outcome.failed)
        why = fmt::format("no failure within {} ({} >= {:.4g} MPa)", limit_text(r), is_bending(r) ? "sigma_f" : "sigma_c",
                          strength_lower_bound(r) / 1e6);
    return why;
}

/// For studies that use the strength and E_s of a run: throws std::runtime_error with
/// `unmeasured_reason` unless the specimen failed and both were measured.
inline void require_measured(const run::report& r) {
    if (const std::string why = unmeasured_reason(r); !why.empty()) throw std::runtime_error(why);
}

/// Prints the run's results (text, or one JSON object with `json`); returns the exit code.
inline int print_report(const run::report& r, bool json) {
    const bool failed = r.outcome.failed;
    // the run itself failed, or its curve gave nothing to measure: one error line
    if (const std::string failure = failure_of(r); !failure.empty()) {
        if (json) fmt::print("{}\n", to_json(r));
        fmt::print(stderr, "error: the run failed: {}\n", printable(failure));
        return 3;
    }
    const int code = failed ? 0 : exit_no_failure;
    if (json) {
        fmt::print("{}\n", to_json(r));
        return code;
    }
    const auto& p = r.in;
    const bool bend = is_bending(r);
    const auto& res = r.outcome.result;
    const char* sigma = bend ? "sigma_f" : "sigma_c";
    fmt::print("{} ({}D), d = {} m: {} particles, {} bonds, h = {:.4f} m, h/d = {:.2f}{}\n",
               bend ? "three-point bending" : "uniaxial compression", p.dim, p.d, r.specimen.specimen_particles,
               r.bonds, r.specimen.h, r.specimen.h_over_d,
               bend           ? std::string()
               : p.platens() ? fmt::format("; flat rigid platens (E = {:g} GPa, mu = {:g})", p.tool_modulus() / 1e9,
                                           p.platen_mu)
                              : std::string("; particle plates"));
    fmt::print("dt = {:.3g} s ({}; stable limit {:.3g} s), {} steps, {:.3f} s simulated, {:.1f} s wall on {} thread{} "
               "({}, {} doubles a lane pack)\n",
               r.dt, r.time_step_rule(), r.dt_critical, r.steps, r.simulated, r.wall, r.threads, r.threads == 1 ? "" : "s",
               floe::simd_level, floe::simd_lanes<double>);
    if (p.adaptive()) {
        const auto& dr = r.outcome.drive;
        fmt::print("adaptive drive: up to {:g} x {:g} m/s (reached {:.4g} m/s); {}; sped up again after a break {} "
                   "time{}; speed at the first break {}\n",
                   p.test.drive.max_factor, p.speed, dr.top_reached,
                   dr.base_since >= 0.0 ? fmt::format("first back at {:g} m/s at t = {:.4f} s (most loaded bond at {:.3f} "
                                                      "of its strength)",
                                                      p.speed, dr.base_since, dr.base_utilisation)
                                        : std::string("never back at the base speed"),
                   dr.resumes, dr.resumes == 1 ? "" : "s",
                   r.outcome.speed_at_first_break > 0.0 ? fmt::format("{:.4g} m/s", r.outcome.speed_at_first_break)
                                                        : std::string("- (no break)"));
    }
    const std::string breaks =
        r.broken == 0 ? std::string("no bond broke")
                      : fmt::format("broken bonds: {} ({} in tension, {} in shear), first at t = {:.4f} s", r.broken,
                                    r.modes.tension, r.modes.shear, r.outcome.first_break);
    if (!failed) {
        fmt::print("no failure within {}: P at the end = {:.1f} N, P_max = {:.1f} N ({} >= {:.4g} MPa, a lower bound "
                   "of the strength); {}\n",
                   limit_text(r), r.outcome.curve.empty() ? 0.0 : r.outcome.curve.back().load, res.p_max, sigma,
                   strength_lower_bound(r) / 1e6, breaks);
        return code;
    }
    const bool gauge = p.test.modulus_from == floe::measure::deformation::gauge;
    fmt::print("P_max = {:.1f} N   {} = {:.4g} MPa ({} / sigma_b = {:.3f})\n", res.p_max, sigma, res.strength / 1e6,
               sigma, res.strength / p.sigma_b);
    fmt::print("E_s = {:.4g} GPa (E_s / E_b = {:.3f}; from the {}, points A, B at {:.0f}%, {:.0f}% of P_max; "
               "from the {}: {:.4g} GPa)\n",
               res.modulus / 1e9, res.modulus / p.e_b, gauge ? "specimen gauge" : "tool travel", 100 * res.point_a,
               100 * res.point_b, gauge ? "tool travel" : "specimen gauge", r.other.modulus / 1e9);
    fmt::print("{}\n", breaks);
    const auto& e = r.energy;
    fmt::print("energy: work in {:.4g} J = stored {:.4g} (kinetic {:.3g}, bonds {:.3g}, contacts {:.3g}) + dissipated "
               "{:.4g} (damping {:.3g}, friction {:.3g}, broken bonds {:.3g}, local {:.3g}); balance off by {:.2f}%\n",
               e.work_in, e.stored() - e.start, e.kinetic, e.bond_strain, e.contact_elastic, e.dissipated(), e.damping,
               e.friction, e.breakage, e.local_damping, 100 * e.relative_residual());
    return code;
}

} // namespace cli
