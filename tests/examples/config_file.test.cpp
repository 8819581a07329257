// SPDX-License-Identifier: MIT
/// @file
/// `--config FILE` of the specimen examples: JSON values as command-line tokens (numbers that
/// read back to the same bits, strings as they are, booleans as 1/0), `--config` read by the
/// examples' option parser, and a one-line error naming the file for each kind of bad file.
#include "../../examples/common/config_file.hpp"
#include "../../examples/common/specimen_cli.hpp"

#include <doctest/doctest.h>

#include <charconv>
#include <filesystem>
#include <fstream>
#include <string>
#include <random>
#include <string>
#include <string_view>
#include <system_error>
#include <vector>

namespace {

/// A file in the temp directory that is removed again at the end of the test. Its name gets a
/// number of this process's own: ctest runs the cases side by side.
class temp_file {
public:
    temp_file(std::string_view name, std::string_view text)
        : path_((std::filesystem::temp_directory_path() / (std::to_string(std::random_device{}()) + "_" + std::string(name)))
                    .string()) {
        std::ofstream out(path_, std::ios::binary);
        out << text;
    }
    temp_file(const temp_file&) = delete;
    temp_file& operator=(const temp_file&) = delete;
    ~temp_file() {
        std::error_code ec;
        std::filesystem::remove(path_, ec);
    }
    [[nodiscard]] const std::string& path() const noexcept { return path_; }

private:
    std::string path_;
};

std::vector<std::string> tokens_of(std::string_view json) {
    const temp_file f("floe_config_file.test.json", json);
    return cli::config_tokens(f.path());
}

/// The message of the config_error that reading `json` throws ("" when nothing is thrown).
std::string error_of(std::string_view json, std::string& path) {
    const temp_file f("floe_config_file_bad.test.json", json);
    path = f.path();
    try {
        (void)cli::config_tokens(f.path());
    } catch (const cli::config_error& e) {
        return e.what();
    }
    return "";
}

bool contains(std::string_view text, std::string_view part) { return text.find(part) != std::string_view::npos; }

double parse_double(std::string_view token) {
    double v = 0;
    const auto [end, ec] = std::from_chars(token.data(), token.data() + token.size(), v);
    REQUIRE(ec == std::errc());
    REQUIRE(end == token.data() + token.size());
    return v;
}

} // namespace

TEST_SUITE("examples") {

TEST_CASE("config file: numbers strings and booleans as tokens") {
    const auto t = tokens_of(R"({"d": 0.01, "dim": 3, "threads": 18446744073709551615, "dt": "auto",
                                 "json": true, "quiet": false, "lambda-r": -2, "E-b": 1e9})");
    // keys come out in sorted order
    const std::vector<std::string> expected{"--E-b", "1000000000", "--d", "0.01", "--dim", "3", "--dt", "auto",
                                            "--json", "1", "--lambda-r", "-2", "--quiet", "0", "--threads",
                                            "18446744073709551615"};
    CHECK(t == expected);
}

TEST_CASE("config file: a double reads back to the same bits") {
    for (const double x : {0.1, 1.0 / 3.0, 2e-6, -6.02214076e23, 5e-324, 1.7976931348623157e308}) {
        CAPTURE(x);
        const auto t = tokens_of(fmt::format(R"({{"d": {:.17g}}})", x));
        REQUIRE(t.size() == 2);
        CHECK(t[0] == "--d");
        const double back = parse_double(t[1]);
        CHECK(back == x);
    }
    CHECK(tokens_of(R"({"speed": 0.1})") == std::vector<std::string>{"--speed", "0.1"});
    // JSON's -0 is an integer; -0.0 a double that keeps its sign
    CHECK(tokens_of(R"({"d": -0.0})") == std::vector<std::string>{"--d", "-0"});
}

TEST_CASE("config file: an empty string and an empty object") {
    CHECK(tokens_of(R"({"csv": ""})") == std::vector<std::string>{"--csv", ""});
    CHECK(tokens_of(" {}\n").empty());
}

TEST_CASE("config file: --config sets the options and the command line overrides them") {
    const temp_file f("floe_config_file_cli.test.json",
                      R"({"d": 0.02, "E-b": 2.5e9, "dt": "auto", "csv": "", "json": true, "quiet": false,
                          "force-dt": true, "speed": 0.1})");
    std::vector<std::string> args{"three_point_bending", "--speed", "0.003", "--config", f.path()};
    std::vector<char*> argv;
    for (auto& s : args) argv.push_back(s.data());
    cli::options o(floe::scene::test_kind::bending);
    o.parse(int(argv.size()), argv.data());
    CHECK(o.num("d") == 0.02);
    CHECK(o.num("E-b") == 2.5e9);
    CHECK(o.str("dt") == "auto");
    CHECK(o.str("csv").empty());
    CHECK(o.flag("json"));
    CHECK_FALSE(o.flag("quiet"));
    CHECK(o.flag("force-dt"));
    CHECK(o.num("speed") == 0.003);
}

TEST_CASE("config file: errors name the file") {
    std::string path;
    SUBCASE("missing file") {
        path = (std::filesystem::temp_directory_path() / "floe_no_such_config.json").string();
        std::filesystem::remove(path);
        CHECK_THROWS_WITH_AS((void)cli::config_tokens(path), ("cannot read config file " + path).c_str(),
                             cli::config_error);
    }
    SUBCASE("a directory") {
        path = std::filesystem::temp_directory_path().string();
        CHECK_THROWS_AS((void)cli::config_tokens(path), cli::config_error);
    }
    SUBCASE("invalid JSON, with the byte") {
        // the '3' where ':' belongs is byte 20, counted from 1
        const std::string e = error_of("{\"d\": 0.01,\n \"dim\" 3}", path);
        CHECK(contains(e, path));
        CHECK(contains(e, "is not valid JSON (byte 20)"));
        CHECK(contains(e, "line 2"));
        CHECK_FALSE(contains(e, "\n"));
        CHECK_FALSE(contains(e, "[json.exception"));
    }
    SUBCASE("an empty file") { CHECK(contains(error_of("", path), "is not valid JSON")); }
    SUBCASE("not an object") {
        CHECK(contains(error_of(R"([{"d": 0.01}])", path), "must hold one JSON object"));
        CHECK(contains(error_of(R"([{"d": 0.01}])", path), "not an array"));
        CHECK(contains(error_of("0.01", path), "not a number"));
        CHECK(contains(error_of(R"("d")", path), "not a string"));
    }
    SUBCASE("bad value types") {
        CHECK(contains(error_of(R"({"d": null})", path), "\"d\" is null"));
        CHECK(contains(error_of(R"({"d": [0.01]})", path), "\"d\" is an array"));
        CHECK(contains(error_of(R"({"sigma-b": {"value": 1e6}})", path), "\"sigma-b\" is an object"));
        const std::string e = error_of(R"({"d": null})", path); // path is set by the call
        CHECK(contains(e, path));
    }
    SUBCASE("a repeated key") { CHECK(contains(error_of(R"({"d": 0.01, "d": 0.02})", path), "\"d\" appears twice")); }
    SUBCASE("not an option name") {
        CHECK(contains(error_of(R"({"--d": 0.01})", path), "is not an option name"));
        CHECK(contains(error_of(R"({"d=1": 0.01})", path), "is not an option name"));
        CHECK(contains(error_of(R"({"": 0.01})", path), "is not an option name"));
    }
}

}
