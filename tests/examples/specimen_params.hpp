// SPDX-License-Identifier: MIT
/// @file
/// The run parameters a specimen example takes from a command line (examples/common/
/// specimen_cli.hpp): what the option tests parse.
#pragma once

#include "../../examples/common/specimen_cli.hpp"

#include <string>
#include <vector>

namespace floe_example_test {

/// `args` parsed as the example of test `kind` parses its command line.
inline run::params params_of(floe::scene::test_kind kind, std::vector<std::string> args) {
    args.insert(args.begin(), "example");
    std::vector<char*> argv;
    for (auto& s : args) argv.push_back(s.data());
    cli::options o(kind);
    o.parse(int(argv.size()), argv.data());
    return cli::to_params(o);
}

} // namespace floe_example_test
