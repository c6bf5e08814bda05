// SPDX-License-Identifier: Apache-2.0
// Status codes returned by every fallible core function (no exceptions in flight code).
#pragma once

#include <cstdint>

namespace acs {

enum class Status : std::uint8_t {
  kOk = 0,
  // Input data
  kNonFinite,            // a NaN or Inf in an input vector or scalar
  kZeroVector,           // a vector whose norm is ~0 where a direction is needed
  kNotUnit,              // a unit vector or quaternion whose norm is outside the tolerance
  kOutOfRange,           // a finite value outside its physical range
  kTimeNotIncreasing,    // sample time equal to or earlier than the previous one
  kInputMissing,         // a sample needed by the active mode is flagged invalid
  // Parameters (validate())
  kBadInertia,           // J not symmetric positive definite
  kBadGain,              // a gain not strictly positive (or negative where >= 0 is allowed)
  kBadLimit,             // a limit or tolerance not strictly positive
  kBadGuidance,          // a guidance parameter out of range
  kBadMode,              // an unknown mode value
  // Planning (Theorem 2)
  kBadTimeSpan,          // t1 <= t0, or a manoeuvre time too short or too long
  kPlanSingular,         // the auxiliary vector x(t) passes too close to the origin
  kPlanRepaired,         // a via point was inserted to keep x(t) away from the origin
  // Controller state (informational: the torque is valid)
  kAntipodalEscape,      // q_B near -e_B: an intermediate target drives it off the unstable point
  kSafeMode,             // the controller is in SAFE (rate damping or zero torque)
  kNotInitialized,       // step() called before a valid configure()
  // Task (the executive's answer to a command it did not hand to the controller)
  kRepeatedCommand,      // a ModeCommand whose counter is not above its writer's last one
};

// Static string, never null; "unknown" for a value outside the enum.
const char* to_string(Status s) noexcept;

// True where the torque produced along with this status is a normal control output.
constexpr bool is_ok(Status s) noexcept {
  return s == Status::kOk || s == Status::kPlanRepaired || s == Status::kAntipodalEscape;
}

}  // namespace acs
