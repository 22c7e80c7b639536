# Installs the libraries and headers and exports them, so that a user's project can say
#   find_package(kazeslam REQUIRED)  and link  kazeslam::scalespace.
include(CMakePackageConfigHelpers)

install(DIRECTORY include/kazeslam DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(EXPORT kazeslamTargets NAMESPACE kazeslam::
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/kazeslam)

configure_package_config_file(cmake/kazeslamConfig.cmake.in
  ${PROJECT_BINARY_DIR}/kazeslamConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/kazeslam)
write_basic_package_version_file(${PROJECT_BINARY_DIR}/kazeslamConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/kazeslamConfig.cmake ${PROJECT_BINARY_DIR}/kazeslamConfigVersion.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/kazeslam)
