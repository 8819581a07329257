find_package(benchmark REQUIRED)

set(FLOE_BENCH_SMOKE_FILTER "." CACHE STRING
  "--benchmark_filter regex for the bench.smoke test")

file(GLOB floe_bench_sources CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/*.bench.cpp")
if(NOT floe_bench_sources)
  message(STATUS "floe: no bench/*.bench.cpp sources; floe_bench not built")
  return()
endif()

# All benchmarks in one binary; benchmark_main supplies main().
add_executable(floe_bench ${floe_bench_sources})
target_link_libraries(floe_bench PRIVATE
  floe::floe floe_warnings floe_dev_openmp floe_dev_simd benchmark::benchmark benchmark::benchmark_main)
set_target_properties(floe_bench PROPERTIES
  RUNTIME_OUTPUT_DIRECTORY "${PROJECT_BINARY_DIR}/bench")

# Runs each selected benchmark briefly, to catch crashes rather than measure.
# benchmark 1.7 takes --benchmark_min_time as plain seconds (1.8 adds "0.01s").
if(FLOE_BUILD_TESTS)
  add_test(NAME bench.smoke
    COMMAND floe_bench --benchmark_min_time=0.01
            "--benchmark_filter=${FLOE_BENCH_SMOKE_FILTER}")
  set_tests_properties(bench.smoke PROPERTIES LABELS bench)
endif()
add_subdirectory(peers)

# The distributed step's timing driver (FLOE_MPI): mpiexec -n N floe_mpi_step; docs/parallel.md.
if(FLOE_MPI)
  add_executable(floe_mpi_step mpi_step.cpp)
  target_link_libraries(floe_mpi_step PRIVATE floe::mpi floe::floe floe_warnings floe_dev_simd)
  set_target_properties(floe_mpi_step PROPERTIES RUNTIME_OUTPUT_DIRECTORY "${PROJECT_BINARY_DIR}/bench")
  if(FLOE_BUILD_TESTS)
    # two ranks print the line; a bad option (on one process, without mpiexec's own report of
    # a failed job) is one error line and exit code 2
    set(floe_mpi_step_flags "${MPIEXEC_NUMPROC_FLAG},2")
    execute_process(COMMAND "${MPIEXEC_EXECUTABLE}" --version OUTPUT_VARIABLE floe_mpiexec_version
                    ERROR_VARIABLE floe_mpiexec_version RESULT_VARIABLE floe_mpiexec_result)
    if(floe_mpiexec_result EQUAL 0 AND floe_mpiexec_version MATCHES "Open MPI|OpenRTE")
      string(APPEND floe_mpi_step_flags ",--oversubscribe")
    endif()
    add_test(NAME mpi.step_driver
      COMMAND "${CMAKE_COMMAND}" "-DPROGRAM=${MPIEXEC_EXECUTABLE}"
              "-DARGS=${floe_mpi_step_flags},$<TARGET_FILE:floe_mpi_step>,--d,0.02,--warm,5,--batches,2,--steps,5"
              -DEXPECT=0 "-DOUT_MATCH=ranks=2 dim=2"
              -P "${PROJECT_SOURCE_DIR}/tests/examples/expect_exit.cmake")
    add_test(NAME mpi.step_driver_ice
      COMMAND "${CMAKE_COMMAND}" "-DPROGRAM=${MPIEXEC_EXECUTABLE}"
              "-DARGS=${floe_mpi_step_flags},$<TARGET_FILE:floe_mpi_step>,--scene,ice,--d,0.05,--warm,5,--batches,2,--steps,5"
              -DEXPECT=0 "-DOUT_MATCH=scene=ice ranks=2 dim=2"
              -P "${PROJECT_SOURCE_DIR}/tests/examples/expect_exit.cmake")
    add_test(NAME mpi.step_driver_bad_option
      COMMAND "${CMAKE_COMMAND}" "-DPROGRAM=$<TARGET_FILE:floe_mpi_step>" "-DARGS=--dim,4"
              -DEXPECT=2 "-DMATCH=--dim must be 2 or 3"
              -P "${PROJECT_SOURCE_DIR}/tests/examples/expect_exit.cmake")
    set_tests_properties(mpi.step_driver mpi.step_driver_ice mpi.step_driver_bad_option PROPERTIES
      LABELS mpi TIMEOUT 120
      ENVIRONMENT "OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1;OMPI_MCA_mpi_yield_when_idle=1")
  endif()
endif()
