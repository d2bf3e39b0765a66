# Fuzz targets, one per reader (compressed: AMXC clips). Each one is built
#  - always as fuzz_<target>_replay (the target + replay_main.c): CTest
#    replays the committed seed corpus fuzz/corpus/<target>/ and a freshly
#    generated one (gen_corpus) through it;
#  - with AMX_FUZZ=ON and clang, as fuzz_<target> linked with libFuzzer
#    (the whole build then has -fsanitize=fuzzer-no-link,address,undefined).
# `make fuzz FUZZ_SECONDS=N` runs every libFuzzer target (scripts/ci-fuzz-smoke.sh).

set(AMX_FUZZ_TARGETS gltf glb bvh binary compressed)

# The JSON target exists once the JSON reader does.
set(AMX_FUZZ_HAVE_JSON OFF)
file(GLOB amx_json_sources ${PROJECT_SOURCE_DIR}/src/io/json/*.c)
foreach(src IN LISTS amx_json_sources)
  file(STRINGS ${src} amx_json_loader REGEX "^amx_result amx_asset_load_json\\(")
  if(amx_json_loader)
    set(AMX_FUZZ_HAVE_JSON ON)
  endif()
endforeach()
if(AMX_FUZZ_HAVE_JSON)
  list(APPEND AMX_FUZZ_TARGETS json)
endif()

# The list scripts/ci-fuzz-smoke.sh runs.
string(REPLACE ";" " " amx_fuzz_target_words "${AMX_FUZZ_TARGETS}")
file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/targets.txt "${amx_fuzz_target_words}\n")

add_library(amx_fuzz_common STATIC fuzz_common.c fuzz_consumer.c)
target_link_libraries(amx_fuzz_common PUBLIC animix_io animix m)
target_include_directories(amx_fuzz_common PUBLIC ${CMAKE_CURRENT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/src)
target_compile_options(amx_fuzz_common PRIVATE ${AMX_C_WARNINGS})
if(AMX_FUZZ_HAVE_JSON)
  target_compile_definitions(amx_fuzz_common PUBLIC AMX_FUZZ_HAVE_JSON=1)
endif()

# Seed corpus generator; CTest runs it first (fixture) into the build tree.
set(AMX_FUZZ_GENERATED ${CMAKE_CURRENT_BINARY_DIR}/corpus-generated)
add_executable(fuzz_gen_corpus gen_corpus.c)
target_link_libraries(fuzz_gen_corpus PRIVATE amx_fuzz_common)
target_compile_options(fuzz_gen_corpus PRIVATE ${AMX_C_WARNINGS})
add_test(NAME fuzz_gen_corpus COMMAND fuzz_gen_corpus ${AMX_FUZZ_GENERATED})
set_tests_properties(fuzz_gen_corpus PROPERTIES FIXTURES_SETUP amx_fuzz_corpus)

foreach(target IN LISTS AMX_FUZZ_TARGETS)
  add_executable(fuzz_${target}_replay fuzz_${target}.c replay_main.c)
  target_link_libraries(fuzz_${target}_replay PRIVATE amx_fuzz_common)
  target_compile_options(fuzz_${target}_replay PRIVATE ${AMX_C_WARNINGS})
  set(corpora ${AMX_FUZZ_GENERATED}/${target})
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${target})
    list(PREPEND corpora ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${target})
  endif()
  add_test(NAME fuzz_${target}_corpus COMMAND fuzz_${target}_replay ${corpora})
  set_tests_properties(fuzz_${target}_corpus PROPERTIES FIXTURES_REQUIRED amx_fuzz_corpus TIMEOUT 300)
  if(AMX_FUZZ)
    add_executable(fuzz_${target} fuzz_${target}.c)
    target_link_libraries(fuzz_${target} PRIVATE amx_fuzz_common)
    target_compile_options(fuzz_${target} PRIVATE ${AMX_C_WARNINGS})
    target_link_options(fuzz_${target} PRIVATE -fsanitize=fuzzer)
  endif()
endforeach()

# Determinism across optimisation levels: tests/test_threads.c built against
# a copy of the library compiled at -O0 must print the same scenario hashes
# as the normal (optimised) build. Skipped in Debug builds (both are -O0).
if(NOT CMAKE_BUILD_TYPE STREQUAL "Debug" AND NOT AMX_FUZZ)
  add_library(animix_O0 STATIC ${AMX_SOURCES} ${AMX_IO_SOURCES} ${AMX_ASSIMP_SOURCES})
  target_include_directories(animix_O0 PUBLIC ${PROJECT_SOURCE_DIR}/include
    PRIVATE ${PROJECT_SOURCE_DIR}/src ${PROJECT_SOURCE_DIR}/src/base ${CJSON_INCLUDE_DIRS})
  target_compile_definitions(animix_O0 PRIVATE AMX_HAVE_ASSIMP=0)
  target_compile_options(animix_O0 PRIVATE -O0)
  target_link_libraries(animix_O0 PUBLIC m PRIVATE ${CJSON_LIBRARIES})
  add_executable(test_threads_O0 ${PROJECT_SOURCE_DIR}/tests/test_threads.c ${PROJECT_SOURCE_DIR}/tests/harness.c)
  target_include_directories(test_threads_O0 PRIVATE ${PROJECT_SOURCE_DIR}/tests ${PROJECT_SOURCE_DIR}/src
    ${PROJECT_SOURCE_DIR}/src/base)
  target_compile_definitions(test_threads_O0 PRIVATE AMX_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  target_compile_options(test_threads_O0 PRIVATE -O0 ${AMX_C_WARNINGS})
  target_link_libraries(test_threads_O0 PRIVATE animix_O0)
  add_test(NAME determinism_O0_vs_O2
    COMMAND sh -c "a=$(\"$0\" --hash) && b=$(\"$1\" --hash) && test -n \"$a\" && test \"$a\" = \"$b\" || { echo \"optimised: $a\"; echo \"-O0: $b\"; exit 1; }"
      $<TARGET_FILE:test_threads> $<TARGET_FILE:test_threads_O0>)
endif()
