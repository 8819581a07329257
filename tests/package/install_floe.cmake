# Configure a copy of floe with the options a package test needs and install
# it into a prefix of its own; any failure fails the test.
#
#   cmake -DFLOE_SOURCE_DIR=<floe> -DBINARY_DIR=<scratch build dir>
#         -DPREFIX=<install prefix> [-DFLOE_OPENMP=ON] [-DCMAKE_GENERATOR=...]
#         [-D<forwarded var>=...] -P install_floe.cmake
#
# Only the library and its install rules are configured: floe is header-only,
# so nothing is built before the install.

foreach(var IN ITEMS FLOE_SOURCE_DIR BINARY_DIR PREFIX)
  if(NOT DEFINED ${var})
    message(FATAL_ERROR "install_floe.cmake: ${var} is not set")
  endif()
endforeach()

set(floe_forwarded_vars
  CMAKE_MAKE_PROGRAM CMAKE_CXX_COMPILER CMAKE_CXX_FLAGS CMAKE_BUILD_TYPE
  FLOE_OPENMP Eigen3_DIR fmt_DIR)

function(floe_run step)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE result COMMAND_ECHO STDOUT)
  if(NOT result EQUAL 0)
    message(FATAL_ERROR "floe ${step} failed: ${result}")
  endif()
endfunction()

# Fresh each run, so neither a stale cache nor files no longer installed can
# hide problems.
file(REMOVE_RECURSE "${BINARY_DIR}" "${PREFIX}")

set(configure_args -S "${FLOE_SOURCE_DIR}" -B "${BINARY_DIR}"
  -DFLOE_INSTALL=ON -DFLOE_BUILD_TESTS=OFF -DFLOE_BUILD_EXAMPLES=OFF
  -DFLOE_BUILD_BENCH=OFF -DFLOE_BUILD_DOCS=OFF)
if(CMAKE_GENERATOR)
  list(APPEND configure_args -G "${CMAKE_GENERATOR}")
endif()
foreach(var IN LISTS floe_forwarded_vars)
  if(DEFINED ${var} AND NOT "${${var}}" STREQUAL "")
    list(APPEND configure_args "-D${var}=${${var}}")
  endif()
endforeach()
floe_run(configure "${CMAKE_COMMAND}" ${configure_args})

set(install_args --install "${BINARY_DIR}" --prefix "${PREFIX}")
if(CMAKE_BUILD_TYPE)
  list(APPEND install_args --config "${CMAKE_BUILD_TYPE}")
endif()
floe_run(install "${CMAKE_COMMAND}" ${install_args})
