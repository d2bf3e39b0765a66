# Benchmarks: built with the project, never run by ctest.
#   bench/bench_load [--bones 67] [--fps 30] [--seconds 60] [--runs 21] [--kind linear|tcb|both]
#   bench/bench_load --file ../shared/data/gltf/robot.glb   (a real file, converted to .amx)
add_executable(bench_load bench_load.c)
target_link_libraries(bench_load PRIVATE animix_io animix m)
target_include_directories(bench_load PRIVATE ${PROJECT_SOURCE_DIR}/src ${PROJECT_SOURCE_DIR}/src/base)
target_compile_options(bench_load PRIVATE ${AMX_C_WARNINGS})

#   bench/bench_ik [--runs 21] [--solves 100000]   (two-bone, aim and chain IK, ns per solve)
add_executable(bench_ik bench_ik.c)
target_link_libraries(bench_ik PRIVATE animix m)
target_compile_options(bench_ik PRIVATE ${AMX_C_WARNINGS})
