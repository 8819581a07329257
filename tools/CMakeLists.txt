# The programs that generate docs pages: the trade-off study (docs/trade-offs.md), the paper
# validation (docs/validation.md) and the crack-snapshot renderer the tests run. They use the
# examples' shared helpers (examples/common/). Targets are floe_tool_<name>; the binaries keep the
# plain <name>, in <build>/tools/.
find_package(Threads REQUIRED)
# nlohmann_json: examples/common/config_file.hpp, which the specimen helpers include
find_package(nlohmann_json 3 REQUIRED)

# floe_warnings, floe_dev_openmp and floe_dev_simd exist where the tests, examples or benchmarks are built.
function(floe_add_tool name)
  add_executable(floe_tool_${name} ${ARGN})
  target_include_directories(floe_tool_${name} PRIVATE "${PROJECT_SOURCE_DIR}/examples")
  target_link_libraries(floe_tool_${name} PRIVATE floe::floe "$<TARGET_NAME_IF_EXISTS:floe_warnings>"
    "$<TARGET_NAME_IF_EXISTS:floe_dev_simd>")
  set_target_properties(floe_tool_${name} PROPERTIES
    OUTPUT_NAME "${name}"
    RUNTIME_OUTPUT_DIRECTORY "${PROJECT_BINARY_DIR}/tools")
endfunction()

floe_add_tool(trade_study trade_study/main.cpp)
floe_add_tool(paper_validation paper_validation.cpp)
foreach(tool trade_study paper_validation)
  target_link_libraries(floe_tool_${tool} PRIVATE "$<TARGET_NAME_IF_EXISTS:floe_dev_openmp>" Threads::Threads
    nlohmann_json::nlohmann_json)
endforeach()

if(NOT FLOE_BUILD_TESTS)
  return()
endif()

# the committed trade-off study is rewritten from its runs.csv with every digit kept
add_test(NAME tools.trade_study.reuse
  COMMAND "${CMAKE_COMMAND}" "-DPROGRAM=$<TARGET_FILE:floe_tool_trade_study>"
          "-DDOCS=${PROJECT_SOURCE_DIR}/docs" "-DOUT=${CMAKE_CURRENT_BINARY_DIR}/trade_study_reuse"
          -P "${CMAKE_CURRENT_SOURCE_DIR}/trade_study/reuse.cmake")
set_tests_properties(tools.trade_study.reuse PROPERTIES LABELS "examples;tools")

# bad input ends with one "error: ..." line and exit code 2, before anything runs: tool|name|args|text
foreach(case "trade_study|unknown_option|--frobnicate|unknown option '--frobnicate'"
             "trade_study|large_size|--sizes,0.5|larger than half the beam height"
             "paper_validation|unknown_option|--frobnicate,1|unknown option --frobnicate"
             "paper_validation|negative_speed|--speed,-1|--speed must be positive")
  string(REPLACE "|" ";" parts "${case}")
  list(GET parts 0 tool)
  list(GET parts 1 what)
  list(GET parts 2 args)
  list(GET parts 3 match)
  add_test(NAME tools.${tool}.${what}
    COMMAND "${CMAKE_COMMAND}" "-DPROGRAM=$<TARGET_FILE:floe_tool_${tool}>" "-DARGS=${args}" -DEXPECT=2
            "-DMATCH=${match}" -P "${PROJECT_SOURCE_DIR}/tests/examples/expect_exit.cmake")
  set_tests_properties(tools.${tool}.${what} PROPERTIES LABELS tools)
endforeach()

# Crack-pattern PNG snapshots and the load curve, drawn by gnuplot (common/snapshots.hpp): a
# fast bending run renders them and checks the files. Without gnuplot the program is still built.
floe_add_tool(snapshots_render snapshots_render.cpp)
find_program(FLOE_GNUPLOT_EXECUTABLE gnuplot)
if(FLOE_GNUPLOT_EXECUTABLE)
  add_test(NAME tools.snapshots.render
    COMMAND floe_tool_snapshots_render "${CMAKE_CURRENT_BINARY_DIR}/snapshots")
  set_tests_properties(tools.snapshots.render PROPERTIES
    LABELS "examples;tools"
    ENVIRONMENT "FLOE_GNUPLOT=${FLOE_GNUPLOT_EXECUTABLE}")
else()
  message(STATUS "floe: gnuplot not found; skipping the test tools.snapshots.render")
endif()
