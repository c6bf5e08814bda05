# SPDX-License-Identifier: Apache-2.0
# Cross toolchain: bare-metal Arm Cortex-M7 with the double-precision FPU (FPv5-D16), Debian 12
# gcc-arm-none-eabi + newlib. Install with toolchains/setup.sh.
#   cmake --preset cortex-m7        (or -DCMAKE_TOOLCHAIN_FILE=toolchains/cortex-m7.cmake)
# CMAKE_SYSTEM_NAME Generic turns ACS_HOSTED off (top-level CMakeLists.txt): only the flight
# core and its on-target test program (tests/target) are built; DDS, the task, the simulator
# and the host tests are left out.
set(CMAKE_SYSTEM_NAME Generic)
set(CMAKE_SYSTEM_PROCESSOR cortex-m7)

set(CMAKE_C_COMPILER arm-none-eabi-gcc)
set(CMAKE_CXX_COMPILER arm-none-eabi-g++)
set(CMAKE_ASM_COMPILER arm-none-eabi-gcc)

# Target selection (not project policy): Cortex-M7, double-precision FPU, hard-float ABI,
# Thumb-2. They select the newlib/libgcc multilib thumb/v7e-m+dp/hard.
set(_acs_m7_flags "-mcpu=cortex-m7 -mfpu=fpv5-d16 -mfloat-abi=hard -mthumb")
set(CMAKE_C_FLAGS_INIT "${_acs_m7_flags}")
set(CMAKE_CXX_FLAGS_INIT "${_acs_m7_flags}")
set(CMAKE_ASM_FLAGS_INIT "${_acs_m7_flags}")

# No OS to run a test executable on while configuring: compiler checks build a static library.
set(CMAKE_TRY_COMPILE_TARGET_TYPE STATIC_LIBRARY)

# Search only the arm-none-eabi tree (newlib) for libraries, headers and packages; host
# programs (qemu-system-arm, arm-none-eabi-size) are found on the host.
set(CMAKE_FIND_ROOT_PATH /usr/lib/arm-none-eabi)
set(CMAKE_FIND_ROOT_PATH_MODE_PROGRAM NEVER)
set(CMAKE_FIND_ROOT_PATH_MODE_LIBRARY ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_INCLUDE ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_PACKAGE ONLY)

# Eigen is header-only and architecture-independent (libeigen3-dev, Architecture: all): its
# package file is /usr/share/eigen3/cmake, outside the arm-none-eabi root, so the root-path
# search above does not see it. A <Package>_DIR is used as given (not re-rooted), so point
# find_package(Eigen3) at it. It adds -isystem /usr/include/eigen3 only: the host's
# /usr/include is not on arm-none-eabi-gcc's search list, so no host header comes with it.
if(NOT DEFINED Eigen3_DIR AND EXISTS /usr/share/eigen3/cmake/Eigen3Config.cmake)
  set(Eigen3_DIR /usr/share/eigen3/cmake CACHE PATH "Eigen3 package (arch-independent headers)")
endif()

# Programs that run on the target are linked by tests/target with its own startup code and
# linker script (toolchains/cortex-m7/) and run under qemu-system-arm -M mps2-an500.
