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
