// SPDX-License-Identifier: MIT
/// @file
/// The layout of the simulation and its threaded part as a translation unit compiled without
/// OpenMP sees it (tests/CMakeLists.txt builds this file with -fno-openmp where the compiler
/// takes it), for sim/layout.test.cpp to compare with its own. Only sizes and alignments are
/// taken here: no member function is instantiated, so no function compiled without OpenMP can
/// stand in for the threaded one elsewhere in the test program.
#include "layout.hpp"

#include <floe/floe.hpp>

namespace floe_test {

layout_sizes layout_without_openmp() noexcept {
    layout_sizes s = layout_here();
#ifdef _OPENMP
    s.openmp = true;
#else
    s.openmp = false;
#endif
    return s;
}

} // namespace floe_test
