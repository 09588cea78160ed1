# adcc_client (adcc::client): adcc::Client (batches to one or several daemons, uploads, failover)
# and RemotePathChecker, the planner seam answered by adccd. On top of adcc::wire.
add_library(adcc_client STATIC src/client.cc src/connection.cc src/requests.cc src/upload.cc
                               src/dispatcher.cc src/placement.cc src/answer_check.cc src/remote_path_checker.cc)
add_library(adcc::client ALIAS adcc_client)
target_include_directories(adcc_client PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_include_directories(adcc_client PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
                                              $<INSTALL_INTERFACE:include>)
# Its public headers include adcc/wire/domain.h and remote_scene.h (DDS settings, a scene on a
# daemon), so adcc::wire is part of its interface.
target_link_libraries(adcc_client PUBLIC adcc_core adcc_planner adcc_wire PRIVATE $<BUILD_INTERFACE:adcc_build_options>)
set_target_properties(adcc_client PROPERTIES POSITION_INDEPENDENT_CODE ON EXPORT_NAME client)

# The client component (find_package(adcc COMPONENTS client)): adcc_wire and adcc_idl are in it too.
install(TARGETS adcc_client EXPORT adccClientTargets ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(EXPORT adccClientTargets NAMESPACE adcc:: FILE adcc-client-targets.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/adcc)
install(FILES include/adcc/client/client.h include/adcc/client/remote_path_checker.h DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/adcc/client)
