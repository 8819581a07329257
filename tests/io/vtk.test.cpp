// SPDX-License-Identifier: MIT
/// @file
/// The VTK writer's pieces: base64 against RFC 4648's vectors, the documents' elements and
/// field names, an array decoded back (header count and values), the .pvd of a series with and
/// without bonds, errors that name the path. tests/io/vtk_readback.py reads whole files with VTK.
#include "../support/test_support.hpp"

#include <floe/floe.hpp>
#include <floe/io/vtk.hpp>

#include <doctest/doctest.h>

#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace {

namespace fs = std::filesystem;

using bonded2d = floe::simulation<floe::model<floe::disk2d<double>, floe::contact::hertz, floe::bond::parallel_bond>>;
using loose3d = floe::simulation<floe::model<floe::sphere3d<double>, floe::contact::hertz, floe::bond::no_bond>>;
using bonded2f = floe::simulation<floe::model<floe::disk2d<float>, floe::contact::hertz, floe::bond::parallel_bond>>;

/// A row of n touching particles along x, the last one moving, every neighbour bonded (when the
/// model has bonds), a few steps run.
template <class Sim>
Sim small_scene(std::size_t n) {
    using Dim = typename Sim::dimension;
    Sim sim(floe_test::make_dimension<Dim>());
    using S = typename Sim::scalar;
    sim.add_material(floe_test::ice<S>());
    constexpr double r = 0.005;
    for (std::size_t k = 0; k < n; ++k) {
        floe::particle_spec<Dim> s;
        s.position = floe_test::axis_vector<Dim>(0, 2.0 * r * double(k));
        s.radius = S(r * (1.0 + 0.01 * double(k)));
        if (k + 1 == n) s.velocity = floe_test::axis_vector<Dim>(1, 0.01);
        s.motion = k == 0 ? floe::motion::fixed : floe::motion::free;
        sim.add_particle(s);
    }
    if constexpr (Sim::has_bonds) floe::scene::bond_touching(sim, 0.05);
    sim.set_time_step_fraction(0.2);
    sim.step(5);
    return sim;
}

std::string read_all(const fs::path& path) {
    std::ifstream in(path, std::ios::binary);
    REQUIRE(in.good());
    return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

/// Decodes base64 (RFC 4648, padded): what the writer's arrays hold.
std::vector<unsigned char> base64_decode(std::string_view s) {
    const auto value = [](char c) -> int {
        if (c >= 'A' && c <= 'Z') return c - 'A';
        if (c >= 'a' && c <= 'z') return c - 'a' + 26;
        if (c >= '0' && c <= '9') return c - '0' + 52;
        if (c == '+') return 62;
        if (c == '/') return 63;
        return -1;
    };
    std::vector<unsigned char> out;
    std::uint32_t acc = 0;
    int bits = 0;
    for (char c : s) {
        if (c == '=') break;
        const int v = value(c);
        REQUIRE(v >= 0);
        acc = acc << 6 | std::uint32_t(v);
        bits += 6;
        if (bits >= 8) {
            bits -= 8;
            out.push_back(static_cast<unsigned char>(acc >> bits & 0xff));
        }
    }
    return out;
}

/// The decoded payload of the DataArray named `name` in `doc`.
std::vector<unsigned char> array_payload(const std::string& doc, std::string_view name) {
    const auto at = doc.find("Name=\"" + std::string(name) + "\"");
    REQUIRE(at != std::string::npos);
    const auto open = doc.find('>', at) + 1;
    const auto close = doc.find("</DataArray>", open);
    std::string text = doc.substr(open, close - open);
    std::erase_if(text, [](char c) { return c == ' ' || c == '\n'; });
    return base64_decode(text);
}

} // namespace

TEST_SUITE("io") {

TEST_CASE("vtk: base64 gives the RFC 4648 test vectors") {
    using floe::io::base64_encode;
    CHECK(base64_encode("") == "");
    CHECK(base64_encode("f") == "Zg==");
    CHECK(base64_encode("fo") == "Zm8=");
    CHECK(base64_encode("foo") == "Zm9v");
    CHECK(base64_encode("foob") == "Zm9vYg==");
    CHECK(base64_encode("fooba") == "Zm9vYmE=");
    CHECK(base64_encode("foobar") == "Zm9vYmFy");
    // every byte value, through the decoder above
    std::string all;
    for (int c = 0; c < 256; ++c) all += char(c);
    const auto back = base64_decode(base64_encode(all));
    REQUIRE(back.size() == all.size());
    CHECK(std::memcmp(back.data(), all.data(), all.size()) == 0);
}

TEST_CASE("vtk: the particle document names every field with its components and counts") {
    const auto sim = small_scene<bonded2d>(6);
    const std::string doc = floe::io::particles_vtp(sim);
    CHECK(doc.starts_with("<?xml version=\"1.0\"?>\n<VTKFile type=\"PolyData\" version=\"1.0\""));
    CHECK(doc.find("header_type=\"UInt64\"") != std::string::npos);
    CHECK(doc.find("NumberOfPoints=\"6\" NumberOfVerts=\"6\" NumberOfLines=\"0\"") != std::string::npos);
    for (const char* field : {"type=\"UInt64\" Name=\"id\" NumberOfComponents=\"1\"",
                              "type=\"Float64\" Name=\"radius\" NumberOfComponents=\"1\"",
                              "type=\"Float64\" Name=\"velocity\" NumberOfComponents=\"3\"",
                              "type=\"Float64\" Name=\"angular_velocity\" NumberOfComponents=\"3\"",
                              "type=\"Float64\" Name=\"force\" NumberOfComponents=\"3\"",
                              "type=\"Float64\" Name=\"stress\" NumberOfComponents=\"9\"",
                              "type=\"UInt8\" Name=\"motion\" NumberOfComponents=\"1\"",
                              "type=\"Float64\" Name=\"Points\" NumberOfComponents=\"3\"",
                              "type=\"Int64\" Name=\"connectivity\"", "type=\"Int64\" Name=\"offsets\""}) {
        CAPTURE(field);
        CHECK(doc.find(field) != std::string::npos);
    }
    CHECK(doc.find("<Verts>") != std::string::npos);

    // an array decoded: the UInt64 byte count, then the values as stored
    const auto radius = array_payload(doc, "radius");
    REQUIRE(radius.size() == 8 + 6 * 8);
    std::uint64_t bytes = 0;
    std::memcpy(&bytes, radius.data(), 8);
    CHECK(bytes == 6 * 8);
    for (std::size_t i = 0; i < 6; ++i) {
        double r = 0.0;
        std::memcpy(&r, radius.data() + 8 + 8 * i, 8);
        CHECK(r == sim.particles().radius()[i]);
    }
    const auto motion = array_payload(doc, "motion");
    REQUIRE(motion.size() == 8 + 6);
    CHECK(motion[8] == 1); // fixed
    CHECK(motion[9] == 0); // free
}

TEST_CASE("vtk: a float simulation is written as Float64 fields") {
    const auto sim = small_scene<bonded2f>(4);
    const std::string doc = floe::io::particles_vtp(sim);
    CHECK(doc.find("type=\"Float32\"") == std::string::npos);
    const auto radius = array_payload(doc, "radius");
    REQUIRE(radius.size() == 8 + 4 * 8);
    double r = 0.0;
    std::memcpy(&r, radius.data() + 8 + 8 * 3, 8);
    CHECK(r == double(sim.particles().radius()[3]));
    CHECK(floe::io::bonds_vtp(sim).find("NumberOfLines=\"3\"") != std::string::npos);
}

TEST_CASE("vtk: the bond document has one line per bond and the bond fields") {
    auto sim = small_scene<bonded2d>(6);
    sim.bonds().break_bond(2);
    const std::string doc = floe::io::bonds_vtp(sim);
    CHECK(doc.find("NumberOfPoints=\"6\" NumberOfVerts=\"0\" NumberOfLines=\"5\"") != std::string::npos);
    CHECK(doc.find("<Lines>") != std::string::npos);
    for (const char* field : {"type=\"UInt8\" Name=\"intact\"", "type=\"Float64\" Name=\"normal_force\"",
                              "type=\"Float64\" Name=\"shear_force\"", "type=\"Float64\" Name=\"moment\"",
                              "type=\"Float64\" Name=\"utilisation\""}) {
        CAPTURE(field);
        CHECK(doc.find(field) != std::string::npos);
    }
    const auto intact = array_payload(doc, "intact");
    REQUIRE(intact.size() == 8 + 5);
    CHECK(intact[8 + 1] == 1);
    CHECK(intact[8 + 2] == 0);
    const auto lines = array_payload(doc, "connectivity");
    REQUIRE(lines.size() == 8 + 10 * 8);
    std::int64_t second_end = -1;
    std::memcpy(&second_end, lines.data() + 8 + 8 * 3, 8); // bond 1's second particle
    CHECK(second_end == std::int64_t(sim.bonds().second()[1]));
}

TEST_CASE("vtk: a series lists its frames in the .pvd and a model without bonds writes particles alone") {
    const fs::path dir = fs::temp_directory_path() / "floe_vtk_series_test";
    fs::remove_all(dir);
    {
        auto sim = small_scene<bonded2d>(4);
        floe::io::vtk_series series(dir / "bonded", "run");
        series.write(sim);
        sim.step(3);
        series.write(sim);
        CHECK(series.frames() == 2);
        for (const char* name : {"run_particles_000000.vtp", "run_bonds_000000.vtp", "run_particles_000001.vtp",
                                 "run_bonds_000001.vtp", "run.pvd"}) {
            CAPTURE(name);
            CHECK(fs::is_regular_file(dir / "bonded" / name));
        }
        CHECK(!fs::exists(dir / "bonded" / "run.pvd.tmp"));
        const std::string pvd = read_all(series.collection_path());
        CHECK(pvd.find("type=\"Collection\"") != std::string::npos);
        CHECK(pvd.find("part=\"1\" file=\"run_bonds_000001.vtp\"") != std::string::npos);
        CHECK(pvd.find(fmt::format("timestep=\"{:.17g}\" group=\"\" part=\"0\" file=\"run_particles_000001.vtp\"",
                                   sim.time())) != std::string::npos);
    }
    {
        const auto sim = small_scene<loose3d>(3);
        floe::io::vtk_series series(dir / "loose", "grains");
        series.write(sim);
        CHECK(fs::is_regular_file(dir / "loose" / "grains_particles_000000.vtp"));
        CHECK(!fs::exists(dir / "loose" / "grains_bonds_000000.vtp"));
        const std::string pvd = read_all(series.collection_path());
        CHECK(pvd.find("part=\"0\"") != std::string::npos);
        CHECK(pvd.find("part=\"1\"") == std::string::npos);
    }
    fs::remove_all(dir);
}

TEST_CASE("vtk: a resumed series keeps the frames up to the checkpoint and numbers on after them") {
    const fs::path dir = fs::temp_directory_path() / "floe_vtk_resume_test";
    fs::remove_all(dir);
    auto sim = small_scene<bonded2d>(4);
    std::vector<double> times;
    {
        floe::io::vtk_series first(dir, "run");
        for (int k = 0; k < 3; ++k) {
            first.write(sim);
            times.push_back(sim.time());
            sim.step(2);
        }
    }
    floe::io::vtk_series second(dir, "run");
    second.resume(times[1]); // the checkpoint was taken at the second frame
    CHECK(second.frames() == 2);
    std::string pvd = read_all(second.collection_path());
    CHECK(pvd.find("run_particles_000001.vtp") != std::string::npos);
    CHECK(pvd.find("run_bonds_000001.vtp") != std::string::npos);
    CHECK(pvd.find("run_particles_000002.vtp") == std::string::npos);
    second.write(sim);
    CHECK(second.frames() == 3);
    pvd = read_all(second.collection_path());
    const std::string last =
        fmt::format("timestep=\"{:.17g}\" group=\"\" part=\"1\" file=\"run_bonds_000002.vtp\"", sim.time());
    CHECK(pvd.find(last) != std::string::npos);
    CHECK(pvd.find(fmt::format("timestep=\"{:.17g}\"", times[2])) == std::string::npos);
    // nothing to continue: an empty series
    floe::io::vtk_series fresh(dir / "other", "run");
    fresh.resume(1.0);
    CHECK(fresh.frames() == 0);
    fs::remove_all(dir);
}

TEST_CASE("vtk: a directory that cannot be made or written is reported by its path") {
    const fs::path dir = fs::temp_directory_path() / "floe_vtk_error_test";
    fs::remove_all(dir);
    fs::create_directories(dir);
    const fs::path file = dir / "plain_file";
    std::ofstream(file) << "x";
    const fs::path below = file / "frames"; // below a regular file: no directory can be made
    try {
        floe::io::vtk_series series(below, "run");
        FAIL("no exception");
    } catch (const std::runtime_error& e) {
        CHECK(std::string(e.what()).find(below.string()) != std::string::npos);
    }
    const auto sim = small_scene<bonded2d>(3);
    const std::string target = (below / "p.vtp").string();
    try {
        floe::io::write_particles_vtp(sim, target);
        FAIL("no exception");
    } catch (const std::runtime_error& e) {
        CHECK(std::string(e.what()).find(target) != std::string::npos);
    }
    CHECK_THROWS_AS(floe::io::vtk_series(dir, "a/b"), floe::invalid_argument);
    CHECK_THROWS_AS(floe::io::vtk_series(dir, ""), floe::invalid_argument);
    fs::remove_all(dir);
}

} // TEST_SUITE
