# server/: adccd and the two libraries it shares (docs/architecture.md).
#   scene_store/      adcc_scene_store      the shared-memory segment format and store; the CLI's
#                                           `adcc scenes list/remove` links it, not the daemon
#   compile_sandbox/  adcc_compile_sandbox  each upload compiled in an adcc-compile-worker process
#   daemon/           adcc_server, adccd    the batch checking daemon
add_subdirectory(scene_store)
add_subdirectory(compile_sandbox)
add_subdirectory(daemon)
