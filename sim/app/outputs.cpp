// SPDX-License-Identifier: Apache-2.0
#include "outputs.hpp"

#include <charconv>
#include <cmath>
#include <cstring>
#include <fstream>
#include <nlohmann/json.hpp>

#include "acs/controller.hpp"
#include "acs/status.hpp"

namespace acs::sim::app {

namespace {

constexpr double kRadToDeg = 180.0 / 3.14159265358979323846;

// %.17g through std::to_chars (specified as printf's conversion, several times faster).
void put(std::string& b, double v) {
  char tmp[40];
  const auto r = std::to_chars(tmp, tmp + sizeof tmp, v, std::chars_format::general, 17);
  b.append(tmp, r.ptr);
}
void put(std::string& b, std::uint64_t v) {
  char tmp[24];
  const auto r = std::to_chars(tmp, tmp + sizeof tmp, v);
  b.append(tmp, r.ptr);
}
void put3(std::string& b, const Vec3& v) {
  for (int i = 0; i < 3; ++i) {
    b += ',';
    put(b, v[i]);
  }
}

}  // namespace

const char* telemetry_header() {
  return "step,t_s,psi_deg,"
         "omega_BI_B_x,omega_BI_B_y,omega_BI_B_z,"
         "torque_B_x,torque_B_y,torque_B_z,"
         "torque_cmd_B_x,torque_cmd_B_y,torque_cmd_B_z,"
         "q_B_x,q_B_y,q_B_z,"
         "qhat_B_x,qhat_B_y,qhat_B_z,qhat_err_deg,"
         "mode,status,saturated,clipped,reply_received,time_to_go_s,faults,"
         "elevation_deg,range_km,range_rate_m_s,visible";
}

TelemetryWriter::~TelemetryWriter() {
  if (f_ != nullptr) {
    std::fclose(f_);
  }
}

bool TelemetryWriter::open(const std::string& path, const ActuatorConfig& actuator,
                           bool station, std::string& why) {
  f_ = std::fopen(path.c_str(), "wb");
  if (f_ == nullptr) {
    why = path + ": cannot create: " + std::strerror(errno);
    return false;
  }
  limit_ = actuator.torque_limit_Nm;
  station_ = station;
  buf_.reserve(1 << 20);
  buf_ = telemetry_header();
  buf_ += '\n';
  return true;
}

void TelemetryWriter::write(const StepRecord& r, std::uint32_t faults) {
  std::string& b = buf_;
  put(b, r.step);
  b += ',';
  put(b, r.t_s);
  b += ',';
  put(b, r.psi_deg);
  put3(b, r.omega_BI_B);
  put3(b, r.torque_applied_B_Nm);
  put3(b, r.torque_command_B_Nm);
  put3(b, r.q_B);
  if (r.qhat_valid) {
    put3(b, r.qhat_B);
    b += ',';
    put(b, std::atan2(r.q_B.cross(r.qhat_B).norm(), r.q_B.dot(r.qhat_B)) * kRadToDeg);
  } else {
    b += ",,,,";
  }
  b += ',';
  if (r.reply_received) {
    b += acs::to_string(static_cast<acs::Mode>(r.mode));
    b += ',';
    b += acs::to_string(static_cast<acs::Status>(r.status));
  } else {
    b += ',';
  }
  const bool clipped = r.reply_received &&
                       (r.torque_command_B_Nm.cwiseAbs() - limit_).maxCoeff() > 0.0;
  b += r.saturated ? ",1" : ",0";
  b += clipped ? ",1" : ",0";
  b += r.reply_received ? ",1," : ",0,";
  put(b, r.time_to_go_s);
  b += ',';
  put(b, static_cast<std::uint64_t>(faults));
  if (station_) {  // the truth seen from the station
    b += ',';
    put(b, r.elevation_deg);
    b += ',';
    put(b, r.range_m * 1e-3);
    b += ',';
    put(b, r.range_rate_m_s);
    b += r.visible ? ",1" : ",0";
  } else {
    b += ",,,,";
  }
  b += '\n';
  ++rows_;
  if (b.size() > (1u << 20) - 1024) {
    flush();
  }
}

void TelemetryWriter::flush() {
  if (f_ != nullptr && !buf_.empty()) {
    write_error_ = write_error_ || std::fwrite(buf_.data(), 1, buf_.size(), f_) != buf_.size();
  }
  buf_.clear();
}

bool TelemetryWriter::close(std::string& why) {
  flush();
  if (f_ == nullptr) {
    return true;
  }
  const bool ok = std::fclose(f_) == 0 && !write_error_;
  f_ = nullptr;
  if (!ok) {
    why = "telemetry.csv: write error";
  }
  return ok;
}

bool write_summary(const std::string& path, const ScenarioSpec& spec, const Summary& s,
                   const SensorCounters& sensors, const RunInfo& info, std::string& why) {
  using json = nlohmann::ordered_json;
  const SimulationConfig& c = spec.sim;
  json j;
  j["scenario"] = s.scenario;
  j["scenario_file"] = spec.path;
  j["controller"] = info.controller;
  j["controller_config"] = spec.controller_config_path;
  j["seed"] = c.seed;
  j["duration_s"] = c.duration_s;
  j["control_period_s"] = c.control_period_s;
  j["theta0_rad"] = c.plant.theta0_rad;
  j["theta0_source"] = spec.theta0_source;
  j["psi_threshold_deg"] = c.psi_threshold_deg;
  j["psi0_deg"] = s.psi0_deg;
  j["psi_final_deg"] = s.psi_final_deg;
  j["settled"] = s.settled;
  j["settle_time_s"] = s.settled ? json(s.settle_time_s) : json(nullptr);
  j["max_torque_Nm"] = s.max_torque_Nm;
  j["torque_energy"] = s.torque_energy;
  j["has_terminal"] = s.has_terminal;
  j["terminal_error_deg"] = s.has_terminal ? json(s.terminal_error_deg) : json(nullptr);
  j["steps"] = s.steps;
  j["replies_missing"] = s.replies_missing;
  j["saturated_steps"] = s.saturated_steps;
  j["commands_refused"] = s.commands_refused;
  j["actuator_timeouts"] = s.actuator_timeouts;
  j["simulated_s"] = s.simulated_s;
  j["wall_s"] = info.wall_s;
  j["sim_speed"] = info.wall_s > 0.0 ? json(s.simulated_s / info.wall_s) : json(nullptr);
  j["status"] = info.status;
  j["telemetry_rows"] = info.rows;
  if (s.station) {
    json passes = json::array();
    for (const Summary::Pass& p : s.passes) {
      passes.push_back({{"aos_s", p.aos_in_run ? json(p.aos_s) : json(nullptr)},
                        {"los_s", p.los_in_run ? json(p.los_s) : json(nullptr)},
                        {"first_visible_s", p.aos_s},
                        {"last_visible_s", p.los_s},
                        {"max_elevation_deg", p.max_elevation_deg},
                        {"worst_psi_deg", p.worst_psi_deg},
                        {"worst_psi_t_s", p.worst_psi_t_s},
                        {"psi_aos_deg", p.psi_aos_deg},
                        {"max_torque_Nm", p.max_torque_Nm},
                        {"saturated_steps", p.saturated_steps}});
    }
    j["visibility"] = {
        {"elevation_mask_deg", c.target.elevation_mask_rad * kRadToDeg},
        {"max_elevation_deg", s.max_elevation_deg},
        {"max_elevation_t_s", s.max_elevation_t_s},
        {"visible_s", s.visible_s},
        {"passes", passes},
        {"note", s.passes.empty() ? "no pass above the mask in the run: the station is below its "
                                    "horizon throughout (the pointing goes through the Earth)"
                                  : ""}};
  }
  j["sensors"] = {
      {"samples", sensors.samples},
      {"gyro_dropouts", sensors.gyro_dropouts},
      {"star_tracker_dropouts", sensors.star_tracker_dropouts},
      {"direction_dropouts", sensors.direction_dropouts},
      {"direction_out_of_fov", sensors.direction_out_of_fov},
      {"navigation_dropouts", sensors.navigation_dropouts},
  };
  if (info.dds.present) {
    const DdsInfo& d = info.dds;
    json dds = {
        {"mode", d.lockstep ? "lockstep" : "realtime"},
        {"domain_id", d.domain_id},
        {"samples_sent", d.samples_sent},
        {"sample_write_failures", d.sample_write_failures},
        {"replies", d.replies},
        {"reply_timeouts", d.reply_timeouts},
        {"unmatched_replies", d.unmatched_replies},
        {"round_trip_p50_s", d.lockstep ? json(d.round_trip_p50_s) : json(nullptr)},
        {"round_trip_p99_s", d.lockstep ? json(d.round_trip_p99_s) : json(nullptr)},
        {"round_trip_max_s", d.lockstep ? json(d.round_trip_max_s) : json(nullptr)},
        {"cycles_per_s", d.lockstep ? json(d.cycles_per_s) : json(nullptr)},
    };
    json stages = json::object();
    for (const DdsInfo::Stage& sg : d.stages) {
      stages[sg.name] = {{"p50_s", sg.p50_s}, {"p99_s", sg.p99_s}};
    }
    dds["round_trip_stages"] = d.lockstep ? stages : json(nullptr);
    dds["controller"] = {
        {"torque_writers_seen", d.torque_writers_seen},
        {"controller_switches", d.controller_switches},
        {"torques_other_writer", d.torques_other_writer},
        {"torques_before_controller", d.torques_before_controller},
        {"health_other_writer", d.health_other_writer},
        {"second_controller", d.second_controller},
        {"no_answer", d.no_answer},
    };
    json cmds = json::array();
    for (const CommandInfo& ci : d.commands) {
      cmds.push_back({{"counter", ci.counter},
                      {"kind", ci.kind},
                      {"acknowledged", ci.acknowledged},
                      {"status", ci.acknowledged ? json(ci.status) : json(nullptr)}});
    }
    dds["commands"] = {
        {"sent", d.commands_sent},
        {"accepted", d.commands_accepted},
        {"refused", d.commands_refused},
        {"unacknowledged", d.commands_unacknowledged},
        {"list", cmds},
    };
    if (d.have_health) {
      // Every counter of the task's health list (acs/task/health.hpp), by its own name, then
      // the derived seconds and the fields around the list.
      json t = json::object();
#define ACS_SIM_HEALTH_JSON(name, type, doc) t[#name] = d.task.name;
      ACS_TASK_HEALTH_COUNTERS(ACS_SIM_HEALTH_JSON)
#undef ACS_SIM_HEALTH_JSON
      t["max_exec_s"] = static_cast<double>(d.task.max_exec_ns) * 1e-9;
      t["max_wake_late_s"] = static_cast<double>(d.task.max_wake_late_ns) * 1e-9;
      t["link_ok"] = d.task.link_ok;
      t["mode"] = acs::to_string(static_cast<acs::Mode>(d.task_mode));
      t["safe_entries"] = d.task_safe_entries;
      t["saturation_count"] = d.task_saturation_count;
      t["last_command_counter"] = d.task_last_command_counter;
      t["last_command_status"] = acs::to_string(static_cast<acs::Status>(d.task_last_command_status));
      t["sample_writers_alive"] = d.task_sample_writers_alive;
      t["commands_refused_sender"] = d.task_commands_refused_sender;
      if (d.task_visibility_valid) {  // the controller's own view of the station
        t["visibility"] = {{"visible", d.task_visible},
                           {"elevation_deg", d.task_elevation_deg},
                           {"range_m", d.task_range_m},
                           {"range_rate_m_s", d.task_range_rate_m_s},
                           {"pass_phase", acs::to_string(static_cast<acs::PassPhase>(d.task_pass_phase))},
                           {"next_aos_s", d.task_next_aos_valid ? json(d.task_next_aos_s)
                                                                : json(nullptr)}};
      }
      dds["task"] = t;
    } else {
      dds["task"] = nullptr;
    }
    if (d.secure) {
      dds["security"] = {
          {"profile", "secure"},
          {"pinned_controller_prefix", d.pinned_controller_prefix},
          {"torques_refused_sender", d.torques_refused_sender},
          {"torque_writers_refused", d.torque_writers_refused},
          {"task_commands_refused_sender",
           d.have_health ? json(d.task_commands_refused_sender) : json(nullptr)},
      };
    }
    j["dds"] = dds;
  }
  for (const auto& item : info.extra.items()) {
    j[item.key()] = item.value();
  }
  j["warnings"] = spec.warnings;
  std::ofstream f(path, std::ios::binary | std::ios::trunc);
  if (!f) {
    why = path + ": cannot create: " + std::strerror(errno);
    return false;
  }
  f << j.dump(2) << '\n';
  f.close();
  if (!f) {
    why = path + ": write error";
    return false;
  }
  return true;
}

}  // namespace acs::sim::app
