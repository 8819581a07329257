// SPDX-License-Identifier: MIT
// Uniaxial compression of a bonded ice block (the ice-beam paper, section 3.1): a block 100 mm
// wide and 250 mm high of hexagonally packed disks between two plates, the bottom one fixed,
// the top one moving down at 2 mm/s. Prints P_max, the compressive strength sigma_c = P / (b h)
// and the simulated Young's modulus E_s from the stress-strain slope.
// All options and their defaults (paper Table 1): uniaxial_compression --help
#include "common/specimen_cli.hpp"

int main(int argc, char** argv) { return cli::main(argc, argv, floe::scene::test_kind::compression); }
