# A downstream project that uses the installed adcc package, as a planner would.
# ADCC_CONSUMER_CORE_ONLY=ON: only find_package(adcc) (run.cmake configures it with Cyclone DDS
# and OMPL disabled, so a core user provably needs neither); otherwise also the client and
# ompl components (ompl when ADCC_CONSUMER_OMPL=ON).
cmake_minimum_required(VERSION 3.25)
project(adcc_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
option(ADCC_CONSUMER_CORE_ONLY "Only the core component" OFF)
option(ADCC_CONSUMER_OMPL "Also the ompl component" OFF)
find_package(adcc 0.1 REQUIRED)
add_executable(consumer consumer.cc)
target_link_libraries(consumer PRIVATE adcc::core)
add_executable(consumer_planner consumer_planner.cc)
target_link_libraries(consumer_planner PRIVATE adcc::planner)
# The same program as written before 0.2, when the planners were part of adcc::core.
add_executable(consumer_planner_via_core consumer_planner.cc)
target_link_libraries(consumer_planner_via_core PRIVATE adcc::core)
if(NOT ADCC_CONSUMER_CORE_ONLY)
  # The client library links too (adcc::client pulls in Cyclone DDS through the package).
  find_package(adcc 0.1 REQUIRED COMPONENTS client)
  add_executable(consumer_client consumer_client.cc)
  target_link_libraries(consumer_client PRIVATE adcc::client)
  if(ADCC_CONSUMER_OMPL)
    find_package(adcc 0.1 REQUIRED COMPONENTS ompl)
    add_executable(consumer_ompl consumer_ompl.cc)
    target_link_libraries(consumer_ompl PRIVATE adcc::ompl)
  endif()
endif()
