# A consumer of floe::core alone (tests/package.find_package_core and
# package.add_subdirectory_core): floe must configure and the consumer must
# build with fmt out of reach. Installed floe through find_package(floe
# COMPONENTS core), or the source tree when FLOE_SOURCE_DIR is given.
cmake_minimum_required(VERSION 3.25)
project(floe_consumer_core LANGUAGES CXX)

# Any find_package(fmt), in floeConfig.cmake or in floe's CMakeLists.txt,
# now finds nothing.
set(CMAKE_DISABLE_FIND_PACKAGE_fmt TRUE)

set(FLOE_SOURCE_DIR "" CACHE PATH "Path to the floe source tree (empty: find the installed package)")
if(FLOE_SOURCE_DIR)
  add_subdirectory("${FLOE_SOURCE_DIR}" floe-build)
else()
  find_package(floe REQUIRED COMPONENTS core)
  message(STATUS "floe ${floe_VERSION} (core) found in ${floe_DIR}")
  # Only the component asked for is loaded.
  foreach(target IN ITEMS floe::io floe::floe)
    if(TARGET ${target})
      message(FATAL_ERROR "find_package(floe COMPONENTS core) defined ${target}")
    endif()
  endforeach()
endif()

if(TARGET fmt::fmt)
  message(FATAL_ERROR "fmt::fmt exists although fmt was never to be found")
endif()

# Nothing that floe::core links, directly or through another target, is fmt.
function(floe_check_no_fmt target)
  get_target_property(links ${target} INTERFACE_LINK_LIBRARIES)
  if(NOT links)
    return()
  endif()
  foreach(link IN LISTS links)
    if(link MATCHES "fmt")
      message(FATAL_ERROR "floe::core links ${link} (through ${target})")
    endif()
    if(TARGET ${link})
      floe_check_no_fmt(${link})
    endif()
  endforeach()
endfunction()
floe_check_no_fmt(floe::core)

add_executable(floe_consumer main.cpp)
target_link_libraries(floe_consumer PRIVATE floe::core)
