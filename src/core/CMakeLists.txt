add_library(acs_core STATIC
  status.cpp
  quaternion.cpp
  unit_vector.cpp
  vector_model.cpp
  stabilization.cpp
  lyapunov_pointing.cpp
  reorientation.cpp
  guidance.cpp
  limits.cpp
  controller.cpp)
add_library(acs::core ALIAS acs_core)
target_include_directories(acs_core PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>)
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
endif()
