# common/: the libraries without a network edge (docs/architecture.md).
#   core/     adcc::core     geometry, kinematics, scenes, bounds, checkers (no DDS, no OMPL)
#   planner/  adcc::planner  SBL / A-SBL, smoothing, the planner seam (PathChecker), query files
add_subdirectory(core)
add_subdirectory(planner)

# The installable package (see tests/cmake_consumer): find_package(adcc) gives adcc::core and
# adcc::planner; the components client (wire/, client/) and ompl (ompl/) install export sets of
# their own, so that core users need neither Cyclone DDS nor OMPL (cmake/adccConfig.cmake.in).
include(CMakePackageConfigHelpers)
install(TARGETS adcc_core adcc_planner EXPORT adccCoreTargets ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY core/include/adcc planner/include/adcc DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(EXPORT adccCoreTargets NAMESPACE adcc:: FILE adcc-core-targets.cmake DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/adcc)
configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/adccConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/adccConfig.cmake INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/adcc)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/adccConfigVersion.cmake COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/adccConfig.cmake ${CMAKE_CURRENT_BINARY_DIR}/adccConfigVersion.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/adcc)
