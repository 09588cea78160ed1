# adcc_core (adcc::core): geometry, kinematics, scenes, bounds, checkers. No DDS, no OMPL.
# Public headers: include/adcc/<area>/; private ones beside their sources: src/<area>/detail/.
# include/adcc/<area>/detail/ holds the few internals that tests and benchmarks also reach
# (the BV-pair primitives, the blob checksum): installed, not a stable API.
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
set_target_properties(adcc_core PROPERTIES POSITION_INDEPENDENT_CODE ON EXPORT_NAME core)
# The single-precision BV bound's 8-lane kernel (issue 32): only its own file is built for AVX2
# + FMA, and it runs only on CPUs that have both (chosen at run time, rss_lower_bound.cc); the
# rest of the build stays at the baseline instruction set (no -march=native).
if(CMAKE_SYSTEM_PROCESSOR MATCHES "^(x86_64|AMD64|amd64)$")
  target_compile_definitions(adcc_core PRIVATE ADCC_RSS_AVX2)
  set_source_files_properties(src/proximity/rss_lower_bound_avx2.cc PROPERTIES COMPILE_OPTIONS "-mavx2;-mfma")
endif()
# Mutation check of the tests (issue 19): ADCC_MUTATION=lambda_half|drop_pair|cell_lie|shape_lie builds a
# deliberately unsound core that the independent oracle (tests/oracle/) must reject. Only the
# one file changes (so the rest of the build is shared); empty, the default, is the product.
if(ADCC_MUTATION STREQUAL "lambda_half")
  set_source_files_properties(src/motion/motion_bounds.cc PROPERTIES COMPILE_DEFINITIONS ADCC_MUTATION_LAMBDA_HALF)
elseif(ADCC_MUTATION STREQUAL "drop_pair")
  set_source_files_properties(src/scene/compile_pairs.cc PROPERTIES COMPILE_DEFINITIONS ADCC_MUTATION_DROP_PAIR)
elseif(ADCC_MUTATION STREQUAL "cell_lie")
  set_source_files_properties(src/motion/cell_certificate.cc PROPERTIES COMPILE_DEFINITIONS ADCC_MUTATION_CELL_LIE)
elseif(ADCC_MUTATION STREQUAL "shape_lie")
  set_source_files_properties(src/proximity/shape_distance.cc PROPERTIES COMPILE_DEFINITIONS ADCC_MUTATION_SHAPE_LIE)
elseif(NOT ADCC_MUTATION STREQUAL "")
  message(FATAL_ERROR "ADCC_MUTATION must be lambda_half, drop_pair, cell_lie, shape_lie or empty, not '${ADCC_MUTATION}'")
endif()
