// SPDX-License-Identifier: MIT
// The examples' exit codes: 0 done, 2 bad input (one "error: ..." line, a checkpoint that cannot
// be resumed among them), 3 the run failed, 4 the specimen did not fail within the time or travel
// limit (specimen_report.hpp), 130 stopped by SIGINT or SIGTERM (specimen_cli.hpp).
#pragma once

#include <floe/core/error.hpp>
#include <floe/io/archive.hpp>

#include <fmt/format.h>

#include <cstdio>
#include <exception>
#include <stdexcept>
#include <string>
#include <string_view>

namespace cli {

/// `text` with every byte that is not printable UTF-8 written as \xHH (a control character, a
/// byte outside a valid UTF-8 sequence): an error line quotes file contents and paths, and must
/// stay one valid line of text whatever they hold.
[[nodiscard]] inline std::string printable(std::string_view text) {
    std::string out;
    const auto byte = [&](std::size_t k) { return static_cast<unsigned char>(text[k]); };
    for (std::size_t k = 0; k < text.size();) {
        const unsigned char c = byte(k);
        // the length of a well-formed sequence starting here (RFC 3629: no overlong forms, no
        // surrogates, nothing above U+10FFFF), 0 for none
        std::size_t n = 0;
        if (c >= 0x20 && c < 0x7f) n = 1;
        else if (c >= 0xc2 && c <= 0xdf) n = 2;
        else if (c >= 0xe0 && c <= 0xef) n = 3;
        else if (c >= 0xf0 && c <= 0xf4) n = 4;
        bool ok = n > 0 && k + n <= text.size();
        for (std::size_t q = 1; ok && q < n; ++q) ok = (byte(k + q) & 0xc0) == 0x80;
        if (ok && n == 3) {
            const unsigned char c1 = byte(k + 1);
            ok = !(c == 0xe0 && c1 < 0xa0) && !(c == 0xed && c1 >= 0xa0);
        }
        if (ok && n == 4) {
            const unsigned char c1 = byte(k + 1);
            ok = !(c == 0xf0 && c1 < 0x90) && !(c == 0xf4 && c1 >= 0x90);
        }
        if (ok) {
            out.append(text.substr(k, n));
            k += n;
        } else {
            out += fmt::format("\\x{:02X}", c);
            ++k;
        }
    }
    return out;
}

/// Runs `body` and turns what it throws into an exit code and a one-line message.
template <class Body>
int guarded_main(Body&& body) {
    try {
        return body();
    } catch (const std::invalid_argument& e) { // floe::invalid_argument and usage errors
        fmt::print(stderr, "error: {}\n", printable(e.what()));
        return 2;
    } catch (const floe::io::checkpoint_error& e) { // a --restart file that cannot be used
        fmt::print(stderr, "error: {}\n", printable(e.what()));
        return 2;
    } catch (const floe::unstable_time_step& e) {
        fmt::print(stderr, "error: {} (--force-dt to run anyway)\n", printable(e.what()));
        return 2;
    } catch (const std::exception& e) {
        fmt::print(stderr, "error: the run failed: {}\n", printable(e.what()));
        return 3;
    }
}

} // namespace cli
