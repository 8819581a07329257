// SPDX-License-Identifier: MIT
// A floe::core consumer: the umbrella header needs no fmt, and a bonded beam loaded by its pin
// runs (the bonds hold for the first steps, every particle stays finite).
#include <floe/floe.hpp>

#ifdef FMT_VERSION
#error "<floe/floe.hpp> includes fmt; only io/ may"
#endif

#include <cmath>
#include <cstdio>

int main() {
    using dim = floe::disk2d<double>;
    using model = floe::model<dim, floe::contact::hertz, floe::bond::parallel_bond>;
    floe::simulation<model> sim{dim{0.07}, floe::contact::hertz{{.restitution = 0.3, .friction = 0.015}},
                                floe::bond::parallel_bond{{.youngs_modulus = 1e9, .tensile_strength = 1e6}}};
    floe::scene::specimen_spec spec;
    spec.d = 0.02;
    spec.material = sim.add_material({920.0, 1e9, 0.3});
    spec.tool_material = spec.material;
    const auto sp = floe::scene::build_specimen(sim, spec);
    const std::size_t bonds = floe::scene::bond_specimen(sim, sp);
    sim.set_time_step(0.5 * sim.critical_time_step());
    sim.step(500);

    const auto& p = sim.particles();
    for (int k = 0; k < model::dimension::dim; ++k)
        for (auto x : p.x(k))
            if (!std::isfinite(double(x))) {
                std::fprintf(stderr, "a particle position is not finite\n");
                return 1;
            }
    std::printf("floe %s core: %zu particles, %zu bonds, %zu intact after %zu steps\n", floe::version_string,
                p.size(), bonds, sim.bonds().intact(), std::size_t(sim.step_count()));
    if (bonds == 0 || sim.bonds().intact() != bonds) {
        std::fprintf(stderr, "expected the bonded beam to hold for its first steps\n");
        return 1;
    }
    return 0;
}
