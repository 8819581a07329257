// SPDX-License-Identifier: MIT
// How an example starts under an MPI launcher (mpirun -np N, built with floe::mpi:
// FLOE_EXAMPLE_MPI): `cli::launch` starts MPI only in a process a launcher started, tells the
// rank and the rank count, refuses a launch a build without floe::mpi cannot spread, and
// silences every rank but 0 (docs/parallel.md, "The examples over the ranks").
#pragma once

#ifdef FLOE_EXAMPLE_MPI
#include <floe/mpi/communicator.hpp>
#endif

#include <fmt/format.h>

#include <cstdio>
#include <cstdlib>
#include <optional>

namespace cli {

/// The size of the MPI launch this process is one rank of, and its rank, from the launcher's
/// environment (OpenMPI's OMPI_COMM_WORLD_SIZE and _RANK, MPICH's and Intel MPI's PMI_SIZE and
/// PMI_RANK); 1 and 0 outside one.
inline long launch_value(const char* openmpi, const char* pmi, long otherwise) {
    for (const char* name : {openmpi, pmi})
        if (const char* v = std::getenv(name)) {
            char* end = nullptr;
            const long n = std::strtol(v, &end, 10);
            if (end != v && *end == '\0') return n;
        }
    return otherwise;
}

/// The MPI ranks a run is spread over (floe::mpi, FLOE_EXAMPLE_MPI; one without it or without
/// mpirun): rank 0 prints and writes, the others run silently. MPI is started only in a process
/// a launcher started (its environment says so), so a run without mpirun starts no MPI at all.
/// Built without floe::mpi, a process started as one of several ranks would run the whole test
/// alone and print it: `refused` says so.
struct launch {
    /// Whether a launcher (mpirun, mpiexec, srun) started this process.
    [[nodiscard]] static bool launched() { return launch_value("OMPI_COMM_WORLD_SIZE", "PMI_SIZE", 0) > 0; }
#ifdef FLOE_EXAMPLE_MPI
    launch(int& argc, char**& argv) {
        if (launched()) env.emplace(argc, argv);
    }
    std::optional<floe::mpi::environment> env;
    /// Whether MPI runs in this process.
    [[nodiscard]] bool mpi() const noexcept { return env.has_value(); }
    [[nodiscard]] int size() const { return mpi() ? floe::mpi::communicator{}.size() : 1; }
    [[nodiscard]] int rank() const { return mpi() ? floe::mpi::communicator{}.rank() : 0; }
    [[nodiscard]] static constexpr bool refused() noexcept { return false; }
#else
    launch(int&, char**&) {}
    [[nodiscard]] static constexpr bool mpi() noexcept { return false; }
    [[nodiscard]] static constexpr int size() noexcept { return 1; }
    [[nodiscard]] static int rank() { return int(launch_value("OMPI_COMM_WORLD_RANK", "PMI_RANK", 0)); }
    [[nodiscard]] static bool refused() { return launch_value("OMPI_COMM_WORLD_SIZE", "PMI_SIZE", 1) > 1; }
#endif
    /// Before the example `name` runs: refuses a launch it cannot spread (one error line from
    /// rank 0) and silences every rank but 0. Returns the exit code to stop with (2, or 3 when
    /// the output cannot be silenced), or 0 to go on.
    [[nodiscard]] int start(const char* name) const {
        if (refused()) {
            if (rank() == 0)
                fmt::print(stderr, "error: {} was built without floe::mpi (CMake FLOE_MPI=ON): run it without mpirun, "
                                   "with --threads for the cores\n",
                           name);
            return 2;
        }
        if (rank() != 0 && (!std::freopen("/dev/null", "w", stdout) || !std::freopen("/dev/null", "w", stderr))) return 3;
        return 0;
    }
};

} // namespace cli
