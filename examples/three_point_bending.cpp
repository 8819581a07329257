// SPDX-License-Identifier: MIT
// Three-point bending of a bonded ice beam (the ice-beam paper, section 3.1): a 700 x 70 mm beam
// of hexagonally packed disks, supports 500 mm apart, a pin at mid-span moving down at
// 2 mm/s. Prints P_max, the flexural strength sigma_f = 3 P l / (2 b h^2) and the simulated
// Young's modulus E_s; `--json` prints them as one JSON object, `--csv FILE` writes the curve.
// All options and their defaults (paper Table 1): three_point_bending --help
#include "common/specimen_cli.hpp"

int main(int argc, char** argv) { return cli::main(argc, argv, floe::scene::test_kind::bending); }
