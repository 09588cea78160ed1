# adcc_ompl (adcc::ompl, docs/ompl.md): the OMPL bindings -- state validity checker, motion
# validator and certified planner over the planner seam (adcc::PathChecker), so they run in
# process or against adccd. Built only when OMPL is found; the core never needs it. Installed
# as the package's ompl component: find_package(adcc COMPONENTS ompl).
set(ADCC_OMPL_TARGET_SCOPE GLOBAL)  # tests/, bench/ and examples/ link through it
include(${PROJECT_SOURCE_DIR}/cmake/adccOmplTarget.cmake)

add_library(adcc_ompl STATIC src/state_space.cc src/thread_checkers.cc src/state_validity_checker.cc
                             src/motion_validator.cc src/certified_planner.cc)
add_library(adcc::ompl ALIAS adcc_ompl)
target_include_directories(adcc_ompl PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
                                            $<INSTALL_INTERFACE:include>)
target_link_libraries(adcc_ompl PUBLIC adcc_core adcc_planner ompl::ompl PRIVATE $<BUILD_INTERFACE:adcc_build_options>)
set_target_properties(adcc_ompl PROPERTIES POSITION_INDEPENDENT_CODE ON EXPORT_NAME ompl)

install(TARGETS adcc_ompl EXPORT adccOmplTargets ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY include/adcc/ompl DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/adcc)
install(EXPORT adccOmplTargets NAMESPACE adcc:: FILE adcc-ompl-targets.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/adcc)
install(FILES ${PROJECT_SOURCE_DIR}/cmake/adccOmplTarget.cmake DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/adcc)
