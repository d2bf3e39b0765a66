cmake_minimum_required(VERSION 3.16)
# AMX_CORE_ONLY: only the core library (animix, animix_shared), the examples and
# the tests that need nothing else: no animix_io (cJSON, Assimp), tool, fuzz
# targets, benchmarks, header check or C++ compiler. For cross builds, e.g.
# the emulated AArch64 (NEON) run of scripts/ci-neon.sh.
option(AMX_CORE_ONLY "Build only the core library, the examples and the core tests" OFF)
if(AMX_CORE_ONLY)
  project(animix VERSION 0.1.0 LANGUAGES C)
else()
  project(animix VERSION 0.1.0 LANGUAGES C CXX)
endif()

# ---- options ------------------------------------------------------------------
option(AMX_WERROR "Treat warnings as errors" OFF)
option(AMX_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(AMX_BUILD_TESTS "Build the tests, examples and header checks" ON)

set(CMAKE_C_STANDARD 11)
set(CMAKE_C_STANDARD_REQUIRED ON)
set(CMAKE_C_EXTENSIONS OFF)
set(CMAKE_CXX_STANDARD 11)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "Build type" FORCE)
endif()

include(GNUInstallDirs)

set(AMX_C_WARNINGS
  -Wall -Wextra -Wpedantic -Wconversion -Wsign-conversion -Wshadow -Wstrict-prototypes
  -Wmissing-prototypes -Wdouble-promotion -Wcast-qual -Wundef -Wvla -Wformat=2
  -Wwrite-strings -Wswitch-enum)
set(AMX_CXX_WARNINGS -Wall -Wextra -Wpedantic -Wconversion -Wshadow)
if(AMX_WERROR)
  list(APPEND AMX_C_WARNINGS -Werror)
  list(APPEND AMX_CXX_WARNINGS -Werror)
endif()
# Same float results whatever the compiler decides about fused multiply-add.
add_compile_options(-ffp-contract=off)
if(AMX_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined -fno-sanitize-recover=all)
endif()
# Fuzzing build (clang): libFuzzer coverage plus ASan + UBSan everywhere; fuzz/ then
# also builds the libFuzzer targets (see fuzz/CMakeLists.txt, make fuzz).
option(AMX_FUZZ "Build the libFuzzer targets (clang only)" OFF)
if(AMX_FUZZ AND NOT CMAKE_C_COMPILER_ID MATCHES "Clang")
  message(WARNING "AMX_FUZZ needs clang (CC=clang): libFuzzer targets not built")
  set(AMX_FUZZ OFF)
endif()
if(AMX_FUZZ)
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined -fno-sanitize-recover=all)
endif()

# ---- the library: one folder per module ---------------------------------------
set(AMX_MODULES base kernel math value track animation mixer transform skeleton playlist io ik retarget pose motion compress character)
set(AMX_SOURCES "")
foreach(module IN LISTS AMX_MODULES)
  file(GLOB module_sources CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/src/${module}/*.c)
  list(APPEND AMX_SOURCES ${module_sources})
endforeach()
file(GLOB AMX_PUBLIC_HEADERS CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/include/animix/*.h)

add_library(animix_objects OBJECT ${AMX_SOURCES})
# Hidden visibility: the shared library exports exactly the AMX_API functions.
set_target_properties(animix_objects PROPERTIES POSITION_INDEPENDENT_CODE ON C_VISIBILITY_PRESET hidden)
target_include_directories(animix_objects PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
  PRIVATE ${PROJECT_SOURCE_DIR}/src ${PROJECT_SOURCE_DIR}/src/base)
target_compile_options(animix_objects PRIVATE ${AMX_C_WARNINGS})

add_library(animix STATIC $<TARGET_OBJECTS:animix_objects>)
add_library(animix_shared SHARED $<TARGET_OBJECTS:animix_objects>)
set_target_properties(animix_shared PROPERTIES OUTPUT_NAME animix
  VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR})
foreach(t animix animix_shared)
  target_include_directories(${t} PUBLIC
    $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  target_link_libraries(${t} PUBLIC m)
endforeach()
add_library(animix::animix ALIAS animix)
add_library(animix::animix_shared ALIAS animix_shared)

# ---- animix_io: importers and the JSON format (cJSON; Assimp when found) -----
set(AMX_INSTALL_TARGETS animix animix_shared)
if(NOT AMX_CORE_ONLY)
list(APPEND AMX_INSTALL_TARGETS animix_io)
find_package(cJSON REQUIRED)
# src/io/assimp/*.c is always compiled; it calls Assimp only when AMX_HAVE_ASSIMP.
file(GLOB AMX_ASSIMP_SOURCES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/src/io/assimp/*.c)
file(GLOB AMX_IO_SOURCES CONFIGURE_DEPENDS
  ${PROJECT_SOURCE_DIR}/src/io/gltf/*.c ${PROJECT_SOURCE_DIR}/src/io/bvh/*.c ${PROJECT_SOURCE_DIR}/src/io/json/*.c
  ${PROJECT_SOURCE_DIR}/src/io/import/*.c)
# The formats library: JSON, glTF, BVH (and Assimp) readers and writers.
add_library(animix_io STATIC ${AMX_IO_SOURCES} ${AMX_ASSIMP_SOURCES})
target_include_directories(animix_io PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>
  PRIVATE ${PROJECT_SOURCE_DIR}/src ${PROJECT_SOURCE_DIR}/src/base ${CJSON_INCLUDE_DIRS})
target_link_libraries(animix_io PUBLIC animix PRIVATE ${CJSON_LIBRARIES})
target_compile_options(animix_io PRIVATE ${AMX_C_WARNINGS})
add_library(animix::animix_io ALIAS animix_io)
option(AMX_WITH_ASSIMP "Build the Assimp importer when Assimp is found" ON)
if(AMX_WITH_ASSIMP)
  find_package(assimp QUIET)
endif()
if(assimp_FOUND)
  # NOTICE (stderr): seen even when the configure output is not.
  message(NOTICE "animix: importers: glTF, BVH, JSON, and Assimp (FBX, COLLADA, ...)")
  target_compile_definitions(animix_io PRIVATE AMX_HAVE_ASSIMP=1)
  target_link_libraries(animix_io PRIVATE assimp::assimp)
else()
  message(NOTICE "animix: importers: glTF, BVH, JSON; Assimp disabled: FBX and COLLADA need libassimp-dev")
  target_compile_definitions(animix_io PRIVATE AMX_HAVE_ASSIMP=0)
endif()
endif() # NOT AMX_CORE_ONLY

# ---- install, CMake package, pkg-config ---------------------------------------
include(CMakePackageConfigHelpers)
install(TARGETS ${AMX_INSTALL_TARGETS} EXPORT animixTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(FILES ${AMX_PUBLIC_HEADERS} DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/animix)
install(EXPORT animixTargets NAMESPACE animix:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/animix)
configure_package_config_file(cmake/animixConfig.cmake.in ${PROJECT_BINARY_DIR}/animixConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/animix)
write_basic_package_version_file(${PROJECT_BINARY_DIR}/animixConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/animixConfig.cmake ${PROJECT_BINARY_DIR}/animixConfigVersion.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/animix)
# The .pc file finds its prefix relative to itself, so the install is relocatable.
file(RELATIVE_PATH AMX_PC_TO_PREFIX "/prefix/${CMAKE_INSTALL_LIBDIR}/pkgconfig" "/prefix")
string(REGEX REPLACE "/$" "" AMX_PC_TO_PREFIX "${AMX_PC_TO_PREFIX}")
configure_file(cmake/animix.pc.in ${PROJECT_BINARY_DIR}/animix.pc @ONLY)
install(FILES ${PROJECT_BINARY_DIR}/animix.pc DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig)

# ---- tests, examples, header checks -------------------------------------------
if(AMX_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
  add_subdirectory(examples)
  if(NOT AMX_CORE_ONLY)
    add_subdirectory(fuzz)
  endif()
endif()
if(AMX_CORE_ONLY)
  return()
endif()

# ---- the animix command-line tool ------------------------------------------------
add_subdirectory(tools)

# ---- benchmarks (built, not run by ctest) -------------------------------------
add_subdirectory(bench)
