find_package(doctest 2.4 REQUIRED)
# For tests/examples/: the examples' --config reader (examples/common/config_file.hpp).
find_package(nlohmann_json 3 REQUIRED)
# doctestConfig.cmake appends its own directory to CMAKE_MODULE_PATH, which is
# what lets include(doctest) find doctest.cmake (doctest_discover_tests).
include(doctest)

# --- Unit tests: one executable, one ctest entry per TEST_CASE ------------------
# *.test.cpp anywhere below tests/ (except the standalone consumer projects in
# package/), plus every source in static/: compile-only checks
# (static_assert, concepts) that fail the build rather than a test.
file(GLOB_RECURSE floe_test_sources
  RELATIVE "${CMAKE_CURRENT_SOURCE_DIR}"
  CONFIGURE_DEPENDS
  "${CMAKE_CURRENT_SOURCE_DIR}/*.test.cpp"
  "${CMAKE_CURRENT_SOURCE_DIR}/static/*.cpp")
list(FILTER floe_test_sources EXCLUDE REGEX "^package/")
list(REMOVE_DUPLICATES floe_test_sources)

if(floe_test_sources)
  add_library(floe_doctest_main OBJECT main.cpp)
  target_compile_features(floe_doctest_main PRIVATE cxx_std_20)
  target_link_libraries(floe_doctest_main PRIVATE doctest::doctest floe_warnings floe_dev_simd)

  add_executable(floe_tests ${floe_test_sources})
  # The layout of the simulation as a translation unit without OpenMP sees it, which
  # sim/layout.test.cpp compares with its own.
  target_sources(floe_tests PRIVATE sim/no_openmp.cpp)
  if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
    set_source_files_properties(sim/no_openmp.cpp PROPERTIES COMPILE_OPTIONS "-fno-openmp")
  endif()
  target_link_libraries(floe_tests PRIVATE
    floe_doctest_main floe::floe doctest::doctest floe_warnings floe_dev_openmp floe_dev_simd
    nlohmann_json::nlohmann_json)

  # Discovery runs floe_tests --list-test-cases after each build. ADD_LABELS
  # (supported by doctest.cmake since 2.4.7, present in Debian's 2.4.9) then
  # runs floe_tests --test-case=<name> --list-test-suites per test case and
  # turns the TEST_SUITE name into a ctest LABEL, so
  # TEST_SUITE("validation") tests are selected with `ctest -L validation`.
  # Because the name is reused as a doctest filter, TEST_CASE names must not
  # contain ',', '*', '?' or ';', and should be unique across suites.
  doctest_discover_tests(floe_tests ADD_LABELS 1
    # A case that cannot run in this build (FLOE_TEST_SKIP_UNLESS in
    # support/test_support.hpp: no OpenMP) prints "floe_test: skipped:" and is
    # reported skipped, not passed. Passive OpenMP waits: threads that spin at
    # the step's barriers stall each other for whole time slices when ctest -j
    # or other work shares the cores (seconds instead of a tenth of one).
    PROPERTIES SKIP_REGULAR_EXPRESSION "floe_test: skipped:"
               ENVIRONMENT "OMP_WAIT_POLICY=passive")
else()
  message(STATUS "floe: no test sources under tests/; floe_tests not built")
endif()

# --- MPI tests (FLOE_MPI): one executable of the mpi/*.mpi.cpp cases, run by
# mpiexec on 1 to 4 ranks, each rank count one ctest entry (label mpi). As
# root, OpenMPI needs OMPI_ALLOW_RUN_AS_ROOT*; on a two-core machine 3 and 4
# ranks need --oversubscribe (OpenMPI's flag, added only for OpenMPI), and
# waiting ranks must yield their core (OMPI_MCA_mpi_yield_when_idle=1): busy
# polling ranks on shared cores took the 4-rank bending test from 3 s to 560 s.
# Each entry has a timeout: a rank left waiting in a collective call fails
# the test instead of hanging it.
if(FLOE_MPI)
  file(GLOB floe_mpi_test_sources CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/mpi/*.mpi.cpp")
  add_executable(floe_mpi_tests mpi/main.cpp ${floe_mpi_test_sources})
  target_link_libraries(floe_mpi_tests PRIVATE floe::mpi doctest::doctest floe_warnings floe_dev_simd)
  set(floe_mpiexec_flags ${MPIEXEC_PREFLAGS})
  execute_process(COMMAND "${MPIEXEC_EXECUTABLE}" --version
    OUTPUT_VARIABLE floe_mpiexec_version ERROR_VARIABLE floe_mpiexec_version RESULT_VARIABLE floe_mpiexec_result)
  if(floe_mpiexec_result EQUAL 0 AND floe_mpiexec_version MATCHES "Open MPI|OpenRTE")
    list(APPEND floe_mpiexec_flags --oversubscribe)
  endif()
  foreach(ranks RANGE 1 4)
    add_test(NAME mpi.np${ranks}
      COMMAND "${MPIEXEC_EXECUTABLE}" ${MPIEXEC_NUMPROC_FLAG} ${ranks} ${floe_mpiexec_flags}
              "$<TARGET_FILE:floe_mpi_tests>" ${MPIEXEC_POSTFLAGS})
    set_tests_properties(mpi.np${ranks} PROPERTIES
      LABELS mpi
      TIMEOUT 300
      ENVIRONMENT "OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1;OMPI_MCA_mpi_yield_when_idle=1;OMP_WAIT_POLICY=passive")
  endforeach()
endif()

# --- Package tests: floe consumed through install + find_package, and through
# add_subdirectory, by the small projects in package/ -------------------------
# The consumers are configured with the parent's generator, compiler, flags
# and build type, and with the same Eigen3/fmt packages.
set(floe_consumer_script "${CMAKE_CURRENT_SOURCE_DIR}/package/run_consumer.cmake")
set(floe_consumer_work "${CMAKE_CURRENT_BINARY_DIR}/package")
set(floe_package_prefix "${PROJECT_BINARY_DIR}/package-prefix")
set(floe_consumer_args
  "-DCMAKE_GENERATOR=${CMAKE_GENERATOR}"
  "-DCMAKE_MAKE_PROGRAM=${CMAKE_MAKE_PROGRAM}"
  "-DCMAKE_CXX_COMPILER=${CMAKE_CXX_COMPILER}"
  "-DCMAKE_CXX_FLAGS=${CMAKE_CXX_FLAGS}"
  "-DCMAKE_BUILD_TYPE=$<CONFIG>"
  "-DEigen3_DIR=${Eigen3_DIR}"
  "-Dfmt_DIR=${fmt_DIR}")
set(floe_package_tests "")

# floe_consumer_test(<name> <consumer dir> [FIXTURE <fixture>] [<-Dvar=value>...])
# adds package.<name>: run_consumer.cmake on package/<consumer dir>. The
# -D arguments come last, so they override floe_consumer_args ("-Dfmt_DIR="
# forwards no fmt_DIR).
function(floe_consumer_test name dir)
  cmake_parse_arguments(PARSE_ARGV 2 arg "" "FIXTURE" "")
  add_test(NAME package.${name}
    COMMAND "${CMAKE_COMMAND}"
            "-DSOURCE_DIR=${CMAKE_CURRENT_SOURCE_DIR}/package/${dir}"
            "-DBINARY_DIR=${floe_consumer_work}/${name}"
            ${floe_consumer_args}
            ${arg_UNPARSED_ARGUMENTS}
            -P "${floe_consumer_script}")
  if(arg_FIXTURE)
    set_tests_properties(package.${name} PROPERTIES FIXTURES_REQUIRED ${arg_FIXTURE})
  endif()
  set(floe_package_tests ${floe_package_tests} package.${name} PARENT_SCOPE)
endfunction()

if(FLOE_INSTALL)
  # A fresh prefix each run, so files no longer installed cannot linger.
  add_test(NAME package.clean
    COMMAND "${CMAKE_COMMAND}" -E rm -rf "${floe_package_prefix}")
  set_tests_properties(package.clean PROPERTIES
    FIXTURES_SETUP floe_package_clean)

  add_test(NAME package.install
    COMMAND "${CMAKE_COMMAND}" --install "${PROJECT_BINARY_DIR}"
            --prefix "${floe_package_prefix}" --config "$<CONFIG>")
  set_tests_properties(package.install PROPERTIES
    FIXTURES_REQUIRED floe_package_clean
    FIXTURES_SETUP floe_package_prefix)
  list(APPEND floe_package_tests package.clean package.install)

  # find_package(floe) and floe::floe, as before floe had components.
  floe_consumer_test(find_package find_package FIXTURE floe_package_prefix
    "-DCMAKE_PREFIX_PATH=${floe_package_prefix}")
  # find_package(floe COMPONENTS core) with fmt out of reach.
  floe_consumer_test(find_package_core core FIXTURE floe_package_prefix
    "-DCMAKE_PREFIX_PATH=${floe_package_prefix}" "-Dfmt_DIR=")
  # find_package(floe COMPONENTS io) writing a break log and a JSON summary.
  floe_consumer_test(find_package_io io FIXTURE floe_package_prefix
    "-DCMAKE_PREFIX_PATH=${floe_package_prefix}")
  # floe::native carries this build's SIMD level and flags; floe::floe adds none.
  floe_consumer_test(find_package_native native FIXTURE floe_package_prefix
    "-DCMAKE_PREFIX_PATH=${floe_package_prefix}" "-DFLOE_EXPECTED_SIMD=${FLOE_SIMD_LEVEL}")
  # find_package(floe COMPONENTS core mpi) and floe::mpi, run as a one-rank
  # singleton (as root in CI, which OpenMPI refuses without these).
  if(FLOE_MPI)
    floe_consumer_test(find_package_mpi mpi FIXTURE floe_package_prefix
      "-DCMAKE_PREFIX_PATH=${floe_package_prefix}")
    set_tests_properties(package.find_package_mpi PROPERTIES
      ENVIRONMENT "OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1" TIMEOUT 300)
  endif()
endif()

floe_consumer_test(add_subdirectory add_subdirectory
  "-DFLOE_SOURCE_DIR=${PROJECT_SOURCE_DIR}")
floe_consumer_test(add_subdirectory_core core
  "-DFLOE_SOURCE_DIR=${PROJECT_SOURCE_DIR}" "-Dfmt_DIR=")
floe_consumer_test(add_subdirectory_io io
  "-DFLOE_SOURCE_DIR=${PROJECT_SOURCE_DIR}")

# FetchContent on the local source tree; the consumer also checks that the
# headers report the version this project() declares.
floe_consumer_test(fetch_content fetch_content
  "-DFLOE_SOURCE_DIR=${PROJECT_SOURCE_DIR}"
  "-DFLOE_EXPECTED_VERSION=${PROJECT_VERSION}")

# A second copy of floe configured with FLOE_OPENMP=ON and installed into a
# prefix of its own, whatever this build's FLOE_OPENMP and FLOE_INSTALL: its
# floeConfig.cmake must find OpenMP for a consumer that runs on 2 threads.
find_package(OpenMP COMPONENTS CXX QUIET)
if(OpenMP_CXX_FOUND)
  set(floe_openmp_prefix "${PROJECT_BINARY_DIR}/package-prefix-openmp")
  add_test(NAME package.install_openmp
    COMMAND "${CMAKE_COMMAND}"
            "-DFLOE_SOURCE_DIR=${PROJECT_SOURCE_DIR}"
            "-DBINARY_DIR=${floe_consumer_work}/floe-openmp"
            "-DPREFIX=${floe_openmp_prefix}"
            -DFLOE_OPENMP=ON
            ${floe_consumer_args}
            -P "${CMAKE_CURRENT_SOURCE_DIR}/package/install_floe.cmake")
  set_tests_properties(package.install_openmp PROPERTIES
    FIXTURES_SETUP floe_package_openmp_prefix)
  list(APPEND floe_package_tests package.install_openmp)
  floe_consumer_test(find_package_openmp openmp FIXTURE floe_package_openmp_prefix
    "-DCMAKE_PREFIX_PATH=${floe_openmp_prefix}")
else()
  message(STATUS "floe: OpenMP not found; package.find_package_openmp skipped")
endif()

set_tests_properties(${floe_package_tests} PROPERTIES LABELS package)

# --- VTK output read back by VTK's own reader ---------------------------------
# floe_vtk_write (io/vtk_write.cpp) writes a small series and the values it
# expects; io/vtk_readback.py reads the files with vtkXMLPolyDataReader. The
# test needs a Python with the vtk module (Debian: python3-vtk9, for
# /usr/bin/python3; or FLOE_VTK_PYTHON); without one it is left out.
add_executable(floe_vtk_write io/vtk_write.cpp)
target_link_libraries(floe_vtk_write PRIVATE floe::floe floe_warnings floe_dev_simd)
set(FLOE_VTK_PYTHON "" CACHE FILEPATH "Python interpreter with the vtk module, for io.vtk_readback (empty: search)")
if(FLOE_VTK_PYTHON)
  set(floe_vtk_candidates "${FLOE_VTK_PYTHON}")
else()
  set(floe_vtk_candidates /usr/bin/python3)
  find_package(Python3 COMPONENTS Interpreter QUIET)
  if(Python3_Interpreter_FOUND)
    list(APPEND floe_vtk_candidates "${Python3_EXECUTABLE}")
  endif()
endif()
set(floe_vtk_python "")
foreach(candidate IN LISTS floe_vtk_candidates)
  if(NOT floe_vtk_python AND EXISTS "${candidate}")
    execute_process(COMMAND "${candidate}" -c "import vtk"
      RESULT_VARIABLE floe_vtk_import OUTPUT_QUIET ERROR_QUIET)
    if(floe_vtk_import EQUAL 0)
      set(floe_vtk_python "${candidate}")
    endif()
  endif()
endforeach()
if(floe_vtk_python)
  add_test(NAME io.vtk_readback
    COMMAND "${CMAKE_COMMAND}"
            "-DWRITER=$<TARGET_FILE:floe_vtk_write>"
            "-DPYTHON=${floe_vtk_python}"
            "-DSCRIPT=${CMAKE_CURRENT_SOURCE_DIR}/io/vtk_readback.py"
            "-DWORK=${CMAKE_CURRENT_BINARY_DIR}/io_vtk_readback"
            -P "${CMAKE_CURRENT_SOURCE_DIR}/io/vtk_readback.cmake")
  set_tests_properties(io.vtk_readback PROPERTIES LABELS io)
else()
  message(STATUS "floe: no Python with the vtk module (Debian: python3-vtk9); io.vtk_readback skipped")
endif()

# --- The compression example between flat platens --------------------------------
# uniaxial_compression --plates platen at d = 10 mm, 0.02 m/s (quasi-static, docs/validation.md):
# the JSON says which plates ran, and sigma_c / sigma_b, E_s from the gauge and from the platen
# travel lie in a band around what floe measures (4.639, 1.331 and 0.282; particle plates give
# 4.630, 1.331 and 0.158). The bands are +-4 % on the strength and the gauge modulus (compiler
# and platform differences in the timing of the breaks), +-10 % on the travel modulus, which
# the end particles' Hertz indentation sets.
if(FLOE_BUILD_EXAMPLES)
  set(floe_platen_args "--d,0.01,--speed,0.02,--sample,1e-5,--plates,platen,--threads,1,--json,--quiet")
  add_test(NAME example.uniaxial_compression.platen_band
    COMMAND "${CMAKE_COMMAND}" "-DPROGRAM=$<TARGET_FILE:floe_example_uniaxial_compression>"
            "-DARGS=${floe_platen_args}"
            "-DBANDS=sigma_c_over_sigma_b:4.45:4.83,E_s_over_E_b:1.28:1.38,E_s_tool:2.54e8:3.1e8,platen_mu:0.0149:0.0151"
            -P "${CMAKE_CURRENT_SOURCE_DIR}/examples/json_band.cmake")
  add_test(NAME example.uniaxial_compression.platen_json
    COMMAND "${CMAKE_COMMAND}" "-DPROGRAM=$<TARGET_FILE:floe_example_uniaxial_compression>"
            "-DARGS=--d,0.02,--speed,0.2,--max-travel,0.0005,--plates,platen,--json,--quiet" -DEXPECT=4
            "-DOUT_MATCH=\"plates\": \"platen\"" "-DOUT_NOT=\"tool_particles\": 1"
            -P "${CMAKE_CURRENT_SOURCE_DIR}/examples/expect_exit.cmake")
  add_test(NAME example.uniaxial_compression.bad_plates
    COMMAND "${CMAKE_COMMAND}" "-DPROGRAM=$<TARGET_FILE:floe_example_uniaxial_compression>"
            "-DARGS=--plates,steel" -DEXPECT=2 "-DMATCH=--plates must be 'particles' or 'platen'"
            -P "${CMAKE_CURRENT_SOURCE_DIR}/examples/expect_exit.cmake")
  set_tests_properties(example.uniaxial_compression.platen_band example.uniaxial_compression.platen_json
    example.uniaxial_compression.bad_plates PROPERTIES LABELS examples)
endif()
