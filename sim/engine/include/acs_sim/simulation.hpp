// SPDX-License-Identifier: Apache-2.0
// The simulation loop: the simulator owns time (NASA 42 style). Each control step
//   truth → sensors → SensorSample → controller (in-process or DDS) → TorqueReply
//   → actuator → plant propagated over the control period with the torque held constant.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "acs_sim/actuator.hpp"
#include "acs_sim/plant.hpp"
#include "acs_sim/sample.hpp"
#include "acs_sim/sensors.hpp"

namespace acs::sim {

// What the pointed axis should look at (truth side, for Ψ and the direction sensor).
struct TargetSpec {
  enum class Kind : std::uint8_t { kGroundStation, kInertialDirection };
  Kind kind = Kind::kGroundStation;
  double lat_rad = 0.0;            // geodetic, WGS84 (GeographicLib)
  double lon_rad = 0.0;
  double height_m = 0.0;
  double elevation_mask_rad = 5.0 * 0.017453292519943295;  // visible at or above (truth)
  Vec3 q_I = Vec3::UnitX();        // inertial direction (unit)
};

// Engine guards: whatever the scenario loader or the command line lets through, the engine
// refuses a run it could not finish. kMaxDurationS is the scenario loader's own bound on
// [scenario] duration_s (1e8 s, three years); kMaxSteps bounds the control steps of one run
// (1e8 s at 10 Hz), and so the telemetry (one row per step).
inline constexpr double kMaxDurationS = 1.0e8;
inline constexpr std::uint64_t kMaxSteps = 1'000'000'000ull;

struct SimulationConfig {
  std::string name = "scenario";
  PlantConfig plant{};
  PlantState initial{};
  SensorConfig sensors{};
  ActuatorConfig actuator{};
  TargetSpec target{};
  Vec3 e_B = Vec3::UnitZ();        // the pointed body axis (Ψ is measured from it)
  double duration_s = 100.0;
  double control_period_s = 0.1;
  std::uint64_t seed = 1;
  double psi_threshold_deg = 0.1;  // settle time: Ψ enters and stays below this
  std::vector<TimedCommand> commands;  // in time order
};

struct StepRecord {
  std::uint64_t step = 0;
  double t_s = 0.0;
  double psi_deg = 0.0;            // eq. (60): true target direction vs the pointing goal
  Vec3 omega_BI_B = Vec3::Zero();  // truth
  Vec3 q_B = Vec3::Zero();         // truth
  Vec3 torque_command_B_Nm = Vec3::Zero();
  Vec3 torque_applied_B_Nm = Vec3::Zero();
  bool reply_received = false;
  bool qhat_valid = false;
  Vec3 qhat_B = Vec3::Zero();
  std::uint8_t mode = 0;
  std::uint8_t status = 0;
  bool saturated = false;
  double time_to_go_s = 0.0;
  // Ground station, truth: the spacecraft seen from the station (GeographicLib's local
  // east-north-up frame at the station).
  double elevation_deg = 0.0;
  double range_m = 0.0;
  double range_rate_m_s = 0.0;
  bool visible = false;
  SensorSample sample{};
};

struct Summary {
  std::string scenario;
  double psi0_deg = 0.0;
  double psi_final_deg = 0.0;
  bool settled = false;
  double settle_time_s = 0.0;      // meaningful when settled
  double max_torque_Nm = 0.0;      // largest |M_i| applied
  double torque_energy = 0.0;      // ∫ ‖M_u‖² dt, N²·m²·s
  bool has_terminal = false;       // a REORIENT with t1 inside the run
  double terminal_error_deg = 0.0; // Ψ at t1 against q_B(t1)
  std::uint64_t steps = 0;
  std::uint64_t replies_missing = 0;
  std::uint64_t saturated_steps = 0;
  std::uint64_t commands_refused = 0;
  std::uint64_t actuator_timeouts = 0;
  double simulated_s = 0.0;         // the caller measures the wall time
  // Ground station (truth): the passes above the scenario's elevation mask in the run. A run
  // without one is no error; the summary says so (passes empty).
  bool station = false;
  double max_elevation_deg = -90.0;
  double max_elevation_t_s = 0.0;
  double visible_s = 0.0;           // time above the mask (steps × control period)
  struct Pass {
    double aos_s = 0.0;             // first step visible (the run's start if visible then)
    double los_s = 0.0;             // last step visible
    double max_elevation_deg = -90.0;
    double worst_psi_deg = 0.0;     // Ψ over the visible steps
    double worst_psi_t_s = 0.0;
    double psi_aos_deg = 0.0;       // Ψ at the first visible step
    double max_torque_Nm = 0.0;     // largest |M_i| applied over the visible steps
    std::uint64_t saturated_steps = 0;  // visible steps whose command the controller scaled
    bool aos_in_run = true;         // false: already visible at the run's start
    bool los_in_run = true;         // false: still visible at the run's end
  };
  std::vector<Pass> passes;
};

class Simulation {
 public:
  // Validates everything and sets the initial state; returns false with a reason.
  bool configure(const SimulationConfig& config, ControllerPort& port, std::string* error);

  bool done() const { return step_ >= total_steps_; }
  // One control step; the record stays valid until the next call.
  const StepRecord& step();

  const SimulationConfig& config() const { return config_; }
  const Plant& plant() const { return plant_; }
  const SensorSuite& sensors() const { return sensors_; }
  std::uint64_t total_steps() const { return total_steps_; }
  // Summary so far (call after the last step for the final one).
  Summary summary() const;

 private:
  TruthSnapshot truth() const;
  void note_visibility(double t);  // rec_'s visibility into the summary's passes

  SimulationConfig config_{};
  ControllerPort* port_ = nullptr;
  Plant plant_{};
  SensorSuite sensors_{};
  Actuator actuator_{};
  Vec3 station_G_m_ = Vec3::Zero();
  Mat3 enu_to_G_ = Mat3::Identity();  // the station's east-north-up axes (columns) in G
  bool was_visible_ = false;
  Vec3 goal_B_ = Vec3::UnitZ();
  std::size_t next_command_ = 0;
  std::uint64_t step_ = 0;
  std::uint64_t total_steps_ = 0;
  StepRecord rec_{};
  // Summary accumulators
  Summary acc_{};
  bool psi0_set_ = false;
  double last_above_s_ = -1.0;
  bool terminal_pending_ = false;
  double terminal_t1_s_ = 0.0;
};

}  // namespace acs::sim
