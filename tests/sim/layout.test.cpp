// SPDX-License-Identifier: MIT
/// @file
/// One layout in every translation unit: the simulation and its thread scheduler have the same
/// size and alignment in this file, compiled with OpenMP, as in sim/no_openmp.cpp, compiled
/// without it. A data member that exists only under `#ifdef _OPENMP` would make two
/// translation units of one program disagree on where the members after it lie (an ODR
/// violation that no linker reports); this case shows it as a difference of sizes.
#include "layout.hpp"

#include <doctest/doctest.h>

TEST_SUITE("sim") {

TEST_CASE("sim layout: the simulation is laid out alike with and without OpenMP") {
    const auto here = floe_test::layout_here();
    const auto other = floe_test::layout_without_openmp();
    if (other.openmp == floe::sim::openmp_enabled)
        MESSAGE("both translation units have OpenMP " << (other.openmp ? "on" : "off")
                                                      << ": the comparison cannot tell a difference");
    CHECK(here.size_align == other.size_align);
}

} // TEST_SUITE
