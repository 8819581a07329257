# The SIMD level of floe's own programs and of the opt-in target floe::native
# (FLOE_SIMD: auto, sse2, avx2, avx512). Included from the top-level
# CMakeLists.txt; sets
#   FLOE_SIMD_LEVEL  the level chosen: sse2, avx2, avx512, or generic (a
#                    compiler that is not x86-64: no target flags)
#   FLOE_SIMD_FLAGS  its compile options (a list), -ffp-contract=off included
#                    wherever the compiler takes it
#
# Levels and flags (GCC and Clang):
#   sse2    none: the x86-64 baseline, what floe::floe alone compiles for
#   avx2    -mavx2 -mfma (Haswell, Zen and later)
#   avx512  -mavx512f -mavx512dq -mavx512vl -mavx512bw -mavx2 -mfma
#           (Skylake-SP, Ice Lake, Zen 4 and later)
# auto probes the configuring machine (__builtin_cpu_supports) and takes the
# highest level it has and the compiler accepts; cross-compiling, or where the
# probe cannot be built or run, auto is sse2. On a compiler that is not
# x86-64, auto and sse2 both mean the portable level (generic: no flags) and
# avx2 and avx512 are refused.
#
# -ffp-contract=off goes with every level: with -mfma (and on targets that
# have FMA in their baseline, such as AArch64) GCC would otherwise fuse a*b+c
# into one rounding where it sees fit, differently at each level and
# vectorisation, so the same scene would give other bits at another level.
# GCC 12's straight-line (SLP) vectoriser still forms fused multiply-adds
# (vfmaddsub, from an a*b - c beside an a*b + c) with -ffp-contract=off, so
# the FMA levels also get -fno-tree-slp-vectorize on GCC (the kernels are
# vectorised by hand, the integrator by the loop vectoriser: measured, the
# bending step is no slower without SLP).

include(CheckCXXCompilerFlag)
include(CheckCXXSourceCompiles)

set(floe_simd_levels auto sse2 avx2 avx512)
set(FLOE_SIMD "auto" CACHE STRING
  "SIMD level of floe's own programs and of floe::native: auto (the configuring machine's), sse2, avx2 or avx512")
set_property(CACHE FLOE_SIMD PROPERTY STRINGS ${floe_simd_levels})
if(NOT FLOE_SIMD IN_LIST floe_simd_levels)
  list(JOIN floe_simd_levels ", " floe_simd_allowed)
  message(FATAL_ERROR "FLOE_SIMD is '${FLOE_SIMD}'; it must be one of ${floe_simd_allowed}")
endif()

set(floe_simd_flags_sse2 "")
set(floe_simd_flags_avx2 -mavx2 -mfma)
set(floe_simd_flags_avx512 -mavx512f -mavx512dq -mavx512vl -mavx512bw -mavx2 -mfma)
# What the compiler must define with each level's flags.
set(floe_simd_macros_avx2 __AVX2__ __FMA__)
set(floe_simd_macros_avx512 __AVX512F__ __AVX512DQ__ __AVX512VL__ __AVX512BW__ __AVX2__ __FMA__)

check_cxx_source_compiles([[
#if !defined(__x86_64__) && !defined(_M_X64)
#error not an x86-64 compiler
#endif
int main() { return 0; }
]] FLOE_SIMD_X86_64)

# floe_simd_compiler_accepts(<level> <result var>): whether the compiler takes
# the level's flags and then defines the level's macros (cached per level).
function(floe_simd_compiler_accepts level out)
  set(check "")
  foreach(macro IN LISTS floe_simd_macros_${level})
    string(APPEND check "#if !defined(${macro})\n#error ${macro} is not defined\n#endif\n")
  endforeach()
  list(JOIN floe_simd_flags_${level} " " CMAKE_REQUIRED_FLAGS)
  set(CMAKE_REQUIRED_QUIET ON)
  check_cxx_source_compiles("${check}int main() { return 0; }" FLOE_SIMD_COMPILER_${level})
  set(${out} ${FLOE_SIMD_COMPILER_${level}} PARENT_SCOPE)
endfunction()

# floe_simd_probe(<result var>): the highest level this machine runs (sse2,
# avx2, avx512), or "" where it cannot be told (cross-compiling, a compiler
# without __builtin_cpu_supports, a probe that does not run). Cached.
function(floe_simd_probe out)
  if(DEFINED FLOE_SIMD_MACHINE)
    set(${out} "${FLOE_SIMD_MACHINE}" PARENT_SCOPE)
    return()
  endif()
  set(machine "")
  if(NOT CMAKE_CROSSCOMPILING)
    try_run(run_result compile_result
      SOURCE_FROM_CONTENT floe_simd_probe.cpp [[
#include <cstdio>
int main() {
    __builtin_cpu_init();
    const bool avx512 = __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512dq") &&
                        __builtin_cpu_supports("avx512vl") && __builtin_cpu_supports("avx512bw");
    const bool avx2 = __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma");
    std::printf("%s", avx512 && avx2 ? "avx512" : avx2 ? "avx2" : "sse2");
    return 0;
}
]]
      RUN_OUTPUT_VARIABLE probe_output)
    if(compile_result AND run_result EQUAL 0 AND probe_output MATCHES "^(sse2|avx2|avx512)$")
      set(machine "${probe_output}")
    endif()
  endif()
  set(FLOE_SIMD_MACHINE "${machine}" CACHE INTERNAL "SIMD level of the configuring machine (empty: not probed)")
  set(${out} "${machine}" PARENT_SCOPE)
endfunction()

set(floe_simd_order sse2 avx2 avx512)
if(NOT FLOE_SIMD_X86_64)
  if(FLOE_SIMD MATCHES "^(avx2|avx512)$")
    message(FATAL_ERROR "FLOE_SIMD=${FLOE_SIMD} needs an x86-64 compiler; ${CMAKE_CXX_COMPILER} is not one "
      "(auto or sse2 build for its baseline)")
  endif()
  set(FLOE_SIMD_LEVEL generic)
  set(floe_simd_why "not an x86-64 compiler: its own baseline, no -m flags")
elseif(FLOE_SIMD STREQUAL "auto")
  floe_simd_probe(floe_simd_machine)
  if(floe_simd_machine STREQUAL "")
    set(FLOE_SIMD_LEVEL sse2)
    if(CMAKE_CROSSCOMPILING)
      set(floe_simd_why "cross-compiling, the machine is not probed: the x86-64 baseline")
    else()
      set(floe_simd_why "the machine probe did not build or run: the x86-64 baseline")
    endif()
  else()
    # the machine's level, or the highest below it that the compiler takes
    list(FIND floe_simd_order "${floe_simd_machine}" floe_simd_index)
    set(FLOE_SIMD_LEVEL sse2)
    set(floe_simd_why "detected")
    while(floe_simd_index GREATER 0)
      list(GET floe_simd_order ${floe_simd_index} floe_simd_try)
      floe_simd_compiler_accepts(${floe_simd_try} floe_simd_ok)
      if(floe_simd_ok)
        set(FLOE_SIMD_LEVEL ${floe_simd_try})
        break()
      endif()
      set(floe_simd_why "detected ${floe_simd_machine}, which the compiler does not build for")
      math(EXPR floe_simd_index "${floe_simd_index} - 1")
    endwhile()
  endif()
else()
  set(FLOE_SIMD_LEVEL ${FLOE_SIMD})
  set(floe_simd_why "chosen")
  if(NOT FLOE_SIMD STREQUAL "sse2")
    floe_simd_compiler_accepts(${FLOE_SIMD} floe_simd_ok)
    if(NOT floe_simd_ok)
      list(JOIN floe_simd_flags_${FLOE_SIMD} " " floe_simd_text)
      message(FATAL_ERROR "FLOE_SIMD=${FLOE_SIMD}: ${CMAKE_CXX_COMPILER} does not build with ${floe_simd_text}")
    endif()
    floe_simd_probe(floe_simd_machine)
    list(FIND floe_simd_order "${floe_simd_machine}" floe_simd_have)
    list(FIND floe_simd_order "${FLOE_SIMD}" floe_simd_want)
    if(NOT floe_simd_machine STREQUAL "" AND floe_simd_have LESS floe_simd_want)
      message(WARNING "floe: FLOE_SIMD=${FLOE_SIMD} but this machine has ${floe_simd_machine} only: floe's tests, "
        "examples and benchmarks built here stop at their first ${FLOE_SIMD} instruction")
    endif()
  endif()
endif()

set(FLOE_SIMD_FLAGS ${floe_simd_flags_${FLOE_SIMD_LEVEL}})
check_cxx_compiler_flag(-ffp-contract=off FLOE_SIMD_FP_CONTRACT_OFF)
if(FLOE_SIMD_FP_CONTRACT_OFF)
  list(APPEND FLOE_SIMD_FLAGS -ffp-contract=off)
endif()
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND FLOE_SIMD_LEVEL MATCHES "^avx")
  list(APPEND FLOE_SIMD_FLAGS -fno-tree-slp-vectorize)
endif()

list(JOIN FLOE_SIMD_FLAGS " " floe_simd_text)
if(floe_simd_text STREQUAL "")
  set(floe_simd_text "none")
endif()
message(STATUS "floe: SIMD level ${FLOE_SIMD_LEVEL} (FLOE_SIMD=${FLOE_SIMD}, ${floe_simd_why}); "
  "flags of floe's programs and floe::native: ${floe_simd_text}")
