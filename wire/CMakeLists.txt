# adcc_wire (adcc::wire): the DDS edge that the daemon and the client share -- RAII entities,
# QoS, domain configuration, IDL <-> core conversions, the fault hook. Only this folder, client/
# and server/ include Cyclone DDS.
add_library(adcc_wire STATIC src/dds.cc src/convert.cc src/scene_info.cc src/world_message.cc src/fault_hook.cc)
add_library(adcc::wire ALIAS adcc_wire)
target_include_directories(adcc_wire PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
                                            $<INSTALL_INTERFACE:include>)
target_link_libraries(adcc_wire PUBLIC adcc_core adcc_idl CycloneDDS::ddsc PRIVATE $<BUILD_INTERFACE:adcc_build_options>)
set_target_properties(adcc_wire PROPERTIES POSITION_INDEPENDENT_CODE ON EXPORT_NAME wire)
# Part of the client component (find_package(adcc COMPONENTS client)), with adcc_idl.
install(TARGETS adcc_wire EXPORT adccClientTargets ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(FILES include/adcc/wire/domain.h include/adcc/wire/remote_scene.h
        DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/adcc/wire)
