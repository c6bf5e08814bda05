# SPDX-License-Identifier: Apache-2.0
# Controller::step test vectors (vectors.inc, committed), replayed by the host core and by the
# core built for the Cortex-M7.
#   hosted build (host, aarch64): gen_target_vectors (writes vectors.inc; target
#     regen_target_vectors) and the ctest test target_vectors_host;
#   bare-metal build (toolchains/cortex-m7.cmake): acs_target_vectors.elf and
#     acs_target_fault.elf, run by ctest under qemu-system-arm -M mps2-an500.

if(ACS_HOSTED)
  add_executable(gen_target_vectors gen_vectors.cpp)
  target_link_libraries(gen_target_vectors PRIVATE acs::core)
  add_custom_target(regen_target_vectors
    COMMAND gen_target_vectors ${CMAKE_CURRENT_SOURCE_DIR}/vectors.inc
    COMMENT "Writing ${CMAKE_CURRENT_SOURCE_DIR}/vectors.inc from this build's core"
    VERBATIM)

  add_executable(test_vectors_host test_vectors_host.cpp)
  target_link_libraries(test_vectors_host PRIVATE acs::core)
  target_compile_options(test_vectors_host PRIVATE -Wall -Wextra)
  # On a cross build (aarch64) ctest runs it through CMAKE_CROSSCOMPILING_EMULATOR.
  add_test(NAME target_vectors_host COMMAND test_vectors_host)
  set_tests_properties(target_vectors_host PROPERTIES LABELS "unit;target" TIMEOUT 120)
  return()
endif()

# ---------------------------------------------------------------- bare metal (Cortex-M7)
# The target-selection flags come from the toolchain's CMAKE_<LANG>_FLAGS_INIT; a
# -DCMAKE_CXX_FLAGS=... on the first configure replaces them (then the core is built for the
# compiler's default armv4t soft-float multilib and nothing links). Add flags through the
# CFLAGS/CXXFLAGS environment variables instead: CMake puts those in front of the _INIT ones.
foreach(_lang C CXX)
  if(NOT CMAKE_${_lang}_FLAGS MATCHES "-mcpu=cortex-m7")
    message(FATAL_ERROR "CMAKE_${_lang}_FLAGS (${CMAKE_${_lang}_FLAGS}) lacks the Cortex-M7 "
            "flags of toolchains/cortex-m7.cmake: pass extra flags in ${_lang}FLAGS (the "
            "environment), not -DCMAKE_${_lang}_FLAGS")
  endif()
endforeach()
set(ACS_M7_BOARD_DIR ${PROJECT_SOURCE_DIR}/toolchains/cortex-m7)
set(ACS_M7_LINKER_SCRIPT ${ACS_M7_BOARD_DIR}/mps2-an500.ld)

# Startup code, vector table, semihosting and SysTick (toolchains/cortex-m7/startup.c).
add_library(acs_m7_startup OBJECT ${ACS_M7_BOARD_DIR}/startup.c)
target_include_directories(acs_m7_startup PUBLIC ${ACS_M7_BOARD_DIR})
target_compile_options(acs_m7_startup PRIVATE -Wall -Wextra)

# acs_m7_program(<name> SOURCES ... [LIBS ...]): an ELF for the board. Linked by the C driver
# with newlib + librdimon (printf over semihosting) and no C++ runtime library: the programs
# use no exceptions, RTTI, iostreams or operator new (libstdc++-arm-none-eabi-newlib is not
# installed; only the C++ headers are).
function(acs_m7_program name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES} $<TARGET_OBJECTS:acs_m7_startup>)
  target_include_directories(${name} PRIVATE ${ACS_M7_BOARD_DIR} ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} m)
  target_compile_options(${name} PRIVATE
    $<$<COMPILE_LANGUAGE:CXX>:-fno-exceptions -fno-rtti -fno-threadsafe-statics>
    -Wall -Wextra)
  target_link_options(${name} PRIVATE
    -T${ACS_M7_LINKER_SCRIPT} --specs=rdimon.specs -nostartfiles
    -Wl,--gc-sections -Wl,-Map=$<TARGET_FILE:${name}>.map)
  set_target_properties(${name} PROPERTIES
    SUFFIX .elf LINKER_LANGUAGE C LINK_DEPENDS ${ACS_M7_LINKER_SCRIPT})
endfunction()

acs_m7_program(acs_target_vectors SOURCES target_main.cpp LIBS acs::core)
acs_m7_program(acs_target_fault SOURCES fault_probe.c)

# qemu-system-arm: the MPS2 AN500 FPGA image (Cortex-M7, FPv5-D16), semihosting for stdout
# and the exit status, -icount for exact instruction counts; timeout -s KILL in case the
# program hangs (qemu never returns then).
find_program(ACS_QEMU_SYSTEM_ARM qemu-system-arm)
find_program(ACS_TIMEOUT timeout)
set(ACS_M7_ICOUNT_SHIFT 6 CACHE STRING
    "qemu -icount shift for the Cortex-M7 tests (>= 6 resolves single instructions)")
if(ACS_QEMU_SYSTEM_ARM AND ACS_TIMEOUT)
  set(_qemu ${ACS_TIMEOUT} -s KILL 120 ${ACS_QEMU_SYSTEM_ARM} -M mps2-an500 -nographic
      -semihosting-config enable=on,target=native -icount shift=${ACS_M7_ICOUNT_SHIFT}
      -kernel)
  add_test(NAME target_vectors_m7 COMMAND ${_qemu} $<TARGET_FILE:acs_target_vectors>)
  add_test(NAME target_fault_m7
           COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/expect_fault.sh ${_qemu}
                   $<TARGET_FILE:acs_target_fault>)
  set_tests_properties(target_vectors_m7 target_fault_m7 PROPERTIES
    LABELS "target" TIMEOUT 180)
else()
  message(WARNING "qemu-system-arm or timeout not found: the Cortex-M7 tests are not "
                  "registered (toolchains/setup.sh installs qemu-system-arm)")
endif()
