// SPDX-License-Identifier: MIT
// Calibrates the bond parameters to target ice properties as the paper's section 3.5 does for
// the Bohai Sea (E = 1 GPa, sigma_f 1.08 / 2.42 MPa, sigma_c 2.56 / 5.98 MPa): floe measures its
// own ratios E_s/E_b, sigma_f/sigma_b, sigma_c/sigma_b at the particle size, derives E_b and
// sigma_b for each test, runs the tests again and prints the strengths against the targets.
//   calibration [--d 0.01] [--dim 2|3] [--speed 0.02] [--E 1e9] [--sigma-f 1.08e6,2.42e6] [--sigma-c 2.56e6,5.98e6]
#include "common/calibrate.hpp"
#include "common/guarded_main.hpp"

#include <fmt/format.h>

#include <charconv>
#include <cmath>
#include <cstdio>
#include <string>
#include <string_view>

namespace {

double number(std::string_view key, std::string_view s) {
    double v = 0;
    const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
    if (ec != std::errc() || end != s.data() + s.size() || !std::isfinite(v) || !(v > 0))
        throw floe::invalid_argument(fmt::format("--{} must be a positive number, got '{}'", key, s));
    return v;
}

void pair(std::string_view key, std::string_view s, double& a, double& b) {
    const auto comma = s.find(',');
    if (comma == std::string_view::npos) throw floe::invalid_argument(fmt::format("--{} takes MEAN,MAX", key));
    a = number(key, s.substr(0, comma));
    b = number(key, s.substr(comma + 1));
}

} // namespace

int main(int argc, char** argv) {
    return cli::guarded_main([&] {
        run::params base;
        base.speed = 0.02; // quasi-static already (docs/validation.md), ten times faster
        calibrate::targets t;
        for (int i = 1; i < argc; ++i) {
            const std::string_view k = argv[i];
            if (i + 1 >= argc) throw floe::invalid_argument(fmt::format("option {} needs a value", k));
            const std::string_view v = argv[++i];
            if (k == "--d") base.d = number("d", v);
            else if (k == "--speed") base.speed = number("speed", v);
            else if (k == "--dim") base.dim = int(number("dim", v));
            else if (k == "--E") t.youngs = number("E", v);
            else if (k == "--sigma-f") pair("sigma-f", v, t.sigma_f_mean, t.sigma_f_max);
            else if (k == "--sigma-c") pair("sigma-c", v, t.sigma_c_mean, t.sigma_c_max);
            else throw floe::invalid_argument(fmt::format("unknown option {}", k));
        }
        const auto r = calibrate::measure_ratios(base);
        fmt::print("d = {} m: E_s/E_b = {:.3f} (bending), {:.3f} (compression); sigma_f/sigma_b = {:.3f}, "
                   "sigma_c/sigma_b = {:.3f}\n",
                   base.d, r.e_bend, r.e_comp, r.f_bend, r.f_comp);
        fmt::print("{:<12} {:<5} {:>10} {:>12} {:>12} {:>12} {:>8}\n", "test", "level", "E_b GPa", "sigma_b MPa",
                   "target MPa", "floe MPa", "error %");
        for (const auto& row : calibrate::calibrated_runs(base, r, t))
            fmt::print("{:<12} {:<5} {:>10.3f} {:>12.3f} {:>12.3f} {:>12.3f} {:>8.2f}\n", row.test, row.level,
                       row.e_b / 1e9, row.sigma_b / 1e6, row.target / 1e6, row.simulated / 1e6, 100 * row.error());
        return 0;
    });
}
