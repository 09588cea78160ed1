# The independent oracle (issue 19): its own FK, geometry and pair list (oracle_scene.h) against
# the checker, on every builtin scene and shared model. It depends on adcc_core only.
add_executable(adcc_oracle_tests independent_oracle_test.cc oracle_scene.cc)
target_include_directories(adcc_oracle_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(adcc_oracle_tests PRIVATE adcc_test_support adcc_core adcc_build_options GTest::gtest_main fcl
                      urdfdom::urdfdom_model tinyxml2::tinyxml2)
gtest_discover_tests(adcc_oracle_tests DISCOVERY_MODE PRE_TEST DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 900 LABELS oracle)

# The mutation check: a broken core must make this oracle fail (mutation_check.cmake). One
# small tree (adcc_core + adcc_oracle_tests, -j2); the two mutations share it.
add_test(NAME IndependentOracle.MutantsAreCaught
  COMMAND ${CMAKE_COMMAND} -DADCC_SOURCE_DIR=${PROJECT_SOURCE_DIR} -DADCC_BINARY_DIR=${PROJECT_BINARY_DIR}
          -DCXX=${CMAKE_CXX_COMPILER} -DLAUNCHER=${CMAKE_CXX_COMPILER_LAUNCHER}
          -P ${CMAKE_CURRENT_SOURCE_DIR}/mutation_check.cmake)
set_tests_properties(IndependentOracle.MutantsAreCaught PROPERTIES TIMEOUT 1500 LABELS oracle)
