// SPDX-License-Identifier: MIT
// Checkpoints (io/checkpoint.hpp): a run stopped, written, read back into a fresh simulation
// and resumed goes on with the same bits as the run that never stopped (every field of the
// state, the break log, the energy ledger and the test's curve); a truncated file, flipped
// bytes, another format version, another model and a missing file are refused with a reason,
// and the simulation they were read into is left as it was.
#include <floe/floe.hpp>
#include <floe/io/checkpoint.hpp>
#include <floe/measure/specimen_test.hpp>
#include <floe/scene/specimen.hpp>

#include <doctest/doctest.h>

#include <cstddef>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

namespace {

using Dim = floe::disk2d<double>;
using model = floe::model<Dim, floe::contact::hertz, floe::bond::parallel_bond, floe::integrate::velocity_verlet,
                          floe::track_energy>;
using sim_type = floe::simulation<model>;

/// The paper's bending beam at d = 20 mm with the pin at 0.1 m/s: bonds break within a few
/// thousand steps, contacts slide at the tools.
struct beam {
    sim_type sim{Dim{0.07}, floe::contact::hertz{{.restitution = 0.3, .friction = 0.3}},
                 floe::bond::parallel_bond{{.youngs_modulus = 1e9, .tensile_strength = 1e6}}};
    floe::scene::specimen sp;
    beam() {
        floe::scene::specimen_spec spec;
        spec.d = 0.02;
        spec.speed = 0.1;
        spec.material = sim.add_material({920.0, 1e9, 0.3});
        spec.tool_material = spec.material;
        sp = floe::scene::build_specimen(sim, spec);
        floe::scene::bond_specimen(sim, sp);
        sim.set_time_step(0.5 * sim.critical_time_step());
    }
};

std::vector<unsigned char> bytes_of(const sim_type& s) {
    floe::io::byte_writer w;
    w(s);
    return w.bytes();
}

std::filesystem::path temp_file(const std::string& name) {
    return std::filesystem::temp_directory_path() / ("floe-checkpoint-test-" + name);
}

std::vector<char> read_all(const std::filesystem::path& p) {
    std::ifstream in(p, std::ios::binary);
    return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}
void write_all(const std::filesystem::path& p, const std::vector<char>& b) {
    std::ofstream out(p, std::ios::binary | std::ios::trunc);
    out.write(b.data(), std::streamsize(b.size()));
}

} // namespace

TEST_SUITE("io") {

TEST_CASE("checkpoint: a resumed run has every bit of the run that never stopped") {
    const auto path = temp_file("resume.ckpt");
    beam whole;
    beam half;
    whole.sim.step(3000);
    half.sim.step(3000);
    floe::io::save_checkpoint(path, half.sim);
    CHECK_FALSE(std::filesystem::exists(path.string() + ".tmp")); // renamed into place

    // read into a simulation built differently (other laws' parameters, nothing stepped)
    sim_type resumed{Dim{0.05}, floe::contact::hertz{{.restitution = 0.9, .friction = 0.0}},
                     floe::bond::parallel_bond{{.youngs_modulus = 5e9, .tensile_strength = 3e6}}};
    floe::io::load_checkpoint(path, resumed);
    CHECK(bytes_of(resumed) == bytes_of(half.sim));

    whole.sim.step(4000);
    resumed.step(4000);
    REQUIRE(whole.sim.breaks().size() > 3); // the resumed part breaks bonds and has contacts
    CHECK(whole.sim.contact_count() > 0);
    CHECK(resumed.step_count() == whole.sim.step_count());
    CHECK(resumed.time() == whole.sim.time());
    CHECK(resumed.breaks().size() == whole.sim.breaks().size());
    CHECK(resumed.energy().residual() == whole.sim.energy().residual());
    CHECK(bytes_of(resumed) == bytes_of(whole.sim));
    std::filesystem::remove(path);
}

TEST_CASE("checkpoint: a test resumed from its state gives the curve of the whole test") {
    const auto path = temp_file("test.ckpt");
    floe::measure::test_options opt;
    opt.sample_interval = 2e-4;
    opt.max_time = 0.05;
    beam whole;
    const auto ref = floe::measure::run_specimen_test(whole.sim, whole.sp, opt, [](double, double) {});
    REQUIRE(ref.failed);

    beam first;
    floe::measure::test_state state;
    std::size_t samples = 0;
    const auto stop = floe::measure::run_specimen_test(first.sim, first.sp, opt, state, [](double, double) {},
                                                       [&](const sim_type&, const floe::measure::test_state&) {
                                                           return ++samples < ref.curve.size() / 2;
                                                       });
    REQUIRE(stop.interrupted);
    floe::io::save_checkpoint(path, first.sim, state);

    beam second;
    floe::measure::test_state resumed_state;
    floe::io::load_checkpoint(path, second.sim, resumed_state);
    const auto rest = floe::measure::run_specimen_test(second.sim, second.sp, opt, resumed_state, [](double, double) {},
                                                       [](const sim_type&, const floe::measure::test_state&) { return true; });
    CHECK(rest.failed);
    REQUIRE(rest.curve.size() == ref.curve.size());
    bool same = true;
    for (std::size_t k = 0; k < ref.curve.size(); ++k)
        same = same && rest.curve[k].time == ref.curve[k].time && rest.curve[k].load == ref.curve[k].load &&
               rest.curve[k].gauge == ref.curve[k].gauge && rest.curve[k].broken == ref.curve[k].broken;
    CHECK(same);
    CHECK(rest.result.modulus == ref.result.modulus);
    CHECK(rest.result.strength == ref.result.strength);
    CHECK(bytes_of(second.sim) == bytes_of(whole.sim));
    std::filesystem::remove(path);
}

TEST_CASE("checkpoint: truncated, corrupt, other-version, other-model and missing files are refused") {
    const auto path = temp_file("bad.ckpt");
    beam b;
    b.sim.step(200);
    floe::io::save_checkpoint(path, b.sim);
    const auto good = read_all(path);
    REQUIRE(good.size() > 64);

    beam target;
    const auto before = bytes_of(target.sim);
    const auto refused = [&](const std::vector<char>& file, const std::string& why) {
        write_all(path, file);
        CHECK_THROWS_WITH_AS(floe::io::load_checkpoint(path, target.sim), doctest::Contains(why.c_str()),
                             floe::io::checkpoint_error);
        CHECK(bytes_of(target.sim) == before);
    };
    SUBCASE("truncated") {
        auto cut = good;
        cut.resize(cut.size() - 100);
        refused(cut, "is truncated");
        cut.resize(20);
        refused(cut, "not a floe checkpoint");
    }
    SUBCASE("flipped bytes") {
        auto bad = good;
        bad[bad.size() / 2] ^= char(0x10);
        refused(bad, "do not match the hash");
        bad = good;
        bad[40] ^= char(0x01);
        refused(bad, "do not match the hash");
    }
    SUBCASE("another format version") {
        auto bad = good;
        bad[8] = char(floe::io::checkpoint_format_version + 1);
        refused(bad, "format version");
    }
    SUBCASE("not a checkpoint") {
        auto bad = good;
        bad[0] = 'X';
        refused(bad, "not a floe checkpoint");
    }
    SUBCASE("another model") {
        using other = floe::model<Dim, floe::contact::hooke, floe::bond::parallel_bond>;
        floe::simulation<other> s{Dim{0.07}};
        s.add_material({920.0, 1e9, 0.3});
        floe::particle_spec<Dim> p;
        p.radius = 0.01;
        s.add_particle(p);
        write_all(path, good);
        CHECK_THROWS_WITH_AS(floe::io::load_checkpoint(path, s), doctest::Contains("another model configuration"),
                             floe::io::checkpoint_error);
        CHECK(s.particles().size() == 1);
    }
    SUBCASE("missing") {
        std::filesystem::remove(path);
        CHECK_THROWS_WITH_AS(floe::io::load_checkpoint(path, target.sim), doctest::Contains("cannot read"),
                             floe::io::checkpoint_error);
    }
    std::filesystem::remove(path);
}

TEST_CASE("checkpoint: an unwritable path is an error and leaves no file") {
    beam b;
    const auto path = std::filesystem::path("/nonexistent-floe-dir") / "x.ckpt";
    CHECK_THROWS_WITH_AS(floe::io::save_checkpoint(path, b.sim), doctest::Contains("cannot write checkpoint"),
                         floe::io::checkpoint_error);
}

} // TEST_SUITE

TEST_SUITE("io") {

TEST_CASE("checkpoint: the note is read back without a simulation") {
    const auto path = temp_file("note.ckpt");
    beam b;
    floe::io::save_checkpoint(path, floe::io::checkpoint_note{"--d 0.02 --speed 0.1"}, b.sim);
    const auto [signature, note] = floe::io::read_checkpoint_note(path);
    CHECK(note.text == "--d 0.02 --speed 0.1");
    CHECK(signature == floe::io::model_signature<sim_type>());
    CHECK(signature.find("floe::disk2d<double>") != std::string::npos);
    CHECK(signature.find("floe::contact::hertz") != std::string::npos);
    sim_type other{Dim{0.07}};
    floe::io::load_checkpoint(path, other);
    CHECK(bytes_of(other) == bytes_of(b.sim));
    std::filesystem::remove(path);
}

} // TEST_SUITE
