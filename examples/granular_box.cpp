// SPDX-License-Identifier: MIT
/// @file
/// The collapse of a granular column in a box (a dam break of loose ice rubble): `across` x `up`
/// loose disks (3D: `across` x `deep` x `up` spheres) at rest in the left corner of a box of
/// rigid walls, released under gravity. The column falls, spreads along the floor and comes to
/// rest as a pile. Prints the run-out (L_f - L_0) / L_0 and the final height H_f / H_0 against
/// the column's aspect ratio a = H_0 / L_0, beside the scaling that experiments on quasi-2D
/// columns found (Lube et al. 2005, Phys. Rev. E 72, 041301: (L_f - L_0) / L_0 = 1.2 a for
/// a < 2.3, 1.9 a^(2/3) above), and the static check of a pile at rest: the walls carry its
/// weight (the sum of their vertical loads over m g). `--json` prints one JSON object. All
/// options: granular_box --help
///
/// Built with floe::mpi (CMake FLOE_MPI=ON), `mpirun -np N granular_box ...` spreads the run over
/// N ranks (mpi/decomposition.hpp: the parts cut again as the grains flow, and re-balanced) with
/// the numbers of one process; rank 0 prints (docs/parallel.md).
#include "common/guarded_main.hpp"
#include "common/specimen_cli.hpp"

#include <floe/field/walls.hpp>
#include <floe/floe.hpp>
#include <floe/io/json.hpp>
#include <floe/scene/granular_box.hpp>

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstddef>
#include <cstdio>
#include <map>
#include <numeric>
#include <optional>
#include <string>
#include <tuple>
#include <unistd.h>
#include <vector>

namespace {

std::map<std::string, cli::option> option_table() {
    return {
        {"dim", {"2", "2: disks (--thickness thick); 3: spheres"}},
        {"across", {"8", "grains across the column (x)"}},
        {"up", {"30", "grain layers up the column"}},
        {"deep", {"4", "3D: grains along y (the box is as deep as the column)"}},
        {"d", {"0.01", "largest grain diameter, m"}},
        {"size-ratio", {"0.8", "smallest over largest diameter, in (0, 1]"}},
        {"width", {"0.8", "box width, m (the column stands against its left wall)"}},
        {"thickness", {"0.01", "2D: disk thickness, m"}},
        {"kn", {"1e4", "normal contact stiffness k_n, N/m (the tangential one: the same)"}},
        {"rho", {"920", "grain density, kg/m^3 (ice)"}},
        {"mu", {"0.5", "grain-grain and grain-wall friction"}},
        {"mu-roll", {"0.1", "rolling friction mu_r: the couple a contact resists rolling with, over R* F_n"}},
        {"e", {"0.5", "coefficient of restitution"}},
        {"dt-factor", {"0.3", "time step as a fraction of the stable one"}},
        {"max-time", {"1.5", "simulated time, s"}},
        {"sample", {"0.01", "s of simulated time between samples (the settling check)"}},
        {"threads", {"1", "threads for the step (0: every core; results do not depend on it)"}},
        {"json", {"0", "print one JSON object", true}},
        {"quiet", {"0", "no progress line", true}},
        {"help", {"0", "this help", true}},
    };
}

/// What one run measured.
struct result {
    std::size_t grains = 0, steps = 0;
    double dt = 0.0, simulated = 0.0, wall = 0.0;
    double l0 = 0.0, h0 = 0.0, lf = 0.0, hf = 0.0;
    double width = 0.0, d = 0.0;
    double weight = 0.0, wall_load = 0.0, floor_load = 0.0, kinetic = 0.0, potential_drop = 0.0;
    floe::energy_balance energy;
    [[nodiscard]] double aspect() const { return h0 / l0; }
    [[nodiscard]] double runout() const { return (lf - l0) / l0; }
    /// Lube et al. (2005), quasi-2D columns.
    [[nodiscard]] double runout_reference() const {
        const double a = aspect();
        return a < 2.3 ? 1.2 * a : 1.9 * std::cbrt(a * a);
    }
    /// At rest: the kinetic energy below a millionth of the potential energy the collapse released.
    [[nodiscard]] bool settled() const { return kinetic < 1e-6 * potential_drop; }
    /// Whether the pile's front stopped short of the right wall (else the box, not the grains,
    /// set the run-out).
    [[nodiscard]] bool free_front() const { return lf < width - d; }
    [[nodiscard]] bool measured() const { return settled() && free_front(); }
};

/// The front (largest x + r) and the top (largest height + r) of the pile in `sim`, m: the
/// grains that touch, through one another, the grain nearest the left wall's foot (grains
/// that rolled away on their own do not count).
template <class Sim>
std::pair<double, double> pile_extent(const Sim& sim) {
    const auto& p = sim.particles();
    constexpr int up = Sim::dim - 1;
    std::vector<std::uint32_t> root(p.size());
    std::iota(root.begin(), root.end(), 0u);
    const auto find = [&](std::uint32_t i) {
        while (root[i] != i) i = root[i] = root[root[i]];
        return i;
    };
    const auto& nl = sim.neighbors();
    const auto off = nl.offsets();
    const auto nb = nl.partners();
    for (std::size_t i = 0; i + 1 < off.size() && i < p.size(); ++i)
        for (std::uint32_t k = off[i]; k < off[i + 1]; ++k) {
            const std::size_t j = nb[k];
            if ((p.position(j) - p.position(i)).norm() < p.radius()[i] + p.radius()[j])
                root[find(std::uint32_t(i))] = find(std::uint32_t(j));
        }
    std::size_t foot = 0;
    for (std::size_t i = 1; i < p.size(); ++i)
        if (p.x(0)[i] + p.x(up)[i] < p.x(0)[foot] + p.x(up)[foot]) foot = i;
    double front = 0.0, top = 0.0;
    for (std::size_t i = 0; i < p.size(); ++i) {
        if (find(std::uint32_t(i)) != find(std::uint32_t(foot))) continue;
        front = std::max(front, double(p.x(0)[i] + p.radius()[i]));
        top = std::max(top, double(p.x(up)[i] + p.radius()[i]));
    }
    return {front, top};
}

template <class Dim>
result collapse(const cli::options& o, Dim dim, cli::progress_bar& progress, [[maybe_unused]] const cli::launch& world) {
    using S = typename Dim::scalar;
    constexpr int D = Dim::dim, up = D - 1;
    // 1. The model: linear spring-dashpot contacts with Coulomb friction and rolling resistance
    //    (contact/linear_rolling.hpp: round grains that roll freely run out far further than
    //    real ones), no bonds, velocity Verlet, rigid walls of the same law, the energy ledger.
    using walls = floe::field::walls<floe::contact::linear_rolling>;
    using model = floe::model<Dim, floe::contact::linear_rolling, floe::bond::no_bond, floe::integrate::velocity_verlet,
                              walls, floe::track_energy>;
    const double d = o.num("d"), e = o.num("e"), kn = o.num("kn");
    if (e > 1.0) throw cli::usage_error(fmt::format("--e must be in (0, 1], got {}", o.str("e")));
    const floe::contact::linear_rolling law{{.normal_stiffness = kn,
                                             .tangential_stiffness = kn,
                                             .restitution = e,
                                             .friction = o.num("mu", false, true),
                                             .rolling_friction = o.num("mu-roll", false, true)}};
    floe::simulation<model> sim{dim, law, floe::bond::no_bond{}};
    const auto m = sim.add_material({S(o.num("rho")), S(1e9), S(0.3)}); // the law's own stiffness acts

    // 2. The column in the corner, and the box: the floor, the left and right walls (3D: the
    //    front and back walls at the column's sides), of the grains' material.
    floe::scene::granular_column_spec col;
    const auto count = [&](const char* key) {
        const double v = o.num(key);
        if (v != std::floor(v) || v > 1e6) throw cli::usage_error(fmt::format("--{} must be a whole number of grains", key));
        return static_cast<std::size_t>(v);
    };
    col.across = count("across");
    col.up = count("up");
    col.deep = D == 3 ? count("deep") : 1;
    if (double(col.across) * double(col.up) * double(col.deep) > 1e7)
        throw cli::usage_error(fmt::format("{} x {}{} grains: more than the 1e7 this example builds", col.across, col.up,
                                           D == 3 ? fmt::format(" x {}", col.deep) : std::string()));
    col.radius = 0.5 * d;
    col.size_ratio = o.num("size-ratio");
    col.pitch = 1.02 * d;
    col.material = m;
    result r;
    r.grains = floe::scene::add_granular_column(sim, col);
    r.l0 = col.pitch * (double(col.across) + 0.1);
    r.h0 = col.pitch * double(col.up);
    const double width = o.num("width");
    r.width = width;
    r.d = d;
    if (!(width > 1.5 * r.l0))
        throw cli::usage_error(fmt::format("--width {} m leaves the column ({:.3g} m across) no room to spread", width, r.l0));
    typename Dim::vector gravity;
    gravity.setZero();
    gravity[up] = S(-9.81);
    sim.set_gravity(gravity);
    auto& box = sim.template field<walls>();
    box.set_law(law);
    floe::field::rigid_wall w;
    w.material = {o.num("rho"), 1e9, 0.3};
    const auto add = [&](int axis, double at, double sign) {
        w.point = {0.0, 0.0, 0.0};
        w.normal = {0.0, 0.0, 0.0};
        w.point[std::size_t(axis)] = at;
        w.normal[std::size_t(axis)] = sign;
        box.add(w);
    };
    add(up, 0.0, 1.0);   // wall 0: the floor
    add(0, 0.0, 1.0);    // the left wall
    add(0, width, -1.0); // the right wall
    if constexpr (D == 3) {
        add(1, 0.0, 1.0);
        add(1, col.pitch * (double(col.deep) + 0.1), -1.0);
    }
    const auto& p0 = sim.particles();
    double mass = 0.0, height = 0.0;
    for (std::size_t i = 0; i < p0.size(); ++i) {
        mass += double(p0.mass()[i]);
        height += double(p0.mass()[i]) * double(p0.x(up)[i]);
    }
    r.weight = 9.81 * mass;

    // 3. The time step: a fraction of the stable one.
    r.dt = o.num("dt-factor") * sim.critical_time_step();
    if (o.num("dt-factor") > 1.0) throw cli::usage_error("--dt-factor must lie in (0, 1]");
    sim.set_time_step(r.dt);
    const double threads = o.num("threads", false, true);
    if (threads != std::floor(threads)) throw cli::usage_error("--threads must be a whole number");
    sim.set_threads(static_cast<unsigned>(threads));

    // 4. The run, sample by sample. Over MPI ranks each rank steps its part (cut again as the
    //    grains move a quarter of a diameter, and when a part grows 5 % heavier than the mean)
    //    and every rank gathers the whole scene at each sample, as one process holds it.
    const double max_time = o.num("max-time"), sample = o.num("sample");
    const double total = std::ceil(max_time / r.dt);
    if (total > 1e8)
        throw cli::usage_error(fmt::format("--max-time {:g} s takes {:.3g} steps of {:.3g} s (--d {:g} m, --kn {:g} N/m), "
                                           "more than the 1e8 this example runs: give larger grains or a shorter time",
                                           max_time, total, r.dt, d, kn));
    const auto steps = static_cast<std::size_t>(total);
    const auto per_sample = std::max<std::size_t>(1, static_cast<std::size_t>(std::llround(sample / r.dt)));
#ifdef FLOE_EXAMPLE_MPI
    std::optional<floe::mpi::distributed_simulation<model>> parts;
    if (world.size() > 1) {
        parts.emplace(floe::mpi::communicator{}, sim, d);
        parts->set_rebalance(1.05, 200);
    }
#endif
    const auto start = std::chrono::steady_clock::now();
    for (std::size_t done = 0; done < steps;) {
        const std::size_t n = std::min(per_sample, steps - done);
        done += n;
#ifdef FLOE_EXAMPLE_MPI
        if (parts) {
            parts->step(n);
            sim = parts->gather_whole_everywhere();
        } else
#endif
            sim.step(n);
        progress(sim.time(), box.load(0).force[std::size_t(up)], 0);
    }
    r.wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();

    // 5. The measurement: the pile's extent, the walls' vertical loads against its weight, the
    //    kinetic energy left, the ledger.
    const auto& p = sim.particles();
    std::tie(r.lf, r.hf) = pile_extent(sim);
    // the loads the grains put on the walls point down: the weight they carry is their opposite
    for (std::size_t k = 0; k < box.size(); ++k) r.wall_load -= box.load(k).force[std::size_t(up)];
    r.floor_load = -box.load(0).force[std::size_t(up)];
    r.energy = sim.energy();
    r.kinetic = r.energy.kinetic;
    double height_now = 0.0;
    for (std::size_t i = 0; i < p.size(); ++i) height_now += double(p.mass()[i]) * double(p.x(up)[i]);
    r.potential_drop = 9.81 * (height - height_now);
    r.steps = sim.step_count();
    r.simulated = sim.time();
    return r;
}

int report(const result& r, bool json) {
    if (json) {
        floe::io::json_object j;
        j.add("grains", r.grains)
            .add("steps", r.steps)
            .add("dt", r.dt)
            .add("simulated_seconds", r.simulated)
            .add("wall_seconds", r.wall)
            .add("aspect_ratio", r.aspect())
            .add("L_0", r.l0)
            .add("H_0", r.h0)
            .add("L_f", r.lf)
            .add("H_f", r.hf)
            .add("runout", r.measured() ? r.runout() : std::nan(""))
            .add("runout_reference", r.runout_reference())
            .add("height_ratio", r.measured() ? r.hf / r.h0 : std::nan(""))
            .add("settled", r.settled())
            .add("reached_right_wall", !r.free_front())
            .add("kinetic_over_potential_drop", r.kinetic / r.potential_drop)
            .add("walls_load_over_weight", r.wall_load / r.weight)
            .add("floor_load_over_weight", r.floor_load / r.weight)
            .raw("energy", cli::energy_json(r.energy).str());
        fmt::print("{}\n", j.str());
    } else {
        fmt::print("granular collapse: {} grains, a = H_0/L_0 = {:.3g} ({:.3g} m over {:.3g} m), {} steps of {:.3g} s\n",
                   r.grains, r.aspect(), r.h0, r.l0, r.steps, r.dt);
        if (r.measured())
            fmt::print("run-out (L_f - L_0)/L_0 = {:.3g} (Lube et al. 2005: {:.3g}); H_f/H_0 = {:.3g}\n", r.runout(),
                       r.runout_reference(), r.hf / r.h0);
        fmt::print("at t = {:.3g} s: kinetic energy {:.3g} of the {:.3g} J released; the walls carry {:.4f} of the "
                   "weight, the floor {:.4f}\n",
                   r.simulated, r.kinetic / r.potential_drop, r.potential_drop, r.wall_load / r.weight,
                   r.floor_load / r.weight);
        fmt::print("energy: residual {:.3g} of what went through the ledger; {:.3g} s\n",
                   r.energy.relative_residual(), r.wall);
    }
    if (!r.settled()) {
        fmt::print(stderr, "the pile has not come to rest by t = {:.3g} s (kinetic energy {:.3g} of the energy "
                           "released): no run-out; give a longer --max-time\n",
                   r.simulated, r.kinetic / r.potential_drop);
        return 4;
    }
    if (!r.free_front()) {
        fmt::print(stderr, "the pile reached the right wall ({:.3g} m): the box set its run-out, not the grains; give a "
                           "wider --width\n",
                   r.width);
        return 4;
    }
    return 0;
}

} // namespace

int main(int argc, char** argv) {
    const cli::launch world(argc, argv);
    if (const int code = world.start("granular_box")) return code;
    return cli::guarded_main([&] {
        cli::options o("granular_box", option_table());
        o.parse(argc, argv);
        if (o.flag("help")) {
            o.print_help(argv[0]);
            return 0;
        }
        cli::progress_bar bar(!o.flag("quiet") && isatty(fileno(stderr)));
        const double dim = o.num("dim");
        if (dim != 2.0 && dim != 3.0) throw cli::usage_error(fmt::format("--dim must be 2 or 3, got {}", o.str("dim")));
        const result r = dim == 3.0 ? collapse(o, floe::sphere3d<double>{}, bar, world)
                                    : collapse(o, floe::disk2d<double>{o.num("thickness")}, bar, world);
        bar.done();
        return report(r, o.flag("json"));
    });
}
