# Consumes floe's source tree as a subproject (tests/package.add_subdirectory).
cmake_minimum_required(VERSION 3.25)
project(floe_consumer_add_subdirectory LANGUAGES CXX)

set(FLOE_SOURCE_DIR "" CACHE PATH "Path to the floe source tree")
if(NOT EXISTS "${FLOE_SOURCE_DIR}/CMakeLists.txt")
  message(FATAL_ERROR "FLOE_SOURCE_DIR='${FLOE_SOURCE_DIR}' is not a floe source tree")
endif()

add_subdirectory("${FLOE_SOURCE_DIR}" floe-build)

# As a subproject floe must add nothing but its library target.
foreach(target IN ITEMS floe_tests floe_bench floe_warnings floe_dev_openmp floe_dev_simd)
  if(TARGET ${target})
    message(FATAL_ERROR "floe defined developer target ${target} as a subproject")
  endif()
endforeach()
# floe::native is there for a parent that opts in; floe::floe does not link it.
if(NOT TARGET floe::native)
  message(FATAL_ERROR "floe defined no floe::native as a subproject")
endif()

add_executable(floe_consumer main.cpp)
target_link_libraries(floe_consumer PRIVATE floe::floe)
