# adcc_wire: the DDS edge shared by the server and the client (RAII entities, QoS, domain
# configuration, IDL <-> core conversions). adcc_client: adcc::Client on top of it.
add_library(adcc_wire STATIC src/wire/dds.cc src/wire/convert.cc src/wire/scene_info.cc src/wire/fault_hook.cc)
add_library(adcc::wire ALIAS adcc_wire)
target_include_directories(adcc_wire PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
                                            $<INSTALL_INTERFACE:include>)
target_link_libraries(adcc_wire PUBLIC adcc_core adcc_idl CycloneDDS::ddsc PRIVATE $<BUILD_INTERFACE:adcc_build_options>)
set_target_properties(adcc_wire PROPERTIES POSITION_INDEPENDENT_CODE ON EXPORT_NAME wire)

add_library(adcc_client STATIC src/client/client.cc src/client/connection.cc src/client/requests.cc src/client/upload.cc
                               src/client/dispatcher.cc src/client/placement.cc src/client/answer_check.cc src/client/remote_path_checker.cc)
add_library(adcc::client ALIAS adcc_client)
target_link_libraries(adcc_client PUBLIC adcc_core PRIVATE adcc_wire $<BUILD_INTERFACE:adcc_build_options>)
target_include_directories(adcc_client PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
                                              $<INSTALL_INTERFACE:include>)
set_target_properties(adcc_client PROPERTIES POSITION_INDEPENDENT_CODE ON EXPORT_NAME client)

# The client component (find_package(adcc COMPONENTS client)): adcc_idl (idl/) is in it too.
install(TARGETS adcc_wire adcc_client EXPORT adccClientTargets ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(EXPORT adccClientTargets NAMESPACE adcc:: FILE adcc-client-targets.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/adcc)
install(FILES include/adcc/client/client.h include/adcc/client/remote_path_checker.h DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/adcc/client)
install(FILES include/adcc/wire/domain.h include/adcc/wire/remote_scene.h
        DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/adcc/wire)
