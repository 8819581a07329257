# A consumer of floe::io (tests/package.find_package_io and
# package.add_subdirectory_io): installed floe through find_package(floe
# COMPONENTS io), or the source tree when FLOE_SOURCE_DIR is given.
cmake_minimum_required(VERSION 3.25)
project(floe_consumer_io LANGUAGES CXX)

set(FLOE_SOURCE_DIR "" CACHE PATH "Path to the floe source tree (empty: find the installed package)")
if(FLOE_SOURCE_DIR)
  add_subdirectory("${FLOE_SOURCE_DIR}" floe-build)
else()
  find_package(floe REQUIRED COMPONENTS io)
  message(STATUS "floe ${floe_VERSION} (io) found in ${floe_DIR}")
  # io brings core, which it links, and the everything target.
  foreach(target IN ITEMS floe::core floe::io floe::floe fmt::fmt)
    if(NOT TARGET ${target})
      message(FATAL_ERROR "find_package(floe COMPONENTS io) did not define ${target}")
    endif()
  endforeach()
endif()

add_executable(floe_consumer main.cpp)
target_link_libraries(floe_consumer PRIVATE floe::io)
target_compile_definitions(floe_consumer PRIVATE
  "FLOE_CONSUMER_OUT=\"${CMAKE_CURRENT_BINARY_DIR}\"")
