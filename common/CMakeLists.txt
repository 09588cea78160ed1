# adcc_core: geometry, kinematics, scenes, bounds, checkers. No DDS here.
file(GLOB_RECURSE ADCC_CORE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cc)
add_library(adcc_core ${ADCC_CORE_SOURCES})
add_library(adcc::core ALIAS adcc_core)
target_include_directories(adcc_core PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_include_directories(adcc_core PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:include>)
target_link_libraries(adcc_core
  PUBLIC Eigen3::Eigen Threads::Threads
  PRIVATE $<BUILD_INTERFACE:adcc_build_options> fcl assimp::assimp urdfdom::urdfdom_model yaml-cpp
          tinyxml2::tinyxml2 OpenSSL::Crypto)
set_target_properties(adcc_core PROPERTIES POSITION_INDEPENDENT_CODE ON)
# Mutation check of the tests (issue 19): ADCC_MUTATION=lambda_half|drop_pair|cell_lie builds a
# deliberately unsound core that the independent oracle (tests/oracle/) must reject. Only the
# one file changes (so the rest of the build is shared); empty, the default, is the product.
if(ADCC_MUTATION STREQUAL "lambda_half")
  set_source_files_properties(src/motion/motion_bounds.cc PROPERTIES COMPILE_DEFINITIONS ADCC_MUTATION_LAMBDA_HALF)
elseif(ADCC_MUTATION STREQUAL "drop_pair")
  set_source_files_properties(src/scene/compile_pairs.cc PROPERTIES COMPILE_DEFINITIONS ADCC_MUTATION_DROP_PAIR)
elseif(ADCC_MUTATION STREQUAL "cell_lie")
  set_source_files_properties(src/motion/cell_certificate.cc PROPERTIES COMPILE_DEFINITIONS ADCC_MUTATION_CELL_LIE)
elseif(NOT ADCC_MUTATION STREQUAL "")
  message(FATAL_ERROR "ADCC_MUTATION must be lambda_half, drop_pair, cell_lie or empty, not '${ADCC_MUTATION}'")
endif()

# The installable package (see tests/cmake_consumer): find_package(adcc) gives adcc::core;
# the components client (client/) and ompl (ompl/) install export sets of their own, so that
# core users need neither Cyclone DDS nor OMPL (cmake/adccConfig.cmake.in).
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)
set_target_properties(adcc_core PROPERTIES EXPORT_NAME core)
install(TARGETS adcc_core EXPORT adccCoreTargets ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY include/adcc DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(EXPORT adccCoreTargets NAMESPACE adcc:: FILE adcc-core-targets.cmake DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/adcc)
configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/adccConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/adccConfig.cmake INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/adcc)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/adccConfigVersion.cmake COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/adccConfig.cmake ${CMAKE_CURRENT_BINARY_DIR}/adccConfigVersion.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/adcc)
