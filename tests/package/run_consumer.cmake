# Configure, build and run one consumer project; any failure fails the test.
#
#   cmake -DSOURCE_DIR=<consumer> -DBINARY_DIR=<scratch build dir>
#         [-DCMAKE_GENERATOR=...] [-D<forwarded var>=...] -P run_consumer.cmake
#
# The variables in floe_forwarded_vars are passed on to the consumer's
# configure step when they are defined.

foreach(var IN ITEMS SOURCE_DIR BINARY_DIR)
  if(NOT DEFINED ${var})
    message(FATAL_ERROR "run_consumer.cmake: ${var} is not set")
  endif()
endforeach()

set(floe_forwarded_vars
  CMAKE_MAKE_PROGRAM CMAKE_CXX_COMPILER CMAKE_CXX_FLAGS CMAKE_BUILD_TYPE
  CMAKE_PREFIX_PATH FLOE_SOURCE_DIR FLOE_EXPECTED_VERSION FLOE_EXPECTED_SIMD Eigen3_DIR fmt_DIR)

function(floe_run step)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE result COMMAND_ECHO STDOUT)
  if(NOT result EQUAL 0)
    message(FATAL_ERROR "consumer ${step} failed: ${result}")
  endif()
endfunction()

# Always start from an empty build tree so a stale cache cannot hide problems.
file(REMOVE_RECURSE "${BINARY_DIR}")

set(configure_args -S "${SOURCE_DIR}" -B "${BINARY_DIR}")
if(CMAKE_GENERATOR)
  list(APPEND configure_args -G "${CMAKE_GENERATOR}")
endif()
foreach(var IN LISTS floe_forwarded_vars)
  if(DEFINED ${var} AND NOT "${${var}}" STREQUAL "")
    list(APPEND configure_args "-D${var}=${${var}}")
  endif()
endforeach()
floe_run(configure "${CMAKE_COMMAND}" ${configure_args})

set(build_args --build "${BINARY_DIR}")
if(CMAKE_BUILD_TYPE)
  # Only matters for multi-config generators; harmless otherwise.
  list(APPEND build_args --config "${CMAKE_BUILD_TYPE}")
endif()
floe_run(build "${CMAKE_COMMAND}" ${build_args})

# Single-config generators put the executable in BINARY_DIR, multi-config ones
# in BINARY_DIR/<config>.
set(consumer "")
foreach(dir IN ITEMS "${BINARY_DIR}" "${BINARY_DIR}/${CMAKE_BUILD_TYPE}")
  foreach(name IN ITEMS floe_consumer floe_consumer.exe)
    if(NOT consumer AND EXISTS "${dir}/${name}" AND NOT IS_DIRECTORY "${dir}/${name}")
      set(consumer "${dir}/${name}")
    endif()
  endforeach()
endforeach()
if(NOT consumer)
  message(FATAL_ERROR "consumer executable floe_consumer not found under ${BINARY_DIR}")
endif()
floe_run(run "${consumer}")
