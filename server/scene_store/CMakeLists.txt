# adcc_scene_store: compiled scenes in POSIX shared memory (adcc/server/scene_store.h).
add_library(adcc_scene_store STATIC src/scene_store.cc)
target_include_directories(adcc_scene_store PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(adcc_scene_store PUBLIC adcc_core PRIVATE adcc_build_options rt)
