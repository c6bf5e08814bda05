// SPDX-License-Identifier: Apache-2.0
// Monte Carlo campaigns: acs_sim --campaign N --scenario FILE [--campaign-kind K] [--jobs J].
//
// Two kinds (--campaign-kind):
//  * stabilize (default): each case perturbs the scenario from its own seed (initial attitude,
//    rate, target, truth inertia, sensor noise, torque limit, within the ranges below) and
//    counts success as Ψ settling below psi_threshold_deg by the deadline, or, for a
//    scenario with a REORIENT command, the Theorem 2 terminal error (classified
//    automatically from the scenario's commands, as before the kind existed).
//  * passes: each case also draws a near-circular orbit, a ground station and an epoch (the
//    Earth angle θ0), finds the first pass above the mask with a pre-screen propagation of
//    the truth orbit model, and starts the run a pre-AOS time before AOS (the epoch shifted:
//    the orbit starts at its state then, θ0 set accordingly) and ends it a margin after LOS.
//    Success: worst Ψ <= psi_threshold_deg over every visible window of the run.
// Every case runs in process with the flight controller. A case is rerun alone, with full
// outputs, by `acs_sim --scenario FILE --case-seed SEED` plus the kind and every non-default
// campaign option (the report gives the exact command). docs/campaigns.md.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "acs_sim/scenario.hpp"

namespace acs::sim::app {

enum class CampaignKind : std::uint8_t { kStabilize, kPasses };
const char* to_string(CampaignKind k);
// "stabilize" | "passes"; false for anything else.
bool parse_campaign_kind(const std::string& s, CampaignKind& out);

struct CampaignRanges {
  double rate_max_rad_s = 0.002;       // |ω0| uniform in [0, this], random direction (0.11°/s)
  double inertia_spread = 0.05;        // truth principal moments × U[1 − s, 1 + s]
  double inertia_products = 0.01;      // truth products of inertia U[−p, p] × mean moment
  double noise_scale_max = 2.0;        // every sensor noise sigma × U[0, this]
  double torque_scale_min = 0.5;       // torque limit (controller and actuator) × U[min, max]
  double torque_scale_max = 1.5;
  double station_lat_max_deg = 80.0;   // ground station: lat U on the sphere within ±this
  double antipodal_cone_deg = 5.0;     // stabilization: Ψ0 > 180° − this is reported apart
  bool randomize_attitude = true;
  bool randomize_target = true;
  // Checks the ranges; false with "option: reason".
  bool validate(std::string* error) const;
};

// Default of --campaign-pre-aos-s: the run starts this long before AOS. The controller must
// acquire the station from a random attitude (uniform on SO(3), |ω0| up to 0.11°/s) with the
// torque limit down to half its nominal value, and then hold it (or pre-position) by AOS.
// Measured with realistic.toml (the "track" behaviour, a 0.01 N·m actuator × U[0.5, 1.5]):
// started 3600 s before AOS, 2000 cases first reached Ψ <= 0.1° p50 544 s, p99 904 s, at the
// latest 1131 s after the start; with 1500 s, all of 10 000 cases did before AOS (p99 935 s,
// max 1153 s). 1500 s leaves 347 s over the slowest of them. A pre-positioning policy needs
// its own figure (docs/campaigns.md, "Pre-AOS time").
inline constexpr double kDefaultPreAosS = 1500.0;

// The pass kind's draws and run window (--campaign-* options, docs/campaigns.md).
struct PassRanges {
  double altitude_min_km = 400.0;      // a = R_E + U[min, max] (R_E: the plant's radius)
  double altitude_max_km = 800.0;
  double eccentricity_max = 0.002;     // e U[0, this]
  double inclination_min_deg = 0.0;    // i U[min, max]
  double inclination_max_deg = 98.0;
  double pre_aos_s = kDefaultPreAosS;  // the run starts this long before AOS
  double post_los_s = 60.0;            // and ends this long after LOS
  double search_s = 86400.0;           // a draw without AOS within this (after pre_aos) is redrawn
  // Checks the ranges; false with "option: reason".
  bool validate(std::string* error) const;
};

// Redraws of the orbit, station and epoch allowed per pass case (after the first draw) before
// the case is an error (a station that no drawn orbit can see, e.g. --campaign-fixed-target
// at 80° with --campaign-inclination-max 10).
inline constexpr std::uint32_t kMaxPassRedraws = 50;
// Pre-screen: elevation sampled every kScreenStepS over the truth orbit, edges refined by
// bisection to kScreenTolS.
inline constexpr double kScreenStepS = 10.0;
inline constexpr double kScreenTolS = 1e-3;

struct CampaignOptions {
  CampaignKind kind = CampaignKind::kStabilize;
  std::uint64_t cases = 0;
  std::uint64_t seed = 1;              // campaign seed: case k's seed is derived from (seed, k)
  unsigned jobs = 0;                   // 0: every core
  double deadline_s = 0.0;             // Ψ below the threshold by then; 0: the scenario's duration
  double duration_override_s = 0.0;    // --duration given (stabilize): repeated in rerun commands
  std::string out_dir;
  bool progress = true;
  bool plots = true;
  double max_wall_s = 3600.0;          // --max-wall-s: cases not finished by then are errors
  CampaignRanges ranges{};
  PassRanges pass{};
  // --shard K/M (0/0: the whole campaign): run only the cases of shard K (1-based) of M and
  // write their per-case results to out_dir/shard_file_name(K, M) instead of the report.
  std::uint32_t shard = 0;
  std::uint32_t shards = 0;
};

// Sharding (--shard K/M, --merge-campaign; docs/campaigns.md "Campaigns on a cluster"): case
// i (0-based, the same seeds as the single run) belongs to shard (i mod M) + 1; K is 1-based
// (Slurm's --array=1-M task id). A shard with no case (M > N) is valid and writes a file
// with no case record.
inline constexpr std::uint32_t kMaxShards = 1000000;
// "K/M" with 1 <= K <= M <= kMaxShards; false + reason.
bool parse_shard(const std::string& s, std::uint32_t& k, std::uint32_t& m, std::string* error);
inline bool in_shard(std::uint64_t i, std::uint32_t k, std::uint32_t m) { return i % m == k - 1; }
// The number of the N cases in shard K of M.
std::uint64_t shard_size(std::uint64_t n, std::uint32_t k, std::uint32_t m);
// "campaign-shard-K-of-M.jsonl".
std::string shard_file_name(std::uint32_t k, std::uint32_t m);

// What one case drew (the report's per-case columns).
struct CaseDraw {
  double rate_rad_s = 0.0;             // |ω0|
  double noise_scale = 0.0;
  double torque_scale = 0.0;
  // Pass kind only.
  std::uint32_t redraws = 0;           // orbit/station/epoch draws rejected (no pass) before this one
  KeplerElements orbit{};              // at the draw epoch
  double altitude_km = 0.0;            // a − R_E
  double station_lat_deg = 0.0;
  double station_lon_deg = 0.0;
  double theta0_draw_rad = 0.0;        // Earth angle at the draw epoch
  double start_offset_s = 0.0;         // the run starts this long after the draw epoch
  double theta0_rad = 0.0;             // Earth angle at the run's start, [0, 2π)
  double predicted_aos_s = 0.0;        // run time (pre-screen)
  double predicted_los_s = 0.0;
  double predicted_max_elevation_deg = -90.0;
};

// The seed of case k of a campaign (splitmix64 of the campaign seed and k).
std::uint64_t case_seed(std::uint64_t campaign_seed, std::uint64_t k);

// Applies the perturbations of one stabilize-kind case to a copy of the scenario. false +
// reason if the perturbed case is not a valid configuration (never expected inside the ranges).
bool perturb_case(const ScenarioSpec& base, const CampaignRanges& r, std::uint64_t seed,
                  ScenarioSpec& out, std::string* error, CaseDraw* draw = nullptr);

// Whether the scenario can be the base of a pass campaign (a ground station in the truth and
// in the controller's guidance, no timed commands, orbit radii the controller accepts for the
// drawn altitudes); false + reason.
bool check_pass_base(const ScenarioSpec& base, const PassRanges& p, std::string* error);

// One pass-kind case: the dispersions of perturb_case (attitude, rate, truth inertia, noise,
// torque limit) plus orbit, station and epoch, redrawn until the pre-screen finds a pass; the
// run is moved to start pre_aos_s before that AOS and to end post_los_s after its LOS.
bool perturb_pass_case(const ScenarioSpec& base, const CampaignRanges& r, const PassRanges& p,
                       std::uint64_t seed, ScenarioSpec& out, std::string* error,
                       CaseDraw* draw = nullptr);

// The command that reruns case `seed` alone: the scenario, the kind (when not the default),
// the seed and every non-default campaign option (numbers as %.17g: the rerun is exact).
std::string rerun_command(const ScenarioSpec& base, const CampaignOptions& opt, std::uint64_t seed);

// Runs the campaign, writes campaign.json, campaign.csv and a histogram (stabilize:
// settle_hist.png, passes: pass_psi_hist.png; gnuplot) into out_dir and prints a short table.
// Returns 0 if every case counted against the aim passed, 1 if any failed, 2 on bad options.
// With opt.shards > 0, runs only the shard's cases and writes the shard file (0 when it was
// written, whatever the cases' results: the merge judges the campaign; 1 if it could not be).
int run_campaign(const ScenarioSpec& base, const CampaignOptions& opt);

// acs_sim --merge-campaign INPUT...: every INPUT a directory (its campaign-shard-*-of-*.jsonl
// files) or a shard file. Checks that the shards are of one campaign (the same parameters),
// each shard 1..M exactly once and complete, every case once with its seed, then writes
// campaign.json, campaign.csv (equal, byte for byte, to the single-process run's) and the
// histogram into out_dir (empty: the first INPUT directory). Returns the single run's exit
// code (0 / 1), 2 for shards it refuses (one line on stderr naming the file and the reason).
struct MergeOptions {
  std::vector<std::string> inputs;
  std::string out_dir;
  bool progress = true;
  bool plots = true;
};
int merge_campaign(const MergeOptions& m);

}  // namespace acs::sim::app
