// SPDX-License-Identifier: MIT
// A specimen test over the ranks (mpi/specimen.hpp) with measure::run_specimen_test unchanged:
// the paper's three-point bending test at d = 20 mm (loaded at 0.02 m/s, ten times the paper's
// speed, to keep the test short: on 4 ranks of 2 cores every rank also runs the one-process test) gives on every rank count the load curve (time, tool travel,
// gauge, load, broken bonds) of one process bit for bit, and so the same P_max, strength, E_s
// and first break; with the adaptive drive too. So does uniaxial compression between rigid
// platens (field::walls), whose load is the top platen's, summed over the ranks.
#include <floe/field/walls.hpp>
#include <floe/floe.hpp>
#include <floe/mpi/specimen.hpp>

#include <doctest/doctest.h>

#include <cstddef>
#include <cstring>

namespace {

using model = floe::model<floe::disk2d<double>, floe::contact::hertz, floe::bond::parallel_bond>;
using sim_type = floe::simulation<model>;

struct built {
    sim_type sim;
    floe::scene::specimen sp;
};

built bending() {
    auto spec = floe::scene::paper_specimen(floe::scene::test_kind::bending, 0.02);
    spec.speed = 0.02;
    sim_type sim{floe::disk2d<double>{spec.thickness}, floe::contact::hertz{{.restitution = 0.3, .friction = 0.015}},
                 floe::bond::parallel_bond{{.youngs_modulus = 1e9, .tensile_strength = 1e6}}};
    spec.material = sim.add_material({.density = 920, .youngs_modulus = 1e9, .poisson = 0.3});
    spec.tool_material = spec.material;
    auto sp = floe::scene::build_specimen(sim, spec);
    floe::scene::bond_specimen(sim, sp);
    sim.set_time_step(floe::scene::paper_time_step(sim));
    return {std::move(sim), std::move(sp)};
}

using walls = floe::field::walls<floe::contact::hertz>;
using platen_model = floe::model<floe::disk2d<double>, floe::contact::hertz, floe::bond::parallel_bond,
                                 floe::integrate::velocity_verlet, walls>;
using platen_sim = floe::simulation<platen_model>;

struct built_platens {
    platen_sim sim;
    floe::scene::specimen sp;
};

/// The paper's compression block at d = 20 mm between steel platens, the top one at `speed`.
built_platens compression(double speed) {
    auto spec = floe::scene::paper_specimen(floe::scene::test_kind::compression, 0.02);
    spec.speed = speed;
    spec.plates = floe::scene::plate_kind::platens;
    platen_sim sim{floe::disk2d<double>{spec.thickness}, floe::contact::hertz{{.restitution = 0.3, .friction = 0.015}},
                   floe::bond::parallel_bond{{.youngs_modulus = 1e9, .tensile_strength = 1e6}}};
    sim.field<walls>().set_law(floe::contact::hertz{{.restitution = 0.3, .friction = 0.015}});
    spec.material = sim.add_material({.density = 920, .youngs_modulus = 1e9, .poisson = 0.3});
    spec.tool_material = sim.add_material({.density = 7850, .youngs_modulus = 200e9, .poisson = 0.3});
    auto sp = floe::scene::build_specimen(sim, spec);
    floe::scene::bond_specimen(sim, sp);
    sim.set_time_step(floe::scene::paper_time_step(sim));
    return {std::move(sim), std::move(sp)};
}

bool same(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

void check_same(const floe::measure::test_outcome& a, const floe::measure::test_outcome& b) {
    REQUIRE(a.curve.size() == b.curve.size());
    std::size_t differ = 0;
    for (std::size_t k = 0; k < a.curve.size(); ++k) {
        const auto &x = a.curve[k], &y = b.curve[k];
        differ += !same(x.time, y.time) + !same(x.deflection, y.deflection) + !same(x.gauge, y.gauge) +
                  !same(x.load, y.load) + (x.broken != y.broken);
    }
    CHECK(differ == 0);
    CHECK(a.end == b.end);
    CHECK(same(a.result.p_max, b.result.p_max));
    CHECK(same(a.result.strength, b.result.strength));
    CHECK(same(a.result.modulus, b.result.modulus));
    CHECK(same(a.first_break, b.first_break));
}

/// The test of `make()` run to failure in one process and over the ranks of `comm` with the
/// constant and the adaptive drive: the same curve and results to the bit; `also(d, serial)`
/// checks more of the two.
template <class Model, class Make, class Also>
void over_ranks(const floe::mpi::communicator& comm, Make make, double margin, Also also) {
    for (const auto mode : {floe::measure::drive_mode::constant, floe::measure::drive_mode::adaptive}) {
        INFO("drive " << (mode == floe::measure::drive_mode::adaptive ? "adaptive" : "constant") << ", rank "
                      << comm.rank() << " of " << comm.size());
        floe::measure::test_options opt;
        opt.sample_interval = 1e-4;
        opt.drive.mode = mode;
        auto serial = make();
        const auto one = floe::measure::run_specimen_test(serial.sim, serial.sp, opt, [](double, double) {});
        REQUIRE(one.failed);
        auto whole = make();
        floe::mpi::distributed_specimen<Model> d(comm, std::move(whole.sim), whole.sp, margin);
        const auto many = floe::measure::run_specimen_test(d, whole.sp, opt, [](double, double) {});
        check_same(many, one);
        also(d, serial);
        if (comm.rank() == 0)
            MESSAGE(comm.size() << " ranks: P_max " << many.result.p_max << " N, strength " << many.result.strength
                                << " Pa, E_s " << many.result.modulus << " Pa, " << many.curve.back().broken
                                << " broken, " << many.curve.size() << " samples, " << d.distributed().redistributions()
                                << " cuts");
    }
}

} // namespace

TEST_CASE("mpi specimen: three-point bending to fracture gives the curve of one process on every rank count") {
    over_ranks<model>(floe::mpi::communicator{}, bending, 0.02, [](const auto&, const auto&) {});
}

TEST_CASE("mpi specimen: uniaxial compression between platens gives the curve of one process on every rank count") {
    over_ranks<platen_model>(floe::mpi::communicator{}, [] { return compression(0.5); }, 0.005,
                             [](const auto& d, const auto& serial) {
                                 const auto& top = d.template field<walls>().statistics(serial.sp.top_platen);
                                 const auto& top1 = serial.sim.template field<walls>().statistics(serial.sp.top_platen);
                                 CHECK(same(top.lowest[1], top1.lowest[1]));
                                 CHECK(top.evaluations == top1.evaluations);
                             });
}
