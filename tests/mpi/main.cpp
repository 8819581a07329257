// SPDX-License-Identifier: MIT
// The doctest runner of the MPI tests: every rank runs every case (each case's collective calls
// in the same order on all ranks); rank 0 reports, the others print failures only, and the
// program fails on every rank when a case failed on any.
#define DOCTEST_CONFIG_IMPLEMENT
#include <doctest/doctest.h>

#include <floe/mpi/communicator.hpp>

int main(int argc, char** argv) {
    floe::mpi::environment env(argc, argv);
    const floe::mpi::communicator world;
    doctest::Context context(argc, argv);
    if (world.rank() != 0) context.setOption("minimal", true);
    const int failed = context.run();
    if (context.shouldExit()) return failed;
    return world.any(failed != 0) ? 1 : 0;
}
