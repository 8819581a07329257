// A floe consumer that fetched the source tree: the version it reports is the one its CMake
// project declares, and a small scene runs (two disks collide head-on and rebound).
#include <floe/floe.hpp>

#include <fmt/core.h>

#include <cmath>
#include <cstdio>
#include <string_view>

static_assert(floe::version_major == FLOE_EXPECTED_MAJOR);
static_assert(floe::version_minor == FLOE_EXPECTED_MINOR);
static_assert(floe::version_patch == FLOE_EXPECTED_PATCH);
static_assert(floe::version() == std::string_view(FLOE_EXPECTED_VERSION));

int main() {
    if (floe::version() != FLOE_EXPECTED_VERSION ||
        fmt::format("{}.{}.{}", floe::version_major, floe::version_minor, floe::version_patch) != floe::version()) {
        fmt::print(stderr, "floe reports {} ({}.{}.{}), the project declares {}\n", floe::version(),
                   floe::version_major, floe::version_minor, floe::version_patch, FLOE_EXPECTED_VERSION);
        return 1;
    }

    using dim = floe::disk2d<double>;
    const double d = 0.01, v = 1.0;
    floe::simulation<floe::model<dim, floe::contact::hertz, floe::bond::no_bond>> sim{
        dim{d}, floe::contact::hertz{{.restitution = 0.5, .friction = 0.0}}};
    sim.add_material({.density = 920, .youngs_modulus = 1e9, .poisson = 0.3});
    floe::particle_spec<dim> p, q;
    p.radius = q.radius = d / 2;
    p.position[0] = -0.51 * d;
    q.position[0] = 0.51 * d;
    p.velocity[0] = v / 2;
    q.velocity[0] = -v / 2;
    sim.add_particle(p);
    sim.add_particle(q);
    sim.set_time_step_fraction(0.5);

    bool touched = false;
    for (int i = 0; i < 1000000 && !(touched && sim.contact_count() == 0); ++i) {
        sim.step();
        touched = touched || sim.contact_count() > 0;
    }
    const auto& s = sim.particles();
    const double e = (s.velocity(1)[0] - s.velocity(0)[0]) / v;
    fmt::print("floe {}: two disks collided after {} steps, restitution {:.3f}\n", floe::version(), sim.step_count(),
               e);
    // a contact of some twenty steps resolves the damped rebound to a few per cent
    if (!touched || !(std::abs(e - 0.5) < 0.1)) {
        fmt::print(stderr, "expected a rebound with restitution 0.5\n");
        return 1;
    }
    return 0;
}
