# Every examples/*.c is built and run as a test.
file(GLOB AMX_EXAMPLE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.c)
foreach(src IN LISTS AMX_EXAMPLE_SOURCES)
  get_filename_component(name ${src} NAME_WE)
  add_executable(example_${name} ${src})
  target_link_libraries(example_${name} PRIVATE animix m)
  target_compile_options(example_${name} PRIVATE ${AMX_C_WARNINGS})
  add_test(NAME example_${name} COMMAND example_${name})
endforeach()
