// SPDX-License-Identifier: Apache-2.0
#include "summary.hpp"

#include <cstdio>

namespace acs::sim::app {

namespace {

std::string fmt(const char* f, double v) {
  char b[64];
  std::snprintf(b, sizeof b, f, v);
  return b;
}

unsigned long long ull(std::uint64_t v) { return static_cast<unsigned long long>(v); }

void print_dds(const DdsInfo& d) {
  if (d.lockstep) {
    std::printf("  round trips   %llu (timeouts %llu), sample->torque p50 %.1f us, p99 %.1f us, "
                "max %.1f us; %.0f cycles/s\n",
                ull(d.replies), ull(d.reply_timeouts), d.round_trip_p50_s * 1e6,
                d.round_trip_p99_s * 1e6, d.round_trip_max_s * 1e6, d.cycles_per_s);
  } else {
    std::printf("  torques       %llu received for %llu samples (realtime)\n", ull(d.replies),
                ull(d.samples_sent));
  }
  if (d.commands_sent > 0) {
    std::printf("  commands      %llu sent: %llu accepted, %llu refused, %llu unacknowledged\n",
                ull(d.commands_sent), ull(d.commands_accepted), ull(d.commands_refused),
                ull(d.commands_unacknowledged));
  }
  if (d.controller_switches > 0 || d.torques_other_writer > 0) {
    std::printf("  controller    %u TorqueCommand writers seen, %u switches (restarted task), "
                "%llu torques from another writer\n",
                d.torque_writers_seen, d.controller_switches, ull(d.torques_other_writer));
  }
  if (d.have_health) {
    const acs::task::TaskHealth& t = d.task;
    std::printf("  task health   cycles %llu, cycle slips %llu, max exec %.1f us, samples "
                "rejected %llu / stale %llu / out of order %llu / missing %llu, link losses "
                "%llu\n",
                ull(t.cycles), ull(t.cycle_slips), static_cast<double>(t.max_exec_ns) * 1e-3,
                ull(t.samples_rejected), ull(t.samples_stale), ull(t.samples_out_of_order),
                ull(t.samples_missing), ull(t.link_losses));
  }
  if (d.secure) {
    std::printf("  security      DDS Security profile; refused: %llu TorqueCommands from %u "
                "writers not the controller (%s...), task: %llu ModeCommands not from the "
                "operator\n",
                ull(d.torques_refused_sender), d.torque_writers_refused,
                d.pinned_controller_prefix.c_str(), ull(d.task_commands_refused_sender));
  }
}

}  // namespace

void print_summary(const ScenarioSpec& spec, const Summary& s, const RunInfo& info) {
  const double speed = info.wall_s > 0.0 ? s.simulated_s / info.wall_s : 0.0;
  std::printf("%s: %llu steps, %.1f s simulated in %.3f s wall (%.0f simulated s per wall s)%s\n",
              spec.name.c_str(), ull(s.steps), s.simulated_s, info.wall_s, speed,
              info.status == "ok" ? "" : (" -- " + info.status).c_str());
  std::printf("  psi0          %.6f deg\n", s.psi0_deg);
  std::printf("  final psi     %.3e deg\n", s.psi_final_deg);
  std::printf("  settle time   %s (psi stays below %g deg)\n",
              s.settled ? fmt("%.1f s", s.settle_time_s).c_str() : "not settled",
              spec.sim.psi_threshold_deg);
  std::printf("  peak torque   %.6g N m (saturated steps %llu, energy %.6g N^2 m^2 s)\n",
              s.max_torque_Nm, ull(s.saturated_steps), s.torque_energy);
  std::printf("  terminal err  %s\n",
              s.has_terminal ? fmt("%.3e deg at t1", s.terminal_error_deg).c_str()
                             : "none (no REORIENT ending in the run)");
  if (s.station) {
    const double mask = spec.sim.target.elevation_mask_rad * 180.0 / 3.14159265358979323846;
    if (s.passes.empty()) {
      std::printf("  visibility    no pass above %.1f deg: the station is below its horizon "
                  "throughout (max elevation %.1f deg at %.0f s)\n",
                  mask, s.max_elevation_deg, s.max_elevation_t_s);
    } else {
      std::printf("  visibility    %zu pass(es) above %.1f deg, %.0f s visible, max elevation "
                  "%.1f deg\n", s.passes.size(), mask, s.visible_s, s.max_elevation_deg);
      for (const Summary::Pass& p : s.passes) {
        std::printf("    pass        %s %.1f s .. %s %.1f s, max elevation %.1f deg, worst psi "
                    "%.3e deg at %.1f s\n", p.aos_in_run ? "AOS" : "visible from", p.aos_s,
                    p.los_in_run ? "LOS" : "still visible at", p.los_s, p.max_elevation_deg,
                    p.worst_psi_deg, p.worst_psi_t_s);
        std::printf("                psi at AOS %.3e deg, max |M_i| %.4g N m of %.4g (%llu "
                    "saturated steps)\n", p.psi_aos_deg, p.max_torque_Nm,
                    spec.task.controller.torque_limit_B_Nm.maxCoeff(), ull(p.saturated_steps));
      }
    }
  }
  if (s.commands_refused > 0 && !info.dds.present) {
    std::printf("  commands      %llu refused by the controller\n", ull(s.commands_refused));
  }
  if (info.dds.present) {
    print_dds(info.dds);
  }
}

void print_outputs_line(const std::string& out_dir, const std::vector<std::string>& pngs) {
  std::string names;
  for (const std::string& p : pngs) {
    names += ", " + p.substr(p.find_last_of('/') + 1);
  }
  std::printf("  outputs       %s/ (telemetry.csv, summary.json%s)\n", out_dir.c_str(),
              names.c_str());
}

}  // namespace acs::sim::app
