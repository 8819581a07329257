# Consumes floe::mpi from an installed floe built with FLOE_MPI=ON
# (tests/package.find_package_mpi): find_package(floe COMPONENTS core mpi)
# must find MPI for the consumer, which links floe::mpi alone.
cmake_minimum_required(VERSION 3.25)
project(floe_consumer_mpi LANGUAGES CXX)

find_package(floe REQUIRED COMPONENTS core mpi)
message(STATUS "floe ${floe_VERSION} (core, mpi) found in ${floe_DIR}")
if(NOT TARGET MPI::MPI_CXX)
  message(FATAL_ERROR "find_package(floe COMPONENTS mpi) did not find MPI")
endif()
if(TARGET floe::io OR TARGET floe::floe)
  message(FATAL_ERROR "find_package(floe COMPONENTS core mpi) loaded the io component too")
endif()

add_executable(floe_consumer main.cpp)
target_link_libraries(floe_consumer PRIVATE floe::mpi)
