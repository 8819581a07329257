cmake_minimum_required(VERSION 3.25)

project(floe
  VERSION 0.1.0
  DESCRIPTION "Header-only bonded-particle DEM library"
  LANGUAGES CXX)

# include/floe/version.hpp must carry the version given to project() above, in
# its three numbers and in version_string: a release cannot ship headers that
# report another version than its package files.
file(STRINGS "${PROJECT_SOURCE_DIR}/include/floe/version.hpp" floe_version_lines
  REGEX "^inline constexpr .* version_(major|minor|patch|string) = ")
set(floe_header_version "")
foreach(part IN ITEMS major minor patch)
  string(REGEX MATCH "version_${part} = ([0-9]+)" floe_match "${floe_version_lines}")
  list(APPEND floe_header_version "${CMAKE_MATCH_1}")
endforeach()
list(JOIN floe_header_version "." floe_header_version)
string(REGEX MATCH "version_string = \"([^\"]*)\"" floe_match "${floe_version_lines}")
if(NOT floe_header_version STREQUAL PROJECT_VERSION OR NOT CMAKE_MATCH_1 STREQUAL PROJECT_VERSION)
  message(FATAL_ERROR "include/floe/version.hpp says ${floe_header_version} (version_string "
    "\"${CMAKE_MATCH_1}\") but project(floe VERSION ${PROJECT_VERSION}); update one to match the other")
endif()
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS
  "${PROJECT_SOURCE_DIR}/include/floe/version.hpp")

# Developer targets and install rules default to ON only for a top-level
# build, so a parent project that uses add_subdirectory() gets just the
# library target unless it asks for more.
option(FLOE_BUILD_TESTS "Build the floe test suite" ${PROJECT_IS_TOP_LEVEL})
option(FLOE_BUILD_EXAMPLES "Build the floe examples" ${PROJECT_IS_TOP_LEVEL})
option(FLOE_BUILD_TOOLS "Build the documentation generators in tools/ (studies, validation report, renderers)" ${PROJECT_IS_TOP_LEVEL})
option(FLOE_BUILD_BENCH "Build the floe benchmarks" ${PROJECT_IS_TOP_LEVEL})
option(FLOE_INSTALL "Generate the floe install and package rules" ${PROJECT_IS_TOP_LEVEL})
option(FLOE_BUILD_DOCS "Add the docs target (Doxygen API reference), when Doxygen is found" ${PROJECT_IS_TOP_LEVEL})
option(FLOE_OPENMP "Link floe::floe against OpenMP, so simulations can run on several threads" OFF)
option(FLOE_DEV_OPENMP "Use OpenMP (when found) in floe's own tests, examples and benchmarks" ON)
option(FLOE_WARNINGS_AS_ERRORS "Treat warnings as errors in floe's own tests, examples and benchmarks" OFF)
option(FLOE_MPI "Define floe::mpi (the MPI domain decomposition, include/floe/mpi/) and build its tests; needs an MPI library" OFF)

# Needed for CMAKE_INSTALL_INCLUDEDIR in the install interface below.
include(GNUInstallDirs)

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
# fmt is for floe::io alone: floe's own tests, examples, tools and benchmarks
# need it, a parent project that links only floe::core does not.
if(FLOE_BUILD_TESTS OR FLOE_BUILD_EXAMPLES OR FLOE_BUILD_TOOLS OR FLOE_BUILD_BENCH)
  find_package(fmt REQUIRED)
else()
  find_package(fmt QUIET)
endif()

# --- The library -------------------------------------------------------------
# Three INTERFACE targets, installed/exported under the same names as the
# aliases used in-tree:
#   floe::core  everything but io/, needs Eigen3 alone
#   floe::io    adds io/ (CSV, JSON, VTK output), which needs fmt
#   floe::floe  both, for code that does not care
add_library(floe_core INTERFACE)
add_library(floe::core ALIAS floe_core)
set_target_properties(floe_core PROPERTIES EXPORT_NAME core)
target_include_directories(floe_core INTERFACE
  "$<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>"
  "$<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>")
target_compile_features(floe_core INTERFACE cxx_std_20)
target_link_libraries(floe_core INTERFACE Eigen3::Eigen)
# Threads are opt-in for consumers: the headers use OpenMP only where the
# including translation unit is compiled with it (_OPENMP).
if(FLOE_OPENMP)
  find_package(OpenMP REQUIRED COMPONENTS CXX)
  target_link_libraries(floe_core INTERFACE OpenMP::OpenMP_CXX)
endif()

# Defined even when fmt was not found, so that a parent project which links
# floe::io without fmt gets CMake's "fmt::fmt not found" rather than a missing
# floe target; nothing links it otherwise.
add_library(floe_io INTERFACE)
add_library(floe::io ALIAS floe_io)
set_target_properties(floe_io PROPERTIES EXPORT_NAME io)
target_link_libraries(floe_io INTERFACE floe_core fmt::fmt)

add_library(floe_floe INTERFACE)
add_library(floe::floe ALIAS floe_floe)
set_target_properties(floe_floe PROPERTIES EXPORT_NAME floe)
target_link_libraries(floe_floe INTERFACE floe_core floe_io)

# floe::mpi: the MPI layer (include/floe/mpi/) on top of floe::core, linking
# MPI's C library (MPI::MPI_CXX: the C API from C++; floe uses no C++ bindings).
# Defined only with FLOE_MPI=ON, so a build without MPI changes in nothing.
if(FLOE_MPI)
  find_package(MPI REQUIRED COMPONENTS CXX)
  add_library(floe_mpi INTERFACE)
  add_library(floe::mpi ALIAS floe_mpi)
  set_target_properties(floe_mpi PROPERTIES EXPORT_NAME mpi)
  target_link_libraries(floe_mpi INTERFACE floe_core MPI::MPI_CXX)
  message(STATUS "floe: MPI ${MPI_CXX_VERSION} (${MPIEXEC_EXECUTABLE}); floe::mpi and its tests")
endif()

# --- SIMD level --------------------------------------------------------------
# FLOE_SIMD (auto, sse2, avx2, avx512; cmake/simd.cmake) picks the target
# flags of floe's own programs. floe::floe and floe::core add none: a consumer
# compiles for whatever its own flags say. floe::native is the opt-in for
# consumers: it adds the flags of the level this build chose (installed with
# them, so an installed floe::native keeps the level of the machine floe was
# configured on). Link it beside floe::floe.
include(cmake/simd.cmake)
add_library(floe_native INTERFACE)
add_library(floe::native ALIAS floe_native)
set_target_properties(floe_native PROPERTIES EXPORT_NAME native)
target_compile_options(floe_native INTERFACE ${FLOE_SIMD_FLAGS})

# --- Warnings for floe's own translation units -----------------------------
# Kept off floe::floe so consumers never inherit our warning flags; this target
# is not installed or exported.
if(FLOE_BUILD_TESTS OR FLOE_BUILD_EXAMPLES OR FLOE_BUILD_TOOLS OR FLOE_BUILD_BENCH)
  add_library(floe_warnings INTERFACE)
  if(MSVC)
    target_compile_options(floe_warnings INTERFACE /W4)
    if(FLOE_WARNINGS_AS_ERRORS)
      target_compile_options(floe_warnings INTERFACE /WX)
    endif()
  else()
    target_compile_options(floe_warnings INTERFACE -Wall -Wextra -Wpedantic)
    if(FLOE_WARNINGS_AS_ERRORS)
      target_compile_options(floe_warnings INTERFACE -Werror)
    endif()
  endif()
endif()

# OpenMP for floe's own executables (examples, tests, benchmarks): on by
# default, so the examples run on every core; FLOE_DEV_OPENMP=OFF builds them
# single-threaded.
if(FLOE_BUILD_TESTS OR FLOE_BUILD_EXAMPLES OR FLOE_BUILD_TOOLS OR FLOE_BUILD_BENCH)
  add_library(floe_dev_openmp INTERFACE)
  if(FLOE_DEV_OPENMP)
    find_package(OpenMP COMPONENTS CXX)
    if(OpenMP_CXX_FOUND)
      target_link_libraries(floe_dev_openmp INTERFACE OpenMP::OpenMP_CXX)
    else()
      message(STATUS "floe: OpenMP not found; examples, tests and benchmarks run on one thread")
    endif()
  endif()
endif()

# The SIMD flags for floe's own executables (examples, tools, tests,
# benchmarks): those of floe::native. Not installed or exported.
if(FLOE_BUILD_TESTS OR FLOE_BUILD_EXAMPLES OR FLOE_BUILD_TOOLS OR FLOE_BUILD_BENCH)
  add_library(floe_dev_simd INTERFACE)
  target_link_libraries(floe_dev_simd INTERFACE floe_native)
  # GCC 12's AVX-512 headers start masked intrinsics (_mm512_sqrt_pd, ...) from
  # an undefined register, and -Wall reports that as (maybe) uninitialised
  # wherever they are inlined, dozens of times per translation unit. Silenced
  # at that level and compiler only; the sse2 and avx2 builds keep the warnings.
  if(FLOE_SIMD_LEVEL STREQUAL "avx512" AND CMAKE_CXX_COMPILER_ID STREQUAL "GNU"
     AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
    target_compile_options(floe_dev_simd INTERFACE -Wno-uninitialized -Wno-maybe-uninitialized)
  endif()
endif()

# --- Install / package -------------------------------------------------------
if(FLOE_INSTALL)
  include(cmake/install-rules.cmake)
endif()

# --- Developer subdirectories ------------------------------------------------
# enable_testing() must run in this directory for ctest to see tests added in
# tests/ and bench/ (bench.smoke).
if(FLOE_BUILD_TESTS)
  enable_testing()
  if(EXISTS "${PROJECT_SOURCE_DIR}/tests/CMakeLists.txt")
    add_subdirectory(tests)
  endif()
endif()

if(FLOE_BUILD_EXAMPLES AND EXISTS "${PROJECT_SOURCE_DIR}/examples/CMakeLists.txt")
  add_subdirectory(examples)
endif()

if(FLOE_BUILD_TOOLS AND EXISTS "${PROJECT_SOURCE_DIR}/tools/CMakeLists.txt")
  add_subdirectory(tools)
endif()

if(FLOE_BUILD_BENCH AND EXISTS "${PROJECT_SOURCE_DIR}/bench/CMakeLists.txt")
  add_subdirectory(bench)
endif()

# --- API reference ------------------------------------------------------------
# `cmake --build <build> --target docs` runs Doxygen over the public headers
# (docs/Doxyfile.in) into <build>/docs/api/html. Not part of ALL; a doc comment
# that Doxygen warns about fails the target, and ctest's docs.build runs it.
if(FLOE_BUILD_DOCS)
  find_package(Doxygen)
  if(DOXYGEN_FOUND)
    set(FLOE_DOCS_DIR "${PROJECT_BINARY_DIR}/docs/api")
    configure_file(docs/Doxyfile.in "${PROJECT_BINARY_DIR}/docs/Doxyfile" @ONLY)
    add_custom_target(docs
      # from scratch, so pages of removed entities do not linger
      COMMAND "${CMAKE_COMMAND}" -E rm -rf "${FLOE_DOCS_DIR}"
      COMMAND "${CMAKE_COMMAND}" -E make_directory "${FLOE_DOCS_DIR}"
      COMMAND Doxygen::doxygen "${PROJECT_BINARY_DIR}/docs/Doxyfile"
      WORKING_DIRECTORY "${PROJECT_BINARY_DIR}/docs"
      COMMENT "Doxygen: API reference in ${FLOE_DOCS_DIR}/html"
      VERBATIM)
    if(FLOE_BUILD_TESTS)
      add_test(NAME docs.build
        COMMAND "${CMAKE_COMMAND}" --build "${PROJECT_BINARY_DIR}" --target docs --config "$<CONFIG>")
      set_tests_properties(docs.build PROPERTIES LABELS docs)
    endif()
  else()
    message(STATUS "floe: Doxygen not found; no docs target")
  endif()
endif()
