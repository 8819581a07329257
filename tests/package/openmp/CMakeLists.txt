# Consumes an installed floe that was built with FLOE_OPENMP=ON
# (tests/package.find_package_openmp): floeConfig.cmake must find OpenMP for
# the consumer, which only links floe::floe.
cmake_minimum_required(VERSION 3.25)
project(floe_consumer_openmp LANGUAGES CXX)

find_package(floe REQUIRED)
message(STATUS "floe ${floe_VERSION} found in ${floe_DIR} (floe_OPENMP: ${floe_OPENMP})")
if(NOT floe_OPENMP)
  message(FATAL_ERROR "floe in ${floe_DIR} was not built with FLOE_OPENMP=ON")
endif()
if(NOT TARGET OpenMP::OpenMP_CXX)
  message(FATAL_ERROR "find_package(floe) did not find OpenMP")
endif()

add_executable(floe_consumer main.cpp)
target_link_libraries(floe_consumer PRIVATE floe::floe)
