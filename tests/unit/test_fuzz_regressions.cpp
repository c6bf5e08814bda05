// SPDX-License-Identifier: Apache-2.0
// Regressions for the problems the libFuzzer harnesses (tests/fuzz) found; each crashing
// input is also in tests/fuzz/corpus/<harness>/regression_*.
//
// 1. fuzz_planner: with a tiny PlannerLimits::delta_min (validate() accepts any value in
//    (0, 1)), ReorientationPlan::build accepted a plan whose x(t) passes through the origin,
//    where q̂ = x/‖x‖ is undefined: evaluate() then failed in the middle of an accepted plan.
//    build() now applies at least kMinPlanDelta.
//    And with a huge t1 − t0 (validate() bounds max_duration_s by finiteness only) or huge
//    rates x(t) overflows to NaN inside the manoeuvre while build() returned kOk: it now
//    refuses with kOutOfRange. And a dip of ‖x‖ narrower than the coarse samples (long
//    manoeuvres, large rates) went unseen: min_norm then also searched every stretch between
//    samples that a bound on ‖ẋ‖ could not keep above the limit; it now samples nothing and
//    finds the minimum exactly (the critical points of the degree-6 polynomial ‖x‖²). The
//    exact minimum then met x(t) whose terms are so large (t1 − t0 = 8.7e83 s) that its
//    rounding reaches zero: such a plan is refused (kOutOfRange).
// 2. fuzz_scenario_loader / fuzz_task_config: toml++ 3.3.0 reaches __builtin_unreachable
//    (undefined behaviour) for most non-ASCII code points outside strings and comments
//    (`rate_hz = 10°`) and after a line-ending backslash; both loaders refuse such text
//    first with "file:line:column: syntax: ..." (include/acs/task/toml_guard.hpp).
// 3. fuzz_scenario_loader: error messages could span lines (toml++ quotes the offending
//    text, line breaks included; quoted keys may hold escaped control characters).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <string>

#include "acs/reorientation.hpp"
#include "acs/task/config.hpp"
#include "acs/task/toml_guard.hpp"
#if ACS_FUZZ_REGRESSION_SCENARIO
#include "acs_sim/scenario.hpp"
#endif

namespace {

using acs::BoundaryConditions;
using acs::PlanPoint;
using acs::PlannerLimits;
using acs::ReorientationPlan;
using acs::Status;
using acs::Vec3;

std::string read(const std::string& path) {
  std::ifstream f(path);
  return std::string((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
}

// Antipodal ends at rest: the single cubic x(t) runs straight through the origin.
BoundaryConditions antipodal_at_rest() {
  BoundaryConditions bc;
  bc.t0_s = 15.830238384894466;  // the fuzzer's input
  bc.t1_s = 1673.3749327420223;
  bc.q_B_t0 = Vec3::UnitX();
  bc.q_B_t1 = -Vec3::UnitX();
  return bc;
}

TEST(FuzzRegression, TinyDeltaMinNeverAcceptsAPlanThroughTheOrigin) {
  PlannerLimits lim;
  lim.delta_min = 1.1949553712109495e-310;  // positive and < 1: validate() accepts it
  lim.allow_via_point = false;
  ReorientationPlan plan;
  EXPECT_EQ(plan.build(antipodal_at_rest(), lim), Status::kPlanSingular);
  EXPECT_FALSE(plan.valid());

  // With the via point the repaired plan is defined everywhere.
  lim.allow_via_point = true;
  ASSERT_EQ(plan.build(antipodal_at_rest(), lim), Status::kPlanRepaired);
  EXPECT_GE(plan.delta_min(), acs::kMinPlanDelta);
  for (int k = 0; k <= 1000; ++k) {
    const double t = plan.t0_s() + (plan.t1_s() - plan.t0_s()) * k / 1000.0;
    PlanPoint p;
    ASSERT_EQ(plan.evaluate(t, p), Status::kOk) << "t = " << t;
    EXPECT_TRUE(std::isfinite(p.uhat_B.norm()));
  }
}

TEST(FuzzRegression, OverflowingPlanIsRefused) {
  // validate() bounds max_duration_s only by finiteness: with t1 − t0 = 8e136 s the cubic's
  // T³ overflows, x(t) is NaN inside, and build() used to return kOk (NaN never compared
  // below the best sample).
  PlannerLimits lim;
  lim.max_duration_s = 1.4287969729398293e+262;
  BoundaryConditions bc;
  bc.t0_s = -0.0065582875495134585;
  bc.t1_s = 8.2454865162269007e+136;
  bc.q_B_t0 = Vec3::Constant(1.0).normalized();
  bc.q_B_t1 = bc.q_B_t0;
  bc.q_B_dot_t0 = Vec3(1.0, -1.0, 0.0) * 1e-18;
  bc.q_B_dot_t1 = bc.q_B_dot_t0;
  ReorientationPlan plan;
  EXPECT_EQ(plan.build(bc, lim), Status::kOutOfRange);
  EXPECT_FALSE(plan.valid());
  // Rates at the limit the planner accepts (1e300 /s with max_rate = 1e300) overflow too.
  lim = PlannerLimits{};
  lim.max_rate = 1e300;
  bc = BoundaryConditions{};
  bc.t1_s = 100.0;
  bc.q_B_t1 = Vec3::UnitY();
  bc.q_B_dot_t0 = Vec3(0.0, 1e300, 0.0);
  EXPECT_EQ(plan.build(bc, lim), Status::kOutOfRange);
  EXPECT_FALSE(plan.valid());
}

TEST(FuzzRegression, NarrowDipBetweenCoarseSamplesIsFound) {
  // Antipodal ends with small rates over a very long manoeuvre: x(t) makes a loop far from
  // the unit sphere and comes back past the origin in a dip narrower than the 128 coarse
  // samples; min_norm missed it and build() accepted a plan whose ‖x‖ goes below delta_min.
  // Now exact: no sample of the plan is below the reported minimum, which is attained.
  PlannerLimits lim;
  lim.max_duration_s = 8.2454865166262633e+136;
  BoundaryConditions bc;
  bc.t0_s = 750743.41181676683;
  bc.t1_s = 791725590091.54919;
  bc.q_B_t0 = Vec3(0.89603810820672247, 0.31393925259619726, 0.31393925259619726);
  bc.q_B_t1 = -bc.q_B_t0;
  bc.q_B_dot_t0 = Vec3(1.1154129439220554e-07, -1.5917928323329971e-07, -1.5917928323329971e-07);
  bc.q_B_dot_t1 = bc.q_B_dot_t0;
  ReorientationPlan plan;
  const Status st = plan.build(bc, lim);
  if (st != Status::kOk && st != Status::kPlanRepaired) {
    SUCCEED() << "refused: " << acs::to_string(st);
    return;
  }
  double lowest = 1e300;
  constexpr int kN = 1000000;
  for (int k = 0; k <= kN; ++k) {
    PlanPoint p;
    const double t = plan.t0_s() + (plan.t1_s() - plan.t0_s()) * k / kN;
    ASSERT_EQ(plan.evaluate(t, p), Status::kOk);
    lowest = std::min(lowest, p.delta);
  }
  EXPECT_GE(lowest, lim.delta_min * (1.0 - 1e-9));
  EXPECT_GE(lowest, plan.delta_min() * (1.0 - 1e-6));  // the reported minimum is the true one
  EXPECT_LE(plan.delta_min(), lowest * (1.0 + 1e-12));
  PlanPoint at_min;
  ASSERT_EQ(plan.evaluate(plan.t_delta_min_s(), at_min), Status::kOk);
  EXPECT_NEAR(at_min.delta, plan.delta_min(), 1e-6 * plan.delta_min());
  std::printf("  narrow dip: %s, delta_min %.9g at t = %.6g s, lowest of %d samples %.9g\n",
              acs::to_string(st), plan.delta_min(), plan.t_delta_min_s(), kN, lowest);
}

TEST(FuzzRegression, PlanWhoseRoundingReachesTheLimitIsRefused) {
  // Found by fuzz_planner against the exact minimum: t1 − t0 = 8.7e83 s with rates of
  // 4e-3 /s makes terms of x(t) of 1e81 that cancel to ‖x‖ ~ 1 in exact arithmetic; the
  // exact minimum was 1 (at the ends), but x as evaluate() computes it is rounding noise that
  // reached zero in mid-manoeuvre (evaluate() failed on an accepted plan). A plan whose
  // rounding bound reaches delta_min is now refused as out of range.
  PlannerLimits lim;
  lim.max_duration_s = 1.4287969729405449e+262;
  lim.allow_via_point = false;
  BoundaryConditions bc;
  bc.t0_s = -8.6774608384579897e+83;
  bc.t1_s = 4666.6165334686284;
  bc.q_B_t0 = Vec3(0.30229545838621519, 0.67258069036353496, 0.67546478130926924);
  bc.q_B_t1 = bc.q_B_t0;
  bc.q_B_dot_t0 = Vec3(0.0038517234277532265, -0.00084540657249157936, -0.00088199174774229673);
  bc.q_B_dot_t1 = bc.q_B_dot_t0;
  ReorientationPlan plan;
  EXPECT_EQ(plan.build(bc, lim), Status::kOutOfRange);
  EXPECT_FALSE(plan.valid());
  lim.allow_via_point = true;
  EXPECT_EQ(plan.build(bc, lim), Status::kOutOfRange);
  // A long but sane manoeuvre is unaffected: its rounding bound is tiny against delta_min.
  bc.t0_s = 0.0;
  bc.t1_s = 86400.0;
  bc.q_B_dot_t0 = bc.q_B_dot_t1 = Vec3::Zero();
  bc.q_B_t1 = Vec3(0.0, 0.0, 1.0);
  EXPECT_EQ(plan.build(bc, PlannerLimits{}), Status::kOk);
}

TEST(FuzzRegression, NanDeltaMinStillRefusesEveryPlan) {
  PlannerLimits lim;
  lim.delta_min = NAN;
  BoundaryConditions bc;
  bc.t1_s = 100.0;
  bc.q_B_t1 = Vec3::UnitY();
  ReorientationPlan plan;
  EXPECT_EQ(plan.build(bc, lim), Status::kPlanSingular);
}

TEST(FuzzRegression, TomlGuardRefusesNonAsciiWhereTomlppWouldReachUnreachable) {
  struct Case {
    const char* text;
    bool safe;
    std::uint32_t line, column;
  };
  const Case cases[] = {
      {"a = 1\xc3\xa9\n", false, 1, 6},                 // after a value
      {"[executive]\nrate_hz = 10\xc2\xb0\n", false, 2, 13},
      {"a = 1\n\xc3\xa9\n", false, 2, 1},               // at a line start
      {"a = [1, \xc3\xa9]\n", false, 1, 9},
      {"a = \"\"\"\\\n\xc3\xa9\"\"\"\n", false, 2, 1},  // after a line-ending backslash
      {"a = \"\"\"\\  \xc3\xa9\"\"\"\n", false, 1, 11},
      {"\xbb\xb7#", false, 1, 1},                       // a stray continuation byte
      {"a =+\"\"\"\xc2\xb0\"\n", false, 1, 8},          // a quote that opens no string
      {"a = 0.'''\xc2\xb0'''\n", false, 1, 10},          // a malformed float, not a key
      {"a = 1='\xc3\xa9'\n", false, 1, 8},                // a quote inside a token
      {"a.\"\xc3\xa9\" = 1\n", false, 1, 4},              // inside a token: conservative
      {"0.'#'\xc2\xb0ue_pimorque[>", false, 1, 6},     // a dotted key's quote: '#' no comment
      {"0.'a \"'\xc3\xa9\n", false, 1, 8},              // ... nor a later quote a string
      {"# \xce\x9b comment\n", true, 0, 0},             // comments and strings may hold any
      {"a = 1 # \xc3\xa9\n", true, 0, 0},
      {"a = \"\xc3\xa9 \\\" \xc3\xa9\"\n", true, 0, 0},
      {"a = '\xc3\xa9'\n", true, 0, 0},
      {"\"\xc3\xa9\" = 1\n", true, 0, 0},
      {"a = \"\"\"\n\xc3\xa9\"\"\"\"\"\n", true, 0, 0},  // up to two quotes before the end
      {"a = '''\xc3\xa9'''\n", true, 0, 0},
      {"\xef\xbb\xbf" "a = 1\n", true, 0, 0},           // a byte order mark
  };
  for (const Case& c : cases) {
    acs::task::TomlGuardError where;
    EXPECT_EQ(acs::task::toml_text_is_safe(c.text, where), c.safe) << c.text;
    if (!c.safe) {
      EXPECT_EQ(where.line, c.line) << c.text;
      EXPECT_EQ(where.column, c.column) << c.text;
    }
  }
}

TEST(FuzzRegression, TaskConfigReportsNonAsciiOutsideStringsWithItsPosition) {
  std::string text = read(std::string(ACS_SOURCE_DIR) + "/config/acs.toml");
  const std::string from = "rate_hz = 10.0";
  const std::size_t at = text.find(from);
  ASSERT_NE(at, std::string::npos);
  text.replace(at, from.size(), "rate_hz = 10.0\xc2\xb0");  // a degree sign typed after a value
  std::uint32_t line = 1;
  for (std::size_t i = 0; i < at; ++i) line += text[i] == '\n' ? 1 : 0;
  acs::task::TaskConfig cfg;
  acs::task::ConfigError err;
  ASSERT_FALSE(acs::task::parse_task_config(text.c_str(), static_cast<std::uint32_t>(text.size()),
                                            "acs.toml", cfg, err));
  EXPECT_EQ(err.line, line);
  EXPECT_EQ(err.column, 15u);
  EXPECT_EQ(std::string(err.message),
            "acs.toml:" + std::to_string(line) +
                ":15: syntax: non-ASCII character outside a string or comment");
  // The shipped files (non-ASCII in their comments) still load.
  const std::string ok = read(std::string(ACS_SOURCE_DIR) + "/config/acs.toml");
  EXPECT_TRUE(acs::task::parse_task_config(ok.c_str(), static_cast<std::uint32_t>(ok.size()),
                                           "acs.toml", cfg, err))
      << err.message;
}

TEST(FuzzRegression, ErrorMessagesStayOnOneLine) {
  // toml++ quotes the offending text (a line break included) and a quoted key may hold an
  // escaped line break: both used to split the one-line "file:line:column: key: reason".
  for (const std::string& text : {std::string("a = fals\n"), std::string("\"a\\nb\" = 1\n")}) {
    acs::task::TaskConfig cfg;
    acs::task::ConfigError err;
    ASSERT_FALSE(acs::task::parse_task_config(
        text.c_str(), static_cast<std::uint32_t>(text.size()), "acs.toml", cfg, err));
    EXPECT_EQ(std::string(err.message).find('\n'), std::string::npos) << err.message;
    EXPECT_EQ(std::string(err.message).rfind("acs.toml:1:", 0), 0u) << err.message;
  }
#if ACS_FUZZ_REGRESSION_SCENARIO
  acs::sim::ScenarioSpec spec;
  std::string error;
  EXPECT_FALSE(acs::sim::parse_scenario("[orbit]\nj2 = fals\n", "fuzz.toml",
                                        std::string(ACS_SOURCE_DIR) + "/config/scenarios", spec,
                                        error));
  EXPECT_EQ(error.find('\n'), std::string::npos) << error;
  EXPECT_EQ(error.rfind("fuzz.toml:2:", 0), 0u) << error;
#endif
}

#if ACS_FUZZ_REGRESSION_SCENARIO
TEST(FuzzRegression, ScenarioLoaderReportsNonAsciiOutsideStringsWithItsPosition) {
  const std::string dir = std::string(ACS_SOURCE_DIR) + "/config/scenarios";
  acs::sim::ScenarioSpec spec;
  std::string error;
  EXPECT_FALSE(acs::sim::parse_scenario("\xbb\xb7#\x02#\xee\xbb\xb7#\x02#/", "fuzz.toml", dir,
                                        spec, error));
  EXPECT_EQ(error, "fuzz.toml:1:1: syntax: non-ASCII character outside a string or comment");
  const std::string ok = read(dir + "/example1.toml");
  EXPECT_TRUE(acs::sim::parse_scenario(ok, "example1.toml", dir, spec, error)) << error;
}
#endif

}  // namespace
