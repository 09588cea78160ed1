# A downstream project that uses the installed adcc package, as a planner would.
cmake_minimum_required(VERSION 3.25)
project(adcc_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
find_package(adcc 0.1 REQUIRED)
add_executable(consumer consumer.cc)
target_link_libraries(consumer PRIVATE adcc::core)
# The client library links too (adcc::client pulls in Cyclone DDS through the package).
add_executable(consumer_client consumer_client.cc)
target_link_libraries(consumer_client PRIVATE adcc::client)
