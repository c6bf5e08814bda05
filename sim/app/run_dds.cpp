// SPDX-License-Identifier: Apache-2.0
// acs_sim --controller dds-lockstep | dds-realtime: acs_task across DDS (acs_sim/dds_port.hpp),
// optionally through the fault injector (lockstep only).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <utility>
#include <vector>

#include "runner.hpp"

#ifndef ACS_SIM_NO_DDS
#include "acs/controller.hpp"
#include "acs/status.hpp"
#include "acs_sim/dds_port.hpp"
#include "faults_cli.hpp"
#endif

namespace acs::sim::app {

#ifdef ACS_SIM_NO_DDS

int run_over_dds(const Options& o, const ScenarioSpec&) {
  std::fprintf(stderr, "acs_sim: --controller %s: this build has no DDS (ACS_WITH_DDS=OFF)\n",
               o.controller.c_str());
  return kExitBadInput;
}

#else

namespace {

const char* command_kind_name(std::uint8_t k) {
  switch (k) {
    case acs_msg_MODE_STANDBY: return "STANDBY";
    case acs_msg_MODE_STABILIZE: return "STABILIZE";
    case acs_msg_MODE_REORIENT: return "REORIENT";
    case acs_msg_MODE_SAFE: return "SAFE";
    default: return "other";
  }
}

// What the port measured and the task's last health, for summary.json and the printout.
void fill_dds_info(const DdsPortStats& st, double wall_s, DdsInfo& d) {
  d.samples_sent = st.samples_sent;
  d.sample_write_failures = st.sample_write_failures;
  d.replies = st.replies;
  d.reply_timeouts = st.reply_timeouts;
  d.unmatched_replies = st.unmatched_replies;
  std::vector<double> rt = st.round_trip_s;
  if (!rt.empty()) {
    std::sort(rt.begin(), rt.end());
    auto q = [&rt](double p) {
      return rt[static_cast<std::size_t>(std::floor(p * static_cast<double>(rt.size() - 1)))];
    };
    d.round_trip_p50_s = q(0.50);
    d.round_trip_p99_s = q(0.99);
    d.round_trip_max_s = rt.back();
  }
  const std::pair<const char*, const std::vector<double>*> stages[] = {
      {"sample_write", &st.stage_sample_write_s},
      {"controller", &st.stage_controller_s},
      {"torque_delivery", &st.stage_torque_delivery_s},
      {"plant", &st.stage_plant_s}};
  for (const auto& [name, values] : stages) {
    if (values->empty()) {
      continue;
    }
    std::vector<double> v = *values;
    std::sort(v.begin(), v.end());
    auto at = [&v](double p) {
      return v[static_cast<std::size_t>(std::floor(p * static_cast<double>(v.size() - 1)))];
    };
    d.stages.push_back({name, at(0.50), at(0.99)});
  }
  d.cycles_per_s = wall_s > 0.0 ? static_cast<double>(st.replies) / wall_s : 0.0;
  d.torque_writers_seen = st.torque_writers_seen;
  d.controller_switches = st.controller_switches;
  d.torques_other_writer = st.torques_other_writer;
  d.torques_before_controller = st.torques_before_controller;
  d.health_other_writer = st.health_other_writer;
  d.second_controller = st.second_controller;
  d.no_answer = st.no_answer;
  d.commands_sent = st.commands_sent;
  d.commands_accepted = st.commands_accepted;
  d.commands_refused = st.commands_refused;
  d.commands_unacknowledged = st.commands_unacknowledged;
  for (const CommandRecord& c : st.commands) {
    CommandInfo ci;
    ci.counter = c.counter;
    ci.kind = command_kind_name(c.kind);
    ci.acknowledged = c.acknowledged;
    ci.status = c.acknowledged ? acs::to_string(static_cast<acs::Status>(c.status)) : "";
    d.commands.push_back(ci);
  }
  d.have_health = st.have_health;
  if (st.have_health) {
    const acs_msg_ControllerHealth& h = st.last_health;
    d.task = task_health(h);
    d.task_mode = h.mode;
    d.task_saturation_count = h.saturation_count;
    d.task_safe_entries = h.safe_entries;
    d.task_last_command_counter = h.last_command_counter;
    d.task_last_command_status = h.last_command_status;
    d.task_sample_writers_alive = h.sample_writers_alive;
    d.task_visibility_valid = h.visibility_valid;
    d.task_visible = h.visible;
    d.task_elevation_deg = h.elevation_rad * 57.29577951308232;
    d.task_range_m = h.range_m;
    d.task_range_rate_m_s = h.range_rate_m_s;
    d.task_commands_refused_sender = h.commands_refused_sender;
    d.task_pass_phase = h.pass_phase;
    d.task_next_aos_valid = h.next_aos_valid;
    d.task_next_aos_s = h.next_aos_s;
  }
  d.torques_refused_sender = st.torques_refused;
  d.torque_writers_refused = st.torque_writers_refused;
}

}  // namespace

int run_over_dds(const Options& o, const ScenarioSpec& spec) {
  std::string error;
  DdsPortConfig pc;
  pc.lockstep = o.controller == "dds-lockstep";
  pc.domain_id = o.domain >= 0 ? static_cast<std::uint32_t>(o.domain) : spec.task.dds.domain_id;
  pc.qos = spec.task.dds;
  pc.qos.shared_memory = pc.qos.shared_memory || o.shared_memory;
  pc.reply_timeout_s = o.reply_timeout_s;
  pc.connect_timeout_s = o.connect_timeout_s;
  pc.no_answer_timeout_s = o.no_answer_timeout_s;
  pc.time_scale = o.time_scale;
  pc.control_period_s = spec.sim.control_period_s;
  pc.tolerate_second_controller = o.faults.second_controller_rate > 0.0;  // injected, counted
  pc.second_torque_writer = o.faults.second_controller_rate > 0.0;
  pc.second_sample_writer = o.faults.second_writer_rate > 0.0;
  if (!o.security_dir.empty() && !DdsPort::prepare_security(o.security_dir, pc, &error)) {
    std::fprintf(stderr, "acs_sim: %s\n", error.c_str());
    return kExitBadInput;
  }
  if (!o.quiet) {
    std::fprintf(stderr, "acs_sim: waiting for acs_task on DDS domain %u ...\n", pc.domain_id);
  }
  DdsPort remote;
  if (!remote.open(pc, &error)) {
    std::fprintf(stderr, "acs_sim: %s\n", error.c_str());
    return kExitRuntime;
  }
  RunState st;
  DdsInfo& d = st.info.dds;
  d.present = true;
  d.lockstep = pc.lockstep;
  d.domain_id = pc.domain_id;
  d.secure = pc.secure;
  if (pc.secure) {
    char prefix[13];
    acs::task::format_prefix(pc.plant_security.pin_prefix, prefix);
    d.pinned_controller_prefix = prefix;
  }
  ControllerPort* port = &remote;
  FaultInjectingPort injector;
  const bool inject = o.faults.any();
  if (inject) {
    if (!injector.configure(o.faults, remote, &error)) {
      std::fprintf(stderr, "acs_sim: --fault-*: %s\n", error.c_str());
      return kExitBadInput;
    }
    port = &injector;
    st.injector = &injector;
  }
  const int rc = prepare_run(o, spec, *port, st);
  if (rc >= 0) {
    return rc;
  }
  run_steps(o, spec, st);
  remote.drain_health(0.3);
  fill_dds_info(remote.stats(), st.info.wall_s, d);
  // Off the bus before the outputs (telemetry, plots take seconds): the task sees the
  // writer leave and reports the end of the stream instead of a link loss.
  remote.close();

  // Fault injection: what the task counted against what the simulator predicts.
  TaskCounts task_counts;
  const bool have_task_counts = inject && d.have_health;
  if (have_task_counts) {
    task_counts.samples_received = d.task.samples_received;
    task_counts.samples_rejected = d.task.samples_rejected;
    task_counts.samples_out_of_order = d.task.samples_out_of_order;
    task_counts.samples_missing = d.task.samples_missing;
    task_counts.link_losses = d.task.link_losses;
    task_counts.sequence_jumps = d.task.sequence_jumps;
    task_counts.samples_other_writer = d.task.samples_other_writer;
    task_counts.sim_torques_other_writer = d.torques_other_writer;
  }
  const TaskCounts* tc = have_task_counts ? &task_counts : nullptr;
  if (inject) {
    st.info.extra["faults"] = fault_report(injector.counts(), tc);
    const bool match = st.info.extra["faults"]["counts_match"].get<bool>();
    if (!match && st.info.status == "ok") {
      st.info.status =
          "failed: the task's counts do not match the injected faults (summary.json faults)";
    }
  }
  std::function<void()> extra;
  if (inject) {
    extra = [&injector, tc]() { (void)print_fault_table(injector.counts(), tc); };
  }
  return finish_run(o, spec, st, extra);
}

#endif

}  // namespace acs::sim::app
