// SPDX-License-Identifier: MIT
// A consumer of a floe built with FLOE_OPENMP=ON: linking floe::floe compiles it with OpenMP,
// and a granular box stepped on 2 threads ends in the same bits as on one.
#include <floe/floe.hpp>

#include <fmt/core.h>

#include <cstddef>
#include <vector>

#ifndef _OPENMP
#error "floe::floe from a FLOE_OPENMP=ON build did not compile this file with OpenMP"
#endif

namespace {

using model = floe::model<floe::disk2d<double>, floe::contact::hertz, floe::bond::no_bond>;
using sim_type = floe::simulation<model>;

std::vector<double> run(unsigned threads, unsigned& used) {
    sim_type sim{floe::disk2d<double>{0.01}};
    sim.add_material({});
    floe::scene::granular_box_spec box;
    box.per_side = 12;
    box.speed = 2.0;
    floe::scene::add_granular_box(sim, box);
    sim.set_gravity({0.0, -9.81});
    sim.set_time_step(0.2 * sim.critical_time_step());
    sim.set_threads(threads);
    used = sim.threads();
    sim.step(2000);
    std::vector<double> out;
    const auto& p = sim.particles();
    for (int k = 0; k < sim_type::dim; ++k) {
        for (auto x : p.x(k)) out.push_back(double(x));
        for (auto v : p.v(k)) out.push_back(double(v));
    }
    return out;
}

} // namespace

int main() {
    unsigned one_used = 0, two_used = 0;
    const auto one = run(1, one_used), two = run(2, two_used);
    std::size_t differ = 0;
    for (std::size_t i = 0; i < one.size(); ++i) differ += one[i] != two[i];
    fmt::print("floe {}: {} values on {} and {} threads, {} differ\n", floe::version(), one.size(), one_used,
               two_used, differ);
    if (two_used != 2 || one.size() != two.size() || differ != 0) {
        fmt::print(stderr, "expected 2 threads and the same bits as one thread\n");
        return 1;
    }
    return 0;
}
