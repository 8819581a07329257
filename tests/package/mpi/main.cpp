// SPDX-License-Identifier: MIT
// A consumer of floe::mpi: a small frictional granular scene stepped by one process and by
// mpi::distributed_simulation (here on the one rank of a singleton run, cut again as it moves)
// must agree in every bit.
#include <floe/bond/no_bond.hpp>
#include <floe/contact/hertz.hpp>
#include <floe/core/disk2d.hpp>
#include <floe/mpi/decomposition.hpp>

#include <cstdio>
#include <cstring>

using model = floe::model<floe::disk2d<double>, floe::contact::hertz, floe::bond::no_bond>;

static floe::simulation<model> scene() {
    floe::simulation<model> sim{floe::disk2d<double>{0.05}, floe::contact::hertz{{.restitution = 0.5, .friction = 0.3}}};
    const auto m = sim.add_material({920.0, 1e6, 0.3});
    for (int i = 0; i < 10; ++i)
        for (int j = 0; j < 10; ++j)
            sim.add_particle({.position = {0.01 * i, 0.01 * j}, .velocity = {0.5 - 0.1 * i, 0.05 * j}, .radius = 0.005,
                              .material = m});
    sim.set_time_step(0.3 * sim.critical_time_step());
    return sim;
}

int main(int argc, char** argv) {
    floe::mpi::environment env(argc, argv);
    const floe::mpi::communicator comm;
    auto whole = scene();
    floe::mpi::distributed_simulation<model> ds(comm, scene(), 0.002);
    whole.step(600);
    ds.step(600);
    const auto& p = ds.local().particles();
    const auto got = ds.gather_by_id<2>([&](std::size_t i, auto& o) {
        o[0] = p.x(0)[i];
        o[1] = p.v(1)[i];
    });
    int differ = 0;
    const auto& w = whole.particles();
    for (std::size_t i = 0; i < w.size(); ++i) {
        const double want[2] = {w.x(0)[i], w.v(1)[i]};
        differ += std::memcmp(want, &got[std::size_t(w.ids()[i]) * 2], sizeof want) != 0;
    }
    if (comm.rank() == 0)
        std::printf("floe::mpi consumer: %zu particles, %llu cuts, %d differ from one process\n", w.size(),
                    static_cast<unsigned long long>(ds.redistributions()), differ);
    return differ == 0 && ds.redistributions() > 0 ? 0 : 1;
}
