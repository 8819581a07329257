// SPDX-License-Identifier: MIT
/// @file
/// A flat JSON object written in insertion order (the examples' `--json` summary). Non-finite
/// numbers become null, as JSON has no NaN.
#pragma once

#include <fmt/format.h>

#include <cmath>
#include <concepts>
#include <cstdint>
#include <string>
#include <string_view>

namespace floe::io {

class json_object {
public:
    json_object& add(std::string_view key, double v) {
        return raw(key, std::isfinite(v) ? fmt::format("{:.9g}", v) : std::string("null"));
    }
    json_object& add(std::string_view key, bool v) { return raw(key, v ? "true" : "false"); }
    template <std::integral I>
        requires(!std::same_as<I, bool>)
    json_object& add(std::string_view key, I v) {
        return raw(key, fmt::format("{}", v));
    }
    json_object& add(std::string_view key, std::string_view v) { return raw(key, quote(v)); }
    json_object& add(std::string_view key, const char* v) { return add(key, std::string_view(v)); }
    /// Adds an already-serialised JSON value (a nested object).
    json_object& raw(std::string_view key, std::string_view json) {
        body_ += body_.empty() ? "" : ", ";
        body_ += quote(key);
        body_ += ": ";
        body_ += json;
        return *this;
    }
    [[nodiscard]] std::string str() const { return "{" + body_ + "}"; }

    [[nodiscard]] static std::string quote(std::string_view s) {
        std::string out = "\"";
        for (char c : s) {
            switch (c) {
            case '"': out += "\\\""; break;
            case '\\': out += "\\\\"; break;
            case '\n': out += "\\n"; break;
            case '\t': out += "\\t"; break;
            default:
                if (static_cast<unsigned char>(c) < 0x20) out += fmt::format("\\u{:04x}", int(c));
                else out += c;
            }
        }
        return out + "\"";
    }

private:
    std::string body_;
};

} // namespace floe::io
