# Consumes floe's source tree through FetchContent (tests/package.fetch_content).
# The test passes a local FLOE_SOURCE_DIR; a project of its own would declare
#   FetchContent_Declare(floe GIT_REPOSITORY <url> GIT_TAG v0.1.0)
cmake_minimum_required(VERSION 3.25)
project(floe_consumer_fetch_content LANGUAGES CXX)

set(FLOE_SOURCE_DIR "" CACHE PATH "Path to the floe source tree")
set(FLOE_EXPECTED_VERSION "" CACHE STRING "The version floe's project() declares")
if(NOT EXISTS "${FLOE_SOURCE_DIR}/CMakeLists.txt")
  message(FATAL_ERROR "FLOE_SOURCE_DIR='${FLOE_SOURCE_DIR}' is not a floe source tree")
endif()
if(NOT FLOE_EXPECTED_VERSION MATCHES "^[0-9]+\\.[0-9]+\\.[0-9]+$")
  message(FATAL_ERROR "FLOE_EXPECTED_VERSION='${FLOE_EXPECTED_VERSION}' is not major.minor.patch")
endif()

include(FetchContent)
FetchContent_Declare(floe SOURCE_DIR "${FLOE_SOURCE_DIR}")
FetchContent_MakeAvailable(floe)

# As a dependency floe must add nothing but its library target.
foreach(option IN ITEMS FLOE_BUILD_TESTS FLOE_BUILD_EXAMPLES FLOE_BUILD_BENCH FLOE_BUILD_DOCS FLOE_INSTALL)
  if(${option})
    message(FATAL_ERROR "${option} is ON in floe fetched as a dependency")
  endif()
endforeach()
foreach(target IN ITEMS floe_tests floe_bench floe_warnings floe_dev_openmp docs)
  if(TARGET ${target})
    message(FATAL_ERROR "floe defined developer target ${target} as a dependency")
  endif()
endforeach()
get_target_property(floe_links floe::floe INTERFACE_LINK_LIBRARIES)
if(floe_links MATCHES "nlohmann_json|doctest|benchmark")
  message(FATAL_ERROR "floe::floe links developer dependencies: ${floe_links}")
endif()

string(REPLACE "." ";" floe_expected_parts "${FLOE_EXPECTED_VERSION}")
list(GET floe_expected_parts 0 floe_expected_major)
list(GET floe_expected_parts 1 floe_expected_minor)
list(GET floe_expected_parts 2 floe_expected_patch)

add_executable(floe_consumer main.cpp)
target_link_libraries(floe_consumer PRIVATE floe::floe)
target_compile_definitions(floe_consumer PRIVATE
  "FLOE_EXPECTED_VERSION=\"${FLOE_EXPECTED_VERSION}\""
  FLOE_EXPECTED_MAJOR=${floe_expected_major}
  FLOE_EXPECTED_MINOR=${floe_expected_minor}
  FLOE_EXPECTED_PATCH=${floe_expected_patch})
