// SPDX-License-Identifier: Apache-2.0
// Inputs shared by the core benchmarks: Example 1's spacecraft on its orbit.
#pragma once

#include <cstdint>

#include "acs/controller.hpp"

namespace acs::bench {

ControllerParams example1_params();
ControllerParams example2_params();
// The input sample at step i (dt = 0.1 s): attitude and orbit change slowly with i.
ControllerInputs sample(std::int64_t i);
// Example 2's boundary conditions.
BoundaryConditions example2_boundary();

}  // namespace acs::bench
