// SPDX-License-Identifier: Apache-2.0
// The Lyapunov peer end to end: the configuration key [stabilization] law (file:line:column
// errors like every key), and the law flying the paper's Example 1 and the realistic scenario
// in-process against the reference plant (the same truth as Theorem 1's runs).
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <string>

#include "acs_sim/inprocess_port.hpp"
#include "acs_sim/scenario.hpp"
#include "acs_sim/simulation.hpp"
#include "../support/examples.hpp"
#include "acs/task/config.hpp"

namespace {

std::string read(const std::string& name) {
  std::ifstream f(std::string(ACS_SOURCE_DIR) + "/config/" + name);
  return std::string((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
}

bool parse(const std::string& text, acs::task::TaskConfig& cfg, acs::task::ConfigError& err) {
  return acs::task::parse_task_config(text.c_str(), static_cast<std::uint32_t>(text.size()),
                                      "x.toml", cfg, err);
}

TEST(LyapunovConfig, TheLawKeySelectsThePeerAndDefaultsToTheVectorModel) {
  for (const char* name : {"acs-lyapunov.toml", "acs-realistic-lyapunov.toml"}) {
    acs::task::TaskConfig cfg;
    acs::task::ConfigError err;
    ASSERT_TRUE(parse(read(name), cfg, err)) << name << ": " << err.message;
    EXPECT_EQ(cfg.controller.law, acs::StabilizationLaw::kLyapunov) << name;
  }
  acs::task::TaskConfig cfg;
  acs::task::ConfigError err;
  std::string text = read("acs.toml");
  ASSERT_TRUE(parse(text, cfg, err)) << err.message;
  EXPECT_EQ(cfg.controller.law, acs::StabilizationLaw::kVectorModel);
  // Absent: the default.
  const std::size_t at = text.find("law = \"vector_model\"");
  ASSERT_NE(at, std::string::npos);
  std::string absent = text;
  absent.replace(at, std::string("law = \"vector_model\"").size(), "");
  ASSERT_TRUE(parse(absent, cfg, err)) << err.message;
  EXPECT_EQ(cfg.controller.law, acs::StabilizationLaw::kVectorModel);
}

TEST(LyapunovConfig, AnUnknownLawIsReportedAtItsLineAndColumn) {
  std::string text = read("acs.toml");
  const std::string from = "law = \"vector_model\"";
  const std::size_t at = text.find(from);
  ASSERT_NE(at, std::string::npos);
  text.replace(at, from.size(), "law = \"euler\"");
  std::uint32_t line = 1;
  for (std::size_t i = 0; i < at; ++i) {
    line += text[i] == '\n' ? 1 : 0;
  }
  acs::task::TaskConfig cfg;
  acs::task::ConfigError err;
  ASSERT_FALSE(parse(text, cfg, err));
  const std::string msg = err.message;
  EXPECT_EQ(err.line, line);
  EXPECT_EQ(msg.rfind("x.toml:" + std::to_string(line) + ":7: stabilization.law: ", 0), 0u) << msg;
  EXPECT_NE(msg.find("vector_model, lyapunov"), std::string::npos) << msg;
  text.replace(text.find("law = \"euler\""), 13, "law = 1");
  ASSERT_FALSE(parse(text, cfg, err));
  EXPECT_NE(std::string(err.message).find("stabilization.law: expected a string"),
            std::string::npos)
      << err.message;
}

struct Flown {
  acs::sim::Summary s;
  double psi_late_max_deg = 0.0;   // over the last 500 s
  double psi_late_rms_deg = 0.0;
  acs::StabilizationLaw law = acs::StabilizationLaw::kVectorModel;
};

Flown fly(const acs::sim::SimulationConfig& sc, const acs::ControllerParams& p) {
  acs::sim::InProcessPort port;
  EXPECT_TRUE(port.configure(p));
  acs::sim::Simulation sim;
  std::string err;
  EXPECT_TRUE(sim.configure(sc, port, &err)) << err;
  Flown f;
  double sum2 = 0.0;
  int n = 0;
  while (!sim.done()) {
    const acs::sim::StepRecord& r = sim.step();
    if (r.t_s > sc.duration_s - 500.0) {
      f.psi_late_max_deg = std::fmax(f.psi_late_max_deg, r.psi_deg);
      sum2 += r.psi_deg * r.psi_deg;
      ++n;
    }
  }
  f.s = sim.summary();
  f.psi_late_rms_deg = n > 0 ? std::sqrt(sum2 / n) : 0.0;
  f.law = port.controller().params().law;
  return f;
}

TEST(LyapunovExample1, PointsTheAntennaAtTheGroundStation) {
  const acs::task::TaskConfig task = acs::test::load_task_config_or_fail("acs-lyapunov.toml");
  const Flown f = fly(acs::test::example1(task), task.controller);
  std::printf("Example 1, Lyapunov law: psi0 %.6f deg, final %.3e deg, settle %.1f s, max torque "
              "%.4f N m, energy %.4f\n",
              f.s.psi0_deg, f.s.psi_final_deg, f.s.settle_time_s, f.s.max_torque_Nm,
              f.s.torque_energy);
  EXPECT_EQ(f.law, acs::StabilizationLaw::kLyapunov);
  EXPECT_GT(f.s.psi0_deg, 50.0);
  EXPECT_TRUE(f.s.settled);
  EXPECT_LT(f.s.settle_time_s, 1000.0);
  EXPECT_LT(f.s.psi_final_deg, 1e-3);
  EXPECT_LT(f.psi_late_max_deg, 1e-2);
  EXPECT_EQ(f.s.saturated_steps, 0u);
}

TEST(LyapunovRealistic, SettlesUnderNoiseSaturationAndInertiaError) {
  acs::sim::ScenarioSpec spec;
  std::string err;
  ASSERT_TRUE(acs::sim::load_scenario(
      std::string(ACS_SOURCE_DIR) + "/config/scenarios/realistic-lyapunov.toml", spec, err))
      << err;
  const Flown f = fly(spec.sim, spec.task.controller);
  std::printf("realistic, Lyapunov law: final %.3e deg, settle %.1f s, saturated %llu, late rms "
              "%.3e deg\n",
              f.s.psi_final_deg, f.s.settle_time_s,
              static_cast<unsigned long long>(f.s.saturated_steps), f.psi_late_rms_deg);
  EXPECT_EQ(f.law, acs::StabilizationLaw::kLyapunov);
  EXPECT_TRUE(f.s.settled);
  EXPECT_GT(f.s.saturated_steps, 0u);
  EXPECT_LT(f.psi_late_max_deg, 0.1);
}

}  // namespace
