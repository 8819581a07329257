# Consumes an installed floe through its CMake package (tests/package.find_package).
cmake_minimum_required(VERSION 3.25)
project(floe_consumer_find_package LANGUAGES CXX)

find_package(floe REQUIRED)
message(STATUS "floe ${floe_VERSION} found in ${floe_DIR}")

add_executable(floe_consumer main.cpp)
target_link_libraries(floe_consumer PRIVATE floe::floe)
