# --- core ---
acs_add_gtest(test_controller SOURCES test_controller.cpp ../support/alloc_counter.cpp LIBS acs::core)

# --- core math (formulas vs independent computations) ---
acs_add_gtest(test_core_math
  SOURCES test_core_quaternion.cpp test_core_vector_model.cpp test_core_guidance.cpp
          test_core_reorientation.cpp test_core_limits.cpp
  LIBS acs::core)

# --- plant (sim) ---
acs_add_gtest(test_plant SOURCES test_plant.cpp LIBS acs::plant)
