# SPDX-License-Identifier: Apache-2.0
# Cross toolchain: 64-bit Arm Linux (Debian 12 crossbuild-essential-arm64 + multiarch arm64
# libraries). Install with toolchains/setup.sh. Compilers and search paths only: the project's
# flags stay in the project's CMake files.
#   cmake --preset aarch64          (or -DCMAKE_TOOLCHAIN_FILE=toolchains/aarch64-linux-gnu.cmake)
set(CMAKE_SYSTEM_NAME Linux)
set(CMAKE_SYSTEM_PROCESSOR aarch64)

set(CMAKE_C_COMPILER aarch64-linux-gnu-gcc)
set(CMAKE_CXX_COMPILER aarch64-linux-gnu-g++)

# Debian multiarch: arm64 libraries and their CMake package files live in
# /usr/lib/aarch64-linux-gnu (cyclonedds-dev:arm64, libgtest-dev:arm64, libc6:arm64), headers
# that are the same for every architecture in /usr/include (Eigen, toml++), Eigen's package
# file in /usr/share/eigen3/cmake. So the root is "/" and the library architecture selects the
# arm64 directories: find_library/find_package look in <prefix>/lib/aarch64-linux-gnu, never
# in /usr/lib/x86_64-linux-gnu. The cross compiler's own search list already has
# /usr/include/aarch64-linux-gnu ahead of /usr/include.
set(CMAKE_LIBRARY_ARCHITECTURE aarch64-linux-gnu)
set(CMAKE_FIND_ROOT_PATH /)
set(CMAKE_FIND_ROOT_PATH_MODE_PROGRAM NEVER)   # host tools (idlc, qemu) are amd64
set(CMAKE_FIND_ROOT_PATH_MODE_LIBRARY ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_INCLUDE ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_PACKAGE ONLY)
# Belt and braces: never let an amd64 library directory satisfy a search.
list(APPEND CMAKE_IGNORE_PATH /usr/lib/x86_64-linux-gnu /lib/x86_64-linux-gnu)

# Cyclone DDS's idlc_generate() finds the host idlc itself when cross compiling
# (find_program(idlc NO_CMAKE_FIND_ROOT_PATH) in CycloneDDS/idlc/Generate.cmake); the generated
# C is compiled by the cross compiler, so its type descriptors match the target.

# Test programs (ctest, gtest_discover_tests) run under user-mode qemu. With libc6:arm64
# installed (multiarch), the arm64 loader and libraries are in /lib and /usr/lib/
# aarch64-linux-gnu, so the emulator's prefix is "/". (The dpkg-cross tree
# /usr/aarch64-linux-gnu is only a fallback: with libc6:arm64 also installed, mixing the two
# hangs DDS programs.)
find_program(ACS_QEMU_AARCH64 qemu-aarch64)
if(ACS_QEMU_AARCH64)
  if(EXISTS /lib/ld-linux-aarch64.so.1)
    set(CMAKE_CROSSCOMPILING_EMULATOR "${ACS_QEMU_AARCH64};-L;/")
  else()
    set(CMAKE_CROSSCOMPILING_EMULATOR "${ACS_QEMU_AARCH64};-L;/usr/aarch64-linux-gnu")
  endif()
endif()
