// SPDX-License-Identifier: Apache-2.0
// The committed test vectors (vectors.inc, written by gen_vectors.cpp) in namespace acs::target.
#pragma once

#include "vector_cases.hpp"

namespace acs::target {

#include "vectors.inc"

inline constexpr unsigned kVectorCaseCount = sizeof(kVectorCases) / sizeof(kVectorCases[0]);
inline constexpr unsigned kVectorStepCount = sizeof(kVectorSteps) / sizeof(kVectorSteps[0]);

}  // namespace acs::target
