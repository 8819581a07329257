// SPDX-License-Identifier: MIT
// Calibration as in the paper's section 3.5: run both tests once with reference bond
// parameters, read off floe's own ratios E_s/E_b, sigma_f/sigma_b and sigma_c/sigma_b, derive
// the bond modulus and strengths that hit the targets (separately for each test, as the paper's
// Table 3 does), run both tests again with them, and report the error against the targets.
#pragma once

#include "specimen_report.hpp"
#include "specimen_run.hpp"

#include <array>
#include <string>
#include <vector>

namespace calibrate {

struct targets {
    double youngs = 1.0e9;                 ///< target E, Pa (Bohai Sea: assumed 1 GPa)
    double sigma_f_mean = 1.08e6, sigma_f_max = 2.42e6; ///< Bohai Sea flexural strength, Pa
    double sigma_c_mean = 2.56e6, sigma_c_max = 5.98e6; ///< Bohai Sea compressive strength, Pa
};

/// floe's normalised response at one particle size.
struct ratios {
    double e_bend = 0, f_bend = 0; ///< E_s/E_b and sigma_f/sigma_b in bending
    double e_comp = 0, f_comp = 0; ///< E_s/E_b and sigma_c/sigma_b in compression
};

struct row {
    std::string test, level;   ///< "bending"/"compression", "mean"/"max"
    double e_b, sigma_b;       ///< derived bond parameters
    double target, simulated;  ///< strength, Pa
    double e_s;                ///< simulated modulus, Pa
    [[nodiscard]] double error() const { return simulated / target - 1.0; }
};

/// The reference ratios from runs at E_b = 1 GPa, sigma_b = 1 MPa.
inline ratios measure_ratios(run::params base) {
    ratios r;
    base.e_b = 1e9;
    base.sigma_b = 1e6;
    base.kind = floe::scene::test_kind::bending;
    base.width = base.height = base.thickness = 0.0; // the paper's specimen of each kind
    const auto b = run::run_specimen(base);
    cli::require_measured(b);
    r.e_bend = b.outcome.result.modulus / base.e_b;
    r.f_bend = b.outcome.result.strength / base.sigma_b;
    base.kind = floe::scene::test_kind::compression;
    const auto c = run::run_specimen(base);
    cli::require_measured(c);
    r.e_comp = c.outcome.result.modulus / base.e_b;
    r.f_comp = c.outcome.result.strength / base.sigma_b;
    return r;
}

/// Derives the bond parameters from `r` and runs the four calibrated tests.
inline std::vector<row> calibrated_runs(run::params base, const ratios& r, const targets& t) {
    std::vector<row> out;
    struct job {
        floe::scene::test_kind kind;
        const char* test;
        const char* level;
        double target, e_ratio, f_ratio;
    };
    const std::array<job, 4> jobs{{
        {floe::scene::test_kind::bending, "bending", "mean", t.sigma_f_mean, r.e_bend, r.f_bend},
        {floe::scene::test_kind::bending, "bending", "max", t.sigma_f_max, r.e_bend, r.f_bend},
        {floe::scene::test_kind::compression, "compression", "mean", t.sigma_c_mean, r.e_comp, r.f_comp},
        {floe::scene::test_kind::compression, "compression", "max", t.sigma_c_max, r.e_comp, r.f_comp},
    }};
    for (const auto& j : jobs) {
        run::params p = base;
        p.kind = j.kind;
        p.width = p.height = p.thickness = 0.0;
        p.e_b = t.youngs / j.e_ratio;
        p.sigma_b = j.target / j.f_ratio;
        const auto rep = run::run_specimen(p);
        cli::require_measured(rep);
        out.push_back({j.test, j.level, p.e_b, p.sigma_b, j.target, rep.outcome.result.strength,
                       rep.outcome.result.modulus});
    }
    return out;
}

} // namespace calibrate
