// SPDX-License-Identifier: MIT
/// @file
/// The break log CSV: header, one row per record, doubles that read back to the same bits, an
/// unwritable path reported by name; the per-mode counts.
#include <floe/io/break_log.hpp>

#include <doctest/doctest.h>

#include <array>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <stdexcept>
#include <string>
#include <string_view>
#include <system_error>
#include <vector>

namespace {

std::vector<std::string> split(const std::string& line) {
    std::vector<std::string> out;
    std::string::size_type from = 0;
    for (auto comma = line.find(','); comma != std::string::npos; comma = line.find(',', from)) {
        out.push_back(line.substr(from, comma - from));
        from = comma + 1;
    }
    out.push_back(line.substr(from));
    return out;
}

template <class T>
T parse(const std::string& s) {
    T v{};
    const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
    REQUIRE(ec == std::errc());
    REQUIRE(end == s.data() + s.size());
    return v;
}

std::vector<floe::bond::break_record> sample_records() {
    using floe::bond::break_mode;
    return {
        {.time = 0.1, .step = 50000, .first = 3, .second = 7, .mode = break_mode::tension, .sigma = 1.0000000000000002e6,
         .tau = 1.0 / 3.0, .position = {0.1 + 0.2, -2.5e-3, 0.0}},
        {.time = 1.0 / 7.0, .step = 0xffffffffffULL, .first = 4294967295U, .second = 0, .mode = break_mode::shear,
         .sigma = -0.0, .tau = 5e-324, .position = {1e300, 6.02214076e23, -1.7976931348623157e308}},
        {.time = 2.0, .step = 1, .first = 11, .second = 12, .mode = break_mode::tension, .sigma = 123456.789,
         .tau = 0.0, .position = {0.0, 0.0, 1e-17}},
    };
}

std::string temp_path(std::string_view name) {
    return (std::filesystem::temp_directory_path() / std::string(name)).string();
}

} // namespace

TEST_SUITE("io") {

TEST_CASE("break log: header, one row per record, values read back exactly") {
    const auto records = sample_records();
    const std::string path = temp_path("floe_break_log.test.csv");
    floe::io::write_break_log_csv(path, records);

    std::ifstream in(path);
    REQUIRE(in);
    std::string line;
    REQUIRE(std::getline(in, line));
    CHECK(line == "time_s,step,first_id,second_id,x_m,y_m,z_m,mode,sigma_Pa,tau_Pa");
    CHECK(line == floe::io::break_log_header);

    std::vector<std::vector<std::string>> rows;
    while (std::getline(in, line)) rows.push_back(split(line));
    REQUIRE(rows.size() == records.size());
    for (std::size_t i = 0; i < rows.size(); ++i) {
        CAPTURE(i);
        const auto& r = rows[i];
        const auto& b = records[i];
        REQUIRE(r.size() == 10);
        // bit-for-bit: == on doubles is the point here (-0.0 == 0.0 is checked by its sign below)
        CHECK(parse<double>(r[0]) == b.time);
        CHECK(parse<std::uint64_t>(r[1]) == b.step);
        CHECK(parse<floe::particle_id>(r[2]) == b.first);
        CHECK(parse<floe::particle_id>(r[3]) == b.second);
        for (int k = 0; k < 3; ++k) CHECK(parse<double>(r[4 + k]) == b.position[k]);
        CHECK(r[7] == floe::bond::to_string(b.mode));
        CHECK(parse<double>(r[8]) == b.sigma);
        CHECK(std::signbit(parse<double>(r[8])) == std::signbit(b.sigma));
        CHECK(parse<double>(r[9]) == b.tau);
    }
    CHECK(rows[0][7] == "tension");
    CHECK(rows[1][7] == "shear");
    in.close();
    std::filesystem::remove(path);
}

TEST_CASE("break log: no breaks writes the header alone") {
    const std::string path = temp_path("floe_break_log_empty.test.csv");
    floe::io::write_break_log_csv(path, {});
    std::ifstream in(path);
    std::string all((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    CHECK(all == std::string(floe::io::break_log_header) + "\n");
    in.close();
    std::filesystem::remove(path);
}

TEST_CASE("break log: an unwritable path throws and names the path") {
    const std::string path = temp_path("floe_no_such_directory/break_log.csv");
    std::filesystem::remove_all(std::filesystem::path(path).parent_path());
    const auto records = sample_records();
    CHECK_THROWS_WITH_AS(floe::io::write_break_log_csv(path, records), ("cannot write " + path).c_str(),
                         std::runtime_error);
}

TEST_CASE("break log: counts per mode") {
    const auto records = sample_records();
    const floe::io::break_counts n(records);
    CHECK(n.tension == 2);
    CHECK(n.shear == 1);
    CHECK(n.total() == records.size());
    const floe::io::break_counts none;
    CHECK(none.tension == 0);
    CHECK(none.shear == 0);
}

}
