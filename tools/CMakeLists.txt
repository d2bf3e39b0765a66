# The animix command-line tool (tools/animix) and its test (tests/test_cli.sh).
option(AMX_BUILD_TOOLS "Build the animix command-line tool (needs libstb-dev)" ON)
if(NOT AMX_BUILD_TOOLS)
  return()
endif()
find_package(PkgConfig QUIET)
if(PKG_CONFIG_FOUND)
  pkg_check_modules(STB QUIET stb)
endif()
find_path(AMX_STB_INCLUDE_DIR stb/stb_image_write.h HINTS ${STB_INCLUDEDIR}/..)
find_library(AMX_STB_LIBRARY stb HINTS ${STB_LIBRARY_DIRS})
if(NOT AMX_STB_INCLUDE_DIR OR NOT AMX_STB_LIBRARY)
  message(FATAL_ERROR "animix tool: stb not found: install libstb-dev, or configure with -DAMX_BUILD_TOOLS=OFF")
endif()
find_package(Threads REQUIRED)

file(GLOB AMX_CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/animix/*.c)
# The target cannot be called "animix" (the library is); the program is.
add_executable(animix_cli ${AMX_CLI_SOURCES})
set_target_properties(animix_cli PROPERTIES OUTPUT_NAME animix)
target_include_directories(animix_cli PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/animix)
target_include_directories(animix_cli SYSTEM PRIVATE ${AMX_STB_INCLUDE_DIR})
target_compile_definitions(animix_cli PRIVATE _POSIX_C_SOURCE=200809L
  AMX_CLI_FONT_DIR="/usr/share/fonts/truetype/dejavu")
target_compile_options(animix_cli PRIVATE ${AMX_C_WARNINGS})
target_link_libraries(animix_cli PRIVATE animix_io animix ${AMX_STB_LIBRARY} Threads::Threads m)
install(TARGETS animix_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(FILES ${PROJECT_SOURCE_DIR}/docs/animix.1 DESTINATION ${CMAKE_INSTALL_MANDIR}/man1)

if(AMX_BUILD_TESTS)
  add_test(NAME cli COMMAND sh ${PROJECT_SOURCE_DIR}/tests/test_cli.sh $<TARGET_FILE:animix_cli>
    ${PROJECT_SOURCE_DIR}/../shared/data)
  set_tests_properties(cli PROPERTIES TIMEOUT 600)
endif()
