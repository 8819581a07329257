# Consumes an installed floe's SIMD targets (tests/package.find_package_native):
# floe::native adds the flags of the level floe was configured with (floe_SIMD,
# which must be FLOE_EXPECTED_SIMD, the level of the floe build under test), and
# floe::floe alone adds no target flags.
cmake_minimum_required(VERSION 3.25)
project(floe_consumer_native LANGUAGES CXX)

find_package(floe REQUIRED)
message(STATUS "floe ${floe_VERSION} found in ${floe_DIR} (floe_SIMD: ${floe_SIMD}; flags: ${floe_SIMD_FLAGS})")
if(NOT TARGET floe::native)
  message(FATAL_ERROR "find_package(floe) defined no floe::native")
endif()
if(DEFINED FLOE_EXPECTED_SIMD AND NOT floe_SIMD STREQUAL FLOE_EXPECTED_SIMD)
  message(FATAL_ERROR "floe in ${floe_DIR} records the SIMD level '${floe_SIMD}', not '${FLOE_EXPECTED_SIMD}'")
endif()
get_target_property(native_options floe::native INTERFACE_COMPILE_OPTIONS)
if(NOT native_options STREQUAL floe_SIMD_FLAGS)
  message(FATAL_ERROR "floe::native adds '${native_options}', floeConfig.cmake says '${floe_SIMD_FLAGS}'")
endif()

# The compile options floe::floe brings, through every floe:: target it links.
set(pending floe::floe)
set(seen "")
set(options "")
while(pending)
  list(POP_FRONT pending target)
  if(target IN_LIST seen OR NOT target MATCHES "^floe::" OR NOT TARGET ${target})
    continue()
  endif()
  list(APPEND seen ${target})
  get_target_property(target_options ${target} INTERFACE_COMPILE_OPTIONS)
  if(target_options)
    list(APPEND options ${target_options})
  endif()
  get_target_property(links ${target} INTERFACE_LINK_LIBRARIES)
  if(links)
    list(APPEND pending ${links})
  endif()
endwhile()
foreach(option IN LISTS options)
  if(option MATCHES "^-m|fp-contract|^/arch")
    message(FATAL_ERROR "floe::floe adds the target flag '${option}' (through ${seen})")
  endif()
endforeach()
if("floe::native" IN_LIST seen)
  message(FATAL_ERROR "floe::floe links floe::native")
endif()
if(NOT "floe::core" IN_LIST seen)
  message(FATAL_ERROR "floe::floe does not reach floe::core (walked ${seen})")
endif()

# floe_consumer (run by the test): floe::native; it checks floe::simd_level.
add_executable(floe_consumer main.cpp)
target_link_libraries(floe_consumer PRIVATE floe::floe floe::native)
target_compile_definitions(floe_consumer PRIVATE "FLOE_EXPECTED_SIMD=\"${floe_SIMD}\"")

# floe_plain (built only): floe::floe alone compiles for the consumer's own
# flags, which here select no AVX (unless CMAKE_CXX_FLAGS does).
add_executable(floe_plain plain.cpp)
target_link_libraries(floe_plain PRIVATE floe::floe)
if(CMAKE_CXX_FLAGS MATCHES "-m(arch|avx|fma)|/arch")
  target_compile_definitions(floe_plain PRIVATE FLOE_CONSUMER_OWN_TARGET_FLAGS)
endif()
