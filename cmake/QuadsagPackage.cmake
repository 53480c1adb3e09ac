# Exported CMake package: find_package(quadsag) gives quadsag::<lib> and quadsag::lcmtypes.
include(CMakePackageConfigHelpers)
get_property(QUADSAG_EXTRA_PACKAGE_DEPS GLOBAL PROPERTY QUADSAG_EXTRA_PACKAGE_DEPS)
install(EXPORT quadsagTargets NAMESPACE quadsag::
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/quadsag)
configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/quadsagConfig.cmake.in
  ${PROJECT_BINARY_DIR}/quadsagConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/quadsag)
write_basic_package_version_file(${PROJECT_BINARY_DIR}/quadsagConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/quadsagConfig.cmake ${PROJECT_BINARY_DIR}/quadsagConfigVersion.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/quadsag)
