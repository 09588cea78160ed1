# adcc_planner (adcc::planner): SBL / A-SBL (Section V), shortcut smoothing, the random walk,
# query files, and the planner seam adcc::PathChecker that a daemon can answer (adcc::client's
# RemotePathChecker). Depends on adcc::core only.
file(GLOB ADCC_PLANNER_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cc)
add_library(adcc_planner ${ADCC_PLANNER_SOURCES})
add_library(adcc::planner ALIAS adcc_planner)
target_include_directories(adcc_planner PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_include_directories(adcc_planner PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:include>)
target_link_libraries(adcc_planner PUBLIC adcc_core PRIVATE $<BUILD_INTERFACE:adcc_build_options> yaml-cpp)
set_target_properties(adcc_planner PROPERTIES POSITION_INDEPENDENT_CODE ON EXPORT_NAME planner)
