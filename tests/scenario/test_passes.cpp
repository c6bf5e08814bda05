// SPDX-License-Identifier: Apache-2.0
// The ground-station pass scenarios (config/scenarios/pass-*.toml) flown in process with the
// flight controller and the reference plant: the antenna on the station from AOS to LOS
// within the pointing requirement, the slew onto the pass without a torque step, and the
// on-board two-body pass prediction against the J2 truth. docs/passes.md gives the figures.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>

#include "acs/pass_predictor.hpp"
#include "acs_sim/inprocess_port.hpp"
#include "acs_sim/scenario.hpp"
#include "acs_sim/simulation.hpp"

namespace {

using acs::PassPhase;
using acs::Vec3;

struct Expect {
  const char* file;
  double min_elevation_deg;  // the pass's class
  double max_elevation_deg;
};

struct Flown {
  acs::sim::Summary summary;
  double limit_Nm = 0.0;
  double slew_start_s = -1.0;
  double slew_end_s = -1.0;         // first step after the slew (tracking)
  double predicted_aos_s = 0.0;     // the controller's, when the slew was planned
  double step_at_slew_start_Nm = 0.0;  // |ΔM| (commanded) across the switch into the slew
  double step_at_slew_end_Nm = 0.0;    // and out of it
  double typical_step_Nm = 0.0;        // largest |ΔM| over the 60 s before the slew
  acs::ControllerCounters counters;
  bool torque_ok = true;
};

Flown fly(const acs::sim::ScenarioSpec& spec) {
  acs::sim::InProcessPort port;
  EXPECT_TRUE(port.configure(spec.task.controller));
  acs::sim::Simulation sim;
  std::string err;
  EXPECT_TRUE(sim.configure(spec.sim, port, &err)) << err;
  Flown f;
  f.limit_Nm = spec.task.controller.torque_limit_B_Nm.maxCoeff();
  PassPhase prev_phase = PassPhase::kHold;
  Vec3 prev_torque = Vec3::Zero();
  bool have_prev = false;
  std::vector<std::pair<double, double>> steps;  // t, |ΔM|
  while (!sim.done()) {
    const acs::sim::StepRecord& r = sim.step();
    const acs::ControllerOutputs& out = port.last_outputs();
    const Vec3 m = r.torque_command_B_Nm;
    for (int i = 0; i < 3; ++i) {
      f.torque_ok = f.torque_ok && std::isfinite(m[i]) &&
                    std::fabs(m[i]) <= spec.task.controller.torque_limit_B_Nm[i] * (1 + 1e-12);
    }
    const double dm = have_prev ? (m - prev_torque).cwiseAbs().maxCoeff() : 0.0;
    steps.emplace_back(r.t_s, dm);
    if (out.pass_phase == PassPhase::kSlew && prev_phase != PassPhase::kSlew) {
      f.slew_start_s = r.t_s;
      f.step_at_slew_start_Nm = dm;
      // The plan ends aos_margin_s before the AOS it was planned for.
      f.predicted_aos_s = r.t_s + out.time_to_go_s + spec.task.controller.guidance.aos_margin_s;
    }
    if (prev_phase == PassPhase::kSlew && out.pass_phase != PassPhase::kSlew) {
      f.slew_end_s = r.t_s;
      f.step_at_slew_end_Nm = dm;
    }
    prev_phase = out.pass_phase;
    prev_torque = m;
    have_prev = true;
  }
  for (const auto& [t, dm] : steps) {
    if (t >= f.slew_start_s - 60.0 && t < f.slew_start_s) {
      f.typical_step_Nm = std::fmax(f.typical_step_Nm, dm);
    }
  }
  f.summary = sim.summary();
  f.counters = port.controller().counters();
  return f;
}

class PassScenario : public ::testing::TestWithParam<Expect> {};

TEST_P(PassScenario, FliesFromAosToLosWithinTheRequirement) {
  const Expect e = GetParam();
  acs::sim::ScenarioSpec spec;
  std::string err;
  ASSERT_TRUE(acs::sim::load_scenario(std::string(ACS_SOURCE_DIR) + "/config/scenarios/" + e.file,
                                      spec, err))
      << err;
  ASSERT_EQ(spec.task.controller.guidance.policy, acs::PassPolicy::kPreposition);
  const Flown f = fly(spec);
  EXPECT_TRUE(f.torque_ok);
  const acs::sim::Summary& s = f.summary;
  ASSERT_EQ(s.passes.size(), 1u) << "the scenario's epoch no longer gives one pass";
  const acs::sim::Summary::Pass& p = s.passes.front();
  ASSERT_TRUE(p.aos_in_run && p.los_in_run) << "the run must hold pre-AOS, the pass and LOS";
  EXPECT_GE(p.max_elevation_deg, e.min_elevation_deg);
  EXPECT_LE(p.max_elevation_deg, e.max_elevation_deg);
  const double req = spec.sim.psi_threshold_deg;
  EXPECT_LE(p.psi_aos_deg, req) << "not on target at AOS";
  EXPECT_LE(p.worst_psi_deg, req) << "worst at " << p.worst_psi_t_s << " s";
  EXPECT_LT(p.max_torque_Nm, f.limit_Nm);
  EXPECT_EQ(p.saturated_steps, 0u);
  // One slew, planned preposition_lead_s before the predicted AOS, ending there; the AOS the
  // controller predicted (two-body) against the truth's (J2), one control period resolution.
  EXPECT_EQ(f.counters.pass_slews, 1u);
  EXPECT_EQ(f.counters.pass_slews_refused, 0u);
  EXPECT_EQ(f.counters.pass_late_acquisitions, 0u);
  EXPECT_NEAR(f.slew_start_s, f.predicted_aos_s - spec.task.controller.guidance.preposition_lead_s,
              0.1 + 1e-9);
  // The slew ends aos_margin_s before the predicted AOS; the station is tracked from then.
  const double margin = spec.task.controller.guidance.aos_margin_s;
  EXPECT_NEAR(f.slew_end_s, f.predicted_aos_s - margin, 0.1 + 1e-9);
  EXPECT_NEAR(f.predicted_aos_s, p.aos_s, 0.5);
  // No kick: the torque steps across the two switches are the plan's own start and end
  // acceleration (a cubic's τ is linear, not zero, at its ends), a few mN m against the
  // step-to-step change from the sensor noise before it (about 1 mN m) and a limit of
  // 100 mN m (docs/passes.md). Without the slew (policy "hold") the command saturates at AOS.
  // Measured 1.1–3.5 mN m into the slew and 1.9–5.7 mN m out of it (noise before: 0.7–1.0).
  EXPECT_LT(f.step_at_slew_start_Nm, 0.1 * f.limit_Nm);
  EXPECT_LT(f.step_at_slew_end_Nm, 0.1 * f.limit_Nm);
  std::printf("%s: max el %.1f deg, AOS %.1f s (predicted %.2f s), LOS %.1f s, psi at AOS "
              "%.2e deg, worst psi %.2e deg at AOS + %.1f s, max |M_i| %.4f of %.3f N m; "
              "|dM| slew start %.2e, slew end %.2e, noise before %.2e N m\n",
              e.file, p.max_elevation_deg, p.aos_s, f.predicted_aos_s, p.los_s, p.psi_aos_deg,
              p.worst_psi_deg, p.worst_psi_t_s - p.aos_s, p.max_torque_Nm, f.limit_Nm,
              f.step_at_slew_start_Nm, f.step_at_slew_end_Nm, f.typical_step_Nm);
}

INSTANTIATE_TEST_SUITE_P(Passes, PassScenario,
                         ::testing::Values(Expect{"pass-overhead.toml", 80.0, 90.0},
                                           Expect{"pass-medium.toml", 40.0, 50.0},
                                           Expect{"pass-low.toml", 10.0, 20.0},
                                           Expect{"pass-svalbard.toml", 55.0, 65.0}));

// The on-board prediction's model is two-body; the truth has J2. From the scenario's initial
// state (some 1000–1200 s before AOS, the horizon's scale) the predicted AOS and LOS are off
// by what J2 does over that time.
TEST(PassPrediction, TwoBodyAgainstTheJ2TruthOverTheLead) {
  for (const char* file : {"pass-overhead.toml", "pass-medium.toml", "pass-low.toml",
                           "pass-svalbard.toml"}) {
    acs::sim::ScenarioSpec spec;
    std::string err;
    ASSERT_TRUE(acs::sim::load_scenario(std::string(ACS_SOURCE_DIR) + "/config/scenarios/" + file,
                                        spec, err))
        << err;
    acs::sim::InProcessPort port;
    ASSERT_TRUE(port.configure(spec.task.controller));
    acs::sim::Simulation sim;
    ASSERT_TRUE(sim.configure(spec.sim, port, &err)) << err;
    // The truth at t = 0, before the first step moves the plant.
    const double t0 = sim.plant().state().t_s;
    const Vec3 r_G = sim.plant().r_G();
    const Vec3 v_G = sim.plant().v_G();
    const acs::GuidanceParams& g = spec.task.controller.guidance;
    acs::PassPredictor pred;
    pred.configure(port.controller().station_G_m(),
                   acs::geodetic_up(g.station_lat_rad, g.station_lon_rad), g.elevation_mask_rad,
                   g.earth, g.prediction);
    pred.start(t0, r_G, v_G);
    while (pred.searching()) pred.advance();
    while (!sim.done()) sim.step();
    const acs::sim::Summary s = sim.summary();
    ASSERT_EQ(s.passes.size(), 1u);
    const acs::PassPrediction& p = pred.latest();
    ASSERT_TRUE(p.aos_found && p.los_found) << file;
    const double d_aos = p.aos_s - s.passes[0].aos_s;
    const double d_los = p.los_s - s.passes[0].los_s;
    std::printf("%s: two-body from t = %.1f s: AOS %+.2f s, LOS %+.2f s against the J2 truth "
                "(sampled every 0.1 s), max elevation %.2f vs %.2f deg\n",
                file, t0, d_aos, d_los, p.max_elevation_rad * 180.0 / 3.14159265358979323846,
                s.passes[0].max_elevation_deg);
    // Measured: AOS within 1.3 s, LOS within 5.1 s after 1000–1800 s of propagation.
    EXPECT_LT(std::fabs(d_aos), 3.0) << file;
    EXPECT_LT(std::fabs(d_los), 10.0) << file;
  }
}

}  // namespace
