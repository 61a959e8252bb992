# Installs armsim::tracker as a CMake package (find_package(armsim) → armsim::tracker), plus the
# armsim command, its model and scenarios.
include(CMakePackageConfigHelpers)
install(TARGETS armsim_tracker EXPORT armsimTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
        INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(DIRECTORY ${PROJECT_SOURCE_DIR}/tracker/include/tracker
        DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/armsim)
install(EXPORT armsimTargets NAMESPACE armsim:: FILE armsimTargets.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/armsim)
configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/armsimConfig.cmake.in
        ${PROJECT_BINARY_DIR}/armsimConfig.cmake
        INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/armsim)
write_basic_package_version_file(${PROJECT_BINARY_DIR}/armsimConfigVersion.cmake
        COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/armsimConfig.cmake ${PROJECT_BINARY_DIR}/armsimConfigVersion.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/armsim)
if(NOT ARMSIM_TRACKER_ONLY)
  install(TARGETS armsim RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
  install(DIRECTORY ${PROJECT_SOURCE_DIR}/models ${PROJECT_SOURCE_DIR}/scenarios ${PROJECT_SOURCE_DIR}/sim/presets
          DESTINATION ${CMAKE_INSTALL_DATADIR}/armsim)
endif()
