// SPDX-License-Identifier: Apache-2.0
// Controller: parameter validation, input validation, modes, fault handling, no heap.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <limits>
#include <random>
#include <vector>

#ifndef ACS_NO_ALLOC_COUNT
#include "../support/alloc_counter.hpp"
#endif
#include "acs/controller.hpp"
#include "acs/quaternion.hpp"

namespace {

using acs::Controller;
using acs::ControllerInputs;
using acs::ControllerOutputs;
using acs::ControllerParams;
using acs::Mode;
using acs::Quat;
using acs::Status;
using acs::Vec3;

constexpr double kDeg = 3.14159265358979323846 / 180.0;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

ControllerParams example1_params() {
  ControllerParams p;
  p.J_B = Vec3(195.0, 121.0, 189.0).asDiagonal();
  p.e_B = Vec3(0.25, 0.433012701892219, -0.866025403784439);
  p.guidance.kind = acs::GuidanceKind::kGroundStation;
  p.guidance.station_lat_rad = 45.0 * kDeg;
  p.guidance.station_lon_rad = 60.0 * kDeg;
  p.torque_limit_B_Nm = Vec3(0.5, 0.4, 0.3);
  return p;
}

ControllerInputs valid_inputs(std::int64_t t_ns) {
  ControllerInputs in;
  in.t_ns = t_ns;
  in.omega_BI_B = Vec3(0.0, 0.001, 0.0);
  in.lambda_IB = Quat(0.670900566645541, -0.077273729904976, -0.1628015368791540,
                      -0.719316939833235);
  in.q_B_meas = Vec3(0.0, 0.0, 1.0);
  in.r_G_m = Vec3(4.0e6, 5.0e6, 2.5e6);
  in.v_G_m_s = Vec3(-5.0e3, 3.0e3, 4.0e3);
  in.omega_valid = in.attitude_valid = in.q_B_valid = in.nav_valid = true;
  return in;
}

void expect_torque_bounded(const ControllerOutputs& out, const ControllerParams& p) {
  for (int i = 0; i < 3; ++i) {
    ASSERT_TRUE(std::isfinite(out.torque_B_Nm[i]));
    ASSERT_LE(std::fabs(out.torque_B_Nm[i]), p.torque_limit_B_Nm[i]);
  }
}

// ---------------------------------------------------------------- parameters

TEST(ControllerParams, DefaultsAndExampleValidate) {
  EXPECT_EQ(acs::validate(ControllerParams{}).status, Status::kOk);
  EXPECT_EQ(acs::validate(example1_params()).status, Status::kOk);
}

struct BadParamCase {
  const char* name;
  void (*mutate)(ControllerParams&);
  Status status;
  const char* field;
};

const BadParamCase kBadParams[] = {
    {"J_nan", [](ControllerParams& p) { p.J_B(0, 0) = kNaN; }, Status::kNonFinite, "J_B"},
    {"J_singular", [](ControllerParams& p) { p.J_B = Vec3(1.0, 1.0, 0.0).asDiagonal(); },
     Status::kBadInertia, "J_B"},
    {"J_negative", [](ControllerParams& p) { p.J_B(1, 1) = -5.0; }, Status::kBadInertia, "J_B"},
    {"J_asymmetric", [](ControllerParams& p) { p.J_B(0, 1) = 3.0; }, Status::kBadInertia, "J_B"},
    {"J_zero", [](ControllerParams& p) { p.J_B.setZero(); }, Status::kBadInertia, "J_B"},
    {"e_B_not_unit", [](ControllerParams& p) { p.e_B = Vec3(1.0, 1.0, 0.0); }, Status::kNotUnit,
     "e_B"},
    {"e_B_nan", [](ControllerParams& p) { p.e_B.x() = kNaN; }, Status::kNonFinite, "e_B"},
    {"k1_negative", [](ControllerParams& p) { p.stabilization.k1.y() = -1e-4; },
     Status::kBadGain, "stabilization.k1"},
    {"k2_zero", [](ControllerParams& p) { p.stabilization.k2.z() = 0.0; }, Status::kBadGain,
     "stabilization.k2"},
    {"tracking_k1_inf", [](ControllerParams& p) { p.tracking.k1.x() = kInf; },
     Status::kBadGain, "tracking.k1"},
    {"tracking_k2_nan", [](ControllerParams& p) { p.tracking.k2.x() = kNaN; },
     Status::kBadGain, "tracking.k2"},
    {"torque_limit_zero", [](ControllerParams& p) { p.torque_limit_B_Nm.x() = 0.0; },
     Status::kBadLimit, "torque_limit_B_Nm"},
    {"spin_negative", [](ControllerParams& p) { p.spin_damping_per_s = -1.0; },
     Status::kBadGain, "spin_damping_per_s"},
    {"lat_out_of_range", [](ControllerParams& p) { p.guidance.station_lat_rad = 2.0; },
     Status::kBadGuidance, "guidance.station_lat_rad"},
    {"mu_zero", [](ControllerParams& p) { p.guidance.earth.mu_m3_s2 = 0.0; },
     Status::kBadGuidance, "guidance.earth.mu_m3_s2"},
    {"q_I_zero", [](ControllerParams& p) { p.guidance.q_I.setZero(); }, Status::kNotUnit,
     "guidance.q_I"},
    {"delta_min_one", [](ControllerParams& p) { p.planner.delta_min = 1.0; }, Status::kBadLimit,
     "planner.delta_min"},
    {"renorm_tol_zero", [](ControllerParams& p) { p.unit_renorm_tol = 0.0; }, Status::kBadLimit,
     "unit_renorm_tol"},
    {"radius_order", [](ControllerParams& p) { p.max_orbit_radius_m = p.min_orbit_radius_m; },
     Status::kBadLimit, "max_orbit_radius_m"},
    {"cone_too_wide", [](ControllerParams& p) { p.antipodal_cone_rad = 1.0; }, Status::kBadLimit,
     "antipodal_cone_rad"},
    {"streak_zero", [](ControllerParams& p) { p.invalid_steps_to_safe = 0; }, Status::kBadLimit,
     "invalid_steps_to_safe"},
    {"nav_hold_negative", [](ControllerParams& p) { p.nav_hold_s = -1.0; }, Status::kBadLimit,
     "nav_hold_s"},
    {"initial_reorient", [](ControllerParams& p) { p.initial_mode = Mode::kReorient; },
     Status::kBadMode, "initial_mode"},
    {"initial_garbage", [](ControllerParams& p) { p.initial_mode = static_cast<Mode>(17); },
     Status::kBadMode, "initial_mode"},
};

TEST(ControllerParams, EachBadFieldIsNamed) {
  for (const BadParamCase& c : kBadParams) {
    ControllerParams p = example1_params();
    c.mutate(p);
    const acs::ValidationResult v = acs::validate(p);
    EXPECT_EQ(v.status, c.status) << c.name << ": " << acs::to_string(v.status);
    EXPECT_STREQ(v.field, c.field) << c.name;
  }
}

TEST(ControllerParams, RejectedSetLeavesPreviousInForce) {
  Controller c;
  ASSERT_EQ(c.configure(example1_params()).status, Status::kOk);
  ControllerParams bad = example1_params();
  bad.stabilization.k1.x() = -1.0;
  bad.torque_limit_B_Nm = Vec3::Constant(7.0);
  EXPECT_EQ(c.configure(bad).status, Status::kBadGain);
  EXPECT_DOUBLE_EQ(c.params().torque_limit_B_Nm.x(), 0.5);
  EXPECT_GT(c.params().stabilization.k1.x(), 0.0);
}

TEST(ControllerParams, StepBeforeConfigureGivesZeroTorque) {
  Controller c;
  ControllerOutputs out;
  EXPECT_EQ(c.step(valid_inputs(0), out), Status::kNotInitialized);
  EXPECT_EQ(out.torque_B_Nm, Vec3::Zero());
  EXPECT_EQ(c.request_mode(Mode::kStabilize), Status::kNotInitialized);
}

TEST(ControllerParams, StationConvertedOnceWgs84) {
  Controller c;
  ASSERT_EQ(c.configure(example1_params()).status, Status::kOk);
  // WGS84 at 45° N, 60° E, h = 0: N = a / sqrt(1 − e² sin²φ).
  const double e2 = acs::kWgs84F * (2.0 - acs::kWgs84F);
  const double n = acs::kWgs84A_m / std::sqrt(1.0 - e2 * 0.5);
  const Vec3 expected(n * std::sqrt(0.5) * 0.5, n * std::sqrt(0.5) * std::sqrt(3.0) / 2.0,
                      n * (1.0 - e2) * std::sqrt(0.5));
  EXPECT_LT((c.station_G_m() - expected).norm(), 1e-6);
}

// ---------------------------------------------------------------- inputs

struct BadInputCase {
  const char* name;
  void (*mutate)(ControllerInputs&);
  Status status;
};

const BadInputCase kBadInputs[] = {
    {"omega_nan", [](ControllerInputs& in) { in.omega_BI_B.y() = kNaN; }, Status::kNonFinite},
    {"omega_inf", [](ControllerInputs& in) { in.omega_BI_B.x() = -kInf; }, Status::kNonFinite},
    {"omega_too_fast", [](ControllerInputs& in) { in.omega_BI_B = Vec3(3.0, 0.0, 0.0); },
     Status::kOutOfRange},
    {"omega_invalid_flag", [](ControllerInputs& in) { in.omega_valid = false; },
     Status::kInputMissing},
    {"lambda_nan", [](ControllerInputs& in) { in.lambda_IB.w() = kNaN; }, Status::kNonFinite},
    {"lambda_zero", [](ControllerInputs& in) { in.lambda_IB.coeffs().setZero(); },
     Status::kNotUnit},
    {"lambda_not_unit", [](ControllerInputs& in) { in.lambda_IB.coeffs() *= 1.2; },
     Status::kNotUnit},
    {"lambda_invalid_flag", [](ControllerInputs& in) { in.attitude_valid = false; },
     Status::kInputMissing},
    {"nav_nan", [](ControllerInputs& in) { in.r_G_m.z() = kNaN; }, Status::kNonFinite},
    {"nav_inf_velocity", [](ControllerInputs& in) { in.v_G_m_s.x() = kInf; }, Status::kNonFinite},
    {"nav_inside_earth", [](ControllerInputs& in) { in.r_G_m = Vec3(1.0e6, 0.0, 0.0); },
     Status::kOutOfRange},
    {"nav_zero", [](ControllerInputs& in) { in.r_G_m.setZero(); }, Status::kOutOfRange},
    {"nav_too_fast", [](ControllerInputs& in) { in.v_G_m_s = Vec3(1.0e5, 0.0, 0.0); },
     Status::kOutOfRange},
    {"nav_invalid_flag", [](ControllerInputs& in) { in.nav_valid = false; },
     Status::kInputMissing},
};

TEST(ControllerInputs, EachBadInputHasItsStatusAndBoundedTorque) {
  for (const BadInputCase& c : kBadInputs) {
    Controller ctl;
    ControllerParams p = example1_params();
    p.nav_hold_s = 0.0;  // a missing fix is an error here (the hold is tested on its own)
    ASSERT_EQ(ctl.configure(p).status, Status::kOk);
    ControllerOutputs out;
    ASSERT_EQ(ctl.step(valid_inputs(0), out), Status::kOk) << c.name;
    ControllerInputs in = valid_inputs(100'000'000);
    c.mutate(in);
    EXPECT_EQ(ctl.step(in, out), c.status) << c.name << ": " << acs::to_string(out.status);
    expect_torque_bounded(out, p);
    EXPECT_FALSE(out.pointing_valid) << c.name;
    EXPECT_EQ(ctl.counters().inputs_rejected, 1u) << c.name;
  }
}

TEST(ControllerInputs, SmallDriftIsRenormalizedLargeIsRejected) {
  Controller ctl;
  ASSERT_EQ(ctl.configure(example1_params()).status, Status::kOk);
  ControllerOutputs ref;
  ASSERT_EQ(ctl.step(valid_inputs(0), ref), Status::kOk);
  Controller ctl2;
  ASSERT_EQ(ctl2.configure(example1_params()).status, Status::kOk);
  ControllerInputs in = valid_inputs(0);
  in.lambda_IB.coeffs() *= (1.0 + 5e-4);  // within unit_renorm_tol = 1e-3
  ControllerOutputs out;
  ASSERT_EQ(ctl2.step(in, out), Status::kOk);
  EXPECT_LT((out.torque_B_Nm - ref.torque_B_Nm).norm(), 1e-12);
  in.t_ns = 1;
  in.lambda_IB.coeffs() *= (1.0 + 5e-3);
  EXPECT_EQ(ctl2.step(in, out), Status::kNotUnit);
}

TEST(ControllerInputs, TimeGoingBackwardsIsRejected) {
  Controller ctl;
  const ControllerParams p = example1_params();
  ASSERT_EQ(ctl.configure(p).status, Status::kOk);
  ControllerOutputs out;
  ASSERT_EQ(ctl.step(valid_inputs(1'000'000'000), out), Status::kOk);
  const Vec3 last = out.torque_B_Nm;
  EXPECT_EQ(ctl.step(valid_inputs(1'000'000'000), out), Status::kTimeNotIncreasing);
  expect_torque_bounded(out, p);
  EXPECT_EQ(ctl.step(valid_inputs(500'000'000), out), Status::kTimeNotIncreasing);
  // Nothing from the past is used: the last torque is held (zero-order hold).
  EXPECT_EQ(out.torque_B_Nm, last);
  EXPECT_FALSE(out.pointing_valid);
  EXPECT_EQ(ctl.counters().torque_holds, 2u);
  EXPECT_EQ(ctl.step(valid_inputs(1'100'000'000), out), Status::kOk);
}

TEST(ControllerInputs, ResumeStreamAcceptsAClockThatStartsAgainAndKeepsCounters) {
  Controller ctl;
  ASSERT_EQ(ctl.configure(example1_params()).status, Status::kOk);
  ControllerOutputs out;
  ASSERT_EQ(ctl.step(valid_inputs(100'000'000'000), out), Status::kOk);
  ASSERT_EQ(ctl.step(valid_inputs(0), out), Status::kTimeNotIncreasing);
  ctl.resume_stream();
  EXPECT_EQ(ctl.step(valid_inputs(0), out), Status::kOk);
  EXPECT_EQ(ctl.counters().steps, 3u);
  EXPECT_EQ(ctl.counters().inputs_rejected, 1u);
  EXPECT_EQ(ctl.mode(), Mode::kStabilize);
}

// Issue 12: a sample whose data are rejected must not move the sample clock, or one bad
// sample with a far-future time makes every later good one "time not increasing".
TEST(ControllerInputs, ARejectedSampleDoesNotAdvanceTheSampleTime) {
  Controller ctl;
  ASSERT_EQ(ctl.configure(example1_params()).status, Status::kOk);
  ControllerOutputs out;
  ASSERT_EQ(ctl.step(valid_inputs(1'000'000'000), out), Status::kOk);
  ControllerInputs bad = valid_inputs(9'000'000'000'000'000'000);
  bad.omega_BI_B.x() = std::numeric_limits<double>::quiet_NaN();
  EXPECT_NE(ctl.step(bad, out), Status::kOk);
  EXPECT_EQ(ctl.step(valid_inputs(1'100'000'000), out), Status::kOk);
  EXPECT_EQ(ctl.counters().inputs_rejected, 1u);
}

// Defect 2 of issue 12: a sensor restart used to return to initial_mode. The operator's
// STANDBY and SAFE stay.
TEST(ControllerInputs, ResumeStreamKeepsTheCommandedMode) {
  for (const Mode m : {Mode::kStandby, Mode::kSafe}) {
    Controller ctl;
    ASSERT_EQ(ctl.configure(example1_params()).status, Status::kOk);
    ControllerOutputs out;
    ASSERT_EQ(ctl.step(valid_inputs(1'000'000'000), out), Status::kOk);
    ASSERT_EQ(ctl.request_mode(m), Status::kOk);
    ctl.resume_stream();
    ctl.step(valid_inputs(0), out);
    EXPECT_EQ(ctl.mode(), m);
    EXPECT_EQ(ctl.commanded_mode(), m);
  }
}

// A REORIENT whose t1 is ahead on the new stream's clock is replanned from the state there
// (same terminal conditions); one whose t1 has passed holds q_B(t1).
TEST(ControllerInputs, ResumeStreamReplansAManoeuvreWhoseT1IsAheadAndHoldsOnePassed) {
  const Vec3 q1 = Vec3(1.0, 1.0, 0.0).normalized();
  for (const bool t1_ahead : {true, false}) {
    Controller ctl;
    ASSERT_EQ(ctl.configure(example1_params()).status, Status::kOk);
    ControllerOutputs out;
    ASSERT_EQ(ctl.step(valid_inputs(10'000'000'000), out), Status::kOk);
    ASSERT_EQ(ctl.request_reorient(400.0, q1, Vec3::Zero()), Status::kOk);
    ASSERT_EQ(ctl.step(valid_inputs(10'100'000'000), out), Status::kOk);
    ASSERT_TRUE(ctl.plan().valid());
    const std::uint64_t built = ctl.counters().plans_built;
    ctl.resume_stream();
    // The new stream's clock: 50 s (t1 = 400 s ahead) or 500 s (t1 passed).
    const std::int64_t t_ns = t1_ahead ? 50'000'000'000 : 500'000'000'000;
    ctl.step(valid_inputs(t_ns), out);
    EXPECT_EQ(ctl.mode(), Mode::kReorient);
    EXPECT_EQ(ctl.commanded_mode(), Mode::kReorient);
    if (t1_ahead) {
      ASSERT_TRUE(ctl.plan().valid());
      EXPECT_EQ(ctl.counters().plans_built, built + 1);
      EXPECT_DOUBLE_EQ(ctl.plan().t1_s(), 400.0);
      EXPECT_NEAR(ctl.plan().t0_s(), 50.0, 1e-9);
      EXPECT_TRUE(out.plan_active);
    } else {
      EXPECT_FALSE(ctl.plan().valid());  // holds q_B(t1)
      EXPECT_FALSE(out.plan_active);
      EXPECT_EQ(ctl.counters().plans_built, built);
    }
  }
}

TEST(ControllerInputs, MissingNavigationFixIsBridgedForNavHold) {
  Controller ctl;
  const ControllerParams p = example1_params();  // nav_hold_s = 2 s
  ASSERT_EQ(ctl.configure(p).status, Status::kOk);
  ControllerOutputs out;
  ControllerInputs in = valid_inputs(0);
  ASSERT_EQ(ctl.step(in, out), Status::kOk);
  // A reference controller that gets the true extrapolated fix at t = 1 s: r + v t + a t²/2.
  const double t = 1.0;
  const Vec3 a = acs::two_body_accel_rotating(in.r_G_m, in.v_G_m_s, p.guidance.earth);
  ControllerInputs truth = valid_inputs(1'000'000'000);
  truth.r_G_m = in.r_G_m + in.v_G_m_s * t + 0.5 * t * t * a;
  truth.v_G_m_s = in.v_G_m_s + a * t;
  Controller ref;
  ASSERT_EQ(ref.configure(p).status, Status::kOk);
  ControllerOutputs ref_out;
  ASSERT_EQ(ref.step(valid_inputs(0), ref_out), Status::kOk);
  ASSERT_EQ(ref.step(truth, ref_out), Status::kOk);
  ControllerInputs gap = valid_inputs(1'000'000'000);
  gap.nav_valid = false;
  gap.r_G_m = Vec3::Constant(std::nan(""));  // never read when flagged invalid
  ASSERT_EQ(ctl.step(gap, out), Status::kOk);
  EXPECT_LT((out.torque_B_Nm - ref_out.torque_B_Nm).norm(), 1e-15);
  EXPECT_EQ(ctl.counters().nav_extrapolated, 1u);
  // Beyond nav_hold_s the fix is missing.
  gap.t_ns = 2'100'000'000;
  EXPECT_EQ(ctl.step(gap, out), Status::kInputMissing);
  // Corrupt navigation data is rejected, never bridged.
  ControllerInputs bad = valid_inputs(2'200'000'000);
  bad.r_G_m.x() = kInf;
  EXPECT_EQ(ctl.step(bad, out), Status::kNonFinite);
}

TEST(ControllerInputs, RandomGarbageNeverGivesUnboundedTorque) {
  std::mt19937_64 rng(12345);
  std::uniform_int_distribution<int> pick(0, 9);
  std::normal_distribution<double> g(0.0, 1.0);
  const double specials[] = {kNaN, kInf, -kInf, 0.0, 1e300, -1e300, 1e-300,
                             std::numeric_limits<double>::denorm_min()};
  auto value = [&](double scale) {
    const int k = pick(rng);
    return k < 8 ? specials[k] : scale * g(rng);
  };
  Controller ctl;
  const ControllerParams p = example1_params();
  ASSERT_EQ(ctl.configure(p).status, Status::kOk);
  ControllerOutputs out;
  for (int i = 0; i < 20000; ++i) {
    ControllerInputs in;
    in.t_ns = (pick(rng) == 0) ? 0 : i * 100'000'000LL;
    in.omega_BI_B = Vec3(value(0.1), value(0.1), value(0.1));
    in.lambda_IB = Quat(value(1.0), value(1.0), value(1.0), value(1.0));
    if (pick(rng) < 5) {
      in.lambda_IB.normalize();
    }
    in.q_B_meas = Vec3(value(1.0), value(1.0), value(1.0));
    in.r_G_m = Vec3(value(7e6), value(7e6), value(7e6));
    in.v_G_m_s = Vec3(value(7e3), value(7e3), value(7e3));
    in.omega_valid = pick(rng) < 8;
    in.attitude_valid = pick(rng) < 8;
    in.q_B_valid = pick(rng) < 8;
    in.nav_valid = pick(rng) < 8;
    if (i % 1000 == 0) {
      (void)ctl.request_mode(static_cast<Mode>(i / 1000 % 5));
    }
    if (i % 1500 == 0) {
      (void)ctl.request_reorient(i * 0.1 + value(100.0), Vec3(value(1), value(1), value(1)),
                                 Vec3(value(1e-3), value(1e-3), value(1e-3)));
    }
    ctl.step(in, out);
    expect_torque_bounded(out, p);
    ASSERT_TRUE(std::isfinite(out.psi_rad));
  }
}

// ---------------------------------------------------------------- modes

TEST(ControllerModes, StandbyGivesZeroTorque) {
  Controller ctl;
  ControllerParams p = example1_params();
  p.initial_mode = Mode::kStandby;
  ASSERT_EQ(ctl.configure(p).status, Status::kOk);
  ControllerOutputs out;
  ASSERT_EQ(ctl.step(valid_inputs(0), out), Status::kOk);
  EXPECT_EQ(out.mode, Mode::kStandby);
  EXPECT_EQ(out.torque_B_Nm, Vec3::Zero());
  EXPECT_TRUE(out.pointing_valid);  // telemetry still reports Ψ
}

TEST(ControllerModes, SafeDampsRateAndIsZeroWithoutRate) {
  Controller ctl;
  ControllerParams p = example1_params();
  p.initial_mode = Mode::kSafe;
  p.torque_limit_B_Nm = Vec3::Constant(100.0);
  ASSERT_EQ(ctl.configure(p).status, Status::kOk);
  ControllerOutputs out;
  ControllerInputs in = valid_inputs(0);
  in.omega_BI_B = Vec3(0.01, -0.02, 0.03);
  EXPECT_EQ(ctl.step(in, out), Status::kSafeMode);
  const Vec3 expected = -p.safe_rate_gain_per_s * (p.J_B * in.omega_BI_B);
  EXPECT_LT((out.torque_B_Nm - expected).norm(), 1e-15);
  in.t_ns = 1;
  in.omega_valid = false;
  ctl.step(in, out);
  EXPECT_EQ(out.torque_B_Nm, Vec3::Zero());
}

TEST(ControllerModes, LatchesSafeAfterInvalidStepsAndRecovers) {
  Controller ctl;
  const ControllerParams p = example1_params();
  ASSERT_EQ(ctl.configure(p).status, Status::kOk);
  ControllerOutputs out;
  std::int64_t t = 0;
  const std::int64_t dt = 100'000'000;
  ASSERT_EQ(ctl.step(valid_inputs(t), out), Status::kOk);
  for (std::uint32_t i = 0; i < p.invalid_steps_to_safe; ++i) {
    ControllerInputs in = valid_inputs(t += dt);
    in.attitude_valid = false;
    ctl.step(in, out);
    expect_torque_bounded(out, p);
  }
  EXPECT_EQ(ctl.mode(), Mode::kSafe);
  EXPECT_EQ(ctl.commanded_mode(), Mode::kStabilize);
  EXPECT_EQ(ctl.counters().safe_entries, 1u);
  for (std::uint32_t i = 0; i + 1 < p.valid_steps_to_recover; ++i) {
    EXPECT_EQ(ctl.step(valid_inputs(t += dt), out), Status::kSafeMode);
  }
  EXPECT_EQ(ctl.step(valid_inputs(t += dt), out), Status::kOk);
  EXPECT_EQ(out.mode, Mode::kStabilize);
  EXPECT_EQ(ctl.counters().recoveries, 1u);
}

TEST(ControllerModes, RejectsBadCommandsAndCountsThem) {
  Controller ctl;
  ASSERT_EQ(ctl.configure(example1_params()).status, Status::kOk);
  ControllerOutputs out;
  ASSERT_EQ(ctl.step(valid_inputs(0), out), Status::kOk);
  EXPECT_EQ(ctl.request_mode(Mode::kReorient), Status::kBadMode);
  EXPECT_EQ(ctl.request_mode(static_cast<Mode>(9)), Status::kBadMode);
  EXPECT_EQ(ctl.request_reorient(kNaN, Vec3::UnitX(), Vec3::Zero()), Status::kNonFinite);
  EXPECT_EQ(ctl.request_reorient(100.0, Vec3(2.0, 0.0, 0.0), Vec3::Zero()), Status::kNotUnit);
  EXPECT_EQ(ctl.request_reorient(100.0, Vec3::Zero(), Vec3::Zero()), Status::kZeroVector);
  EXPECT_EQ(ctl.request_reorient(0.0, Vec3::UnitX(), Vec3::Zero()), Status::kBadTimeSpan);
  EXPECT_EQ(ctl.request_reorient(100.0, Vec3::UnitX(), Vec3(5.0, 0.0, 0.0)),
            Status::kOutOfRange);
  EXPECT_EQ(ctl.set_pointing_axis(Vec3(0.0, 0.0, 0.0)), Status::kZeroVector);
  EXPECT_EQ(ctl.set_inertial_target(Vec3::UnitX()), Status::kBadGuidance);
  EXPECT_EQ(ctl.counters().commands_rejected, 9u);
  EXPECT_EQ(ctl.counters().commands_accepted, 0u);
  EXPECT_EQ(ctl.mode(), Mode::kStabilize);
}

TEST(ControllerModes, ReorientPlansFromStateAtNextStep) {
  Controller ctl;
  ControllerParams p = example1_params();
  p.guidance.kind = acs::GuidanceKind::kInertialDirection;
  p.guidance.q_I = Vec3(0.0, 0.6, 0.8);
  ASSERT_EQ(ctl.configure(p).status, Status::kOk);
  ControllerOutputs out;
  ASSERT_EQ(ctl.step(valid_inputs(0), out), Status::kOk);
  ASSERT_EQ(ctl.request_reorient(1000.0, p.e_B, Vec3::Zero()), Status::kOk);
  ASSERT_EQ(ctl.step(valid_inputs(1'000'000'000), out), Status::kOk);
  EXPECT_EQ(out.mode, Mode::kReorient);
  EXPECT_TRUE(out.plan_active);
  ASSERT_TRUE(ctl.plan().valid());
  EXPECT_DOUBLE_EQ(ctl.plan().t0_s(), 1.0);
  EXPECT_NEAR(out.time_to_go_s, 999.0, 1e-9);
  // At t0 the planned direction is the measured one.
  EXPECT_LT((out.qhat_B - out.q_B).norm(), 1e-12);
  EXPECT_EQ(ctl.counters().plans_built, 1u);
}

TEST(ControllerModes, AntipodalStartEscapesWithoutNaN) {
  // q_B = −e_B exactly, at rest, inertial target, equal gains: u would be 0 forever.
  Controller ctl;
  ControllerParams p = example1_params();
  p.guidance.kind = acs::GuidanceKind::kInertialDirection;
  p.J_B = Vec3(100.0, 100.0, 100.0).asDiagonal();
  p.e_B = Vec3::UnitZ();
  p.guidance.q_I = -Vec3::UnitZ();
  ASSERT_EQ(ctl.configure(p).status, Status::kOk);
  ControllerInputs in = valid_inputs(0);
  in.lambda_IB = Quat::Identity();
  in.omega_BI_B.setZero();
  ControllerOutputs out;
  EXPECT_EQ(ctl.step(in, out), Status::kAntipodalEscape);
  EXPECT_NEAR(out.psi_rad, 3.14159265358979323846, 1e-12);
  EXPECT_GT(out.torque_B_Nm.norm(), 1e-6);  // a real torque away from the unstable point
  // The torque turns q_B towards a direction perpendicular to e_B.
  EXPECT_LT(std::fabs(out.torque_B_Nm.z()), 1e-12);
  expect_torque_bounded(out, p);
  // With the escape disabled the documented behaviour is: stuck, zero torque, no NaN.
  Controller stuck;
  p.antipodal_cone_rad = 0.0;
  ASSERT_EQ(stuck.configure(p).status, Status::kOk);
  EXPECT_EQ(stuck.step(in, out), Status::kOk);
  EXPECT_LT(out.torque_B_Nm.norm(), 1e-15);
}

// ---------------------------------------------------------------- no heap

#ifndef ACS_NO_ALLOC_COUNT
TEST(ControllerHeap, CounterSeesAllocations) {
  // Both routes must be seen: the C allocator and operator new (through a container).
  void* (*volatile alloc)(std::size_t) = &std::malloc;
  acs::test::start_counting_allocations();
  void* raw = alloc(64);
  EXPECT_EQ(acs::test::stop_counting_allocations(), 1u);
  std::free(raw);
  std::vector<double> v;
  acs::test::start_counting_allocations();
  v.resize(1000);
  EXPECT_GE(acs::test::stop_counting_allocations(), 1u);
  EXPECT_EQ(v.size(), 1000u);
}

TEST(ControllerHeap, NoAllocationIn10000StepsOfEachMode) {
  // Modes 0..3, then STABILIZE with the pass policies hold (4) and preposition (5: the
  // prediction runs every step).
  for (int mode = 0; mode < 6; ++mode) {
    Controller ctl;
    ControllerParams p = example1_params();
    if (mode >= 4) {
      p.guidance.policy = mode == 4 ? acs::PassPolicy::kHold : acs::PassPolicy::kPreposition;
    }
    ASSERT_EQ(ctl.configure(p).status, Status::kOk);
    ControllerOutputs out;
    std::int64_t t = 0;
    const std::int64_t dt = 100'000'000;
    ASSERT_EQ(ctl.step(valid_inputs(t), out), Status::kOk);
    acs::test::start_counting_allocations();
    if (mode == 2) {
      (void)ctl.request_reorient(1500.0, p.e_B, Vec3::Zero());
    } else {
      (void)ctl.request_mode(static_cast<Mode>(mode >= 4 ? 1 : mode));
    }
    for (int i = 0; i < 10000; ++i) {
      ControllerInputs in = valid_inputs(t += dt);
      in.omega_BI_B = Vec3(1e-3 * std::sin(i * 1e-3), 1e-3, -2e-4);
      if (i % 97 == 0) {
        in.nav_valid = false;  // exercise the fault path too
      }
      ctl.step(in, out);
    }
    const std::uint64_t n = acs::test::stop_counting_allocations();
    EXPECT_EQ(n, 0u) << "case " << mode;
    EXPECT_EQ(out.mode, static_cast<Mode>(mode >= 4 ? 1 : mode));
    if (mode == 5) {
      EXPECT_GT(ctl.counters().pass_searches, 0u);  // the prediction did run
    }
  }
}

#else
TEST(ControllerHeap, NoAllocationIn10000StepsOfEachMode) {
  GTEST_SKIP() << "sanitizer build: ASan replaces malloc, allocations are counted in the "
                  "ordinary build";
}
#endif

}  // namespace
