// The flight controller linked into the simulator: the same acs::Controller the task runs,
// configured from the same task configuration file.
#pragma once

#include "acs/controller.hpp"
#include "acs_sim/sample.hpp"

namespace acs::sim {

// SensorSample → acs::ControllerInputs (shared with the DDS bridge's tests).
ControllerInputs to_controller_inputs(const SensorSample& s);

class InProcessPort final : public ControllerPort {
 public:
  // params must have passed validate(); returns false otherwise.
  bool configure(const ControllerParams& params);
  void exchange(const SensorSample& sample, TorqueReply& reply) override;
  bool command(const TimedCommand& cmd) override;
  const Controller& controller() const { return controller_; }
  const ControllerOutputs& last_outputs() const { return out_; }

 private:
  Controller controller_{};
  ControllerOutputs out_{};
  std::uint64_t sequence_ = 0;
};

}  // namespace acs::sim
