# The hpp-core peer benchmark: its own project, never part of the product build (bench/peers/hpp/README.md).
#   cmake -S bench/hpp -B build/hpp -DCMAKE_PREFIX_PATH="$(bench/peers/hpp/setup.sh)"
cmake_minimum_required(VERSION 3.22)
project(adcc_peer_hpp CXX)
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()
find_package(hpp-core 9 REQUIRED)
find_package(yaml-cpp REQUIRED)
add_executable(peer_hpp peer_hpp.cc)
target_link_libraries(peer_hpp PRIVATE hpp-core::hpp-core yaml-cpp)
# The wheels' libraries (libhpp-statistics and others linked by name) live in the cmeel prefix.
foreach(p ${CMAKE_PREFIX_PATH})
  list(APPEND _rpath "${p}/lib")
endforeach()
set_target_properties(peer_hpp PROPERTIES BUILD_RPATH "${_rpath}")
# DT_RPATH rather than DT_RUNPATH: it also serves the wheels' own libraries, whose dependencies
# (libhpp-statistics.so, ...) have no run path of their own.
target_link_options(peer_hpp PRIVATE "LINKER:--disable-new-dtags")
