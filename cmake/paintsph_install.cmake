# Install rules and the config package (find_package(paintsph) with find_dependency for its public deps).
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

set(PAINTSPH_CONFIG_DIR "${CMAKE_INSTALL_LIBDIR}/cmake/paintsph" CACHE STRING
  "Install folder of paintsphConfig.cmake, relative to the prefix")

install(TARGETS paintsph EXPORT paintsph-targets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR}
  INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
# The output component has an export file of its own: the config file loads it (and finds libpng for it) only
# when `find_package(paintsph COMPONENTS output)` asks for it, so a simulation-only user never needs libpng.
install(TARGETS paintsph_output EXPORT paintsph-output-targets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR}
  INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(DIRECTORY "${PROJECT_SOURCE_DIR}/include/paintsph" DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(EXPORT paintsph-targets NAMESPACE paintsph:: DESTINATION "${PAINTSPH_CONFIG_DIR}")
install(EXPORT paintsph-output-targets NAMESPACE paintsph:: DESTINATION "${PAINTSPH_CONFIG_DIR}")
install(FILES "${PROJECT_SOURCE_DIR}/LICENSE" DESTINATION "${CMAKE_INSTALL_DATADIR}/doc/paintsph")

# A static library's private dependencies (PNG, of paintsph::output) become link dependencies of its users.
get_target_property(_paintsph_type paintsph_output TYPE)
if(_paintsph_type STREQUAL "STATIC_LIBRARY")
  set(PAINTSPH_CONFIG_STATIC TRUE)
else()
  set(PAINTSPH_CONFIG_STATIC FALSE)
endif()
configure_package_config_file("${PROJECT_SOURCE_DIR}/cmake/paintsphConfig.cmake.in"
  "${PROJECT_BINARY_DIR}/paintsphConfig.cmake"
  INSTALL_DESTINATION "${PAINTSPH_CONFIG_DIR}")
# 0.x: a minor version may break the API (docs/api_changes.md), so only the same minor is compatible.
write_basic_package_version_file("${PROJECT_BINARY_DIR}/paintsphConfigVersion.cmake"
  COMPATIBILITY SameMinorVersion)
install(FILES "${PROJECT_BINARY_DIR}/paintsphConfig.cmake" "${PROJECT_BINARY_DIR}/paintsphConfigVersion.cmake"
  DESTINATION "${PAINTSPH_CONFIG_DIR}")
