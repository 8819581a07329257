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
  target_link_libraries(floe_doctest_main PRIVATE doctest::doctest floe_warnings)

  add_executable(floe_tests ${floe_test_sources})
  target_link_libraries(floe_tests PRIVATE
    floe_doctest_main floe::floe doctest::doctest floe_warnings floe_dev_openmp
    nlohmann_json::nlohmann_json)

  # Discovery runs floe_tests --list-test-cases after each build. ADD_LABELS
  # (supported by doctest.cmake since 2.4.7, present in Debian's 2.4.9) then
  # runs floe_tests --test-case=<name> --list-test-suites per test case and
  # turns the TEST_SUITE name into a ctest LABEL, so
  # TEST_SUITE("validation") tests are selected with `ctest -L validation`.
  # Because the name is reused as a doctest filter, TEST_CASE names must not
  # contain ',', '*', '?' or ';', and should be unique across suites.
  doctest_discover_tests(floe_tests ADD_LABELS 1)
else()
  message(STATUS "floe: no test sources under tests/; floe_tests not built")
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

  add_test(NAME package.find_package
    COMMAND "${CMAKE_COMMAND}"
            "-DSOURCE_DIR=${CMAKE_CURRENT_SOURCE_DIR}/package/find_package"
            "-DBINARY_DIR=${floe_consumer_work}/find_package"
            "-DCMAKE_PREFIX_PATH=${floe_package_prefix}"
            ${floe_consumer_args}
            -P "${floe_consumer_script}")
  set_tests_properties(package.find_package PROPERTIES
    FIXTURES_REQUIRED floe_package_prefix)

  set_tests_properties(package.clean package.install package.find_package
    PROPERTIES LABELS package)
endif()

add_test(NAME package.add_subdirectory
  COMMAND "${CMAKE_COMMAND}"
          "-DSOURCE_DIR=${CMAKE_CURRENT_SOURCE_DIR}/package/add_subdirectory"
          "-DBINARY_DIR=${floe_consumer_work}/add_subdirectory"
          "-DFLOE_SOURCE_DIR=${PROJECT_SOURCE_DIR}"
          ${floe_consumer_args}
          -P "${floe_consumer_script}")
set_tests_properties(package.add_subdirectory PROPERTIES LABELS package)

# FetchContent on the local source tree; the consumer also checks that the
# headers report the version this project() declares.
add_test(NAME package.fetch_content
  COMMAND "${CMAKE_COMMAND}"
          "-DSOURCE_DIR=${CMAKE_CURRENT_SOURCE_DIR}/package/fetch_content"
          "-DBINARY_DIR=${floe_consumer_work}/fetch_content"
          "-DFLOE_SOURCE_DIR=${PROJECT_SOURCE_DIR}"
          "-DFLOE_EXPECTED_VERSION=${PROJECT_VERSION}"
          ${floe_consumer_args}
          -P "${floe_consumer_script}")
set_tests_properties(package.fetch_content PROPERTIES LABELS package)

# --- VTK output read back by VTK's own reader ---------------------------------
# floe_vtk_write (io/vtk_write.cpp) writes a small series and the values it
# expects; io/vtk_readback.py reads the files with vtkXMLPolyDataReader. The
# test needs a Python with the vtk module (Debian: python3-vtk9, for
# /usr/bin/python3; or FLOE_VTK_PYTHON); without one it is left out.
add_executable(floe_vtk_write io/vtk_write.cpp)
target_link_libraries(floe_vtk_write PRIVATE floe::floe floe_warnings)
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
