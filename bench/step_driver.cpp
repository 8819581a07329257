// SPDX-License-Identifier: MIT
/// @file
/// Standalone timing driver for scripts/performance.sh: steps the three-point bending beam and
/// prints its step rate. It uses only what floe has offered since before the staged loops of
/// commit ef3660f (`build_specimen`, `bond_specimen`, `critical_time_step`, `step`), so the
/// script compiles it against the headers of an older commit too and compares the two builds on
/// the same machine in the same run.
///
/// Scene: the beam of bench/specimen.bench.cpp's `bending_step` (double, Hertz, parallel bonds,
/// velocity Verlet, the paper's time step rule min(2e-6, 0.5 of the critical step), tool at
/// 0.02 m/s), from `floe::scene::paper_specimen` and `paper_time_step` where the headers have
/// them; older headers get the same numbers written out (`paper_beam`, `paper_step`). After `--warm`
/// untimed steps it times `--batches` batches of `--steps` steps each and prints one line of
/// `key=value` pairs: the median and the fastest batch per step, and from the median the bond-
/// and particle-steps per second. Single thread (compiled without OpenMP).
///
///   step_driver [--dim 2|3] [--d metres] [--warm N] [--batches N] [--steps N] [--threads N] [--guard N]
///               [--float 0|1]
///
/// `--float 1` steps the beam in single precision (the same scene; the paper's time step).
#include <floe/floe.hpp>
#include <floe/scene/specimen.hpp>

#include <algorithm>
#include <chrono>
#include <cstddef>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <type_traits>
#include <vector>

namespace {

struct options {
    int dim = 2;
    double d = 0.005;
    int warm = 200;
    int batches = 20;
    int steps = 50;
    unsigned threads = 1; ///< headers without threads ignore it
    long guard = -1;      ///< steps between guard checks; -1: the library's default
    bool single = false;  ///< float instead of double
};

/// The paper's beam at diameter d: floe::scene::paper_specimen, found by argument-dependent
/// lookup through test_kind, or on headers older than it the same beam by the fields they had
/// (`Spec` keeps those field names out of the new headers' way).
template <class Spec, class Kind>
Spec paper_beam(Kind bending, double d) {
    if constexpr (requires { paper_specimen(bending, d); }) {
        return paper_specimen(bending, d);
    } else {
        Spec spec;
        spec.d = d;
        spec.length = 0.7;
        spec.height = 0.07;
        spec.thickness = 0.07;
        spec.span = 0.5;
        spec.tool_radius = 0.01;
        return spec;
    }
}

/// The paper's time step rule at half the stable step: floe::scene::paper_time_step, or on
/// headers older than it the same rule written out.
template <class Sim>
double paper_step(Sim& sim) {
    // new headers: the name is found here; older ones: the call is left to argument-dependent
    // lookup through Sim, which finds nothing, and the requires-expression is false
    using namespace floe::scene;
    if constexpr (requires { paper_time_step(sim, 0.5); }) return paper_time_step(sim, 0.5);
    else return std::min(2e-6, 0.5 * sim.critical_time_step());
}

template <class Dim>
int run(Dim dim, const options& o) {
    using model = floe::model<Dim, floe::contact::hertz, floe::bond::parallel_bond, floe::integrate::velocity_verlet>;
    floe::contact::hertz contact{{.restitution = 0.3, .friction = 0.015}};
    floe::bond::parallel_bond bond{{.youngs_modulus = 1e9,
                                    .stiffness_ratio = 2.0,
                                    .radius_factor = 1.0,
                                    .tensile_strength = 1e6,
                                    .shear_strength = 0.0}};
    floe::simulation<model> sim{dim, contact, bond};
    auto spec = paper_beam<floe::scene::specimen_spec>(floe::scene::test_kind::bending, o.d);
    // float: a faster tool, so that its step stays above the store's resolution check (the cost is the same)
    spec.speed = std::is_same_v<typename Dim::scalar, float> ? 5.0 : 0.02;
    spec.material = sim.add_material({920.0, 1e9, 0.3});
    spec.tool_material = spec.material;
    const auto sp = floe::scene::build_specimen(sim, spec);
    const std::size_t bonds = floe::scene::bond_specimen(sim, sp);
    sim.set_time_step(paper_step(sim));
    if constexpr (requires { sim.set_threads(1u); }) sim.set_threads(o.threads);
    if constexpr (requires { sim.set_guard(std::size_t(1)); })
        if (o.guard >= 0) sim.set_guard(static_cast<std::size_t>(o.guard));
    sim.step(static_cast<std::size_t>(o.warm));

    std::vector<double> per_step;
    for (int b = 0; b < o.batches; ++b) {
        const auto t0 = std::chrono::steady_clock::now();
        sim.step(static_cast<std::size_t>(o.steps));
        const auto t1 = std::chrono::steady_clock::now();
        per_step.push_back(std::chrono::duration<double>(t1 - t0).count() / o.steps);
    }
    std::sort(per_step.begin(), per_step.end());
    const double median = per_step[per_step.size() / 2];
    const double n = double(sim.particles().size());
    std::printf("dim=%d d=%g particles=%zu bonds=%zu dt=%.6g median_us=%.3f min_us=%.3f bond_steps_per_s=%.6g "
                "particle_steps_per_s=%.6g broken=%zu\n",
                Dim::dim, o.d, sim.particles().size(), bonds, sim.time_step(), median * 1e6, per_step.front() * 1e6,
                double(bonds) / median, n / median, sim.breaks().size());
    return 0;
}

} // namespace

int main(int argc, char** argv) {
    options o;
    for (int a = 1; a + 1 < argc; a += 2) {
        const char* key = argv[a];
        const char* value = argv[a + 1];
        if (std::strcmp(key, "--dim") == 0) o.dim = std::atoi(value);
        else if (std::strcmp(key, "--d") == 0) o.d = std::atof(value);
        else if (std::strcmp(key, "--warm") == 0) o.warm = std::atoi(value);
        else if (std::strcmp(key, "--batches") == 0) o.batches = std::atoi(value);
        else if (std::strcmp(key, "--steps") == 0) o.steps = std::atoi(value);
        else if (std::strcmp(key, "--threads") == 0) o.threads = unsigned(std::atoi(value));
        else if (std::strcmp(key, "--guard") == 0) o.guard = std::atol(value);
        else if (std::strcmp(key, "--float") == 0) o.single = std::atoi(value) != 0;
        else {
            std::fprintf(stderr, "unknown option %s\n", key);
            return 2;
        }
    }
    if (argc % 2 == 0 || o.batches < 1 || o.steps < 1 || o.warm < 0 || !(o.d > 0.0)) {
        std::fprintf(stderr, "usage: step_driver [--dim 2|3] [--d metres] [--warm N] [--batches N] [--steps N] [--threads N] [--guard N] [--float 0|1]\n");
        return 2;
    }
    const double thickness = paper_beam<floe::scene::specimen_spec>(floe::scene::test_kind::bending, o.d).thickness;
    if (o.dim == 2) return o.single ? run(floe::disk2d<float>{float(thickness)}, o) : run(floe::disk2d<double>{thickness}, o);
    if (o.dim == 3) return o.single ? run(floe::sphere3d<float>{}, o) : run(floe::sphere3d<double>{}, o);
    std::fprintf(stderr, "--dim must be 2 or 3\n");
    return 2;
}
