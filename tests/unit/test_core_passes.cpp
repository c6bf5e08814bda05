// SPDX-License-Identifier: Apache-2.0
// The pass prediction (acs/pass_predictor.hpp) against an independent computation: circular
// two-body orbits written in closed form in the inertial frame, turned into the Earth frame by
// the Earth angle, and the station's elevation sampled every 0.05 s. And the controller's pass
// policies (track, hold, preposition) step by step on such an orbit.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "acs/controller.hpp"
#include "acs/pass_predictor.hpp"
#include "acs/quaternion.hpp"

namespace acs {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kDeg = kPi / 180.0;

// A circular orbit in closed form: r_I(t) = R3(Ω) R1(i) a (cos u, sin u, 0), u = u0 + n t.
struct CircularOrbit {
  double a_m = 6378137.0 + 550e3;
  double i_rad = 97.6 * kDeg;
  double raan_rad = 0.0;
  double u0_rad = 0.0;
  double mu = EarthModel{}.mu_m3_s2;
  double n() const { return std::sqrt(mu / (a_m * a_m * a_m)); }
  Mat3 rot() const {
    const double cO = std::cos(raan_rad), sO = std::sin(raan_rad);
    const double ci = std::cos(i_rad), si = std::sin(i_rad);
    Mat3 r3, r1;
    r3 << cO, -sO, 0, sO, cO, 0, 0, 0, 1;
    r1 << 1, 0, 0, 0, ci, -si, 0, si, ci;
    return r3 * r1;
  }
  void inertial(double t, Vec3& r, Vec3& v) const {
    const double u = u0_rad + n() * t;
    r = rot() * Vec3(a_m * std::cos(u), a_m * std::sin(u), 0.0);
    v = rot() * Vec3(-a_m * n() * std::sin(u), a_m * n() * std::cos(u), 0.0);
  }
  // In G, turned by θ(t) = θ0 + ω t about z: r_G = Rz(−θ) r_I, v_G = Rz(−θ)(v_I − ω × r_I).
  void earth_fixed(double t, const EarthModel& e, Vec3& r_G, Vec3& v_G) const {
    Vec3 r, v;
    inertial(t, r, v);
    const double th = e.theta0_rad + e.rate_rad_s * t;
    Mat3 rz;
    rz << std::cos(th), std::sin(th), 0, -std::sin(th), std::cos(th), 0, 0, 0, 1;
    const Vec3 w(0, 0, e.rate_rad_s);
    r_G = rz * r;
    v_G = rz * (v - w.cross(r));
  }
};

struct Station {
  double lat = 45.0 * kDeg, lon = 60.0 * kDeg;
  Vec3 s_G() const { return geodetic_to_ecef(lat, lon, 0.0); }
  // The ellipsoid normal, written here from latitude and longitude.
  Vec3 up() const {
    return Vec3(std::cos(lat) * std::cos(lon), std::cos(lat) * std::sin(lon), std::sin(lat));
  }
};

struct TruePass {
  double aos = 0, los = 0, max_el = -kPi;
  Vec3 los_I_at_aos = Vec3::Zero();
};

// The first pass starting after t0 (sampled every 0.05 s, crossings interpolated linearly).
bool true_first_pass(const CircularOrbit& o, const Station& st, const EarthModel& e, double mask,
                     double t0, double horizon, TruePass& out) {
  const double dt = 0.05;
  auto elevation = [&](double t) {
    Vec3 r, v;
    o.earth_fixed(t, e, r, v);
    const Vec3 d = r - st.s_G();
    return std::asin(st.up().dot(d) / d.norm());
  };
  double prev = elevation(t0);
  bool inside = prev >= mask;
  bool in_pass = false;
  for (double t = t0 + dt; t <= t0 + horizon; t += dt) {
    const double el = elevation(t);
    if (inside) {
      inside = el >= mask;  // started in a pass: not this one
    } else if (!in_pass && el >= mask) {
      in_pass = true;
      out.aos = t - dt + dt * (mask - prev) / (el - prev);
      Vec3 r, v, ri, vi;
      o.earth_fixed(out.aos, e, r, v);
      o.inertial(out.aos, ri, vi);
      // spacecraft → station in I: the station turned with the Earth, minus r_I.
      const double th = e.theta0_rad + e.rate_rad_s * out.aos;
      Mat3 rz;
      rz << std::cos(th), -std::sin(th), 0, std::sin(th), std::cos(th), 0, 0, 0, 1;
      out.los_I_at_aos = (rz * st.s_G() - ri).normalized();
    }
    if (in_pass) {
      out.max_el = std::max(out.max_el, el);
      if (el < mask) {
        out.los = t - dt + dt * (mask - prev) / (el - prev);
        return true;
      }
    }
    prev = el;
  }
  return false;
}

PassPrediction predict(PassPredictor& p, const CircularOrbit& o, const EarthModel& e, double t0,
                       std::uint32_t& calls, std::uint32_t& max_steps) {
  Vec3 r, v;
  o.earth_fixed(t0, e, r, v);
  p.start(t0, r, v);
  calls = 0;
  max_steps = 0;
  while (p.searching() && calls < 100000) {
    max_steps = std::max(max_steps, p.advance());
    ++calls;
  }
  return p.latest();
}

TEST(PassPredictor, MatchesClosedFormOrbitsAosLosAndMaxElevation) {
  EarthModel e;
  e.theta0_rad = 0.3;
  const double mask = 5.0 * kDeg;
  PassPredictorParams pp;  // defaults (20 s steps, 4 per cycle) over 4 h
  pp.horizon_s = 14400.0;
  int compared = 0;
  double worst_aos = 0, worst_los = 0, worst_el = 0, worst_dir = 0;
  for (int k = 0; k < 40; ++k) {
    CircularOrbit o;
    o.a_m = 6378137.0 + 400e3 + 10e3 * k;
    o.i_rad = (10.0 + 2.2 * k) * kDeg;
    o.raan_rad = 0.7 * k;
    o.u0_rad = 1.3 * k;
    Station st;
    st.lat = (-60.0 + 3.0 * k) * kDeg;
    st.lon = (17.0 * k) * kDeg;
    PassPredictor p;
    p.configure(st.s_G(), geodetic_up(st.lat, st.lon), mask, e, pp);
    std::uint32_t calls = 0, max_steps = 0;
    const PassPrediction got = predict(p, o, e, 100.0, calls, max_steps);
    ASSERT_TRUE(got.valid);
    EXPECT_LE(max_steps, pp.steps_per_cycle);          // the per-cycle budget
    EXPECT_LE(calls, p.cycles_per_search());
    TruePass want;
    const bool has = true_first_pass(o, st, e, mask, 100.0, pp.horizon_s, want);
    // A pass that ends past the horizon is predicted by its AOS only.
    if (!has) {
      if (got.aos_found) {
        EXPECT_FALSE(got.los_found);
      }
      continue;
    }
    ASSERT_TRUE(got.aos_found) << "case " << k;
    ASSERT_TRUE(got.los_found) << "case " << k;
    worst_aos = std::max(worst_aos, std::fabs(got.aos_s - want.aos));
    worst_los = std::max(worst_los, std::fabs(got.los_s - want.los));
    worst_el = std::max(worst_el, std::fabs(got.max_elevation_rad - want.max_el));
    worst_dir = std::max(worst_dir, std::acos(std::min(1.0, got.los_I_at_aos.dot(want.los_I_at_aos))));
    ++compared;
  }
  EXPECT_GE(compared, 10) << "too few geometries with a pass: the test proves little";
  // Measured: 3.9e-5 s, 8.4e-5 s, 0.036°, 8.9e-8 rad (the truth's own linear interpolation of
  // 0.05 s samples is of the same order as the time errors).
  EXPECT_LT(worst_aos, 5e-3);           // s
  EXPECT_LT(worst_los, 5e-3);
  EXPECT_LT(worst_el, 0.1 * kDeg);      // the parabola through 20 s samples
  EXPECT_LT(worst_dir, 1e-5);           // rad
  std::printf("compared %d passes: |dAOS| %.3g s, |dLOS| %.3g s, |dmax el| %.3g deg, "
              "|d los_I| %.3g rad\n",
              compared, worst_aos, worst_los, worst_el / kDeg, worst_dir);
}

TEST(PassPredictor, NoPassInTheHorizonIsAResultNotAnError) {
  // Equatorial orbit, station at 80° N: never above 5°.
  EarthModel e;
  CircularOrbit o;
  o.i_rad = 0.0;
  Station st;
  st.lat = 80.0 * kDeg;
  PassPredictor p;
  p.configure(st.s_G(), geodetic_up(st.lat, st.lon), 5.0 * kDeg, e, PassPredictorParams{});
  std::uint32_t calls = 0, max_steps = 0;
  const PassPrediction got = predict(p, o, e, 0.0, calls, max_steps);
  EXPECT_TRUE(got.valid);
  EXPECT_FALSE(got.aos_found);
  EXPECT_GE(got.searched_to_s, PassPredictorParams{}.horizon_s);
  EXPECT_EQ(calls, p.cycles_per_search());
}

TEST(PassPredictor, StartingInsideAPassPredictsTheNextOne) {
  EarthModel e;
  CircularOrbit o;
  o.raan_rad = 1.0;
  o.u0_rad = 0.2;
  Station st;
  const double mask = 5.0 * kDeg;
  // Find a pass, then start a search in its middle.
  TruePass first;
  ASSERT_TRUE(true_first_pass(o, st, e, mask, 0.0, 86400.0, first));
  const double mid = 0.5 * (first.aos + first.los);
  PassPredictorParams pp;
  pp.horizon_s = 86400.0;
  PassPredictor p;
  p.configure(st.s_G(), geodetic_up(st.lat, st.lon), mask, e, pp);
  std::uint32_t calls = 0, max_steps = 0;
  const PassPrediction got = predict(p, o, e, mid, calls, max_steps);
  TruePass next;
  ASSERT_TRUE(true_first_pass(o, st, e, mask, mid, pp.horizon_s, next));
  ASSERT_TRUE(got.aos_found);
  EXPECT_GT(got.aos_s, first.los);
  EXPECT_NEAR(got.aos_s, next.aos, 0.05);
}

TEST(PassPredictor, AbsurdStatesEndTheSearchWithoutAResult) {
  EarthModel e;
  Station st;
  PassPredictor p;
  p.configure(st.s_G(), geodetic_up(st.lat, st.lon), 5.0 * kDeg, e, PassPredictorParams{});
  const double nan = std::nan("");
  p.start(0.0, Vec3(nan, 0, 0), Vec3::Zero());
  EXPECT_FALSE(p.searching());  // refused
  p.start(0.0, Vec3(1.0, 0.0, 0.0), Vec3::Zero());  // at the Earth's centre
  EXPECT_FALSE(p.searching());
  // Falling straight down from 7000 km: the search ends when it reaches the Earth, with no
  // pass (and never more than the budget per call).
  p.start(0.0, Vec3(7.0e6, 0.0, 0.0), Vec3::Zero());
  ASSERT_TRUE(p.searching());
  std::uint32_t calls = 0;
  while (p.searching() && calls < 10000) {
    EXPECT_LE(p.advance(), PassPredictorParams{}.steps_per_cycle);
    ++calls;
  }
  EXPECT_FALSE(p.searching());
  EXPECT_TRUE(p.latest().valid);
  EXPECT_FALSE(p.latest().aos_found);
  EXPECT_LT(p.latest().searched_to_s, 3000.0);  // it ended at the fall, not at the horizon
}


// ---------------------------------------------------------------------------------------------
// The controller's pass policies on a closed-form orbit (navigation exact, attitude fixed: the
// phases and the pointed directions do not depend on the torque).

ControllerParams pass_params(PassPolicy policy) {
  ControllerParams p;
  p.J_B = Vec3(195.0, 121.0, 189.0).asDiagonal();
  p.e_B = Vec3::UnitZ();
  p.stabilization.k1 = Vec3::Constant(1e-2);
  p.stabilization.k2 = Vec3::Constant(2e-1);
  p.tracking = p.stabilization;
  p.torque_limit_B_Nm = Vec3::Constant(0.05);
  p.guidance.kind = GuidanceKind::kGroundStation;
  p.guidance.station_lat_rad = 45.0 * kDeg;
  p.guidance.station_lon_rad = 60.0 * kDeg;
  p.guidance.policy = policy;
  p.control_period_s = 0.1;
  return p;
}

struct PolicyRun {
  struct Row {
    double t;
    PassPhase phase;
    bool visible;
    Vec3 target_I;  // the pointed target direction, inertial axes
    Vec3 los_I;     // spacecraft → station, inertial axes (truth)
    bool next_aos_valid;
    double next_aos_s;
    Vec3 torque;
  };
  std::vector<Row> rows;
  ControllerCounters counters;
};

// Steps the controller at 10 Hz over [t0, t1] with exact navigation and Λ_IB = identity.
// Samples in [bad_from, bad_to) have no gyro rate (unusable: SAFE after 5).
PolicyRun fly(const ControllerParams& p, const CircularOrbit& o, double t0, double t1,
              double bad_from = 0.0, double bad_to = 0.0) {
  Controller c;
  EXPECT_EQ(c.configure(p).status, Status::kOk);
  PolicyRun run;
  const Station st;
  for (std::int64_t k = 0;; ++k) {
    const std::int64_t t_ns = static_cast<std::int64_t>(std::llround(t0 * 1e9)) + k * 100'000'000;
    const double t = seconds_from_ns(t_ns);
    if (t > t1) break;
    ControllerInputs in;
    in.t_ns = t_ns;
    in.omega_valid = in.attitude_valid = in.nav_valid = true;
    in.omega_valid = !(t >= bad_from && t < bad_to);
    o.earth_fixed(t, p.guidance.earth, in.r_G_m, in.v_G_m_s);
    ControllerOutputs out;
    c.step(in, out);
    PolicyRun::Row r;
    r.t = t;
    r.phase = out.pass_phase;
    r.visible = out.visible;
    r.target_I = out.q_B;  // Λ_IB = identity: body axes are inertial axes
    Vec3 ri, vi;
    o.inertial(t, ri, vi);
    const double th = p.guidance.earth.theta0_rad + p.guidance.earth.rate_rad_s * t;
    Mat3 rz;
    rz << std::cos(th), -std::sin(th), 0, std::sin(th), std::cos(th), 0, 0, 0, 1;
    r.los_I = (rz * st.s_G() - ri).normalized();
    r.next_aos_valid = out.next_aos_valid;
    r.next_aos_s = out.next_aos_s;
    r.torque = out.torque_B_Nm;
    EXPECT_TRUE(all_finite(out.torque_B_Nm));
    EXPECT_LE(out.torque_B_Nm.cwiseAbs().maxCoeff(), 0.05 * (1 + 1e-12));
    run.rows.push_back(r);
  }
  run.counters = c.counters();
  return run;
}

double angle(const Vec3& a, const Vec3& b) { return angle_between(a.normalized(), b.normalized()); }

// A geometry with a pass about 1500 s after the start of the run.
CircularOrbit pass_orbit(TruePass& pass) {
  CircularOrbit o;
  o.raan_rad = 1.0;
  o.u0_rad = 0.2;
  const Station st;
  // The first pass whose AOS is at least 1600 s after t = 0 (so runs start at t >= 100 s).
  double from = 1600.0;
  for (int i = 0; i < 20; ++i) {
    EXPECT_TRUE(true_first_pass(o, st, EarthModel{}, 5.0 * kDeg, from, 86400.0, pass));
    if (pass.aos >= 1600.0) break;
    from = pass.los + 1.0;
  }
  EXPECT_GE(pass.aos, 1600.0);
  return o;
}

TEST(PassPolicy, PrepositionHoldsTheAosDirectionSlewsOntoThePassAndTracksIt) {
  TruePass pass;
  const CircularOrbit o = pass_orbit(pass);
  const ControllerParams p = pass_params(PassPolicy::kPreposition);
  const PolicyRun run = fly(p, o, pass.aos - 1500.0, pass.los + 300.0);
  double slew_start = -1.0, first_track = -1.0;
  int preposition_rows = 0;
  int after_los_preposition = 0;
  for (const PolicyRun::Row& r : run.rows) {
    if (r.visible) {
      EXPECT_EQ(r.phase, PassPhase::kTrack) << "t = " << r.t;
      EXPECT_LT(angle(r.target_I, r.los_I), 1e-9);  // the station itself
    }
    if (r.phase == PassPhase::kPreposition && r.t > pass.los) {
      // After LOS: the next pass (one orbit later, within the 6000 s horizon).
      ASSERT_TRUE(r.next_aos_valid);
      EXPECT_GT(r.next_aos_s, pass.los + 3000.0);
      ++after_los_preposition;
    } else if (r.phase == PassPhase::kPreposition) {
      ++preposition_rows;
      ASSERT_TRUE(r.next_aos_valid);
      EXPECT_NEAR(r.next_aos_s, pass.aos, 0.05);
      // The held target: the line of sight the station will have at its AOS.
      EXPECT_LT(angle(r.target_I, pass.los_I_at_aos), 1e-6) << "t = " << r.t;
    }
    if (r.phase == PassPhase::kSlew && slew_start < 0.0) slew_start = r.t;
    if (r.phase == PassPhase::kTrack && first_track < 0.0) first_track = r.t;
    if (r.t > pass.los + 0.2) {
      EXPECT_TRUE(r.phase == PassPhase::kHold || r.phase == PassPhase::kPreposition)
          << "after LOS at t = " << r.t;
    }
  }
  // A prediction within the first search's 75 cycles, then pre-positioning until the slew.
  EXPECT_GT(preposition_rows, 10000);
  EXPECT_NEAR(slew_start, pass.aos - p.guidance.preposition_lead_s, 0.1 + 0.05);
  // The slew ends aos_margin_s before the predicted AOS: tracking from then on.
  EXPECT_NEAR(first_track, pass.aos - p.guidance.aos_margin_s, 0.1 + 0.05);
  EXPECT_EQ(run.counters.pass_slews, 1u);
  EXPECT_EQ(run.counters.pass_late_acquisitions, 0u);
  EXPECT_GT(run.counters.pass_searches, 100u);
  EXPECT_GT(after_los_preposition, 2000);  // pre-positioned for the next pass after LOS
}

TEST(PassPolicy, SafeDuringTheSlewPlansItAgainFromTheStateAfterRecovery) {
  TruePass pass;
  const CircularOrbit o = pass_orbit(pass);
  const ControllerParams p = pass_params(PassPolicy::kPreposition);
  // 10 s without rates in the middle of the slew: SAFE, then recovery 0.5 s after.
  const PolicyRun run = fly(p, o, pass.aos - 600.0, pass.aos + 60.0, pass.aos - 150.0,
                            pass.aos - 140.0);
  EXPECT_EQ(run.counters.safe_entries, 1u);
  EXPECT_EQ(run.counters.recoveries, 1u);
  EXPECT_EQ(run.counters.pass_slews, 2u);  // the first, and the one planned after SAFE
  double first_track = -1.0;
  for (const PolicyRun::Row& r : run.rows) {
    if (r.t > pass.aos - 139.0 && r.t < pass.aos - p.guidance.aos_margin_s - 0.2) {
      EXPECT_EQ(r.phase, PassPhase::kSlew) << "t = " << r.t;
    }
    if (r.phase == PassPhase::kTrack && first_track < 0.0) first_track = r.t;
  }
  EXPECT_NEAR(first_track, pass.aos - p.guidance.aos_margin_s, 0.15);
}

TEST(PassPolicy, HoldKeepsTheConfiguredDirectionThenTheLastLineOfSight) {
  TruePass pass;
  const CircularOrbit o = pass_orbit(pass);
  ControllerParams p = pass_params(PassPolicy::kHold);
  p.guidance.hold_q_I = Vec3::UnitY();
  const PolicyRun run = fly(p, o, pass.aos - 300.0, pass.los + 300.0);
  Vec3 last_los = Vec3::Zero();
  for (const PolicyRun::Row& r : run.rows) {
    if (r.visible) {
      EXPECT_EQ(r.phase, PassPhase::kTrack);
      EXPECT_LT(angle(r.target_I, r.los_I), 1e-9);
      last_los = r.los_I;
    } else if (r.t < pass.aos) {
      EXPECT_EQ(r.phase, PassPhase::kHold);
      EXPECT_LT(angle(r.target_I, Vec3::UnitY()), 1e-12);
    } else {
      EXPECT_EQ(r.phase, PassPhase::kHold);
      EXPECT_LT(angle(r.target_I, last_los), 1e-12) << "t = " << r.t;
    }
    EXPECT_FALSE(r.next_aos_valid);  // no prediction with "hold"
  }
  EXPECT_EQ(run.counters.pass_late_acquisitions, 1u);  // the pass was entered without a slew
  EXPECT_EQ(run.counters.pass_slews, 0u);
}

TEST(PassPolicy, TrackPointsAtTheStationThroughTheEarth) {
  TruePass pass;
  const CircularOrbit o = pass_orbit(pass);
  const PolicyRun run = fly(pass_params(PassPolicy::kTrack), o, pass.aos - 300.0, pass.aos + 60.0);
  for (const PolicyRun::Row& r : run.rows) {
    EXPECT_EQ(r.phase, PassPhase::kTrack);
    EXPECT_LT(angle(r.target_I, r.los_I), 1e-9);
  }
}

TEST(PassPolicy, BadParametersAreNamed) {
  struct Case {
    const char* field;
    void (*edit)(ControllerParams&);
  };
  const Case cases[] = {
      {"guidance.policy", [](ControllerParams& p) { p.guidance.policy = static_cast<PassPolicy>(7); }},
      {"guidance.policy", [](ControllerParams& p) {
         p.guidance.kind = GuidanceKind::kInertialDirection;
       }},
      {"guidance.policy", [](ControllerParams& p) { p.use_measured_q_B = true; }},
      {"guidance.hold_q_I", [](ControllerParams& p) { p.guidance.hold_q_I = Vec3(1, 1, 0); }},
      {"guidance.preposition_lead_s", [](ControllerParams& p) { p.guidance.preposition_lead_s = 0.5; }},
      {"guidance.aos_grace_s", [](ControllerParams& p) { p.guidance.aos_grace_s = -1.0; }},
      {"guidance.aos_margin_s", [](ControllerParams& p) { p.guidance.aos_margin_s = 300.0; }},
      {"guidance.prediction.step_s", [](ControllerParams& p) { p.guidance.prediction.step_s = 0.0; }},
      {"guidance.prediction.steps_per_cycle",
       [](ControllerParams& p) { p.guidance.prediction.steps_per_cycle = 0; }},
      {"guidance.prediction.horizon_s", [](ControllerParams& p) { p.guidance.prediction.horizon_s = 1e9; }},
      // The budget: 1 step of 1 s per 1 s cycle covers the 6000 s horizon in 6000 s; twice
      // that exceeds 6000 − 300.
      {"guidance.prediction.horizon_s", [](ControllerParams& p) {
         p.guidance.prediction.step_s = 1.0;
         p.guidance.prediction.steps_per_cycle = 1;
         p.control_period_s = 1.0;
       }},
      {"control_period_s", [](ControllerParams& p) { p.control_period_s = 0.0; }},
      {"max_measurement_age_s", [](ControllerParams& p) { p.max_measurement_age_s = 0.0; }},
  };
  for (const Case& c : cases) {
    ControllerParams p = pass_params(PassPolicy::kPreposition);
    c.edit(p);
    const ValidationResult v = validate(p);
    EXPECT_NE(v.status, Status::kOk) << c.field;
    EXPECT_STREQ(v.field, c.field);
  }
  // The budget's limit itself: 2 x ceil(6000 / (20 x 4)) x 0.1 s = 15 s <= 5700 s is accepted;
  // at 0.1 Hz (10 s periods) 2 x 75 x 10 s = 1500 s <= 5700 s still is; with 1 step per cycle
  // 2 x 300 x 10 s = 6000 s > 5700 s is refused.
  ControllerParams p = pass_params(PassPolicy::kPreposition);
  EXPECT_EQ(validate(p).status, Status::kOk);
  p.control_period_s = 10.0;
  EXPECT_EQ(validate(p).status, Status::kOk);
  p.guidance.prediction.steps_per_cycle = 1;
  const ValidationResult v = validate(p);
  EXPECT_STREQ(v.field, "guidance.prediction.horizon_s");
  EXPECT_NE(std::string(v.reason).find("budget"), std::string::npos);
}

// ---------------------------------------------------------------------------------------------
// Time-tagged measurements: the attitude brought forward by the gyro rate, the navigation fix
// by the two-body model, give what the current values give.

TEST(TimeTags, AnOldAttitudeAndFixAreBroughtToTheSampleTime) {
  ControllerParams p = pass_params(PassPolicy::kTrack);
  Controller now_c, tagged_c;
  ASSERT_EQ(now_c.configure(p).status, Status::kOk);
  ASSERT_EQ(tagged_c.configure(p).status, Status::kOk);
  TruePass pass;
  const CircularOrbit o = pass_orbit(pass);
  const Vec3 w(0.004, -0.011, 0.007);  // rad/s, constant in B: Λ(t) = Λ0 ∘ exp(ω t / 2)
  const Quat lam0 = Quat(0.3, -0.5, 0.6, 0.2).normalized();
  const auto attitude = [&](double t) {
    const double a = 0.5 * w.norm() * t;
    const Vec3 v = std::sin(a) * w.normalized();
    return compose(lam0, Quat(std::cos(a), v.x(), v.y(), v.z()));
  };
  double worst = 0.0;
  for (int k = 0; k < 50; ++k) {
    const double t = pass.aos + 0.1 * k;
    const double tau_att = 0.2 + 0.004 * k;   // s
    const double tau_nav = 0.1 + 0.02 * k;    // up to 1.08 s
    const std::int64_t t_ns = std::llround(t * 1e9);
    ControllerInputs now, old;
    now.t_ns = old.t_ns = t_ns;
    now.omega_valid = old.omega_valid = true;
    now.omega_BI_B = old.omega_BI_B = w;
    now.attitude_valid = old.attitude_valid = true;
    now.nav_valid = old.nav_valid = true;
    now.lambda_IB = attitude(t);
    o.earth_fixed(t, p.guidance.earth, now.r_G_m, now.v_G_m_s);
    old.attitude_time_valid = true;
    old.attitude_t_ns = t_ns - std::llround(tau_att * 1e9);
    old.lambda_IB = attitude(seconds_from_ns(old.attitude_t_ns));
    old.nav_time_valid = true;
    old.nav_t_ns = t_ns - std::llround(tau_nav * 1e9);
    o.earth_fixed(seconds_from_ns(old.nav_t_ns), p.guidance.earth, old.r_G_m, old.v_G_m_s);
    ControllerOutputs a, b;
    ASSERT_EQ(now_c.step(now, a), Status::kOk);
    ASSERT_EQ(tagged_c.step(old, b), Status::kOk);
    ASSERT_TRUE(a.pointing_valid && b.pointing_valid);
    worst = std::max(worst, angle(a.q_B, b.q_B));
  }
  // Measured 1.2e-9 rad: the fix's second-order propagation over up to 1.08 s (1.5 mm at
  // 1000 km); the attitude's is exact for a constant rate. Untagged, the same inputs are
  // 0.2–1.1 s of motion off (~1e-2 rad).
  EXPECT_LT(worst, 1e-8);
  std::printf("worst angle between tagged-old and current inputs: %.3g rad\n", worst);
}

TEST(TimeTags, AMissingAttitudeIsCarriedByTheGyroForAttitudeHold) {
  ControllerParams p = pass_params(PassPolicy::kTrack);
  p.attitude_hold_s = 1.0;
  Controller c;
  ASSERT_EQ(c.configure(p).status, Status::kOk);
  TruePass pass;
  const CircularOrbit o = pass_orbit(pass);
  const Vec3 w(0.004, -0.011, 0.007);  // constant in B: Λ(t) = Λ0 ∘ exp(ω t / 2)
  const Quat lam0 = Quat(0.3, -0.5, 0.6, 0.2).normalized();
  const auto attitude = [&](double t) {
    const double a = 0.5 * w.norm() * t;
    const Vec3 v = std::sin(a) * w.normalized();
    return compose(lam0, Quat(std::cos(a), v.x(), v.y(), v.z()));
  };
  Controller truth_c;  // the same controller given the true attitude every step
  ASSERT_EQ(truth_c.configure(p).status, Status::kOk);
  double worst = 0.0;
  int rejected = 0;
  for (int k = 0; k < 40; ++k) {
    const double t = pass.aos + 0.1 * k;
    ControllerInputs in;
    in.t_ns = std::llround(t * 1e9);
    in.omega_valid = in.nav_valid = true;
    in.omega_BI_B = w;
    o.earth_fixed(t, p.guidance.earth, in.r_G_m, in.v_G_m_s);
    in.lambda_IB = attitude(t);
    ControllerInputs truth = in;
    truth.attitude_valid = true;
    in.attitude_valid = k < 5;  // then none: bridged for 1 s (steps 5..14), refused after
    ControllerOutputs a, b;
    truth_c.step(truth, a);
    const Status st = c.step(in, b);
    if (k <= 14) {
      ASSERT_EQ(st, Status::kOk) << k;
      worst = std::max(worst, angle(a.q_B, b.q_B));
    } else {
      // Rejected (input missing), and after invalid_steps_to_safe of them SAFE.
      EXPECT_TRUE(st == Status::kInputMissing || st == Status::kSafeMode) << k;
      EXPECT_FALSE(b.pointing_valid);
      ++rejected;
    }
  }
  EXPECT_EQ(c.counters().attitude_propagated, 10u);
  EXPECT_EQ(rejected, 25);
  EXPECT_LT(worst, 1e-9);  // exact for a constant rate (rounding only)
}

TEST(TimeTags, AMeasurementFromTheFutureOrTooOldIsRejected) {
  ControllerParams p = pass_params(PassPolicy::kTrack);
  TruePass pass;
  const CircularOrbit o = pass_orbit(pass);
  for (int which = 0; which < 5; ++which) {
    Controller c;
    ASSERT_EQ(c.configure(p).status, Status::kOk);
    ControllerInputs in;
    in.t_ns = 5'000'000'000;
    in.omega_valid = in.attitude_valid = in.nav_valid = true;
    o.earth_fixed(5.0, p.guidance.earth, in.r_G_m, in.v_G_m_s);
    const std::int64_t future = in.t_ns + 1;
    const std::int64_t too_old = in.t_ns - std::llround((p.max_measurement_age_s + 0.1) * 1e9);
    if (which == 4) {
      in.attitude_time_valid = true;  // the oldest representable time: no overflow, too old
      in.attitude_t_ns = std::numeric_limits<std::int64_t>::min();
    } else if (which < 2) {
      in.attitude_time_valid = true;
      in.attitude_t_ns = which == 0 ? future : too_old;
    } else {
      in.nav_time_valid = true;
      in.nav_t_ns = which == 2 ? future : too_old;
    }
    ControllerOutputs out;
    EXPECT_EQ(c.step(in, out), Status::kOutOfRange) << which;
    EXPECT_FALSE(out.pointing_valid);
    EXPECT_TRUE(all_finite(out.torque_B_Nm));
    EXPECT_EQ(c.counters().inputs_rejected, 1u);
  }
}

}  // namespace
}  // namespace acs
