// SPDX-License-Identifier: Apache-2.0
#include "acs/status.hpp"

namespace acs {

const char* to_string(Status s) noexcept {
  switch (s) {
    case Status::kOk: return "ok";
    case Status::kNonFinite: return "non_finite";
    case Status::kZeroVector: return "zero_vector";
    case Status::kNotUnit: return "not_unit";
    case Status::kOutOfRange: return "out_of_range";
    case Status::kTimeNotIncreasing: return "time_not_increasing";
    case Status::kInputMissing: return "input_missing";
    case Status::kBadInertia: return "bad_inertia";
    case Status::kBadGain: return "bad_gain";
    case Status::kBadLimit: return "bad_limit";
    case Status::kBadGuidance: return "bad_guidance";
    case Status::kBadMode: return "bad_mode";
    case Status::kBadTimeSpan: return "bad_time_span";
    case Status::kPlanSingular: return "plan_singular";
    case Status::kPlanRepaired: return "plan_repaired";
    case Status::kAntipodalEscape: return "antipodal_escape";
    case Status::kSafeMode: return "safe_mode";
    case Status::kNotInitialized: return "not_initialized";
    case Status::kRepeatedCommand: return "repeated_command";
  }
  return "unknown";
}

}  // namespace acs
