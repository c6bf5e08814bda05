// SPDX-License-Identifier: Apache-2.0
// The paper's Example 2 boundary conditions for Theorem 2's reorientation plan (t0 = 0 s,
// t1 = 1000 s), shared by the reorientation unit tests and the core benchmarks.
#pragma once

#include "acs/reorientation.hpp"

namespace acs::test {

inline BoundaryConditions example2_boundary() {
  BoundaryConditions bc;
  bc.t0_s = 0.0;
  bc.t1_s = 1000.0;
  bc.q_B_t0 = Vec3(-0.162161484770419, 0.635129976541619, -0.755191078969618);
  bc.q_B_dot_t0 = Vec3(0.296186315679564, -0.828484883752114, -0.760371266945204) * 1e-4;
  bc.q_B_t1 = Vec3(0.25, 0.433012701892219, -0.866025403784439);
  bc.q_B_dot_t1 = Vec3::Zero();
  return bc;
}

}  // namespace acs::test
