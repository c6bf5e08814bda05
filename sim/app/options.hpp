// SPDX-License-Identifier: Apache-2.0
// acs_sim's command line: every option, its bounds, and the checks against the scenario.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "acs_sim/fault_injector.hpp"
#include "acs_sim/scenario.hpp"
#include "campaign.hpp"

namespace acs::sim::app {

inline constexpr int kExitOk = 0;
inline constexpr int kExitRuntime = 1;
inline constexpr int kExitBadInput = 2;

// Default of --max-wall-s: one hour of wall time for one run or one campaign (Example 1 takes
// 0.05 s in process, 1.5 s over DDS in lockstep; the 10 000-case campaign about 8 minutes).
inline constexpr double kDefaultMaxWallS = 3600.0;

struct Options {
  std::string scenario_path;
  bool duration_given = false;
  double duration_s = 0.0;
  std::string out_dir;
  bool seed_given = false;
  std::uint64_t seed = 0;
  bool quiet = false;
  bool no_plots = false;
  bool print_controller_config = false;
  std::string controller = "in-process";  // in-process | dds-lockstep | dds-realtime
  std::string psi_scale = "both";
  int domain = -1;
  bool shared_memory = false;  // as [dds] shared_memory = true in the controller configuration
  double time_scale = 1.0;
  double reply_timeout_s = 2.0;
  double connect_timeout_s = 30.0;
  double no_answer_timeout_s = 30.0;
  double max_wall_s = kDefaultMaxWallS;
  std::string security_dir;
  FaultConfig faults{};
  // Monte Carlo
  CampaignOptions campaign{};
  bool campaign_seed_given = false;
  std::uint64_t case_seed = 0;
  bool fixed_attitude = false;
  bool fixed_target = false;
  std::string campaign_kind = "stabilize";        // --campaign-kind
  std::string shard;                              // --shard K/M (with --campaign)
  std::vector<std::string> merge_inputs;          // --merge-campaign DIR|FILE...
  std::vector<std::string> campaign_options_given;  // every --campaign-* option on the line
  std::vector<std::string> pass_options_given;      // those only for --campaign-kind passes
  std::vector<std::string> stabilize_options_given; // those only for --campaign-kind stabilize

  bool dds() const { return controller != "in-process"; }
  bool merge() const { return !merge_inputs.empty(); }
};

// Parses argv. Returns -1 to go on, else the exit code (help: 0; a bad option: 2, after
// CLI11's message).
int parse_options(int argc, char** argv, Options& o);

// Applies the command line to the loaded scenario (duration, seed, output directory) and
// checks what depends on both: the duration bound, the campaign and fault-injection rules.
// false + one-line reason ("acs_sim: " is added by the caller): exit 2.
bool apply_options(Options& o, ScenarioSpec& spec, std::string* error);

}  // namespace acs::sim::app
