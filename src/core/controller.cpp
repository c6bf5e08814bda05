// SPDX-License-Identifier: Apache-2.0
#include "acs/controller.hpp"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <cmath>

#include "acs/limits.hpp"
#include "acs/lyapunov_pointing.hpp"
#include "acs/quaternion.hpp"
#include "acs/unit_vector.hpp"

namespace acs {

namespace {

constexpr double kPi = 3.14159265358979323846;

bool positive(double v) noexcept { return std::isfinite(v) && v > 0.0; }
bool non_negative(double v) noexcept { return std::isfinite(v) && v >= 0.0; }
bool all_positive(const Vec3& v) noexcept {
  return positive(v.x()) && positive(v.y()) && positive(v.z());
}
bool is_unit(const Vec3& v, double tol) noexcept {
  return all_finite(v) && std::fabs(v.norm() - 1.0) <= tol;
}
bool is_pointing_mode(Mode m) noexcept { return m == Mode::kStabilize || m == Mode::kReorient; }

ValidationResult bad(Status s, const char* field) noexcept { return ValidationResult{s, field}; }

// Λ̇_IB = ½ Λ_IB ∘ ω_B^BI for a constant body rate over dt: Λ(t + dt) = Λ(t) ∘ δΛ with
// δΛ = cos(|ω|dt/2) + sin(|ω|dt/2) ω/|ω| (first order below 1e-12 rad), renormalized.
Quat turned_by_rate(const Quat& lambda_IB, const Vec3& omega_BI_B, double dt_s) noexcept {
  const double half = 0.5 * omega_BI_B.norm() * dt_s;
  const Vec3 v = half > 1e-12 ? Vec3(std::sin(half) / half * 0.5 * dt_s * omega_BI_B)
                              : Vec3(0.5 * dt_s * omega_BI_B);
  return compose(lambda_IB, Quat(std::cos(half), v.x(), v.y(), v.z())).normalized();
}

}  // namespace

const char* to_string(Mode m) noexcept {
  switch (m) {
    case Mode::kStandby: return "STANDBY";
    case Mode::kStabilize: return "STABILIZE";
    case Mode::kReorient: return "REORIENT";
    case Mode::kSafe: return "SAFE";
  }
  return "UNKNOWN";
}

const char* to_string(GuidanceKind g) noexcept {
  switch (g) {
    case GuidanceKind::kInertialDirection: return "inertial_direction";
    case GuidanceKind::kGroundStation: return "ground_station";
  }
  return "unknown";
}

const char* to_string(PassPolicy p) noexcept {
  switch (p) {
    case PassPolicy::kTrack: return "track";
    case PassPolicy::kHold: return "hold";
    case PassPolicy::kPreposition: return "preposition";
  }
  return "unknown";
}

const char* to_string(PassPhase p) noexcept {
  switch (p) {
    case PassPhase::kTrack: return "TRACK";
    case PassPhase::kHold: return "HOLD";
    case PassPhase::kPreposition: return "PREPOSITION";
    case PassPhase::kSlew: return "SLEW";
  }
  return "UNKNOWN";
}

const char* to_string(StabilizationLaw l) noexcept {
  switch (l) {
    case StabilizationLaw::kVectorModel: return "vector_model";
    case StabilizationLaw::kLyapunov: return "lyapunov";
  }
  return "unknown";
}

ValidationResult validate(const ControllerParams& p) noexcept {
  // Inertia: finite, symmetric, positive definite and not near singular.
  if (!all_finite(p.J_B)) {
    return bad(Status::kNonFinite, "J_B");
  }
  const double j_scale = p.J_B.cwiseAbs().maxCoeff();
  if (!(j_scale > 0.0) || (p.J_B - p.J_B.transpose()).cwiseAbs().maxCoeff() > 1e-9 * j_scale) {
    return bad(Status::kBadInertia, "J_B");
  }
  const Eigen::SelfAdjointEigenSolver<Mat3> eig(p.J_B, Eigen::EigenvaluesOnly);
  if (eig.info() != Eigen::Success || !(eig.eigenvalues().minCoeff() > 1e-9 * j_scale)) {
    return bad(Status::kBadInertia, "J_B");
  }
  // A rigid body: every principal moment within [1e-4, 1e6] kg·m² (a CubeSat to a space
  // station; below it the dynamics are stiff enough to stall any integrator) and the
  // triangle inequality J1 <= J2 + J3 of the moments (the task loader's bounds agree).
  {
    const Vec3 moments = eig.eigenvalues();  // ascending
    if (!(moments.x() >= 1e-4 && moments.z() <= 1e6) ||
        moments.z() > moments.x() + moments.y() + 1e-9 * moments.z()) {
      return bad(Status::kBadInertia, "J_B");
    }
  }
  if (!is_unit(p.e_B, 1e-6)) {
    return bad(all_finite(p.e_B) ? Status::kNotUnit : Status::kNonFinite, "e_B");
  }
  // Gains: > 0 and at most 100 (k1 in 1/s², k2 in 1/s: ωn <= 10 rad/s, beyond what a
  // sampled attitude loop can follow at the executive's 1 kHz limit).
  const auto gains_ok = [](const Vec3& k) noexcept {
    return all_positive(k) && k.maxCoeff() <= 100.0;
  };
  if (!gains_ok(p.stabilization.k1)) return bad(Status::kBadGain, "stabilization.k1");
  if (!gains_ok(p.stabilization.k2)) return bad(Status::kBadGain, "stabilization.k2");
  if (p.law != StabilizationLaw::kVectorModel && p.law != StabilizationLaw::kLyapunov) {
    return bad(Status::kBadMode, "law");
  }
  if (!gains_ok(p.tracking.k1)) return bad(Status::kBadGain, "tracking.k1");
  if (!gains_ok(p.tracking.k2)) return bad(Status::kBadGain, "tracking.k2");
  // Per-axis torque limit in (0, 1e4] N·m: reaction wheels to the largest CMGs.
  if (!(all_positive(p.torque_limit_B_Nm) && p.torque_limit_B_Nm.maxCoeff() <= 1e4)) {
    return bad(Status::kBadLimit, "torque_limit_B_Nm");
  }
  if (!(non_negative(p.spin_damping_per_s) && p.spin_damping_per_s <= 100.0)) {
    return bad(Status::kBadGain, "spin_damping_per_s");
  }
  if (!(non_negative(p.safe_rate_gain_per_s) && p.safe_rate_gain_per_s <= 100.0)) {
    return bad(Status::kBadGain, "safe_rate_gain_per_s");
  }

  const GuidanceParams& g = p.guidance;
  if (g.kind != GuidanceKind::kInertialDirection && g.kind != GuidanceKind::kGroundStation) {
    return bad(Status::kBadGuidance, "guidance.kind");
  }
  if (!is_unit(g.q_I, 1e-6)) {
    return bad(all_finite(g.q_I) ? Status::kNotUnit : Status::kNonFinite, "guidance.q_I");
  }
  if (!(std::fabs(g.station_lat_rad) <= 0.5 * kPi)) {
    return bad(Status::kBadGuidance, "guidance.station_lat_rad");
  }
  if (!(std::fabs(g.station_lon_rad) <= 2.0 * kPi)) {
    return bad(Status::kBadGuidance, "guidance.station_lon_rad");
  }
  if (!(g.station_height_m >= -1.0e4 && g.station_height_m <= 1.0e5)) {
    return bad(Status::kBadGuidance, "guidance.station_height_m");
  }
  if (!positive(g.earth.mu_m3_s2)) return bad(Status::kBadGuidance, "guidance.earth.mu_m3_s2");
  if (!(std::isfinite(g.earth.rate_rad_s) && std::fabs(g.earth.rate_rad_s) < 1e-3)) {
    return bad(Status::kBadGuidance, "guidance.earth.rate_rad_s");
  }
  // An angle: |θ0| <= 2π (one turn either way; 1e-12 relative for 360° converted to rad).
  if (!(std::isfinite(g.earth.theta0_rad) &&
        std::fabs(g.earth.theta0_rad) <= 2.0 * kPi * (1.0 + 1e-12))) {
    return bad(Status::kBadGuidance, "guidance.earth.theta0_rad");
  }
  // [1 m, 100 km]: below the altitude of any orbit, above the numerical noise of a range.
  if (!(g.min_range_m >= 1.0 && g.min_range_m <= 1e5)) {
    return bad(Status::kBadLimit, "guidance.min_range_m");
  }
  // [−5°, 60°]: below the horizon a little (a station on a mountain), at most a steep cone.
  if (!(g.elevation_mask_rad >= -5.0 * kPi / 180.0 * (1.0 + 1e-12) &&
        g.elevation_mask_rad <= 60.0 * kPi / 180.0 * (1.0 + 1e-12))) {
    return bad(Status::kBadGuidance, "guidance.elevation_mask_rad");
  }

  // [1 ms, 10 s]: what the executive can schedule.
  if (!(p.control_period_s >= 1e-3 && p.control_period_s <= 10.0)) {
    return bad(Status::kBadLimit, "control_period_s");
  }
  if (g.policy != PassPolicy::kTrack && g.policy != PassPolicy::kHold &&
      g.policy != PassPolicy::kPreposition) {
    return bad(Status::kBadGuidance, "guidance.policy");
  }
  if (g.policy != PassPolicy::kTrack) {
    // A pass exists for a ground station only; and the direction sensor sees the station
    // only during one, so the held and planned directions come from navigation and attitude.
    if (g.kind != GuidanceKind::kGroundStation || p.use_measured_q_B) {
      return ValidationResult{Status::kBadGuidance, "guidance.policy",
                              "hold and preposition need kind = ground_station and "
                              "use_measured_q_B = false"};
    }
    if (!(g.hold_q_I.isZero(0.0) || is_unit(g.hold_q_I, 1e-6))) {
      return bad(all_finite(g.hold_q_I) ? Status::kNotUnit : Status::kNonFinite,
                 "guidance.hold_q_I");
    }
    if (!(g.aos_grace_s >= 0.0 && g.aos_grace_s <= 600.0)) {
      return bad(Status::kBadLimit, "guidance.aos_grace_s");
    }
  }
  if (g.policy == PassPolicy::kPreposition) {
    const PassPredictorParams& pr = g.prediction;
    if (!(pr.step_s >= 1.0 && pr.step_s <= 120.0)) {
      return bad(Status::kBadLimit, "guidance.prediction.step_s");
    }
    if (!(pr.steps_per_cycle >= 1 && pr.steps_per_cycle <= 256)) {
      return bad(Status::kBadLimit, "guidance.prediction.steps_per_cycle");
    }
    if (!(g.preposition_lead_s >= p.planner.min_duration_s && g.preposition_lead_s <= 3600.0 &&
          g.preposition_lead_s <= p.planner.max_duration_s)) {
      return bad(Status::kBadLimit, "guidance.preposition_lead_s");
    }
    // The slew must fit between the lead and the margin.
    if (!(g.aos_margin_s >= 0.0 &&
          g.aos_margin_s <= g.preposition_lead_s - p.planner.min_duration_s)) {
      return bad(Status::kBadLimit, "guidance.aos_margin_s");
    }
    if (!(pr.horizon_s >= 600.0 && pr.horizon_s <= 86400.0)) {
      return bad(Status::kBadLimit, "guidance.prediction.horizon_s");
    }
    // The budget must cover the horizon in time: a search over it takes L = ceil(H /
    // (step · steps_per_cycle)) periods, and a pass that enters the horizon just after a
    // search started is known after at most 2 L. It must be known a lead before its AOS:
    // 2 L <= H − lead.
    const double per_cycle = pr.step_s * static_cast<double>(pr.steps_per_cycle);
    const double latency_s = std::ceil(pr.horizon_s / per_cycle) * p.control_period_s;
    if (!(2.0 * latency_s <= pr.horizon_s - g.preposition_lead_s)) {
      return ValidationResult{
          Status::kBadLimit, "guidance.prediction.horizon_s",
          "the prediction budget cannot cover the horizon in time: 2 x ceil(horizon / (step x "
          "steps_per_cycle)) control periods must be <= horizon - preposition_lead_s"};
    }
  }

  const PlannerLimits& pl = p.planner;
  if (!(positive(pl.delta_min) && pl.delta_min < 1.0)) {
    return bad(Status::kBadLimit, "planner.delta_min");
  }
  if (!positive(pl.min_duration_s)) return bad(Status::kBadLimit, "planner.min_duration_s");
  if (!(std::isfinite(pl.max_duration_s) && pl.max_duration_s > pl.min_duration_s)) {
    return bad(Status::kBadLimit, "planner.max_duration_s");
  }
  if (!(positive(pl.unit_tol) && pl.unit_tol <= 0.1)) {
    return bad(Status::kBadLimit, "planner.unit_tol");
  }
  if (!positive(pl.max_rate)) return bad(Status::kBadLimit, "planner.max_rate");

  if (!(positive(p.unit_renorm_tol) && p.unit_renorm_tol <= 0.1)) {
    return bad(Status::kBadLimit, "unit_renorm_tol");
  }
  if (!positive(p.max_rate_rad_s)) return bad(Status::kBadLimit, "max_rate_rad_s");
  if (!positive(p.min_orbit_radius_m)) return bad(Status::kBadLimit, "min_orbit_radius_m");
  if (!(std::isfinite(p.max_orbit_radius_m) && p.max_orbit_radius_m > p.min_orbit_radius_m)) {
    return bad(Status::kBadLimit, "max_orbit_radius_m");
  }
  if (!positive(p.max_speed_m_s)) return bad(Status::kBadLimit, "max_speed_m_s");
  if (!(non_negative(p.nav_hold_s) && p.nav_hold_s <= 60.0)) {
    return bad(Status::kBadLimit, "nav_hold_s");
  }
  if (!(p.max_measurement_age_s > 0.0 && p.max_measurement_age_s <= 60.0)) {
    return bad(Status::kBadLimit, "max_measurement_age_s");
  }
  if (!(non_negative(p.attitude_hold_s) && p.attitude_hold_s <= 10.0)) {
    return bad(Status::kBadLimit, "attitude_hold_s");
  }
  if (!(non_negative(p.antipodal_cone_rad) && p.antipodal_cone_rad <= 0.25 * kPi)) {
    return bad(Status::kBadLimit, "antipodal_cone_rad");
  }
  if (p.invalid_steps_to_safe < 1) return bad(Status::kBadLimit, "invalid_steps_to_safe");
  if (p.valid_steps_to_recover < 1) return bad(Status::kBadLimit, "valid_steps_to_recover");
  if (p.initial_mode != Mode::kStandby && p.initial_mode != Mode::kStabilize &&
      p.initial_mode != Mode::kSafe) {
    // REORIENT needs boundary conditions: it is entered by command only.
    return bad(Status::kBadMode, "initial_mode");
  }
  return ValidationResult{};
}

ValidationResult Controller::configure(const ControllerParams& params) noexcept {
  const ValidationResult v = validate(params);
  if (v.status != Status::kOk) {
    return v;
  }
  p_ = params;
  p_.e_B.normalize();
  p_.guidance.q_I.normalize();
  J_inv_B_ = p_.J_B.inverse();
  J_diag_B_ = Diag3(p_.J_B.diagonal());
  J_is_diagonal_ = (p_.J_B - Mat3(J_diag_B_)).isZero(0.0);
  s_G_ = geodetic_to_ecef(p_.guidance.station_lat_rad, p_.guidance.station_lon_rad,
                          p_.guidance.station_height_m);
  up_G_ = geodetic_up(p_.guidance.station_lat_rad, p_.guidance.station_lon_rad);
  if (!p_.guidance.hold_q_I.isZero(0.0)) {
    p_.guidance.hold_q_I.normalize();
  }
  predictor_.configure(s_G_, up_G_, p_.guidance.elevation_mask_rad, p_.guidance.earth,
                       p_.guidance.prediction);
  configured_ = true;
  reset_state();
  counters_ = ControllerCounters{};
  return v;
}

void Controller::reset_state() noexcept {
  commanded_ = p_.initial_mode;
  active_ = p_.initial_mode;
  fault_safe_ = false;
  invalid_streak_ = 0;
  valid_streak_ = 0;
  have_last_time_ = false;
  last_t_ns_ = 0;
  escape_latched_ = false;
  have_nav_ = false;
  have_att_ = false;
  have_hold_torque_ = false;
  reorient_pending_ = false;
  resume_pending_ = false;
  plan_.clear();
  hold_goal_B_ = p_.e_B;
  clear_pass_state();
  have_hold_q_I_ = !p_.guidance.hold_q_I.isZero(0.0);
  hold_q_I_ = have_hold_q_I_ ? p_.guidance.hold_q_I : Vec3::UnitX();
}

void Controller::clear_pass_state() noexcept {
  predictor_.reset();
  pass_phase_ = p_.guidance.policy == PassPolicy::kTrack ? PassPhase::kTrack : PassPhase::kHold;
  in_pass_ = false;
  slew_for_aos_ = false;
  pass_plan_.clear();
}

void Controller::set_pass_phase(PassPhase p) noexcept {
  if (p != pass_phase_) {
    escape_latched_ = false;  // a new target: the escape decision is taken again
    pass_phase_ = p;
  }
}

void Controller::resume_stream() noexcept {
  if (!configured_) {
    return;
  }
  // The sample clock may start again: forget everything tied to the old stream's time.
  have_last_time_ = false;
  last_t_ns_ = 0;
  have_nav_ = false;
  have_att_ = false;
  have_hold_torque_ = false;
  escape_latched_ = false;
  valid_streak_ = 0;  // the new stream proves itself before a latched SAFE is left
  // The prediction and a slew onto a pass are tied to the old clock; the held direction
  // (inertial) stays.
  clear_pass_state();
  // The commanded mode, the fault latch and the invalid streak stay. A manoeuvre already
  // planned is decided at the next step, on the new stream's time (apply_stream_resume).
  resume_pending_ = commanded_ == Mode::kReorient && plan_.valid() && !reorient_pending_;
}

void Controller::apply_stream_resume(double t_s) noexcept {
  resume_pending_ = false;
  if (plan_.t1_s() - t_s >= p_.planner.min_duration_s) {
    // t1 still ahead: replan from the state measured now to the same terminal conditions.
    pending_t1_s_ = plan_.t1_s();
    pending_q_B_t1_ = plan_.boundary().q_B_t1;
    pending_q_B_dot_t1_ = plan_.boundary().q_B_dot_t1;
    reorient_pending_ = true;
  } else {
    plan_.clear();  // t1 passed (or too close to plan): hold q_B(t1)
  }
  ++counters_.stream_resumes;
}

void Controller::sanitize(const ControllerInputs& in, Sanitized& s) noexcept {
  if (have_last_time_ && in.t_ns <= last_t_ns_) {
    s.first_error = Status::kTimeNotIncreasing;
    return;  // a sample from the past is not used at all
  }
  s.t_s = seconds_from_ns(in.t_ns);  // correctly rounded: compares exactly with a decimal t1
  auto note = [&s](Status st) {
    if (s.first_error == Status::kOk) {
      s.first_error = st;
    }
  };
  if (in.omega_valid) {
    if (!all_finite(in.omega_BI_B)) {
      note(Status::kNonFinite);
    } else if (!(in.omega_BI_B.norm() <= p_.max_rate_rad_s)) {
      note(Status::kOutOfRange);
    } else {
      s.omega_BI_B = in.omega_BI_B;
      s.omega_ok = true;
    }
  }
  // The age of a time-tagged measurement at the sample time (s), or false: from the future
  // or older than max_measurement_age_s (then rejected as out of range).
  const auto age_of = [&](bool tagged, std::int64_t t_meas_ns, double& age_s) {
    age_s = 0.0;
    if (!tagged) {
      return true;
    }
    if (t_meas_ns > in.t_ns) {
      return false;
    }
    // The difference in integer ns, in unsigned arithmetic: with t_meas <= t it is exact for
    // any two int64 times (a signed difference could overflow for absurd ones).
    const std::uint64_t d =
        static_cast<std::uint64_t>(in.t_ns) - static_cast<std::uint64_t>(t_meas_ns);
    age_s = static_cast<double>(d) / 1e9;
    return age_s <= p_.max_measurement_age_s;
  };
  if (in.attitude_valid) {
    s.lambda_IB = in.lambda_IB;
    double age_s = 0.0;
    Status st = normalize_checked(s.lambda_IB, p_.unit_renorm_tol);
    if (st == Status::kOk && !age_of(in.attitude_time_valid, in.attitude_t_ns, age_s)) {
      st = Status::kOutOfRange;
    }
    if (st == Status::kOk && age_s > 0.0) {
      if (s.omega_ok) {
        // Over the age at the measured rate (the rate's own age is the gyro's, not known).
        s.lambda_IB = turned_by_rate(s.lambda_IB, s.omega_BI_B, age_s);
      } else {
        st = Status::kInputMissing;  // an old attitude without a rate cannot be brought forward
      }
    }
    s.attitude_ok = st == Status::kOk;
    if (!s.attitude_ok) {
      note(st);
    } else {
      have_att_ = true;
      att_meas_t_s_ = s.t_s - age_s;
      att_t_s_ = s.t_s;
      att_lambda_IB_ = s.lambda_IB;
    }
  } else if (have_att_ && s.omega_ok && s.t_s > att_t_s_ &&
             s.t_s - att_meas_t_s_ <= p_.attitude_hold_s) {
    // No attitude this step (the star tracker said so): the estimate carried forward with the
    // gyro rate over the step, Λ(t) = Λ(t − Δt) ∘ exp(½ ω Δt).
    att_lambda_IB_ = turned_by_rate(att_lambda_IB_, s.omega_BI_B, s.t_s - att_t_s_);
    att_t_s_ = s.t_s;
    s.lambda_IB = att_lambda_IB_;
    s.attitude_ok = true;
    s.attitude_propagated = true;
  }
  if (in.q_B_valid) {
    s.q_B_meas = in.q_B_meas;
    const Status st = normalize_checked(s.q_B_meas, p_.unit_renorm_tol);
    s.q_B_ok = st == Status::kOk;
    if (!s.q_B_ok) {
      note(st);
    }
  }
  double nav_age_s = 0.0;
  if (in.nav_valid) {
    if (!all_finite(in.r_G_m, in.v_G_m_s)) {
      note(Status::kNonFinite);
    } else {
      const double r = in.r_G_m.norm();
      if (!(r >= p_.min_orbit_radius_m && r <= p_.max_orbit_radius_m) ||
          !(in.v_G_m_s.norm() <= p_.max_speed_m_s) ||
          !age_of(in.nav_time_valid, in.nav_t_ns, nav_age_s)) {
        note(Status::kOutOfRange);
      } else {
        s.nav_ok = true;
        s.r_G_norm_m = r;
        have_nav_ = true;
        nav_t_s_ = s.t_s - nav_age_s;  // the fix's own time
        nav_r_G_m_ = in.r_G_m;
        nav_v_G_m_s_ = in.v_G_m_s;
      }
    }
  } else if (have_nav_ && s.t_s > nav_t_s_ && s.t_s - nav_t_s_ <= p_.nav_hold_s) {
    // No fix this step (the receiver said so): bridge the gap from the last fix.
    s.nav_ok = true;
    s.nav_extrapolated = true;
  }
  if (s.nav_ok) {
    // From the fix's time to the sample time with (48), to second order in the gap (at 2 s
    // the error is ~0.1 m against ranges of 1000 km). A fix at the sample time is used as is.
    const double dt = s.nav_extrapolated ? s.t_s - nav_t_s_ : nav_age_s;
    if (dt > 0.0) {
      const Vec3 a = two_body_accel_rotating(nav_r_G_m_, nav_v_G_m_s_, p_.guidance.earth);
      s.r_G_m = nav_r_G_m_ + nav_v_G_m_s_ * dt + 0.5 * dt * dt * a;
      s.v_G_m_s = nav_v_G_m_s_ + a * dt;
      s.r_G_norm_m = s.r_G_m.norm();
      s.nav_propagated = true;
    } else {
      s.r_G_m = nav_r_G_m_;
      s.v_G_m_s = nav_v_G_m_s_;
    }
  }
}

void Controller::line_of_sight(const Sanitized& s, LineOfSight& los) const noexcept {
  // The fix as received passed sanitize()'s finite and range checks; one brought forward by
  // (48) is checked here. s_G_ is finite (configure()).
  if (!s.nav_ok || (s.nav_propagated && !all_finite(s.r_G_m, s.v_G_m_s))) {
    return;
  }
  los.los_G = s.r_G_m - s_G_;  // station → spacecraft
  los.range_m = los.los_G.norm();
  los.ok = std::isfinite(los.range_m) && los.range_m >= p_.guidance.min_range_m;
}

Status Controller::pointing_state(const Sanitized& s, const LineOfSight& los, VectorState& vs,
                                  double& range_m) const noexcept {
  if (s.first_error == Status::kTimeNotIncreasing) {
    return s.first_error;
  }
  const bool need_nav = p_.guidance.kind == GuidanceKind::kGroundStation;
  const bool have = s.omega_ok && s.attitude_ok && (!need_nav || s.nav_ok) &&
                    (!p_.use_measured_q_B || s.q_B_ok);
  if (!have) {
    return s.first_error != Status::kOk ? s.first_error : Status::kInputMissing;
  }
  GuidanceOutput g;
  if (need_nav) {
    // The usual case on the line of sight already computed (ξ_G = −los_G exactly, the same
    // norm); anything else through the checked function, for the same status as ever.
    const Status st =
        los.ok && s.r_G_norm_m >= 1000.0
            ? ground_station_guidance_of_finite(-los.los_G, los.range_m, s.r_G_m, s.r_G_norm_m,
                                                s.v_G_m_s, s.t_s, p_.guidance.earth,
                                                s.lambda_IB, g)
            : ground_station_guidance(s_G_, s.r_G_m, s.v_G_m_s, s.t_s, p_.guidance.earth,
                                      s.lambda_IB, p_.guidance.min_range_m, g);
    if (st != Status::kOk) {
      return st;
    }
  } else {
    inertial_guidance(p_.guidance.q_I, s.lambda_IB, g);
  }
  // Both guidance kinds give a frame turning at a constant rate about its z axis (G at the
  // Earth rate, I at none).
  vector_state_z_spin(g.lambda_RB, s.omega_BI_B, g.frame.omega_RI_R.z(), g.target, vs);
  if (p_.use_measured_q_B) {
    replace_body_direction(vs, s.q_B_meas);
  }
  range_m = g.range_m;
  return Status::kOk;
}

Vec3 Controller::safe_torque(const Sanitized& s) const noexcept {
  if (!s.omega_ok) {
    return Vec3::Zero();  // no rate known: command nothing rather than guess
  }
  const Vec3 J_omega =
      J_is_diagonal_ ? Vec3(J_diag_B_ * s.omega_BI_B) : Vec3(p_.J_B * s.omega_BI_B);
  return -p_.safe_rate_gain_per_s * J_omega;
}

Vec3 Controller::stabilize_goal(const VectorState& vs, const Vec3& goal_B, Status& st,
                                AngleArgs& goal_args) noexcept {
  // Theorem 1 has a second, unstable equilibrium at q_B = −e_B, where u = 0 for equal gains.
  // Within the antipodal cone a body-fixed goal perpendicular to e_B is used until q_B has
  // left twice the cone (hysteresis); the goal is taken along q̇_B when the vector moves.
  const double cone = p_.antipodal_cone_rad;
  Vec3 target = goal_B;
  goal_args = angle_args(vs.q_B, goal_B);
  if (cone > 0.0) {
    // Only the side of a threshold matters here (step() computes the angle itself, for psi):
    // the atan2 is left to the rare steps within 1e-12 rad of it. Stand-in angles π and 0
    // give the same decisions as the true one on their side.
    const int side = angle_side(goal_args, escape_latched_ ? kPi - 2.0 * cone : kPi - cone);
    const double ang = side > 0 ? kPi : (side < 0 ? 0.0 : angle_between(goal_args));
    if (!escape_latched_ && ang > kPi - cone) {
      escape_latched_ = true;
      Vec3 n = perpendicular_part(goal_B, vs.q_B_dot);
      escape_goal_B_ = n.norm() > 1e-9 ? Vec3(n.normalized()) : any_perpendicular(goal_B);
    } else if (escape_latched_ && ang < kPi - 2.0 * cone) {
      escape_latched_ = false;
    }
    if (escape_latched_) {
      target = escape_goal_B_;
      st = Status::kAntipodalEscape;
      ++counters_.antipodal_escapes;
    }
  }
  return target;
}

Vec3 Controller::stabilize_mu(const VectorState& vs, const Vec3& goal_B, Status& st,
                              AngleArgs& goal_args) noexcept {
  return stabilization_mu(vs.q_B, vs.q_B_dot, stabilize_goal(vs, goal_B, st, goal_args),
                          p_.stabilization);
}

Status Controller::start_plan(double t_s, const VectorState& vs) noexcept {
  BoundaryConditions bc;
  bc.t0_s = t_s;
  bc.t1_s = pending_t1_s_;
  bc.q_B_t0 = vs.q_B;
  bc.q_B_dot_t0 = vs.q_B_dot;
  bc.q_B_t1 = pending_q_B_t1_;
  bc.q_B_dot_t1 = pending_q_B_dot_t1_;
  reorient_pending_ = false;
  const Status st = plan_.build(bc, p_.planner);
  if (st == Status::kOk || st == Status::kPlanRepaired) {
    ++counters_.plans_built;
    if (st == Status::kPlanRepaired) {
      ++counters_.plans_repaired;
    }
    hold_goal_B_ = plan_.boundary().q_B_t1;
    return st;
  }
  // Refused: keep pointing with Theorem 1 at the configured axis.
  ++counters_.plans_refused;
  commanded_ = Mode::kStabilize;
  active_ = Mode::kStabilize;
  return st;
}

Status Controller::step(const ControllerInputs& in, ControllerOutputs& out) noexcept {
  out = ControllerOutputs{};
  if (!configured_) {
    out.status = Status::kNotInitialized;
    return out.status;
  }
  ++counters_.steps;

  Sanitized s;
  sanitize(in, s);
  LineOfSight los;
  if (p_.guidance.kind == GuidanceKind::kGroundStation) {
    line_of_sight(s, los);
  }
  if (los.ok) {
    // station_visibility() past the checks line_of_sight() made (the same results).
    StationVisibility vis;
    station_visibility_of_los(up_G_, los.los_G, los.range_m, s.v_G_m_s,
                              p_.guidance.elevation_mask_rad, vis);
    out.visibility_valid = true;
    out.range_m = vis.range_m;
    out.elevation_rad = vis.elevation_rad;
    out.range_rate_m_s = vis.range_rate_m_s;
    out.visible = vis.visible;
  }

  if (p_.guidance.kind == GuidanceKind::kGroundStation &&
      p_.guidance.policy == PassPolicy::kPreposition) {
    // The pass prediction: a new search from each fresh fix once the last one is done, at
    // most prediction.steps_per_cycle propagation steps per call.
    if (!predictor_.searching() && s.nav_ok && !s.nav_extrapolated) {
      predictor_.start(s.t_s, s.r_G_m, s.v_G_m_s);
    }
    const bool was_searching = predictor_.searching();
    out.prediction_steps = predictor_.advance();
    if (was_searching && !predictor_.searching()) {
      ++counters_.pass_searches;
    }
    const PassPrediction& pr = predictor_.latest();
    if (pr.valid && pr.aos_found && pr.aos_s > s.t_s) {
      out.next_aos_valid = true;
      out.next_aos_s = pr.aos_s;
      out.next_los_s = pr.los_found ? pr.los_s : 0.0;
      out.next_max_elevation_rad = pr.max_elevation_rad;
    }
  }

  VectorState vs;
  double range_m = 0.0;
  const Status pst = pointing_state(s, los, vs, range_m);
  const bool pointing_ok = pst == Status::kOk;
  // The sample time advances only with a sample this step can use (the one the counters do
  // not call rejected): a rejected sample with a far-future time must not make every later
  // good sample "time not increasing".
  const bool usable = pointing_ok || (!is_pointing_mode(commanded_) && s.first_error == Status::kOk);
  if (usable) {
    have_last_time_ = true;
    last_t_ns_ = in.t_ns;
    if (resume_pending_) {
      apply_stream_resume(s.t_s);
    }
  }

  // Fault management: latch SAFE after consecutive unusable steps, recover after good ones.
  if (is_pointing_mode(commanded_)) {
    if (pointing_ok) {
      ++valid_streak_;
      invalid_streak_ = 0;
    } else {
      ++invalid_streak_;
      valid_streak_ = 0;
      ++counters_.inputs_rejected;
    }
    if (!fault_safe_ && invalid_streak_ >= p_.invalid_steps_to_safe) {
      fault_safe_ = true;
      active_ = Mode::kSafe;
      have_hold_torque_ = false;
      ++counters_.safe_entries;
    } else if (fault_safe_ && valid_streak_ >= p_.valid_steps_to_recover) {
      fault_safe_ = false;
      active_ = commanded_;
      ++counters_.recoveries;
      // A slew onto a pass planned before SAFE started from a state that is gone: decided
      // again at this step, from the state measured now.
      slew_for_aos_ = false;
      pass_plan_.clear();
      if (commanded_ == Mode::kReorient && plan_.valid() && !reorient_pending_ &&
          plan_.t1_s() - s.t_s >= p_.planner.min_duration_s) {
        // Replan from the state measured now to the same terminal conditions.
        pending_t1_s_ = plan_.t1_s();
        pending_q_B_t1_ = plan_.boundary().q_B_t1;
        pending_q_B_dot_t1_ = plan_.boundary().q_B_dot_t1;
        reorient_pending_ = true;
      } else if (commanded_ == Mode::kReorient && !reorient_pending_) {
        plan_.clear();  // too late to replan: hold q_B(t1)
      }
    }
  } else {
    invalid_streak_ = 0;
    valid_streak_ = 0;
    if (!pointing_ok && s.first_error != Status::kOk) {
      ++counters_.inputs_rejected;
    }
  }

  Status st = Status::kOk;
  Vec3 torque = Vec3::Zero();
  Vec3 goal_B = p_.e_B;
  AngleArgs goal_args;          // angle_args(vs.q_B, goal_B) once the law has computed them
  bool have_goal_args = false;
  switch (active_) {
    case Mode::kStandby:
      break;
    case Mode::kSafe:
      torque = safe_torque(s);
      st = Status::kSafeMode;
      break;
    case Mode::kStabilize:
    case Mode::kReorient: {
      if (!pointing_ok) {
        // Not yet latched SAFE: repeat the last pointing torque (zero-order hold), or damp
        // the rate when there is none, and report why.
        if (have_hold_torque_) {
          torque = hold_torque_B_Nm_;
          ++counters_.torque_holds;
        } else {
          torque = safe_torque(s);
        }
        st = pst;
        break;
      }
      if (s.nav_extrapolated) {
        ++counters_.nav_extrapolated;
      }
      if (s.attitude_propagated) {
        ++counters_.attitude_propagated;
      }
      if (active_ == Mode::kReorient && reorient_pending_) {
        st = start_plan(s.t_s, vs);
      }
      Vec3 mu = Vec3::Zero();
      // The traditional peer (StabilizationLaw::kLyapunov) replaces Theorem 1 only; the
      // manoeuvre itself is always Theorem 2.
      const bool lyapunov = p_.law == StabilizationLaw::kLyapunov;
      bool use_lyapunov = false;
      Vec3 lyapunov_goal_B = p_.e_B;
      if (active_ == Mode::kReorient) {
        goal_B = hold_goal_B_;
        out.time_to_go_s = plan_.valid() && s.t_s < plan_.t1_s() ? plan_.t1_s() - s.t_s : 0.0;
        PlanPoint pp;
        // The plan for t < t1 only: the torque of a step is held for the whole control period
        // after it, so a plan point at t1 would apply t1's feed-forward û(t1) ≠ 0 for one
        // period past t1. From t1 on, Theorem 1 holds q_B(t1).
        if (plan_.valid() && s.t_s < plan_.t1_s() && plan_.evaluate(s.t_s, pp) == Status::kOk) {
          mu = tracking_mu(vs.q_B, vs.q_B_dot, pp.qhat_B, pp.qhat_B_dot, pp.uhat_B, p_.tracking);
          out.plan_active = true;
          out.qhat_B = pp.qhat_B;
        } else if (lyapunov) {
          lyapunov_goal_B = stabilize_goal(vs, hold_goal_B_, st, goal_args);
          have_goal_args = true;
          use_lyapunov = true;
        } else {
          mu = stabilize_mu(vs, hold_goal_B_, st, goal_args);
          have_goal_args = true;
        }
      } else {
        // STABILIZE. With a pass policy the target may be a held inertial direction
        // (pass_guidance() replaces vs) or the slew onto a pass (Theorem 2, as REORIENT).
        bool slew = false;
        if (p_.guidance.kind == GuidanceKind::kGroundStation &&
            p_.guidance.policy != PassPolicy::kTrack) {
          st = pass_guidance(s, out.visibility_valid && out.visible, vs);
          PlanPoint pp;
          if (pass_phase_ == PassPhase::kSlew && pass_plan_.evaluate(s.t_s, pp) == Status::kOk) {
            mu = tracking_mu(vs.q_B, vs.q_B_dot, pp.qhat_B, pp.qhat_B_dot, pp.uhat_B,
                             p_.tracking);
            out.plan_active = true;
            out.qhat_B = pp.qhat_B;
            out.time_to_go_s = pass_plan_.t1_s() - s.t_s;
            slew = true;
          }
        }
        if (slew) {
          // Theorem 2 tracking, whatever the stabilization law (as REORIENT).
        } else if (lyapunov) {
          lyapunov_goal_B = stabilize_goal(vs, p_.e_B, st, goal_args);
          have_goal_args = true;
          use_lyapunov = true;
        } else {
          mu = stabilize_mu(vs, p_.e_B, st, goal_args);
          have_goal_args = true;
        }
      }
      if (use_lyapunov) {
        // mu_B and u_B are not part of this law: reported as zero.
        torque = J_is_diagonal_
                     ? lyapunov_pointing_torque(J_diag_B_, s.omega_BI_B, vs, lyapunov_goal_B,
                                                p_.stabilization, p_.spin_damping_per_s)
                     : lyapunov_pointing_torque(p_.J_B, s.omega_BI_B, vs, lyapunov_goal_B,
                                                p_.stabilization, p_.spin_damping_per_s);
      } else {
        // Spin damping (off by default, as the paper): removes the inertial spin q_Bᵀω_B^BI,
        // not the spin relative to the guidance frame (limits.hpp, docs/errata.md).
        const Vec3 spin = spin_damping_acceleration(vs, s.omega_BI_B, p_.spin_damping_per_s);
        torque = J_is_diagonal_ ? torque_for(J_diag_B_, s.omega_BI_B, vs, mu, spin)
                                : torque_for(p_.J_B, s.omega_BI_B, vs, mu, spin);
      }
      have_hold_torque_ = all_finite(torque);
      hold_torque_B_Nm_ = have_hold_torque_ ? torque : Vec3::Zero();
      out.mu_B = mu;
      if (!use_lyapunov) {
        out.u_B = virtual_control(vs.q_B, mu);  // the Lyapunov law has none: zero
      }
      break;
    }
  }

  if (pointing_ok) {
    out.pointing_valid = true;
    out.q_B = vs.q_B;
    out.q_B_dot = vs.q_B_dot;
    out.psi_rad = angle_between(have_goal_args ? goal_args : angle_args(vs.q_B, goal_B));
    out.range_m = range_m;
  }
  if (!all_finite(torque)) {
    torque = Vec3::Zero();
    st = Status::kNonFinite;
  }
  out.torque_unlimited_B_Nm = torque;
  bool saturated = false;
  out.torque_B_Nm = saturate_direction_preserving(torque, p_.torque_limit_B_Nm, saturated);
  out.saturated = saturated;
  if (saturated) {
    ++counters_.saturated_steps;
  }
  out.mode = active_;
  out.pass_phase = pass_phase_;
  out.status = st;
  return st;
}

Status Controller::pass_guidance(const Sanitized& s, bool visible, VectorState& vs) noexcept {
  Status st = Status::kOk;
  const double t = s.t_s;
  const GuidanceParams& g = p_.guidance;
  const Vec3 los_I = to_ref(s.lambda_IB, vs.q_B);  // spacecraft → station, inertial axes
  if (!have_hold_q_I_) {
    hold_q_I_ = los_I;  // nothing configured: the first line of sight
    have_hold_q_I_ = true;
  }
  PassPhase next = PassPhase::kHold;
  if (visible) {
    if (!in_pass_ && !slew_for_aos_) {
      ++counters_.pass_late_acquisitions;  // entered without a slew onto it
    }
    in_pass_ = true;
    slew_for_aos_ = false;
    pass_plan_.clear();
    hold_q_I_ = los_I;  // the last line of sight, held after LOS
    next = PassPhase::kTrack;
  } else {
    in_pass_ = false;
    if (slew_for_aos_ && t < slew_aos_s_ + g.aos_grace_s) {
      // On the way onto the pass, or on the station waiting for the AOS it predicted.
      next = pass_plan_.valid() && t < pass_plan_.t1_s() ? PassPhase::kSlew : PassPhase::kTrack;
    } else {
      slew_for_aos_ = false;
      pass_plan_.clear();
      const PassPrediction& pr = predictor_.latest();
      if (g.policy == PassPolicy::kPreposition && pr.valid && pr.aos_found && pr.aos_s > t) {
        const double to_go = pr.aos_s - t;
        if (to_go > g.preposition_lead_s) {
          hold_q_I_ = pr.los_I_at_aos;
          next = PassPhase::kPreposition;
        } else {
          slew_for_aos_ = true;
          slew_aos_s_ = pr.aos_s;
          next = PassPhase::kTrack;
          // The slew ends aos_margin_s before the AOS: a low pass's elevation crosses the
          // mask at a shallow angle, so its AOS time is the least certain part of the
          // prediction; from t1 the station is tracked.
          const double t1 = pr.aos_s - g.aos_margin_s;
          if (t1 - t >= p_.planner.min_duration_s) {
            BoundaryConditions bc;
            bc.t0_s = t;
            bc.t1_s = t1;
            bc.q_B_t0 = vs.q_B;
            bc.q_B_dot_t0 = vs.q_B_dot;
            bc.q_B_t1 = p_.e_B;
            bc.q_B_dot_t1 = Vec3::Zero();
            st = pass_plan_.build(bc, p_.planner);
            if (st == Status::kOk || st == Status::kPlanRepaired) {
              ++counters_.pass_slews;
              next = PassPhase::kSlew;
            } else {
              ++counters_.pass_slews_refused;  // the station is tracked by Theorem 1 instead
              pass_plan_.clear();
            }
          }
        }
      }
    }
  }
  set_pass_phase(next);
  if (next == PassPhase::kHold || next == PassPhase::kPreposition) {
    GuidanceOutput held;
    inertial_guidance(hold_q_I_, s.lambda_IB, held);
    vector_state_z_spin(held.lambda_RB, s.omega_BI_B, 0.0, held.target, vs);
  }
  return st;
}

Status Controller::request_mode(Mode m) noexcept {
  if (!configured_) {
    return Status::kNotInitialized;
  }
  if (m != Mode::kStandby && m != Mode::kStabilize && m != Mode::kSafe) {
    ++counters_.commands_rejected;
    return Status::kBadMode;  // REORIENT goes through request_reorient()
  }
  commanded_ = m;
  reorient_pending_ = false;
  have_hold_torque_ = false;
  plan_.clear();
  slew_for_aos_ = false;  // a slew onto a pass is decided again from the state then
  pass_plan_.clear();
  if (!is_pointing_mode(m)) {
    fault_safe_ = false;
  }
  if (!fault_safe_) {
    active_ = m;
  }
  ++counters_.commands_accepted;
  return Status::kOk;
}

Status Controller::request_reorient(double t1_s, const Vec3& q_B_t1,
                                    const Vec3& q_B_dot_t1) noexcept {
  if (!configured_) {
    return Status::kNotInitialized;
  }
  Vec3 q1 = q_B_t1;
  Status st = Status::kOk;
  if (!std::isfinite(t1_s) || !all_finite(q_B_dot_t1)) {
    st = Status::kNonFinite;
  } else {
    st = normalize_checked(q1, p_.planner.unit_tol);
  }
  if (st == Status::kOk && !(q_B_dot_t1.norm() <= p_.planner.max_rate)) {
    st = Status::kOutOfRange;
  }
  if (st == Status::kOk && have_last_time_) {
    const double span = t1_s - seconds_from_ns(last_t_ns_);
    if (!(span >= p_.planner.min_duration_s && span <= p_.planner.max_duration_s)) {
      st = Status::kBadTimeSpan;
    }
  }
  if (st != Status::kOk) {
    ++counters_.commands_rejected;
    return st;
  }
  pending_t1_s_ = t1_s;
  pending_q_B_t1_ = q1;
  pending_q_B_dot_t1_ = q_B_dot_t1;
  reorient_pending_ = true;
  plan_.clear();
  hold_goal_B_ = q1;
  commanded_ = Mode::kReorient;
  if (!fault_safe_) {
    active_ = Mode::kReorient;
  }
  ++counters_.commands_accepted;
  return Status::kOk;
}

void Controller::declare_input_loss() noexcept {
  if (!configured_ || !is_pointing_mode(commanded_)) {
    return;
  }
  valid_streak_ = 0;
  invalid_streak_ = p_.invalid_steps_to_safe;
  if (!fault_safe_) {
    fault_safe_ = true;
    active_ = Mode::kSafe;
    have_hold_torque_ = false;
    ++counters_.safe_entries;
  }
}

Status Controller::set_pointing_axis(const Vec3& e_B) noexcept {
  if (!configured_) {
    return Status::kNotInitialized;
  }
  Vec3 e = e_B;
  const Status st = normalize_checked(e, 1e-6);
  if (st != Status::kOk) {
    ++counters_.commands_rejected;
    return st;
  }
  p_.e_B = e;
  escape_latched_ = false;
  ++counters_.commands_accepted;
  return Status::kOk;
}

Status Controller::set_inertial_target(const Vec3& q_I) noexcept {
  if (!configured_) {
    return Status::kNotInitialized;
  }
  if (p_.guidance.kind != GuidanceKind::kInertialDirection) {
    ++counters_.commands_rejected;
    return Status::kBadGuidance;
  }
  Vec3 q = q_I;
  const Status st = normalize_checked(q, 1e-6);
  if (st != Status::kOk) {
    ++counters_.commands_rejected;
    return st;
  }
  p_.guidance.q_I = q;
  escape_latched_ = false;
  ++counters_.commands_accepted;
  return Status::kOk;
}

}  // namespace acs
