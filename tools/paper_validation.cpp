// SPDX-License-Identifier: MIT
/// @file
/// Reproduces the ice-beam paper's parameter study (section 3, Figs. 6-10, Tables 2-4) and
/// writes docs/validation.md with floe's numbers beside the paper's, the raw results as CSV and
/// the figures as PNG (gnuplot). Cases run two at a time (the machines have two cores).
///
///     paper_validation [--out docs] [--speed 0.02] [--quick] [--threads 2]
///
/// --quick leaves out d = 2.5 mm and the 3D runs (minutes instead of the better part of an hour).
///
/// The plate study runs the compression test at each d with particle plates and with flat
/// rigid platens, sampled every 1e-5 s (the cascade at the peak lasts about one sample of the
/// default 1e-4 s), and tabulates E_s from the gauge and from the plate travel and sigma_c.
#include "common/calibrate.hpp"
#include "common/guarded_main.hpp"

#include <floe/io/json.hpp>

#include <fmt/format.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <mutex>
#include <stdexcept>
#include <string>
#include <string_view>
#include <thread>
#include <vector>

namespace {

using floe::scene::test_kind;

struct result {
    std::string study;   ///< which figure or table the run belongs to
    run::params in;
    double h_over_d = 0, e_ratio = 0, f_ratio = 0, e_tool_ratio = 0;
    double first_break_load = 0; ///< the load at the first broken bond over P_max
    std::size_t particles = 0, bonds = 0, broken = 0;
    std::uint64_t steps = 0;
    double wall = 0, first_break = 0;
    std::string failure; ///< why the run measured nothing (cli::unmeasured_reason); empty when it did
};

const char* name(test_kind k) { return k == test_kind::bending ? "bending" : "compression"; }

double eq22(double h_over_d) { return -0.603 * std::exp(-0.129 * h_over_d) + 1.414; }

/// Runs `cases` on `threads` workers, in order of submission.
std::vector<result> run_all(const std::vector<std::pair<std::string, run::params>>& cases, int threads) {
    std::vector<result> out(cases.size());
    std::atomic<std::size_t> next{0};
    std::mutex print;
    auto worker = [&] {
        for (std::size_t k; (k = next++) < cases.size();) {
            const auto& [study, p] = cases[k];
            const auto r = run::run_specimen(p);
            result& o = out[k];
            o.failure = cli::unmeasured_reason(r); // a row without a measurement stops the report below
            o.study = study;
            o.in = r.in;
            o.h_over_d = r.specimen.h_over_d;
            o.e_ratio = r.outcome.result.modulus / p.e_b;
            o.f_ratio = r.outcome.result.strength / p.sigma_b;
            o.e_tool_ratio = r.e_s_tool() / p.e_b;
            o.particles = r.specimen.specimen_particles;
            o.bonds = r.bonds;
            o.broken = r.broken;
            o.steps = r.steps;
            o.wall = r.wall;
            o.first_break = r.outcome.first_break;
            for (const auto& c : r.outcome.curve)
                if (c.broken > 0) {
                    o.first_break_load = c.load / r.outcome.result.p_max;
                    break;
                }
            const std::lock_guard lock(print);
            fmt::print(stderr, "[{}/{}] {} {} {}D d={} E_b={:.3g} sigma_b={:.3g}: E_s/E_b={:.3f} strength/sigma_b={:.3f} ({:.0f} s)\n",
                       k + 1, cases.size(), study, name(p.kind), p.dim, p.d, p.e_b, p.sigma_b, o.e_ratio, o.f_ratio,
                       r.wall);
        }
    };
    std::vector<std::thread> pool;
    for (int t = 0; t < threads; ++t) pool.emplace_back(worker);
    for (auto& t : pool) t.join();
    for (const auto& o : out)
        if (!o.failure.empty())
            throw std::runtime_error(fmt::format("{} {} at d = {:g} m measured nothing: {}", o.study, name(o.in.kind),
                                                 o.in.d, o.failure));
    return out;
}

std::string pct(double floe, double paper) { return fmt::format("{:+.1f} %", 100.0 * (floe / paper - 1.0)); }

} // namespace

int main(int argc, char** argv) {
    return cli::guarded_main([&] {
        std::string out_dir = "docs";
        double speed = 0.02;
        bool quick = false;
        int threads = 2;
        for (int i = 1; i < argc; ++i) {
            const std::string_view k = argv[i];
            if (k == "--quick") {
                quick = true;
                continue;
            }
            if (i + 1 >= argc) throw floe::invalid_argument(fmt::format("option {} needs a value", k));
            const std::string v = argv[++i];
            if (k == "--out") out_dir = v;
            else if (k == "--speed") speed = std::stod(v);
            else if (k == "--threads") threads = std::max(1, std::stoi(v));
            else throw floe::invalid_argument(fmt::format("unknown option {}", k));
        }
        if (!(speed > 0) || !std::isfinite(speed)) throw floe::invalid_argument("--speed must be positive");
        const std::filesystem::path dir = std::filesystem::path(out_dir) / "validation";
        std::filesystem::create_directories(dir);

        run::params base;
        base.speed = speed;
        std::vector<std::pair<std::string, run::params>> cases;
        auto add = [&](const std::string& study, test_kind k, auto&& set) {
            run::params p = base;
            p.kind = k;
            set(p);
            cases.emplace_back(study, p);
        };
        for (auto k : {test_kind::bending, test_kind::compression}) {
            for (double e : {1e9, 2e9, 3e9}) add("fig6", k, [&](run::params& p) { p.e_b = e; });
            for (double s : {0.5e6, 0.75e6, 1.5e6, 2e6}) add("fig7", k, [&](run::params& p) { p.sigma_b = s; });
            std::vector<double> sizes{0.02, 0.005};
            if (!quick) sizes.push_back(0.0025);
            for (double d : sizes) add("fig9", k, [&](run::params& p) { p.d = d; });
        }
        // loading rate check: the paper's 2 mm/s at d = 10 mm
        add("rate", test_kind::bending, [&](run::params& p) { p.speed = 0.002; });
        add("rate", test_kind::compression, [&](run::params& p) { p.speed = 0.002; });
        // contacts between bonded particles off
        add("nocontact", test_kind::bending, [&](run::params& p) { p.contact_bonded = false; });
        add("nocontact", test_kind::compression, [&](run::params& p) { p.contact_bonded = false; });
        // compression between particle plates and between flat rigid platens, finely sampled
        {
            std::vector<double> sizes{0.02, 0.01, 0.005};
            if (!quick) sizes.push_back(0.0025);
            for (double d : sizes)
                for (auto plates : {floe::scene::plate_kind::particles, floe::scene::plate_kind::platens})
                    add("plates", test_kind::compression, [&](run::params& p) {
                        p.d = d;
                        p.plates = plates;
                        p.test.sample_interval = 1e-5;
                    });
        }
        // the same specimens as 3D packings of spheres
        if (!quick) {
            add("3d", test_kind::bending, [&](run::params& p) { p.dim = 3; p.d = 0.02; });
            add("3d", test_kind::compression, [&](run::params& p) { p.dim = 3; p.d = 0.02; });
            add("3d", test_kind::bending, [&](run::params& p) { p.dim = 3; });
        }
        const auto results = run_all(cases, threads);

        // the reference runs (E_b = 1 GPa, sigma_b = 1 MPa) at each d are fig6 E_b=1 and fig9
        std::map<std::pair<int, double>, const result*> ref; // (kind, d) -> run
        for (const auto& r : results) {
            const bool reference = r.in.e_b == 1e9 && r.in.sigma_b == 1e6 && r.in.dim == 2 && r.in.contact_bonded &&
                                   r.in.plates == floe::scene::plate_kind::particles &&
                                   r.in.speed == speed && (r.study == "fig6" || r.study == "fig9");
            if (reference) ref[{int(r.in.kind), r.in.d}] = &r;
        }
        auto at = [&](test_kind k, double d) -> const result& {
            const auto it = ref.find({int(k), d});
            if (it == ref.end()) throw std::runtime_error("missing reference run");
            return *it->second;
        };

        // calibration (Tables 3-4) at d = 10 and 5 mm from floe's own ratios
        struct cal {
            double d;
            std::vector<calibrate::row> rows;
        };
        std::vector<cal> cals;
        for (double d : {0.01, 0.005}) {
            calibrate::ratios r{at(test_kind::bending, d).e_ratio, at(test_kind::bending, d).f_ratio,
                                at(test_kind::compression, d).e_ratio, at(test_kind::compression, d).f_ratio};
            run::params p = base;
            p.d = d;
            cals.push_back({d, calibrate::calibrated_runs(p, r, {})});
        }

        // raw results
        {
            std::ofstream csv(dir / "results.csv");
            csv << "study,test,dim,d,h_over_d,E_b,sigma_b,speed,contact_bonded,E_s_over_E_b,strength_over_sigma_b,"
                   "E_s_tool_over_E_b,particles,bonds,steps,wall_seconds,first_break_s,plates\n";
            for (const auto& r : results)
                csv << fmt::format("{},{},{},{},{:.4f},{:.4g},{:.4g},{},{},{:.5f},{:.5f},{:.5f},{},{},{},{:.2f},{:.6f},{}\n",
                                   r.study, name(r.in.kind), r.in.dim, r.in.d, r.h_over_d, r.in.e_b, r.in.sigma_b,
                                   r.in.speed, r.in.contact_bonded ? 1 : 0, r.e_ratio, r.f_ratio, r.e_tool_ratio,
                                   r.particles, r.bonds, r.steps, r.wall, r.first_break,
                                   r.in.platens() ? "platens" : "particles");
        }
        // series for the plots
        auto series = [&](const std::string& file, auto&& pick, auto&& x, auto&& y) {
            std::vector<std::pair<double, std::string>> rows;
            for (const auto& r : results)
                if (pick(r)) rows.emplace_back(x(r), y(r));
            std::sort(rows.begin(), rows.end());
            std::ofstream f(dir / file);
            for (const auto& [xv, yv] : rows) f << fmt::format("{:.6g} {}\n", xv, yv);
        };
        const auto is = [](const char* study, test_kind k) {
            return [=](const result& r) {
                return r.in.dim == 2 && r.in.contact_bonded && r.in.kind == k &&
                       (r.study == study || (r.in.e_b == 1e9 && r.in.sigma_b == 1e6 && r.in.d == 0.01 &&
                                             r.study == std::string("fig6")));
            };
        };
        for (auto k : {test_kind::bending, test_kind::compression}) {
            const std::string n = name(k);
            series("fig6_" + n + ".dat", is("fig6", k), [](const result& r) { return r.in.e_b / 1e9; },
                   [](const result& r) { return fmt::format("{:.6g} {:.6g}", r.e_ratio, r.f_ratio); });
            series("fig8_" + n + ".dat", is("fig7", k), [](const result& r) { return r.in.sigma_b / 1e6; },
                   [](const result& r) { return fmt::format("{:.6g}", r.f_ratio * r.in.sigma_b / 1e6); });
            series("fig9_" + n + ".dat", is("fig9", k), [](const result& r) { return r.h_over_d; },
                   [](const result& r) { return fmt::format("{:.6g} {:.6g}", r.e_ratio, r.f_ratio); });
        }
        // gnuplot scripts and PNGs
        auto plot = [&](const std::string& png, const std::string& body) {
            std::ofstream f(dir / (png + ".gp"));
            f << "set terminal pngcairo size 1000,420 font \",10\"\nset output '" << png
              << ".png'\nset grid\nset key bottom right\nset multiplot layout 1,2\n"
              << body << "unset multiplot\n";
        };
        plot("fig6", R"gp(set title "Fig. 6c: E_s/E_b against E_b (d = 10 mm)"
set xlabel "E_b (GPa)"; set ylabel "E_s / E_b"; set yrange [0:2]
plot 'fig6_bending.dat' w lp pt 7 t 'floe bending', 'fig6_compression.dat' w lp pt 5 t 'floe compression', 1.5 w l dt 2 t 'paper bending (1.5)', 1.258 w l dt 3 t 'paper compression (1.258)'
set title "Fig. 6a-b: strength / sigma_b against E_b"; set ylabel "strength / sigma_b"; set yrange [0:6]
plot 'fig6_bending.dat' u 1:3 w lp pt 7 t 'floe sigma_f', 'fig6_compression.dat' u 1:3 w lp pt 5 t 'floe sigma_c', 1.52 w l dt 2 t 'paper 1.52', 4.04 w l dt 3 t 'paper 4.04'
)gp");
        plot("fig8", R"gp(set title "Figs. 7-8: flexural strength against sigma_b"
set xlabel "sigma_b (MPa)"; set ylabel "sigma_f (MPa)"; set yrange [0:*]
plot 'fig8_bending.dat' w lp pt 7 t 'floe', 1.52*x w l dt 2 t 'paper: 1.52 sigma_b'
set title "compressive strength against sigma_b"; set ylabel "sigma_c (MPa)"
plot 'fig8_compression.dat' w lp pt 5 t 'floe', 4.04*x w l dt 2 t 'paper: 4.04 sigma_b'
)gp");
        plot("fig9", R"gp(set title "Fig. 9a: bending E_s/E_b against h/d"
set xlabel "h/d"; set ylabel "E_s / E_b"; set yrange [0.8:1.8]
plot 'fig9_bending.dat' w lp pt 7 t 'floe', 1.5 w l dt 2 t 'paper (converged 1.5)', 1.4846 w l dt 3 t 'lattice theory 1.485'
set title "Fig. 9b: compression E_s/E_b against h/d"
plot 'fig9_compression.dat' w lp pt 5 t 'floe', -0.603*exp(-0.129*x)+1.414 w l dt 2 t 'paper eq. 22', 1.4846 w l dt 3 t 'lattice theory 1.485'
)gp");
        plot("fig10", R"gp(set title "Fig. 10a: sigma_f/sigma_b against h/d"
set xlabel "h/d"; set ylabel "sigma_f / sigma_b"; set yrange [1:2]
plot 'fig9_bending.dat' u 1:3 w lp pt 7 t 'floe', 1.55 w l dt 2 t 'paper (1.55)'
set title "Fig. 10b: sigma_c/sigma_b against h/d"; set ylabel "sigma_c / sigma_b"; set yrange [2:6]
plot 'fig9_compression.dat' u 1:3 w lp pt 5 t 'floe', 4.04 w l dt 2 t 'paper (4.04)'
)gp");
        const bool have_gnuplot = std::system("command -v gnuplot > /dev/null 2>&1") == 0;
        if (have_gnuplot)
            for (const char* f : {"fig6", "fig8", "fig9", "fig10"})
                if (std::system(fmt::format("cd '{}' && gnuplot {}.gp", dir.string(), f).c_str()) != 0)
                    fmt::print(stderr, "warning: gnuplot failed on {}.gp\n", f);

        // the report
        std::ofstream md(std::filesystem::path(out_dir) / "validation.md");
        const auto& b10 = at(test_kind::bending, 0.01);
        const auto& c10 = at(test_kind::compression, 0.01);
        md << "# Validation against the ice-beam paper\n\n"
           << "Generated by `build/release/tools/paper_validation" << (quick ? " --quick" : "")
           << "` (this file, `docs/validation/*.csv`, `*.png`). 2D disks, Hertz contacts beside the bonds, "
           << "E_b = 1 GPa, sigma_b = 1 MPa, d = 10 mm unless a row says otherwise; loading speed " << speed
           << " m/s (the rate check below shows the results are quasi-static there). E_s from the specimen gauge "
           << "(docs/model.md, \"What U measures\"), points A and B at 20 % and 60 % of P_max.\n\n";
        md << "## Main figures (d = 10 mm, h/d = " << fmt::format("{:.2f}", b10.h_over_d) << ")\n\n"
           << "| quantity | floe | paper | difference |\n| --- | --- | --- | --- |\n"
           << fmt::format("| bending E_s / E_b | {:.3f} | 1.47 (Fig. 5a), 1.5 converged (Fig. 9a) | {} |\n", b10.e_ratio, pct(b10.e_ratio, 1.47))
           << fmt::format("| bending sigma_f / sigma_b | {:.3f} | 1.52 (Fig. 8) | {} |\n", b10.f_ratio, pct(b10.f_ratio, 1.52))
           << fmt::format("| compression E_s / E_b (h/d = {:.0f}) | {:.3f} | {:.3f} (eq. 22) | {} |\n", c10.h_over_d, c10.e_ratio, eq22(c10.h_over_d), pct(c10.e_ratio, eq22(c10.h_over_d)))
           << fmt::format("| compression sigma_c / sigma_b | {:.3f} | 4.04 (Fig. 10b) | {} |\n", c10.f_ratio, pct(c10.f_ratio, 4.04))
           << fmt::format("| bending E_s / E_b from the pin travel | {:.3f} | (1.47) | {} |\n", b10.e_tool_ratio, pct(b10.e_tool_ratio, 1.47))
           << fmt::format("| compression E_s / E_b from the plate travel | {:.3f} | (1.258) | {} |\n\n", c10.e_tool_ratio, pct(c10.e_tool_ratio, 1.258));

        md << "## Particle size (Figs. 9-10)\n\n![Fig. 9](validation/fig9.png)\n![Fig. 10](validation/fig10.png)\n\n"
           << "| d (mm) | bending h/d | E_s/E_b | sigma_f/sigma_b | compression h/d | E_s/E_b | eq. 22 | sigma_c/sigma_b |\n"
           << "| --- | --- | --- | --- | --- | --- | --- | --- |\n";
        for (const auto& [key, r] : ref) {
            if (key.first != int(test_kind::bending)) continue;
            const auto& c = at(test_kind::compression, key.second);
            md << fmt::format("| {:g} | {:.2f} | {:.3f} | {:.3f} | {:.1f} | {:.3f} | {:.3f} | {:.3f} |\n", 1000 * key.second,
                              r->h_over_d, r->e_ratio, r->f_ratio, c.h_over_d, c.e_ratio, eq22(c.h_over_d), c.f_ratio);
        }
        md << "\nPaper: bending E_s/E_b converges to 1.5 and sigma_f/sigma_b to 1.55 for h/d > 7.06; compression "
              "sigma_c/sigma_b to 4.04.\n\n";

        // the plate study: particle plates beside flat rigid platens at each d
        md << "## Compression between particle plates and flat platens\n\n"
           << "`uniaxial_compression --plates particles` (the paper's plates, the default) and `--plates platen` "
              "(two rigid steel walls, E = 200 GPa, nu = 0.3, friction 0.015), sampled every 1e-5 s. E_s from the "
              "gauge and from the plate (platen) travel; P_1 is the load at the first broken bond.\n\n"
           << "| d (mm) | h/d | plates | E_s/E_b gauge | E_s/E_b travel | sigma_c/sigma_b | P_1/P_max | broken bonds |\n"
           << "| --- | --- | --- | --- | --- | --- | --- | --- |\n";
        {
            std::vector<const result*> rows;
            for (const auto& r : results)
                if (r.study == "plates") rows.push_back(&r);
            std::stable_sort(rows.begin(), rows.end(), [](const result* a, const result* b) { return a->in.d > b->in.d; });
            for (const auto* r : rows)
                md << fmt::format("| {:g} | {:.1f} | {} | {:.3f} | {:.3f} | {:.3f} | {:.2f} | {} |\n", 1000 * r->in.d,
                                  r->h_over_d, r->in.platens() ? "platens" : "particles", r->e_ratio, r->e_tool_ratio,
                                  r->f_ratio, r->first_break_load, r->broken);
        }
        md << "\nThe study of these runs, with the platens' friction, is at the end of this page (\"Flat platens\").\n\n";

        md << "## Bond modulus and strength (Figs. 6-8)\n\n![Fig. 6](validation/fig6.png)\n![Fig. 8](validation/fig8.png)\n\n"
           << "| study | test | E_b (GPa) | sigma_b (MPa) | E_s/E_b | strength/sigma_b | strength (MPa) |\n"
           << "| --- | --- | --- | --- | --- | --- | --- |\n";
        for (const auto& r : results)
            if ((r.study == "fig6" || r.study == "fig7") )
                md << fmt::format("| {} | {} | {:g} | {:g} | {:.3f} | {:.3f} | {:.3f} |\n", r.study == "fig6" ? "Fig. 6" : "Figs. 7-8",
                                  name(r.in.kind), r.in.e_b / 1e9, r.in.sigma_b / 1e6, r.e_ratio, r.f_ratio,
                                  r.f_ratio * r.in.sigma_b / 1e6);
        md << "\nPaper: E_s proportional to E_b, strengths independent of E_b; strengths proportional to sigma_b "
              "(sigma_f = 1.52 sigma_b), E_s independent of sigma_b.\n\n";

        // Table 2
        for (const auto& r : results)
            if (r.study == "fig7" && r.in.sigma_b == 0.75e6) {
                if (r.in.kind == test_kind::bending)
                    md << "## Table 2 (E_b = 1 GPa, sigma_b = 0.75 MPa)\n\n| quantity | floe | paper | difference |\n| --- | --- | --- | --- |\n"
                       << fmt::format("| sigma_f (MPa) | {:.3f} | 1.15 | {} |\n| E_s bending (GPa) | {:.3f} | 1.47 | {} |\n",
                                      r.f_ratio * 0.75, pct(r.f_ratio * 0.75, 1.15), r.e_ratio, pct(r.e_ratio, 1.47));
                else
                    md << fmt::format("| sigma_c (MPa) | {:.3f} | 3.03 | {} |\n| E_s compression (GPa) | {:.3f} | 1.258 | {} |\n\n",
                                      r.f_ratio * 0.75, pct(r.f_ratio * 0.75, 3.03), r.e_ratio, pct(r.e_ratio, 1.258));
            }

        md << "## Calibration to the Bohai Sea (Tables 3-4)\n\nE = 1 GPa, sigma_f 1.08 / 2.42 MPa, sigma_c 2.56 / 5.98 MPa. "
              "E_b and sigma_b come from floe's own ratios at each d (the reference rows above), as the paper's "
              "section 3.5 does with its ratios; `build/release/examples/calibration --d D` runs the same.\n\n"
           << "| d (mm) | test | level | E_b (GPa) | sigma_b (MPa) | target (MPa) | floe (MPa) | error |\n"
           << "| --- | --- | --- | --- | --- | --- | --- | --- |\n";
        for (const auto& c : cals) {
            double sum = 0, worst = 0;
            for (const auto& row : c.rows) {
                md << fmt::format("| {:g} | {} | {} | {:.3f} | {:.3f} | {:.2f} | {:.3f} | {:+.2f} % |\n", 1000 * c.d, row.test,
                                  row.level, row.e_b / 1e9, row.sigma_b / 1e6, row.target / 1e6, row.simulated / 1e6,
                                  100 * row.error());
                sum += std::abs(row.error());
                worst = std::max(worst, std::abs(row.error()));
            }
            md << fmt::format("| {:g} | | mean abs. error {:.2f} %, max {:.2f} % | | | | | |\n", 1000 * c.d,
                              100 * sum / double(c.rows.size()), 100 * worst);
        }
        md << "\nPaper (Table 4): errors within 2.7 % at d = 10 and 5 mm.\n\n";

        md << "## Checks of the set-up\n\n| run | test | E_s/E_b | strength/sigma_b | wall (s) |\n| --- | --- | --- | --- | --- |\n";
        for (const auto& r : results)
            if (r.study == "rate" || r.study == "nocontact" || r.study == "3d")
                md << fmt::format("| {} | {} | {:.3f} | {:.3f} | {:.0f} |\n",
                                  r.study == "rate"        ? fmt::format("speed {} m/s", r.in.speed)
                                  : r.study == "nocontact" ? std::string("no contact between bonded particles")
                                                           : fmt::format("3D HCP spheres, d = {:g} mm, h/d = {:.2f}", 1000 * r.in.d, r.h_over_d),
                                  name(r.in.kind), r.e_ratio, r.f_ratio, r.wall);
        md << "\n";
        std::ifstream notes(std::filesystem::path(out_dir) / "validation-notes.md");
        if (notes) md << notes.rdbuf();
        fmt::print(stderr, "wrote {}\n", (std::filesystem::path(out_dir) / "validation.md").string());
        return 0;
    });
}
