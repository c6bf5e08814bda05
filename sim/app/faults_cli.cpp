// SPDX-License-Identifier: Apache-2.0
#include "faults_cli.hpp"

#include "acs_sim/simulation.hpp"

#include <cstdio>

namespace acs::sim::app {

void add_fault_options(CLI::App& app, FaultConfig& cfg) {
  const char* g = "Fault injection (--controller dds-lockstep; see docs/robustness.md)";
  auto prob = CLI::Range(0.0, 1.0);
  app.add_option("--fault-seed", cfg.seed, "Seed of the fault generator")->group(g)->capture_default_str();
  app.add_option("--fault-drop", cfg.drop_rate, "Probability a sample is never sent")
      ->group(g)->check(prob)->type_name("P");
  app.add_option("--fault-drop-burst", cfg.drop_burst_rate,
                 "Probability per step that a burst of --fault-drop-burst-length drops starts")
      ->group(g)->check(prob)->type_name("P");
  app.add_option("--fault-drop-burst-length", cfg.drop_burst_length, "Samples per drop burst")
      ->group(g)->check(CLI::Range(1u, 100000u))->capture_default_str();
  app.add_option("--fault-delay", cfg.delay_rate,
                 "Probability a sample is held back 1..--fault-delay-max steps and sent late")
      ->group(g)->check(prob)->type_name("P");
  app.add_option("--fault-delay-max", cfg.delay_steps_max, "Longest delay, in control steps (jitter: uniform 1..this)")
      ->group(g)->check(CLI::Range(1u, 1000u))->capture_default_str();
  app.add_option("--fault-reorder", cfg.reorder_rate,
                 "Probability a sample is sent right after the next one")
      ->group(g)->check(prob)->type_name("P");
  app.add_option("--fault-duplicate", cfg.duplicate_rate, "Probability a sample is sent twice")
      ->group(g)->check(prob)->type_name("P");
  app.add_option("--fault-corrupt", cfg.corrupt_rate,
                 "Probability a sample's rate or attitude is NaN, Inf, huge, over range or non-unit")
      ->group(g)->check(prob)->type_name("P");
  app.add_option("--fault-corrupt-burst", cfg.corrupt_burst_rate,
                 "Probability per step that a burst of --fault-corrupt-burst-length corrupted samples starts")
      ->group(g)->check(prob)->type_name("P");
  app.add_option("--fault-corrupt-burst-length", cfg.corrupt_burst_length,
                 "Samples per corruption burst (more than the controller's invalid_steps_to_safe forces SAFE)")
      ->group(g)->check(CLI::Range(1u, 100000u))->capture_default_str();
  app.add_option("--fault-torque-loss", cfg.torque_loss_rate,
                 "Probability the torque answering a sample is lost (not applied)")
      ->group(g)->check(prob)->type_name("P");
  app.add_option("--fault-glitch", cfg.glitch_rate,
                 "Probability per step that a copy of the sample with a corrupt sequence or time "
                 "(far ahead, older, a year ahead, an hour earlier) goes before it")
      ->group(g)->check(prob)->type_name("P");
  app.add_option("--fault-second-writer", cfg.second_writer_rate,
                 "Probability per step that a second sensor writer publishes a copy of the sample "
                 "before it (the task must keep using the first writer)")
      ->group(g)->check(prob)->type_name("P");
  app.add_option("--fault-second-controller", cfg.second_controller_rate,
                 "Probability per step that a second TorqueCommand writer answers the sample with a "
                 "marker torque (the simulator must refuse and count it; plain bus only)")
      ->group(g)->check(prob)->type_name("P");
  app.add_option("--fault-outage-at", cfg.outage_at_s,
                 "Simulated time (s) at which the simulator stops sending for --fault-outage wall seconds")
      ->group(g)->check(CLI::Range(0.0, acs::sim::kMaxDurationS))->type_name("S");
  app.add_option("--fault-outage", cfg.outage_s,
                 "Length of the outage in wall seconds (longer than the task's sample_timeout_s: "
                 "the task must go SAFE and recover)")
      ->group(g)->check(CLI::Range(0.0, 3600.0))->type_name("S");
}

nlohmann::ordered_json fault_report(const FaultCounts& c, const TaskCounts* task) {
  using json = nlohmann::ordered_json;
  json inj = {
      {"steps", c.steps},
      {"dropped", c.dropped},
      {"dropped_in_bursts", c.dropped_in_bursts},
      {"delayed", c.delayed},
      {"reordered", c.reordered},
      {"duplicated", c.duplicated},
      {"corrupted", c.corrupted},
      {"torques_lost", c.torques_lost},
      {"outages", c.outages},
      {"glitches", c.glitches},
      {"second_writer_samples", c.second_writer_samples},
      {"second_controller_torques", c.second_controller_torques},
      {"samples_written", c.samples_written},
      {"steps_without_torque", c.steps_without_torque},
      {"replies_missing_unexpected", c.replies_missing_unexpected},
  };
  json exp = {
      {"samples_received", c.expect_received},
      {"samples_rejected", c.expect_rejected},
      {"samples_out_of_order", c.expect_out_of_order},
      {"samples_missing", c.expect_missing},
      {"link_losses", c.expect_link_losses},
      {"sequence_jumps", c.expect_sequence_jumps},
      {"samples_other_writer", c.expect_other_writer},
      {"simulator_torques_other_writer", c.second_controller_torques},
  };
  json j = {{"injected", inj}, {"expected_task_counts", exp}};
  if (task != nullptr) {
    j["task_counts"] = {
        {"samples_received", task->samples_received},
        {"samples_rejected", task->samples_rejected},
        {"samples_out_of_order", task->samples_out_of_order},
        {"samples_missing", task->samples_missing},
        {"link_losses", task->link_losses},
        {"sequence_jumps", task->sequence_jumps},
        {"samples_other_writer", task->samples_other_writer},
        {"simulator_torques_other_writer", task->sim_torques_other_writer},
    };
    j["counts_match"] = task->samples_received == c.expect_received &&
                        task->sequence_jumps == c.expect_sequence_jumps &&
                        task->samples_other_writer == c.expect_other_writer &&
                        task->sim_torques_other_writer == c.second_controller_torques &&
                        task->samples_rejected == c.expect_rejected &&
                        task->samples_out_of_order == c.expect_out_of_order &&
                        task->samples_missing == c.expect_missing &&
                        task->link_losses == c.expect_link_losses;
  } else {
    j["task_counts"] = nullptr;
    j["counts_match"] = false;
  }
  return j;
}

bool print_fault_table(const FaultCounts& c, const TaskCounts* task) {
  std::printf("  faults        dropped %llu (in bursts %llu), delayed %llu, reordered %llu, "
              "duplicated %llu, corrupted %llu, torques lost %llu, outages %llu, glitches %llu, "
              "second writer %llu\n",
              static_cast<unsigned long long>(c.dropped),
              static_cast<unsigned long long>(c.dropped_in_bursts),
              static_cast<unsigned long long>(c.delayed), static_cast<unsigned long long>(c.reordered),
              static_cast<unsigned long long>(c.duplicated),
              static_cast<unsigned long long>(c.corrupted),
              static_cast<unsigned long long>(c.torques_lost),
              static_cast<unsigned long long>(c.outages),
              static_cast<unsigned long long>(c.glitches),
              static_cast<unsigned long long>(c.second_writer_samples));
  struct Row {
    const char* name;
    std::uint64_t expected;
    std::uint64_t counted;
  };
  const Row rows[] = {
      {"samples received", c.expect_received, task ? task->samples_received : 0},
      {"samples rejected", c.expect_rejected, task ? task->samples_rejected : 0},
      {"out of order", c.expect_out_of_order, task ? task->samples_out_of_order : 0},
      {"missing", c.expect_missing, task ? task->samples_missing : 0},
      {"link losses", c.expect_link_losses, task ? task->link_losses : 0},
      {"sequence jumps", c.expect_sequence_jumps, task ? task->sequence_jumps : 0},
      {"other writer", c.expect_other_writer, task ? task->samples_other_writer : 0},
      {"foreign torques*", c.second_controller_torques, task ? task->sim_torques_other_writer : 0},
  };
  bool all = task != nullptr;
  std::printf("  %-18s %12s %12s\n", "task count", "expected", "counted");
  for (const Row& r : rows) {
    const bool ok = task != nullptr && r.expected == r.counted;
    all = all && ok;
    if (task != nullptr) {
      std::printf("  %-18s %12llu %12llu %s\n", r.name, static_cast<unsigned long long>(r.expected),
                  static_cast<unsigned long long>(r.counted), ok ? "" : "MISMATCH");
    } else {
      std::printf("  %-18s %12llu %12s\n", r.name, static_cast<unsigned long long>(r.expected), "-");
    }
  }
  return all;
}

}  // namespace acs::sim::app
