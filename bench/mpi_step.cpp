// SPDX-License-Identifier: MIT
/// @file
/// Timing driver of the distributed step (mpi/decomposition.hpp), run under mpiexec: the paper's
/// bending beam (double, Hertz, parallel bonds, velocity Verlet, the paper's time step, the tool
/// at 0.02 m/s), or with `--scene ice` (2D) 18 m of level ice 0.2 m thick floating in water
/// against a 45 degree face moving in at 0.5 m/s and a back wall (fields: water, walls), cut
/// into one part per rank, stepped `--warm` steps untimed and then `--batches` batches of
/// `--steps` steps. Rank 0 prints one line of `key=value` pairs:
///  - the median and fastest batch per step (each batch's time is the slowest rank's), and from
///    the median the bond- and particle-steps per second of the whole scene;
///  - the share of the step in the ghost exchange (the slowest rank's), the values and messages
///    sent per step over all ranks, and the bytes;
///  - the parts: the fewest and most owned particles, the most ghosts, and the imbalance, the
///    most owned over the mean;
///  - the cuts made during the batches, and the cost of one cut (`rebalance`, the median of
///    three, the slowest rank): microseconds and the bytes all ranks sent;
///  - with fields: the share of the step in summing the walls' loads over the ranks (the slowest
///    rank's, waiting included) and the rows all ranks sent for it a step.
///
///   mpiexec -n N floe_mpi_step [--scene beam|ice] [--dim 2|3] [--d metres] [--margin metres] [--warm N]
///                              [--batches N] [--steps N]
///
/// Bad options: one error line on rank 0, exit code 2 on every rank.
#include <floe/floe.hpp>
#include <floe/mpi/decomposition.hpp>
#include <floe/scene/level_ice.hpp>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

namespace {

struct options {
    bool ice = false;
    int dim = 2;
    double d = 0.0; // unless given: the scene's (beam 5 mm, ice 20 mm)
    double margin = 0.005;
    int warm = 100;
    int batches = 10;
    int steps = 50;
};

bool parse(int argc, char** argv, options& o, std::string& error) {
    bool d_given = false;
    for (int k = 1; k < argc; ++k) {
        const char* key = argv[k];
        if (k + 1 >= argc) {
            error = std::string("option ") + key + " needs a value";
            return false;
        }
        const char* value = argv[++k];
        if (std::strcmp(key, "--scene") == 0) {
            if (std::strcmp(value, "beam") != 0 && std::strcmp(value, "ice") != 0) {
                error = std::string("--scene must be beam or ice, got '") + value + "'";
                return false;
            }
            o.ice = std::strcmp(value, "ice") == 0;
            continue;
        }
        char* end = nullptr;
        const double v = std::strtod(value, &end);
        if (end == value || *end != '\0' || !std::isfinite(v)) {
            error = std::string("option ") + key + " needs a number, got '" + value + "'";
            return false;
        }
        if (std::strcmp(key, "--dim") == 0) o.dim = int(v);
        else if (std::strcmp(key, "--d") == 0) {
            o.d = v;
            d_given = true;
        }
        else if (std::strcmp(key, "--margin") == 0) o.margin = v;
        else if (std::strcmp(key, "--warm") == 0) o.warm = int(v);
        else if (std::strcmp(key, "--batches") == 0) o.batches = int(v);
        else if (std::strcmp(key, "--steps") == 0) o.steps = int(v);
        else {
            error = std::string("unknown option ") + key;
            return false;
        }
    }
    if (!d_given) o.d = o.ice ? 0.02 : 0.005;
    if (o.dim != 2 && o.dim != 3) error = "--dim must be 2 or 3";
    else if (o.ice && o.dim != 2) error = "--scene ice is 2D (--dim 2)";
    else if (!(o.d > 0.0)) error = "--d must be positive";
    else if (const double disks = (18.0 / o.d) * (0.2 / (0.866 * o.d)); o.ice && disks > 2e6)
        error = "--d " + std::to_string(o.d) + " makes 18 m of ice of about " + std::to_string(std::llround(disks)) +
                " disks, more than this driver builds (2e6)";
    else if (!(o.margin >= 0.0)) error = "--margin must be >= 0";
    else if (o.warm < 0 || o.batches < 1 || o.steps < 1) error = "--warm must be >= 0, --batches and --steps >= 1";
    else if (const double sites = (0.7 / o.d) * (0.07 / o.d) * (o.dim == 3 ? 0.07 / o.d : 1.0); sites > 2e7)
        error = "--d " + std::to_string(o.d) + " makes a beam of about " + std::to_string(std::llround(sites)) +
                " particles, more than this driver builds (2e7)";
    return error.empty();
}

/// The bending beam at d.
template <class Dim>
floe::simulation<floe::model<Dim, floe::contact::hertz, floe::bond::parallel_bond>> beam(Dim dim, const options& o) {
    floe::simulation<floe::model<Dim, floe::contact::hertz, floe::bond::parallel_bond>> sim{
        dim, floe::contact::hertz{{.restitution = 0.3, .friction = 0.015}},
        floe::bond::parallel_bond{{.youngs_modulus = 1e9, .tensile_strength = 1e6}}};
    auto spec = floe::scene::paper_specimen(floe::scene::test_kind::bending, o.d);
    spec.speed = 0.02;
    spec.material = sim.add_material({920.0, 1e9, 0.3});
    spec.tool_material = spec.material;
    const auto sp = floe::scene::build_specimen(sim, spec);
    floe::scene::bond_specimen(sim, sp);
    sim.set_time_step(floe::scene::paper_time_step(sim));
    return sim;
}

using walls = floe::field::walls<floe::contact::hertz>;
using ice_model = floe::model<floe::disk2d<double>, floe::contact::hertz, floe::bond::parallel_bond,
                              floe::integrate::velocity_verlet, floe::field::water, walls>;

/// Level ice 0.2 m thick and 18 m long at d (E = 2 GPa, sigma_f = 0.6 MPa through the lattice's
/// bending ratios), a steel face at 45 degrees touching its front edge and moving in at 0.5
/// m/s, a wall behind it; 0.4 of the critical time step.
floe::simulation<ice_model> ice(const options& o) {
    const double h_ice = 0.2, angle = 0.25 * 3.141592653589793;
    const std::size_t rows = floe::scene::rows_for_height(h_ice, o.d);
    const auto bond = floe::scene::calibrated_bond(2, 2e9, 0.6e6, floe::scene::hex_height(rows, o.d) / o.d);
    floe::simulation<ice_model> sim{floe::disk2d<double>{1.0}, floe::contact::hertz{{.restitution = 0.3, .friction = 0.1}},
                                    floe::bond::parallel_bond{bond}};
    floe::scene::level_ice_spec spec;
    spec.thickness = h_ice;
    spec.length = 18.0;
    spec.d = o.d;
    spec.material = sim.add_material({900.0, 2e9, 0.3});
    spec.hold_far_end = false;
    const auto sheet = floe::scene::build_level_ice(sim, spec);
    sim.set_gravity({0.0, -9.81});
    sim.field<floe::field::water>() = floe::field::water(floe::field::water::parameters{});
    auto& w = sim.field<walls>();
    w.set_law(floe::contact::hertz{{.restitution = 0.3, .friction = 0.1}});
    floe::field::rigid_wall face;
    face.point = {sheet.front - sheet.bottom / std::tan(angle), 0.0, 0.0};
    face.normal = {-std::sin(angle), std::cos(angle), 0.0};
    face.velocity = {-0.5, 0.0, 0.0};
    face.material = {7850.0, 200e9, 0.3};
    w.add(face);
    floe::field::rigid_wall back = face;
    back.point = {sheet.back, 0.0, 0.0};
    back.normal = {1.0, 0.0, 0.0};
    back.velocity = {};
    w.add(back);
    sim.set_time_step(0.4 * sim.critical_time_step());
    return sim;
}

template <class Model>
int run(const floe::mpi::communicator& comm, floe::simulation<Model> sim, const options& o) {
    const std::size_t n = sim.particles().size(), bonds = sim.bonds().size();
    floe::mpi::distributed_simulation<Model> ds(comm, std::move(sim), o.margin);
    ds.step(std::size_t(o.warm));
    const double exchange0 = ds.exchange_seconds(), field0 = ds.field_sum_seconds();
    const std::uint64_t rows0 = ds.field_sum_rows();
    std::vector<double> per_step;
    double busy = 0.0;
    for (int b = 0; b < o.batches; ++b) {
        MPI_Barrier(comm.handle());
        const double t0 = MPI_Wtime();
        ds.step(std::size_t(o.steps));
        double t = MPI_Wtime() - t0;
        std::vector<double> lo{-t}, hi{t};
        comm.min_max(lo, hi);
        per_step.push_back(hi[0] / o.steps);
        busy += hi[0];
    }
    std::vector<double> share{ds.exchange_seconds() - exchange0, ds.field_sum_seconds() - field0}, none{0.0, 0.0};
    comm.min_max(none, share);
    const double field_rows = double(comm.sum(ds.field_sum_rows() - rows0)) / (double(o.batches) * o.steps);
    std::sort(per_step.begin(), per_step.end());
    const double median = per_step[per_step.size() / 2];
    const std::uint64_t owned = ds.owned().size();
    std::vector<double> counts{-double(owned), -double(ds.ghost_count())}, tops{double(owned), double(ds.ghost_count())};
    comm.min_max(counts, tops);
    const std::uint64_t values = comm.sum(ds.values_sent_per_step()), messages = comm.sum(ds.messages_per_step());
    // the cost of one cut (redistribute), timed over the slowest rank: cut three times, the median
    const std::uint64_t cuts_in_run = ds.redistributions(), bytes0 = ds.redistribute_bytes();
    std::vector<double> cut;
    for (int k = 0; k < 3; ++k) {
        MPI_Barrier(comm.handle());
        const double t0 = MPI_Wtime();
        ds.rebalance();
        cut.push_back(comm.max(MPI_Wtime() - t0));
    }
    std::sort(cut.begin(), cut.end());
    const std::uint64_t cut_bytes = comm.sum(ds.redistribute_bytes() - bytes0) / 3;
    if (comm.rank() == 0)
        std::printf("scene=%s ranks=%d dim=%d d=%g particles=%zu bonds=%zu margin=%g median_us=%.3f min_us=%.3f "
                    "bond_steps_per_s=%.6g particle_steps_per_s=%.6g exchange_share=%.4f values_per_step=%llu "
                    "bytes_per_step=%llu messages_per_step=%llu owned_min=%.0f owned_max=%.0f ghosts_max=%.0f "
                    "imbalance=%.4f cuts_in_run=%llu cut_us=%.1f cut_bytes=%llu field_sum_share=%.4f "
                    "field_rows_per_step=%.1f\n",
                    o.ice ? "ice" : "beam", comm.size(), o.dim, o.d, n, bonds, o.margin, 1e6 * median,
                    1e6 * per_step.front(),
                    double(bonds) / median, double(n) / median, share[0] / busy, (unsigned long long)values,
                    (unsigned long long)(values * sizeof(double)), (unsigned long long)messages, -counts[0], tops[0],
                    tops[1], tops[0] / (double(n) / comm.size()), (unsigned long long)cuts_in_run, 1e6 * cut[1],
                    (unsigned long long)cut_bytes, share[1] / busy, field_rows);
    return 0;
}

} // namespace

int main(int argc, char** argv) {
    floe::mpi::environment env(argc, argv);
    const floe::mpi::communicator comm;
    options o;
    std::string error;
    if (!parse(argc, argv, o, error)) {
        if (comm.rank() == 0) std::fprintf(stderr, "error: %s\n", error.c_str());
        return 2;
    }
    try {
        if (o.ice) return run(comm, ice(o), o);
        return o.dim == 2 ? run(comm, beam(floe::disk2d<double>{0.07}, o), o) : run(comm, beam(floe::sphere3d<double>{}, o), o);
    } catch (const std::exception& e) { // the same on every rank (the decomposition's refusals are collective)
        if (comm.rank() == 0) std::fprintf(stderr, "error: %s\n", e.what());
        return 2;
    }
}
