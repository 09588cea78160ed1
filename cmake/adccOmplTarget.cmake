# ompl::ompl for OMPL releases whose package config sets only variables (1.5: OMPL_INCLUDE_DIRS,
# OMPL_LIBRARIES); newer ones define the target themselves. Used by ompl/CMakeLists.txt and by
# the installed package's ompl component (adccConfig.cmake), so adcc::ompl names it alike.
if(NOT TARGET ompl::ompl)
  add_library(ompl::ompl INTERFACE IMPORTED ${ADCC_OMPL_TARGET_SCOPE})
  set_target_properties(ompl::ompl PROPERTIES INTERFACE_INCLUDE_DIRECTORIES "${OMPL_INCLUDE_DIRS}"
                                              INTERFACE_LINK_LIBRARIES "${OMPL_LIBRARIES}")
endif()
