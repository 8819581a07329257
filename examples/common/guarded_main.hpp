// SPDX-License-Identifier: MIT
// The examples' exit codes: 0 done, 2 bad input (one "error: ..." line, a checkpoint that cannot
// be resumed among them), 3 the run failed, 130 stopped by SIGINT or SIGTERM (specimen_cli.hpp).
#pragma once

#include <floe/core/error.hpp>
#include <floe/io/archive.hpp>

#include <fmt/format.h>

#include <cstdio>
#include <exception>
#include <stdexcept>

namespace cli {

/// Runs `body` and turns what it throws into an exit code and a one-line message.
template <class Body>
int guarded_main(Body&& body) {
    try {
        return body();
    } catch (const std::invalid_argument& e) { // floe::invalid_argument and usage errors
        fmt::print(stderr, "error: {}\n", e.what());
        return 2;
    } catch (const floe::io::checkpoint_error& e) { // a --restart file that cannot be used
        fmt::print(stderr, "error: {}\n", e.what());
        return 2;
    } catch (const floe::unstable_time_step& e) {
        fmt::print(stderr, "error: {} (--force-dt to run anyway)\n", e.what());
        return 2;
    } catch (const std::exception& e) {
        fmt::print(stderr, "error: the run failed: {}\n", e.what());
        return 3;
    }
}

} // namespace cli
