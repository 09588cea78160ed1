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
  PRIVATE adcc_build_options fcl assimp::assimp urdfdom::urdfdom_model yaml-cpp tinyxml2::tinyxml2)
target_compile_definitions(adcc_core PRIVATE ADCC_SHARED_DIR="${ADCC_SHARED_DIR}")
set_target_properties(adcc_core PROPERTIES POSITION_INDEPENDENT_CODE ON)
