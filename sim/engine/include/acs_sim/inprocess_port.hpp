// SPDX-License-Identifier: Apache-2.0
// The flight task linked into the simulator: the real acs::task::Executive (the same code
// acs_task runs over DDS) on the in-memory bus, in lockstep, with the simulated time as its
// clock. Each exchange pushes one SensorSample, runs one lockstep cycle and takes the torque
// that answers it; each command is a ModeCommand from the simulator's operator writer,
// acknowledged (accepted or refused) by the task's health, as over DDS.
#pragma once

#include <memory>

#include "acs/controller.hpp"
#include "acs/task/config.hpp"
#include "acs/task/executive.hpp"
#include "acs/task/in_memory_bus.hpp"
#include "acs_sim/sample.hpp"

namespace acs::sim {

// The simulator's sample ↔ the bus message (shared with the DDS bridge).
acs::task::SensorSampleMsg to_bus(const SensorSample& s);
void from_bus(const acs::task::TorqueCommandMsg& m, TorqueReply& r);
// A scenario's timed command as a ModeCommand (counter left 0).
acs::task::ModeCommandMsg to_bus(const TimedCommand& c);

class InProcessPort final : public ControllerPort {
 public:
  // The writer identities the simulator uses on the in-memory bus.
  static constexpr acs::task::WriterId kSensorWriter = 1;
  static constexpr acs::task::WriterId kOperatorWriter = 2;

  // The task configuration as acs_task would load it (validated by the loader); false if the
  // executive or the controller refuses it.
  bool configure(const acs::task::TaskConfig& cfg);
  // The controller's parameters with the default executive configuration.
  bool configure(const ControllerParams& params);
  void exchange(const SensorSample& sample, TorqueReply& reply) override;
  bool command(const TimedCommand& cmd) override;
  // A ModeCommand as given (its counter is set here); true if the task accepted it.
  bool command_raw(acs::task::ModeCommandMsg m);
  const Controller& controller() const { return exec_->controller(); }
  const ControllerOutputs& last_outputs() const { return exec_->last_outputs(); }
  const acs::task::Executive& executive() const { return *exec_; }
  const acs::task::ControllerHealthMsg& health() const { return bus_->latest_health(); }

 private:
  class SimClock final : public acs::task::Clock {
   public:
    std::int64_t monotonic_ns() noexcept override { return t_ns; }
    std::int64_t t_ns = 0;
  };
  // Fixed-size but large (the executive holds its sample and command buffers): on the heap,
  // once, at construction, never in the loop.
  struct State {
    acs::task::InMemoryBus bus;
    acs::task::Executive exec;
  };
  void advance_clock(std::int64_t t_ns);

  std::unique_ptr<State> state_ = std::make_unique<State>();
  acs::task::InMemoryBus* bus_ = &state_->bus;
  acs::task::Executive* exec_ = &state_->exec;
  SimClock clock_{};
  std::uint64_t command_counter_ = 0;
  acs::task::TorqueCommandMsg torques_[acs::task::InMemoryBus::kCapacity] = {};
};

}  // namespace acs::sim
