# One executable per examples/<name>.cpp. Targets are prefixed to stay clear of
# other target names (and reserved ones such as "test"); the binary keeps the
# plain <name>.
file(GLOB floe_example_sources CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/*.cpp")

foreach(source IN LISTS floe_example_sources)
  get_filename_component(name "${source}" NAME_WLE)
  add_executable(floe_example_${name} "${source}")
  target_link_libraries(floe_example_${name} PRIVATE floe::floe floe_warnings)
  set_target_properties(floe_example_${name} PROPERTIES
    OUTPUT_NAME "${name}"
    RUNTIME_OUTPUT_DIRECTORY "${PROJECT_BINARY_DIR}/examples")
endforeach()
