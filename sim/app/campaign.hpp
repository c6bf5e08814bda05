// Monte Carlo campaigns: acs_sim --campaign N --scenario FILE [--jobs J].
// Each case perturbs the scenario from its own seed (initial attitude, rate, target, truth
// inertia, sensor noise, torque limit, within the ranges below) and runs it in process with
// the flight controller. A case is rerun alone, with full outputs, by
// `acs_sim --scenario FILE --case-seed SEED` (the seed is in the report).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "acs_sim/scenario.hpp"

namespace acs::sim::app {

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

struct CampaignOptions {
  std::uint64_t cases = 0;
  std::uint64_t seed = 1;              // campaign seed: case k's seed is derived from (seed, k)
  unsigned jobs = 0;                   // 0: every core
  double deadline_s = 0.0;             // Ψ below the threshold by then; 0: the scenario's duration
  std::string out_dir;
  bool progress = true;
  bool plots = true;
  double max_wall_s = 3600.0;          // --max-wall-s: cases not finished by then are errors
  CampaignRanges ranges{};
};

// The seed of case k of a campaign (splitmix64 of the campaign seed and k).
std::uint64_t case_seed(std::uint64_t campaign_seed, std::uint64_t k);

// Applies the perturbations of one case to a copy of the scenario. false + reason if the
// perturbed case is not a valid configuration (never expected inside the ranges).
bool perturb_case(const ScenarioSpec& base, const CampaignRanges& r, std::uint64_t seed,
                  ScenarioSpec& out, std::string* error);

// Runs the campaign, writes campaign.json, campaign.csv and settle_hist.png (gnuplot) into
// out_dir and prints a short table. Returns 0 if every case counted against the aim passed,
// 1 if any failed, 2 on bad options.
int run_campaign(const ScenarioSpec& base, const CampaignOptions& opt);

}  // namespace acs::sim::app
