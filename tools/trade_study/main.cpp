// SPDX-License-Identifier: MIT
/// @file
/// What each speed knob costs in accuracy. Runs the paper's three-point bending and uniaxial
/// compression scenes (2D) at a base setting, at a converged reference, and with one knob
/// changed at a time (time step fraction, loading speed, particle size, float/double,
/// integrator, Cundall local damping, contacts between bonded pairs), then runs and verifies
/// the fastest combination within 1 % and 5 %. Writes docs/trade-offs.md,
/// docs/trade-offs/runs.csv, the plot data (*.dat), gnuplot scripts (*.gp) and, where gnuplot is
/// installed, PNG plots. Every run is on one thread, one after the other, timed by its CPU time
/// (std::clock).
///
///     trade_study [--quick] [--out docs] [--sizes 0.02,0.01,0.005,0.0025] [--reuse docs/trade-offs/runs.csv]
///
/// --quick leaves out d = 2.5 mm (the size errors are then against d = 5 mm): about 40 min on
/// one core, the full study about two hours. --reuse rewrites the page from an earlier study's
/// CSV without running anything (runs it lacks are run). Each run is also appended to
/// trade-offs/runs.journal.csv as it ends: a study cut short goes on with --reuse of that file.
/// The page ends with extra_sections(): the markdown files given with --append
/// (scripts/trade_study.sh: "Stability at the extremes").
///
/// The parts: settings.hpp (options, the sweep), runner.hpp (a case, the runs, the single-knob
/// sweep), journal.hpp (runs on disk, --reuse), recommendation.hpp, report.hpp (runs.csv, plot
/// data, plots, the page's file) and page.hpp (the page's text).
#include "journal.hpp"
#include "page.hpp"
#include "recommendation.hpp"
#include "report.hpp"
#include "runner.hpp"
#include "settings.hpp"

#include "common/guarded_main.hpp"

#include <fmt/format.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

int main(int argc, char** argv) {
    using namespace trade_study;
    return cli::guarded_main([&] {
        const auto parsed = parse_options(argc, argv);
        if (!parsed) return 0; // --help
        const options& o = *parsed;
        const std::filesystem::path top(o.out_dir);
        const std::filesystem::path dir = top / "trade-offs";
        std::filesystem::create_directories(dir);
        const auto study_start = std::chrono::steady_clock::now();

        const sweep sw = make_sweep(o);
        runner runs(o.study);
        if (!o.reuse.empty()) {
            for (const auto& [k, s, r] : read_runs(o.reuse)) runs.preload(k, s, r);
            fmt::print(stderr, "read {} runs from {}\n", runs.size(), o.reuse);
        }
        // the journal: each run as it ends, in the columns --reuse reads, so that a study cut
        // short is resumed with `--reuse <out>/trade-offs/runs.journal.csv`
        runs.on_run = open_journal(dir, o.reuse);
        const std::vector<row> rows = run_knobs(runs, sw, o.scenes);
        runs.plan(0);
        const std::vector<recommendation> recs = recommend(runs, sw, rows, o.scenes);
        const double study_wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - study_start).count();

        write_runs_csv(dir, runs, sw, o.scenes, rows, recs);
        const plots pl = write_plots(dir, runs, sw, o.scenes, rows, recs);
        const std::string body = page(o, sw, runs, rows, recs, pl, dir, study_wall);
        // >>> sections appended after the recommendation ("Stability at the extremes"): extra_sections() <<<
        write_page(top / "trade-offs.md", body, extra_sections(o.append));
        fmt::print(stderr, "wrote {} ({:.0f} s)\n", (top / "trade-offs.md").string(), study_wall);
        return 0;
    });
}
