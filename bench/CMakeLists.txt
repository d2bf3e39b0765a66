# Benchmarks: built with the project, never run by ctest.
#   bench/bench_load [--bones 67] [--fps 30] [--seconds 60] [--runs 21] [--kind linear|tcb|both]
#   bench/bench_load --file ../shared/data/gltf/robot.glb   (a real file, converted to .amx)
#   bench/bench_load --scaling [--runs 5] [--only gltf]   (time at n and 10 n per dimension, tests/scaling_cases.h)
add_executable(bench_load bench_load.c)
target_link_libraries(bench_load PRIVATE animix_io animix m)
target_include_directories(bench_load PRIVATE ${PROJECT_SOURCE_DIR}/src ${PROJECT_SOURCE_DIR}/src/base
  ${PROJECT_SOURCE_DIR}/tests)
target_compile_options(bench_load PRIVATE ${AMX_C_WARNINGS})

#   bench/bench_ik [--runs 21] [--solves 100000]   (two-bone, aim and chain IK, ns per solve)
add_executable(bench_ik bench_ik.c)
target_link_libraries(bench_ik PRIVATE animix m)
target_compile_options(bench_ik PRIVATE ${AMX_C_WARNINGS})

#   bench/bench_anim [--runs 21] [--frames 2000] [--characters 1000] [--threads 2] [--only WORKLOAD] [--tol 0.1|1]
#   (issue 6 workloads, generic mixer vs the pose path, and compressed clips on the pose path at 0.1 mm and
#   1 mm: csample_forward, csample_random, cmix3_model; results in docs/performance.md)
find_package(Threads REQUIRED)
add_executable(bench_anim bench_anim.c)
target_link_libraries(bench_anim PRIVATE animix_io animix Threads::Threads m)
target_include_directories(bench_anim PRIVATE ${PROJECT_SOURCE_DIR}/src ${PROJECT_SOURCE_DIR}/src/base)
target_compile_definitions(bench_anim PRIVATE AMX_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_compile_options(bench_anim PRIVATE ${AMX_C_WARNINGS})

#   bench/bench_compress [--runs 11] [--frames 2000] [--only SUBSTRING] [--rate HZ] [--mm 0.1] [--deg 0.01]
#   (compressed clips on ../shared/data and the size workload; results in docs/performance.md)
add_executable(bench_compress bench_compress.c)
target_link_libraries(bench_compress PRIVATE animix_io animix m)
target_include_directories(bench_compress PRIVATE ${PROJECT_SOURCE_DIR}/src ${PROJECT_SOURCE_DIR}/src/base)
target_compile_definitions(bench_compress PRIVATE AMX_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_compile_options(bench_compress PRIVATE ${AMX_C_WARNINGS})
