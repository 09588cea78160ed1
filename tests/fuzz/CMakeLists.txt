# Fuzz targets: one LLVMFuzzerTestOneInput source per input kind, each with two drivers.
#   fuzz_<t>_replay  any compiler, built by default, in CTest: the corpus + seeded mutations
#   fuzz_<t>         ADCC_FUZZ=ON (clang): libFuzzer + ASan + UBSan, run by scripts/fuzz.sh
# Corpora: corpus/<t>/ (valid inputs from tests/data, past crashers; tests/fuzz/make_corpus.py).
set(ADCC_FUZZ_TARGETS scene_file urdf bundle request world)
# Mutations per CTest run, each target well under 20 s on one core.
set(ADCC_FUZZ_REPLAY_MUTATIONS_scene_file 6000)
set(ADCC_FUZZ_REPLAY_MUTATIONS_urdf 6000)
set(ADCC_FUZZ_REPLAY_MUTATIONS_bundle 4000)
set(ADCC_FUZZ_REPLAY_MUTATIONS_request 3000)
set(ADCC_FUZZ_REPLAY_MUTATIONS_world 3000)

foreach(t IN LISTS ADCC_FUZZ_TARGETS)
  set(libs adcc_core adcc_build_options nlohmann_json::nlohmann_json)
  if(t STREQUAL "request")
    list(APPEND libs adcc_server adcc_wire)
  elseif(t STREQUAL "world")
    list(APPEND libs adcc_wire)
  endif()
  set(drivers fuzz_${t}_replay)
  if(ADCC_FUZZ)
    list(APPEND drivers fuzz_${t})
  endif()
  foreach(d IN LISTS drivers)
    if(d STREQUAL "fuzz_${t}")
      add_executable(${d} ${t}_fuzz.cc)
      target_link_options(${d} PRIVATE -fsanitize=fuzzer)
    else()
      add_executable(${d} ${t}_fuzz.cc replay_main.cc)
    endif()
    target_link_libraries(${d} PRIVATE ${libs})
    target_compile_definitions(${d} PRIVATE ADCC_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/../data")
  endforeach()
  if(ADCC_BUILD_TESTS)
    add_test(NAME Fuzz.${t}_replay
             COMMAND fuzz_${t}_replay --seed 1 --mutations ${ADCC_FUZZ_REPLAY_MUTATIONS_${t}}
                     ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${t})
    set_tests_properties(Fuzz.${t}_replay PROPERTIES TIMEOUT 120 LABELS "fuzz"
                         ENVIRONMENT "ADCC_FUZZ_CRASH_DIR=${CMAKE_CURRENT_BINARY_DIR}")
  endif()
endforeach()
