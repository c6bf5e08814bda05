# SPDX-License-Identifier: Apache-2.0
add_library(acs_core STATIC
  status.cpp
  quaternion.cpp
  unit_vector.cpp
  vector_model.cpp
  stabilization.cpp
  lyapunov_pointing.cpp
  reorientation.cpp
  guidance.cpp
  pass_predictor.cpp
  limits.cpp
  controller.cpp)
add_library(acs::core ALIAS acs_core)
target_include_directories(acs_core PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
# Installed and exported as acs::core (cmake/AcsPackage.cmake), the name of the alias above.
set_target_properties(acs_core PROPERTIES EXPORT_NAME core)
target_link_libraries(acs_core PUBLIC Eigen3::Eigen)
# Eigen must never allocate inside the core: any dynamic allocation asserts.
target_compile_definitions(acs_core PRIVATE EIGEN_NO_MALLOC)
target_compile_features(acs_core PUBLIC cxx_std_20)

# Link-time optimization in optimized builds: the core is many small functions across files.
include(CheckIPOSupported)
check_ipo_supported(RESULT acs_ipo_ok OUTPUT acs_ipo_msg LANGUAGES CXX)
if(acs_ipo_ok)
  set_property(TARGET acs_core PROPERTY INTERPROCEDURAL_OPTIMIZATION_RELEASE TRUE)
  set_property(TARGET acs_core PROPERTY INTERPROCEDURAL_OPTIMIZATION_RELWITHDEBINFO TRUE)
  # GCC: fat LTO objects (GIMPLE bytecode and machine code). The in-tree programs still get
  # link-time optimization (GCC's linker plugin uses the bytecode); the installed archive
  # has the bytecode removed (cmake/AcsPackage.cmake), so any compiler links it — clang
  # cannot link slim GCC LTO objects ("plugin needed to handle lto object"). -ffat-lto-objects
  # comes after CMake's -fno-fat-lto-objects on the command line, so it wins.
  if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
    target_compile_options(acs_core PRIVATE -ffat-lto-objects)
  endif()
endif()
