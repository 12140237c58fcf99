include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

install(TARGETS paintsph EXPORT paintsph-targets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR}
  INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(DIRECTORY include/paintsph DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(EXPORT paintsph-targets NAMESPACE paintsph::
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/paintsph)

configure_package_config_file(cmake/paintsphConfig.cmake.in
  "${CMAKE_CURRENT_BINARY_DIR}/paintsphConfig.cmake"
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/paintsph)
write_basic_package_version_file("${CMAKE_CURRENT_BINARY_DIR}/paintsphConfigVersion.cmake"
  COMPATIBILITY SameMinorVersion)
install(FILES "${CMAKE_CURRENT_BINARY_DIR}/paintsphConfig.cmake"
  "${CMAKE_CURRENT_BINARY_DIR}/paintsphConfigVersion.cmake"
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/paintsph)
