// SPDX-License-Identifier: MIT
// `--config FILE` for the specimen examples: a JSON object whose keys are option names as on the
// command line without "--", e.g.
//   {"d": 0.005, "E-b": 1e9, "dt": "auto", "speed": 0.002, "csv": "curve.csv", "quiet": true}
// turned into command-line tokens for cli::options::parse. Numbers keep every bit (a double is
// written in its shortest form that reads back to the same value, an integer as an integer),
// strings are taken as they are, true/false become "1"/"0". Whether a key is an option is not
// checked here: the option parser reports an unknown one.
#pragma once

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <set>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace cli {

/// A config file that cannot be read or does not hold a flat JSON object of option values. An
/// invalid_argument, so that it ends like any other bad input (guarded_main.hpp: exit code 2).
struct config_error : std::invalid_argument {
    using std::invalid_argument::invalid_argument;
};

namespace detail {

/// One option value as its command-line text; throws config_error for null, arrays and objects.
inline std::string config_value(const std::string& path, const std::string& key, const nlohmann::json& v) {
    using t = nlohmann::json::value_t;
    switch (v.type()) {
    case t::boolean: return v.get<bool>() ? "1" : "0";
    case t::number_integer: return fmt::format("{}", v.get<std::int64_t>());
    case t::number_unsigned: return fmt::format("{}", v.get<std::uint64_t>());
    // fmt's default for a double is the shortest text that parses back to the same bits
    case t::number_float: return fmt::format("{}", v.get<double>());
    case t::string: return v.get<std::string>();
    default:
        throw config_error(fmt::format("config file {}: \"{}\" is {}{}; give a number, a string or true/false", path,
                                       key, v.is_null() ? "" : "an ", v.type_name()));
    }
}

} // namespace detail

/// The options of a JSON config file as command-line tokens ("--key", "value", ...): two tokens
/// per entry, also for flags and for an empty string. Throws config_error with a one-line
/// message naming the file when it cannot be read, is not valid JSON, is not one object, repeats
/// a key, or holds a value that is not a number, a string or a boolean.
inline std::vector<std::string> config_tokens(const std::string& path) {
    std::error_code ec;
    if (std::filesystem::is_directory(path, ec)) throw config_error(fmt::format("config file {} is a directory", path));
    std::ifstream in(path, std::ios::binary);
    if (!in) throw config_error(fmt::format("cannot read config file {}", path));
    const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    if (in.bad()) throw config_error(fmt::format("cannot read config file {}", path));
    // an editor's UTF-16 or UTF-32 (byte-order mark first): JSON files are UTF-8 (RFC 8259)
    for (const std::string_view mark : {std::string_view("\x00\x00\xFE\xFF", 4), std::string_view("\xFF\xFE\x00\x00", 4),
                                        std::string_view("\xFE\xFF"), std::string_view("\xFF\xFE")})
        if (std::string_view(text).starts_with(mark))
            throw config_error(fmt::format("config file {} is UTF-{} (it starts with a byte-order mark); save it as UTF-8",
                                           path, mark.size() == 4 ? 32 : 16));

    // The parsed object would keep the last of two equal keys without a word; a repeated option
    // in a file is more likely a slip than an override.
    std::set<std::string> seen;
    const auto no_repeats = [&](int depth, nlohmann::json::parse_event_t event, nlohmann::json& parsed) {
        if (depth == 1 && event == nlohmann::json::parse_event_t::key && !seen.insert(parsed.get<std::string>()).second)
            throw config_error(fmt::format("config file {}: \"{}\" appears twice", path, parsed.get<std::string>()));
        return true;
    };
    nlohmann::json j;
    try {
        j = nlohmann::json::parse(text, no_repeats);
    } catch (const nlohmann::json::parse_error& e) {
        // what() is "[json.exception.parse_error.101] parse error at line 2, column 7: ..."
        std::string_view what = e.what();
        if (const auto close = what.find("] "); close != std::string_view::npos) what.remove_prefix(close + 2);
        throw config_error(fmt::format("config file {} is not valid JSON (byte {}): {}", path, e.byte, what));
    }
    if (!j.is_object())
        throw config_error(fmt::format("config file {} must hold one JSON object {{\"option\": value, ...}}, not {} {}",
                                       path, j.is_array() ? "an" : "a", j.type_name()));

    std::vector<std::string> tokens;
    for (const auto& [key, v] : j.items()) {
        if (key.empty() || key.find('=') != std::string::npos || key.starts_with('-'))
            throw config_error(fmt::format("config file {}: \"{}\" is not an option name (write \"d\" for --d)", path, key));
        tokens.push_back("--" + key);
        tokens.push_back(detail::config_value(path, key, v));
    }
    return tokens;
}

} // namespace cli
