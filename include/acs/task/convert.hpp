// SPDX-License-Identifier: Apache-2.0
// Conversions between the bus messages (acs/task/bus.hpp) and the controller's types. Pure;
// used by the executive, the simulator's in-process port and the fuzzers.
#pragma once

#include "acs/controller.hpp"
#include "acs/task/bus.hpp"

namespace acs::task {

ControllerInputs to_inputs(const SensorSampleMsg& s) noexcept;

// The torque command answering `answered` (sequence_number: the task's own counter).
TorqueCommandMsg make_torque(const ControllerOutputs& out, std::uint64_t sequence,
                             const SensorSampleMsg& answered) noexcept;

// Applies one ModeCommand to the controller; returns the controller's status (kBadMode for an
// unknown kind).
Status apply_mode_command(Controller& c, const ModeCommandMsg& m) noexcept;

}  // namespace acs::task
