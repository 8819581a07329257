# SPDX-License-Identifier: MIT
# floe's side of the comparison with Yade and LAMMPS (scripts/peers.sh).
add_executable(floe_twin floe_twin.cpp)
target_link_libraries(floe_twin PRIVATE floe::floe floe_warnings)
if(TARGET floe_dev_openmp)
  target_link_libraries(floe_twin PRIVATE floe_dev_openmp)
endif()
if(TARGET floe_dev_simd)
  target_link_libraries(floe_twin PRIVATE floe_dev_simd)
endif()
set_target_properties(floe_twin PROPERTIES
  RUNTIME_OUTPUT_DIRECTORY "${PROJECT_BINARY_DIR}/bench")
