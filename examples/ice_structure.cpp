// SPDX-License-Identifier: MIT
/// @file
/// Level ice against an inclined structure: a floating bonded ice sheet, calibrated to a target
/// Young's modulus and flexural strength, and a rigid slope (or in 3D a cone) moving into it at
/// constant speed (docs/ice-structure.md). Prints the peak and mean ice load per unit width
/// against Croasdale's breaking load and the ride-up term, the through-thickness cracks with
/// their breaking lengths against pi / (4 beta), each breaking cycle's peak against H_B + H_R,
/// and the load's dominant period; `--json` prints them as one JSON
/// object, `--csv FILE` writes the load record; `--vtk`, `--png`, `--checkpoint`, `--restart`
/// and `--config` as in the lab-test examples. All options and their defaults:
/// ice_structure --help
///
/// Built with floe::mpi (CMake FLOE_MPI=ON), `mpirun -np N ice_structure ...` spreads the run
/// over N ranks (mpi/decomposition.hpp) with the same results, load record and break log as one
/// process, bit for bit; rank 0 prints and writes the files (docs/parallel.md).
///
/// `break_ice` below is the whole problem: the model, the ice, the water, the structure, the time
/// step, the run and the measurement. The command line, the outputs a run can write besides its
/// result (checkpoints, ParaView, pictures) and the printout are in common/ice_cli.hpp,
/// ice_outputs.hpp and ice_report.hpp.
#include "common/ice_cli.hpp"
#include "common/ice_outputs.hpp"
#include "common/ice_report.hpp"

#include <floe/floe.hpp>
#include <floe/measure/ice_load.hpp>
#include <floe/measure/ice_sheet.hpp>
#include <floe/scene/level_ice.hpp>
#ifdef FLOE_EXAMPLE_MPI
#include <floe/mpi/decomposition.hpp>
#endif

#include <algorithm>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <limits>
#include <optional>
#include <type_traits>
#include <unistd.h>

namespace {

template <class Dim>
ice::report break_ice(const ice::params& in, Dim dim, const ice::outputs& out, cli::progress_bar& progress,
                      [[maybe_unused]] const cli::launch& world) {
    using S = typename Dim::scalar;
    constexpr int D = Dim::dim, up = D - 1;
    using structure = floe::field::walls<floe::contact::hertz>;

    // 1. The model: Hertz contacts and parallel bonds as in the lab tests, still water and a
    //    rigid structure as fields.
    using model = floe::model<Dim, floe::contact::hertz, floe::bond::parallel_bond, floe::integrate::velocity_verlet,
                              floe::field::water, structure>;

    // 2. The ice: the lattice's h/d decides the bond that gives the target E and sigma_f
    //    through floe's own bending ratios (scene::calibrated_bond).
    ice::report r;
    r.in = in;
    r.rows = D == 2 ? floe::scene::rows_for_height(in.h_ice, in.d) : floe::scene::layers_for_thickness(in.h_ice, in.d);
    r.h = D == 2 ? floe::scene::hex_height(r.rows, in.d) : floe::scene::hcp_thickness(r.rows, in.d);
    r.h_over_d = r.h / in.d;
    const auto bond = floe::scene::calibrated_bond(D, in.youngs, in.sigma_f, r.h_over_d);
    r.e_b = bond.youngs_modulus;
    r.sigma_b = bond.tensile_strength;
    floe::simulation<model> sim{dim, floe::contact::hertz{{.restitution = in.e, .friction = in.mu}},
                                floe::bond::parallel_bond{bond}};
    const auto ice_material = sim.add_material({S(in.rho_i), S(in.youngs), S(in.nu)});
    floe::scene::level_ice_spec spec;
    spec.thickness = in.h_ice;
    spec.length = in.length;
    spec.width = in.width;
    spec.d = in.d;
    spec.rho_w = in.rho_w;
    spec.material = ice_material;
    spec.hold_far_end = false; // a wall behind it holds it (step 4)
    const auto sheet = floe::scene::build_level_ice(sim, spec);
    r.particles = sheet.count;
    r.bonds = sheet.bonds;

    // 3. The water: buoyancy and drag under gravity.
    typename Dim::vector g = Dim::vector::Zero();
    g[up] = S(-9.81);
    sim.set_gravity(g);
    floe::field::water::parameters water;
    water.density = in.rho_w;
    water.form_drag = in.drag_form;
    water.skin_drag = in.drag_skin;
    water.heave_drag = in.drag_heave;
    sim.template field<floe::field::water>() = floe::field::water(water);

    // 4. The structure: a steel slope rising away from the ice at alpha across the sheet (or in
    //    3D an upward-breaking cone at alpha on its centre line), its waterline `gap` ahead of
    //    the ice's lowest front corner, moving into the ice at `speed`; its own friction mu_s.
    //    The sheet's far end rests against a fixed vertical wall.
    auto& walls = sim.template field<structure>();
    walls.set_law(floe::contact::hertz{{.restitution = in.e, .friction = in.mu_structure}});
    const double a = in.angle();
    const double cone_r = in.cone ? 0.5 * in.cone_diameter : 0.0;
    const double waterline = sheet.front + in.gap + (0.0 - sheet.bottom) / std::tan(a); // x of the face at y = 0
    floe::field::rigid_wall face;
    face.velocity = {-in.speed, 0.0, 0.0};
    face.material = {7850.0, 200e9, 0.3};
    if (in.cone) {
        double y_lo = 1e300, y_hi = -1e300;
        for (std::size_t i = 0; i < sim.particles().size(); ++i) {
            y_lo = std::min(y_lo, double(sim.particles().x(1)[i]));
            y_hi = std::max(y_hi, double(sim.particles().x(1)[i]));
        }
        face.shape = floe::field::wall_shape::cone;
        face.radius = cone_r;
        face.angle = a;
        face.point = {waterline + cone_r, 0.5 * (y_lo + y_hi), 0.0};
    } else {
        face.point = {waterline, 0.0, 0.0};
        face.normal[0] = -std::sin(a);
        face.normal[std::size_t(up)] = std::cos(a);
    }
    walls.add(face);
    // behind the sheet a vertical wall keeps it from moving away: it may heave and turn
    floe::field::rigid_wall back;
    back.point = {sheet.back, 0.0, 0.0};
    back.normal = {1.0, 0.0, 0.0};
    back.material = face.material;
    walls.add(back);
    for (std::size_t i = 0; i < sim.particles().size(); ++i) { // a structure inside the ice is a bad scene
        double x[3] = {0.0, 0.0, 0.0}, n[3];
        for (int k = 0; k < D; ++k) x[k] = double(sim.particles().x(k)[i]);
        if (floe::field::wall_distance(face, x, face.point, D, n) < double(sim.particles().radius()[i]))
            throw floe::invalid_argument("the structure starts inside the ice (--gap, --angle)");
    }

    // 5. The time step: a fraction of the stable one of the lattice (a wall contact's is
    //    close to a pair's, docs/model.md).
    r.dt = in.dt_factor * sim.critical_time_step();
    sim.set_time_step(r.dt);
    sim.set_threads(in.threads);
    // The structure is a wall, not a driven particle, so the library's resolution check of the
    // drive (sim/time_step.hpp) does not see it; the same test here: the ice it pushes must move
    // at least 100 coordinate spacings of the scalar a step, or round-off distorts its motion.
    if constexpr (std::is_same_v<S, float>) {
        double far = std::abs(face.point[0]);
        for (int k = 0; k < D; ++k)
            for (std::size_t i = 0; i < sim.particles().size(); ++i) far = std::max(far, std::abs(double(sim.particles().x(k)[i])));
        const float f = float(far);
        const double spacing = double(std::nextafter(f, std::numeric_limits<float>::infinity()) - f);
        const double step = in.speed * r.dt;
        if (step < 100.0 * spacing)
            throw floe::invalid_argument(fmt::format(
                "--precision float: the structure moves {:.3g} m a step, under 100 coordinate spacings of float at {:.3g} m "
                "({:.3g} m): round-off would distort the ice's motion; use double, a faster drive or a larger time step",
                step, far, spacing));
    }

    // 6. The run: sample the load per unit width; find the sheet's pieces at each sample and
    //    log a crack each time the piece with the far end loses a cross-section or more. The
    //    recorder resumes a --restart checkpoint (the simulation with its water and walls, and
    //    this record and crack log so far) and writes checkpoints, ParaView frames and pictures
    //    as the run goes (common/ice_outputs.hpp).
    // loads per metre of the sheet's width (2D: the disks' thickness), a cone's whole load
    const double width = [&] {
        if constexpr (D == 2) return double(dim.thickness);
        else return in.cone ? 1.0 : double(sheet.rows) * in.d;
    }();
    r.per_width = !in.cone;
    // the ride-up as a length of sheet: the mass on the face over the sheet's mass per length
    // across the width the face meets (a cone: its waterline diameter)
    const double sheet_width = D == 2 ? width : double(sheet.rows) * in.d;
    const double mass_per_area = [&] {
        double m = 0.0;
        for (std::size_t i = 0; i < sim.particles().size(); ++i) m += double(sim.particles().mass()[i]);
        return m / ((sheet.front - sheet.back) * sheet_width);
    }();
    const double sheet_mass_per_length = mass_per_area * (in.cone ? in.cone_diameter : sheet_width);
    const std::size_t per_sample = std::max<std::size_t>(1, std::size_t(std::llround(in.sample / r.dt)));
    // a crack cuts off a cross-section's worth (with a cone: the part of it the cone meets)
    const std::size_t across = in.cone ? std::min<std::size_t>(sheet.rows, std::size_t(std::ceil(in.cone_diameter / in.d)))
                                       : sheet.rows;
    const std::size_t cross_section = D == 2 ? sheet.rows : across * sheet.layers;
    r.breaking_length_theory = floe::measure::beam_breaking_length(in.rho_w, r.h, in.youngs);
    r.short_sheet = in.length < 2.0 * r.breaking_length_theory;
    ice::structure_lines lines{waterline, in.speed, a, sheet.back, sheet.bottom - 0.5 * r.h, sheet.top + 2.0 * r.h,
                               2.0 * r.breaking_length_theory,
                               fmt::format("{:.3g} m of ice{} against a {:g} degree {} at {:g} m/s", r.h,
                                           D == 3 ? " (3D)" : "", in.angle_deg, in.cone ? "cone" : "slope", in.speed),
                               in.cone ? "kN" : "kN/m"};
    auto& h = r.history;
    h.sheet_size = sheet.count;
    ice::recorder recorder(sim, h, out, lines, in.d);
    // Over MPI ranks each rank steps its part of the scene (mpi/decomposition.hpp: the parts cut
    // again as the ice moves, a quarter of the margin at a time) and after each sample every rank
    // gathers the whole scene into `sim`, measures it and takes the same decisions; rank 0 writes.
    r.writes = out.writes;
#ifdef FLOE_EXAMPLE_MPI
    std::optional<floe::mpi::distributed_simulation<model>> parts;
    if (world.size() > 1) parts.emplace(floe::mpi::communicator{}, sim, 0.5 * in.d);
#endif
    const auto advance = [&](std::size_t n) {
#ifdef FLOE_EXAMPLE_MPI
        if (parts) {
            parts->step(n);
            sim = parts->gather_whole_everywhere();
            return;
        }
#endif
        sim.step(n);
    };
    const auto start = std::chrono::steady_clock::now();
    while (sim.time() < in.max_time) {
        advance(per_sample);
        const auto& load = walls.load(0);
        const auto pieces = floe::measure::find_pieces(sim);
        const double ride_up = floe::measure::ride_up_mass(sim.particles(), face, walls.point_at(0, sim.time()), r.h) /
                               sheet_mass_per_length; // m of sheet lying on the face above the water
        h.record.push_back({sim.time(), load.force[0] / width, load.force[std::size_t(up)] / width, sim.breaks().size(),
                            pieces.count(), ride_up});
        if (load.contacts > 0 && h.first_contact < 0.0) h.first_contact = sim.time();
        const auto& p = sim.particles();
        const std::uint32_t main = pieces.piece[p.index_of(sheet.far_end)];
        if (pieces.size[main] + cross_section <= h.sheet_size) {
            double front = -1e300;
            for (std::size_t i = 0; i < p.size(); ++i)
                if (pieces.piece[i] == main) front = std::max(front, double(p.x(0)[i] + p.radius()[i]));
            const double contact = walls.point_at(0, sim.time())[0] - cone_r; // the face at the water line
            h.cracks.push_back({sim.time(), front, contact - front, h.sheet_size - pieces.size[main]});
        }
        h.sheet_size = pieces.size[main];
        progress(sim.time(), load.force[0] / width, sim.breaks().size());
#ifdef FLOE_EXAMPLE_MPI
        if (parts) // every rank stops, or none
            cli::stop_requested = floe::mpi::communicator{}.any(cli::stop_requested != 0) ? 1 : 0;
#endif
        if (!recorder.after_sample()) break; // a stop request: the checkpoint is written
    }
    r.wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    r.breaks = sim.breaks();

    // 7. The measurement: Croasdale's breaking load and the ride-up term (with a cone: across
    //    its waterline diameter, with the plate's circumferential cracks), then the peak and mean
    //    after the first contact, the breaking cycles, the dominant period, the walls' own peaks
    //    over every step; then what a run that ended writes last (the last frame, pictures,
    //    checkpoint).
    r.croasdale = in.cone ? floe::measure::croasdale_breaking_3d(a, in.mu_structure, in.sigma_f, in.rho_w, r.h, in.youngs,
                                                                 in.nu, in.cone_diameter)
                          : floe::measure::croasdale_breaking(a, in.mu_structure, in.sigma_f, in.rho_w, r.h, in.youngs);
    // H_R = xi g (the mass on the face): per unit length ridden up, xi g times the sheet's mass
    // per length, in the loads' unit (measure::ride_up_load with rho_i h the lattice's mass per area)
    r.ride_up_factor = floe::measure::slope_factor(a, in.mu_structure) * floe::measure::standard_gravity *
                       sheet_mass_per_length / width;
    ice::analyse(r);
    r.step_peak_fx = walls.statistics(0).peak[0] / width;
    r.step_peak_fy = -walls.statistics(0).lowest[std::size_t(up)] / width;
    recorder.finish(r);
    return r;
}

} // namespace

int main(int argc, char** argv) {
    const cli::launch world(argc, argv);
    if (const int code = world.start("ice_structure")) return code;
    return cli::guarded_main([&] {
        cli::options o("ice_structure", ice::option_table());
        o.parse(argc, argv); // after the --restart checkpoint's options and a --config file's
        if (o.flag("help")) {
            o.print_help(argv[0]);
            return 0;
        }
        const ice::params in = ice::to_params(o);
        ice::outputs out = ice::to_outputs(o);
        out.writes = world.rank() == 0;
        cli::progress_bar bar(!o.flag("quiet") && isatty(fileno(stderr)));
        std::signal(SIGINT, cli::request_stop);
        std::signal(SIGTERM, cli::request_stop);
        const ice::report r = in.dim == 3 ? (in.single ? break_ice(in, floe::sphere3d<float>{}, out, bar, world)
                                                       : break_ice(in, floe::sphere3d<double>{}, out, bar, world))
                                          : (in.single ? break_ice(in, floe::disk2d<float>{1.0f}, out, bar, world)
                                                       : break_ice(in, floe::disk2d<double>{1.0}, out, bar, world));
        std::signal(SIGINT, SIG_DFL);
        std::signal(SIGTERM, SIG_DFL);
        bar.done();
        return ice::write_and_report(o, r);
    });
}
