# Benchmarks: built with the project, never run by ctest.
#   bench/bench_load [--bones 67] [--fps 30] [--seconds 60] [--runs 21] [--kind linear|tcb|both]
add_executable(bench_load bench_load.c)
target_link_libraries(bench_load PRIVATE animix m)
target_include_directories(bench_load PRIVATE ${PROJECT_SOURCE_DIR}/src ${PROJECT_SOURCE_DIR}/src/base)
target_compile_options(bench_load PRIVATE ${AMX_C_WARNINGS})
