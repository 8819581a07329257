# Install rules for the header-only floe package. Included from the top-level
# CMakeLists.txt when FLOE_INSTALL is ON.

include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

# Header-only and architecture independent, so the package files go under
# share/ rather than lib/.
set(FLOE_INSTALL_CMAKEDIR "${CMAKE_INSTALL_DATADIR}/cmake/floe"
  CACHE STRING "Install directory for floe's CMake package files, relative to the prefix")
mark_as_advanced(FLOE_INSTALL_CMAKEDIR)

install(DIRECTORY "${PROJECT_SOURCE_DIR}/include/"
  DESTINATION "${CMAKE_INSTALL_INCLUDEDIR}"
  COMPONENT floe_Development)

# One export file per package component, so that floeConfig.cmake loads the
# fmt-linked targets (floe::io, floe::floe) only when fmt is wanted.
# floe::native (compile options alone) goes with core, so that
# find_package(floe COMPONENTS core) has it too.
install(TARGETS floe_core floe_native EXPORT floeCoreTargets)
install(TARGETS floe_io floe_floe EXPORT floeIoTargets)
set(floe_export_sets floeCoreTargets floeIoTargets)
# floe::mpi (the domain decomposition, MPI::MPI_CXX), when this build defines it.
if(FLOE_MPI)
  install(TARGETS floe_mpi EXPORT floeMpiTargets)
  list(APPEND floe_export_sets floeMpiTargets)
endif()

foreach(export_set IN LISTS floe_export_sets)
  install(EXPORT ${export_set}
    NAMESPACE floe::
    DESTINATION "${FLOE_INSTALL_CMAKEDIR}"
    COMPONENT floe_Development)
endforeach()

# 0.x releases are not promised to be compatible with each other beyond what
# SameMajorVersion says; revisit at 1.0.
write_basic_package_version_file(
  "${PROJECT_BINARY_DIR}/floeConfigVersion.cmake"
  VERSION "${PROJECT_VERSION}"
  COMPATIBILITY SameMajorVersion
  ARCH_INDEPENDENT)

configure_package_config_file(
  "${PROJECT_SOURCE_DIR}/cmake/floeConfig.cmake.in"
  "${PROJECT_BINARY_DIR}/floeConfig.cmake"
  INSTALL_DESTINATION "${FLOE_INSTALL_CMAKEDIR}")

install(FILES
  "${PROJECT_BINARY_DIR}/floeConfig.cmake"
  "${PROJECT_BINARY_DIR}/floeConfigVersion.cmake"
  DESTINATION "${FLOE_INSTALL_CMAKEDIR}"
  COMPONENT floe_Development)
