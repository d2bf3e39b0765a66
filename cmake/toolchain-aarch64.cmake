# Cross build for AArch64 Linux with Debian's cross toolchain (the NEON
# kernels of the pose path), run under user-mode QEMU:
#   apt-get install gcc-aarch64-linux-gnu libc6-dev-arm64-cross qemu-user
#   cmake -S . -B build-aarch64 -DCMAKE_TOOLCHAIN_FILE=cmake/toolchain-aarch64.cmake -DAMX_CORE_ONLY=ON
# ctest then runs every test through qemu-aarch64 (CMAKE_CROSSCOMPILING_EMULATOR).
# scripts/ci-neon.sh does all of it. AMX_AARCH64_TRIPLE selects another triple.
set(CMAKE_SYSTEM_NAME Linux)
set(CMAKE_SYSTEM_PROCESSOR aarch64)

if(NOT AMX_AARCH64_TRIPLE)
  set(AMX_AARCH64_TRIPLE aarch64-linux-gnu)
endif()
set(CMAKE_C_COMPILER ${AMX_AARCH64_TRIPLE}-gcc)
set(CMAKE_CXX_COMPILER ${AMX_AARCH64_TRIPLE}-g++) # only without AMX_CORE_ONLY

# Target headers and libraries from the cross sysroot only, programs from the host.
set(CMAKE_FIND_ROOT_PATH /usr/${AMX_AARCH64_TRIPLE})
set(CMAKE_FIND_ROOT_PATH_MODE_PROGRAM NEVER)
set(CMAKE_FIND_ROOT_PATH_MODE_LIBRARY ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_INCLUDE ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_PACKAGE ONLY)

# Test executables run under qemu-aarch64 with the cross sysroot's loader and libc.
find_program(AMX_QEMU_AARCH64 qemu-aarch64)
if(AMX_QEMU_AARCH64)
  set(CMAKE_CROSSCOMPILING_EMULATOR ${AMX_QEMU_AARCH64} -L /usr/${AMX_AARCH64_TRIPLE})
endif()
