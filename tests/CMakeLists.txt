# Every tests/test_*.c is one executable and one CTest test, linked with the
# harness and the static library.
add_library(amx_harness STATIC harness.c)
target_link_libraries(amx_harness PUBLIC animix)
target_compile_definitions(amx_harness PRIVATE AMX_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_compile_options(amx_harness PRIVATE ${AMX_C_WARNINGS})

file(GLOB AMX_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.c)
# AMX_CORE_ONLY: the tests calling nothing of animix_io (no glTF, BVH, Assimp,
# JSON or load.h function in their source, nor the scaling cases).
set(AMX_TEST_IO_LIBRARY animix_io)
if(AMX_CORE_ONLY)
  set(AMX_TEST_IO_LIBRARY "")
  set(core_sources "")
  foreach(src IN LISTS AMX_TEST_SOURCES)
    file(STRINGS ${src} io_calls REGEX "amx_(gltf|bvh|assimp)_|amx_asset_(load|save)_json|amx_asset_load_(file|memory)|amx__(json|gltf)_|scaling_cases[.]h")
    if(NOT io_calls)
      list(APPEND core_sources ${src})
    endif()
  endforeach()
  set(AMX_TEST_SOURCES ${core_sources})
endif()
foreach(src IN LISTS AMX_TEST_SOURCES)
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE amx_harness ${AMX_TEST_IO_LIBRARY} animix m)
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/src
    ${PROJECT_SOURCE_DIR}/src/base)
  target_compile_options(${name} PRIVATE ${AMX_C_WARNINGS})
  target_compile_definitions(${name} PRIVATE AMX_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  add_test(NAME ${name} COMMAND ${name})
  # 77: a case was skipped (../shared/data or Assimp absent): CTest says so.
  set_tests_properties(${name} PROPERTIES TIMEOUT 300 SKIP_RETURN_CODE 77)
endforeach()

# 10 000 mixer frames per file of ../shared/data against a double-precision
# reference: about 40 s of CPU under ASan + UBSan.
if(TARGET test_mixer_reference_data)
  set_tests_properties(test_mixer_reference_data PROPERTIES TIMEOUT 900)
endif()

# test_compress measures the embedded character of `animix demo`.
if(TARGET test_compress)
  target_sources(test_compress PRIVATE ${PROJECT_SOURCE_DIR}/tools/animix/demo_character.c)
  target_include_directories(test_compress PRIVATE ${PROJECT_SOURCE_DIR}/tools/animix)
endif()

if(AMX_CORE_ONLY)
  return()
endif()

# test_gltf_write leaves its outputs for the readers of tests/node (below).
set(AMX_GLTF_OUT ${CMAKE_CURRENT_BINARY_DIR}/gltf_write_out)
file(MAKE_DIRECTORY ${AMX_GLTF_OUT})
target_compile_definitions(test_gltf_write PRIVATE AMX_GLTF_OUT="${AMX_GLTF_OUT}")
# test_writers_cli runs the animix tool (tools/, configured later: the
# generator expression is resolved at generation) and leaves its outputs there too.
target_compile_definitions(test_writers_cli PRIVATE AMX_GLTF_OUT="${AMX_GLTF_OUT}")
if(NOT DEFINED AMX_BUILD_TOOLS OR AMX_BUILD_TOOLS) # the option is declared in tools/
  target_compile_definitions(test_writers_cli PRIVATE AMX_CLI="$<TARGET_FILE:animix_cli>")
  add_dependencies(test_writers_cli animix_cli)
endif()
set(AMX_BVH_OUT ${CMAKE_CURRENT_BINARY_DIR}/bvh_write_out)
file(MAKE_DIRECTORY ${AMX_BVH_OUT})
target_compile_definitions(test_bvh_write PRIVATE AMX_BVH_OUT="${AMX_BVH_OUT}")

# Independent readers of those outputs (tests/node): the Khronos glTF validator
# and three.js's GLTFLoader + AnimationMixer, installed by node_checks_install
# from the committed lockfile into the build folder. They skip (exit 77) when
# the packages could not be installed; without node they are not added.
find_program(AMX_NODE node)
if(AMX_NODE)
  set(AMX_NODE_DIR ${CMAKE_BINARY_DIR}/node-checks)
  add_test(NAME node_checks_install COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/node/install.sh ${AMX_NODE_DIR})
  set_tests_properties(node_checks_install PROPERTIES FIXTURES_SETUP node_packages TIMEOUT 600)
  set_tests_properties(test_gltf_write test_writers_cli PROPERTIES FIXTURES_SETUP gltf_outputs)
  add_test(NAME gltf_validator COMMAND ${AMX_NODE} ${AMX_NODE_DIR}/validate.mjs ${AMX_GLTF_OUT})
  add_test(NAME gltf_three_readback COMMAND ${AMX_NODE} ${AMX_NODE_DIR}/three_readback.mjs ${AMX_GLTF_OUT})
  set_tests_properties(gltf_validator gltf_three_readback PROPERTIES FIXTURES_REQUIRED "node_packages;gltf_outputs"
    SKIP_RETURN_CODE 77 TIMEOUT 300)
  set_tests_properties(test_bvh_write PROPERTIES FIXTURES_SETUP bvh_outputs)
  add_test(NAME bvh_three_readback COMMAND ${AMX_NODE} ${AMX_NODE_DIR}/three_bvh.mjs ${AMX_BVH_OUT})
  set_tests_properties(bvh_three_readback PROPERTIES FIXTURES_REQUIRED "node_packages;bvh_outputs"
    SKIP_RETURN_CODE 77 TIMEOUT 300)
else()
  message(STATUS "animix: node not found: the glTF validator and three.js checks are skipped")
endif()

# Each public header compiles alone, as C11 and as C++11.
set(AMX_HEADER_CHECK_SOURCES "")
foreach(header IN LISTS AMX_PUBLIC_HEADERS)
  get_filename_component(hname ${header} NAME_WE)
  foreach(ext c cpp)
    set(out ${CMAKE_CURRENT_BINARY_DIR}/hdrchk/${hname}_alone.${ext})
    file(WRITE ${out}.tmp "#include \"animix/${hname}.h\"\n#include \"animix/${hname}.h\"\nint amx_header_check_${hname}_${ext}(void);\nint amx_header_check_${hname}_${ext}(void) { return 0; }\n")
    configure_file(${out}.tmp ${out} COPYONLY)
    list(APPEND AMX_HEADER_CHECK_SOURCES ${out})
  endforeach()
endforeach()
file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/hdrchk/main.c.tmp "int main(void) { return 0; }\n")
configure_file(${CMAKE_CURRENT_BINARY_DIR}/hdrchk/main.c.tmp ${CMAKE_CURRENT_BINARY_DIR}/hdrchk/main.c COPYONLY)
add_executable(header_check ${AMX_HEADER_CHECK_SOURCES} ${CMAKE_CURRENT_BINARY_DIR}/hdrchk/main.c)
target_include_directories(header_check PRIVATE ${PROJECT_SOURCE_DIR}/include)
target_compile_options(header_check PRIVATE $<$<COMPILE_LANGUAGE:C>:${AMX_C_WARNINGS}>
  $<$<COMPILE_LANGUAGE:CXX>:${AMX_CXX_WARNINGS}>)
add_test(NAME header_check COMMAND header_check)

# libanimix.so exports exactly the AMX_API functions; libanimix_io.a defines
# no unprefixed global function.
add_test(NAME exported_symbols COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/check_exports.sh ${PROJECT_SOURCE_DIR}/include
  $<TARGET_FILE:animix_shared> $<TARGET_FILE:animix_io>)

# The installed library works from an outside project (CMake package and pkg-config).
set(AMX_CONSUMER_FLAGS "")
if(AMX_SANITIZE)
  set(AMX_CONSUMER_FLAGS "-fsanitize=address,undefined")
endif()
add_test(NAME install_consumer
  COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/install/run.sh ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR} ${CMAKE_C_COMPILER}
    "${AMX_CONSUMER_FLAGS}")
set_tests_properties(install_consumer PROPERTIES TIMEOUT 300)
