// SPDX-License-Identifier: Apache-2.0
// acs_sim outputs: telemetry.csv (one row per control step) and summary.json.
#pragma once

#include <cstdio>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "acs/task/health.hpp"
#include "acs_sim/scenario.hpp"
#include "acs_sim/simulation.hpp"

namespace acs::sim::app {

// The CSV columns, in order (the header line). Numbers are written as printf's %.17g (exact
// round trip); an empty field means "not available" (q̂_B when no plan is active, mode and
// status when no reply arrived). Same scenario and seed ⇒ byte-identical file.
const char* telemetry_header();

class TelemetryWriter {
 public:
  TelemetryWriter() = default;
  TelemetryWriter(const TelemetryWriter&) = delete;
  TelemetryWriter& operator=(const TelemetryWriter&) = delete;
  ~TelemetryWriter();

  // station: the target is a ground station (its visibility columns are filled, else empty).
  bool open(const std::string& path, const ActuatorConfig& actuator, bool station,
            std::string& why);
  // faults: the step's fault-injection bits (acs_sim/fault_injector.hpp), 0 without.
  void write(const StepRecord& r, std::uint32_t faults = 0);
  bool close(std::string& why);  // flushes; false on a write error
  std::uint64_t rows() const { return rows_; }

 private:
  void flush();
  std::FILE* f_ = nullptr;
  std::string buf_;
  Vec3 limit_ = Vec3::Constant(kDefaultTorqueLimitNm);
  std::uint64_t rows_ = 0;
  bool write_error_ = false;
  bool station_ = false;
};

// One ModeCommand as the task acknowledged it (DDS modes).
struct CommandInfo {
  std::uint64_t counter = 0;
  std::string kind;                 // STANDBY, STABILIZE, REORIENT, SAFE, ...
  bool acknowledged = false;
  std::string status;               // acs::Status name ("ok" = accepted); "" if unacknowledged
};

// The controller across DDS: the exchange as the simulator measured it and the task's last
// ControllerHealth.
struct DdsInfo {
  bool present = false;
  bool lockstep = true;
  std::uint32_t domain_id = 0;
  std::uint64_t samples_sent = 0;
  std::uint64_t sample_write_failures = 0;  // refused by dds_write: not sent (the task counts them missing)
  std::uint64_t replies = 0;
  std::uint64_t reply_timeouts = 0;
  std::uint64_t unmatched_replies = 0;
  double round_trip_p50_s = 0.0;    // lockstep: sample written → its answer taken
  double round_trip_p99_s = 0.0;
  double round_trip_max_s = 0.0;
  double cycles_per_s = 0.0;        // lockstep: control cycles per wall second
  // Lockstep: where a round trip goes (DdsPortStats::stage_*), p50 and p99, s; empty if none.
  struct Stage {
    const char* name = "";
    double p50_s = 0.0;
    double p99_s = 0.0;
  };
  std::vector<Stage> stages;
  // One controller (acs_sim/dds_port.hpp).
  std::uint32_t torque_writers_seen = 0;
  std::uint32_t controller_switches = 0;
  std::uint64_t torques_other_writer = 0;
  std::uint64_t torques_before_controller = 0;  // answering no sent sample, no controller yet
  std::uint64_t health_other_writer = 0;
  bool second_controller = false;
  bool no_answer = false;
  // Commands, as acknowledged by the task's health.
  std::uint64_t commands_sent = 0;
  std::uint64_t commands_accepted = 0;
  std::uint64_t commands_refused = 0;
  std::uint64_t commands_unacknowledged = 0;
  std::vector<CommandInfo> commands;
  // The task's last ControllerHealth: its counters (the list of acs/task/health.hpp) and the
  // fields around them.
  bool have_health = false;
  acs::task::TaskHealth task{};
  std::uint8_t task_mode = 0;
  std::uint64_t task_saturation_count = 0;
  std::uint64_t task_safe_entries = 0;
  std::uint64_t task_last_command_counter = 0;
  std::uint8_t task_last_command_status = 0;
  std::uint32_t task_sample_writers_alive = 0;
  // The controller's own view of the station in its last health (visibility_valid).
  bool task_visibility_valid = false;
  bool task_visible = false;
  double task_elevation_deg = 0.0;
  double task_range_m = 0.0;
  double task_range_rate_m_s = 0.0;
  std::uint8_t task_pass_phase = 0;   // acs::PassPhase of the last health
  bool task_next_aos_valid = false;   // its next predicted AOS (policy "preposition")
  double task_next_aos_s = 0.0;
  // DDS Security profile (acs_sim --security): what the writer pins refused.
  bool secure = false;
  std::string pinned_controller_prefix;          // GUID prefix bytes 0..5, hex
  std::uint64_t torques_refused_sender = 0;      // TorqueCommands not from the controller
  std::uint32_t torque_writers_refused = 0;      // such writers
  std::uint64_t task_commands_refused_sender = 0;  // ModeCommands not from the operator (task)
};

struct RunInfo {
  std::string controller = "in-process";
  std::string out_dir;
  double wall_s = 0.0;
  std::string status = "ok";  // "ok" or "failed: reason"
  std::uint64_t rows = 0;
  DdsInfo dds{};
  // Further sections for summary.json (fault injection), written as given.
  nlohmann::ordered_json extra = nlohmann::ordered_json::object();
};

// summary.json: the engine's Summary (settle_time_s and terminal_error_deg null when not
// meaningful), the seed, and where everything came from.
bool write_summary(const std::string& path, const ScenarioSpec& spec, const Summary& s,
                   const SensorCounters& sensors, const RunInfo& info, std::string& why);

}  // namespace acs::sim::app
