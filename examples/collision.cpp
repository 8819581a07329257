// SPDX-License-Identifier: MIT
// Two equal ice particles collide head-on; floe measures the coefficient of restitution and the
// contact duration and prints them beside the values the contact law promises: e as requested,
// and for Hertz with e = 1 the analytic t_c = 2.87 (m*^2 / (R* E*^2 v))^(1/5) (Johnson 1985).
//   collision [--law hertz|hooke] [--dim 2|3] [--e 0.3] [--v 1] [--d 0.01] [--E 1e9]
#include <floe/floe.hpp>
#include "common/guarded_main.hpp"

#include <fmt/format.h>

#include <charconv>
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <string>
#include <string_view>

namespace {

struct args {
    std::string law = "hertz";
    int dim = 2;
    double e = 0.3, v = 1.0, d = 0.01, youngs = 1e9;
};

double number(std::string_view key, const char* text) {
    double v = 0;
    const std::string_view s(text);
    const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
    if (ec != std::errc() || end != s.data() + s.size() || !std::isfinite(v) || !(v > 0))
        throw std::invalid_argument(fmt::format("--{} must be a positive number, got '{}'", key, s));
    return v;
}

template <class Dim, class Law>
void collide(const args& a, Dim dim, Law law) {
    using model = floe::model<Dim, Law, floe::bond::no_bond>;
    floe::simulation<model> sim{dim, law};
    const floe::material<double> ice{.density = 920, .youngs_modulus = a.youngs, .poisson = 0.3};
    sim.add_material(ice);
    const double r = a.d / 2;
    floe::particle_spec<Dim> p, q;
    p.radius = q.radius = r;
    p.position[0] = -r * (1 + 1e-9);
    q.position[0] = r * (1 + 1e-9);
    p.velocity[0] = a.v / 2;
    q.velocity[0] = -a.v / 2;
    sim.add_particle(p);
    sim.add_particle(q);

    // analytic contact time of the undamped Hertz collision, the scale for the time step
    const double m = sim.particles().mass()[0], m_eff = m / 2, r_eff = r / 2;
    const double e_eff = floe::combine(ice, ice).e_eff;
    const double t_hertz = 2.87 * std::pow(m_eff * m_eff / (r_eff * e_eff * e_eff * a.v), 0.2);
    sim.set_time_step(std::min(t_hertz / 2000, 0.5 * sim.critical_time_step()));

    double t_in = -1;
    while (sim.time() < 100 * t_hertz) {
        sim.step();
        if (sim.contact_count() > 0 && t_in < 0) t_in = sim.time() - sim.time_step();
        if (sim.contact_count() == 0 && t_in >= 0) break;
    }
    const auto& s = sim.particles();
    const double e_measured = (s.velocity(1)[0] - s.velocity(0)[0]) / a.v;
    fmt::print("{} contact, {}D, d = {} m, E = {:.3g} Pa, impact speed {} m/s, dt = {:.3g} s\n", a.law, Dim::dim,
               a.d, a.youngs, a.v, sim.time_step());
    fmt::print("restitution: requested {:.4f}, measured {:.4f} ({:+.3f} %)\n", a.e, e_measured,
               100 * (e_measured / a.e - 1));
    fmt::print("contact time: measured {:.4g} s", sim.time() - t_in);
    if (a.law == "hertz" && a.e == 1.0) fmt::print(", analytic {:.4g} s", t_hertz);
    fmt::print("\n");
}

template <class Dim>
void run(const args& a, Dim dim) {
    if (a.law == "hertz") collide(a, dim, floe::contact::hertz{{.restitution = a.e, .friction = 0.0}});
    else collide(a, dim, floe::contact::hooke{{.stiffness = 0.0, .characteristic_velocity = a.v, .restitution = a.e, .friction = 0.0}});
}

} // namespace

int main(int argc, char** argv) {
    return cli::guarded_main([&] {
        args a;
        for (int i = 1; i < argc; ++i) {
            const std::string_view k = argv[i];
            if (i + 1 >= argc) throw std::invalid_argument(fmt::format("option {} needs a value", k));
            const char* v = argv[++i];
            if (k == "--law") a.law = v;
            else if (k == "--dim") a.dim = int(number("dim", v));
            else if (k == "--e") a.e = number("e", v);
            else if (k == "--v") a.v = number("v", v);
            else if (k == "--d") a.d = number("d", v);
            else if (k == "--E") a.youngs = number("E", v);
            else throw std::invalid_argument(fmt::format("unknown option {}", k));
        }
        if (a.law != "hertz" && a.law != "hooke") throw std::invalid_argument("--law must be hertz or hooke");
        if (a.dim == 2) run(a, floe::disk2d<double>{a.d});
        else if (a.dim == 3) run(a, floe::sphere3d<double>{});
        else throw std::invalid_argument("--dim must be 2 or 3");
        return 0;
    });
}
