// SPDX-License-Identifier: Apache-2.0
// The controller: the one entry point the ACS task calls each control cycle.
//
// Basilisk-style: a parameter struct, configure() that validates it whole before it is
// activated (cFS-table style: a rejected set leaves the previous one in force), and step()
// that computes. No heap, no exceptions, no OS; every input is validated and the output
// torque is finite and within the per-axis limits for every input.
//
// Modes
//   STANDBY    zero torque.
//   STABILIZE  Theorem 1: point the body axis e_B at the guidance target.
//   REORIENT   Theorem 2: fixed-time manoeuvre to q_B(t1), q̇_B(t1); after t1 hold q_B(t1)
//              with Theorem 1. The plan (and its feed-forward û) is used for sample times
//              t < t1 only; the sample at t1 itself and every later one hold q_B(t1), so no
//              feed-forward is held past t1 (for t1 on the sample grid).
//   SAFE       rate damping M = −k_safe J ω_B^BI when the rate is known, else zero torque.
//              Entered on command, or automatically after `invalid_steps_to_safe`
//              consecutive steps whose inputs the active mode cannot use; left
//              automatically after `valid_steps_to_recover` good steps (to the commanded
//              mode; a manoeuvre whose t1 is still ahead is replanned from the current state,
//              otherwise the controller holds q_B(t1)).
//              Before SAFE latches, a step whose inputs are unusable repeats the last
//              pointing torque (zero-order hold) rather than kick the rate damping in.
#pragma once

#include <cstdint>

#include "acs/guidance.hpp"
#include "acs/pass_predictor.hpp"
#include "acs/quaternion.hpp"
#include "acs/reorientation.hpp"
#include "acs/stabilization.hpp"
#include "acs/status.hpp"
#include "acs/types.hpp"
#include "acs/vector_model.hpp"

namespace acs {

enum class Mode : std::uint8_t { kStandby = 0, kStabilize = 1, kReorient = 2, kSafe = 3 };
inline constexpr std::uint8_t kModeCount = 4;
const char* to_string(Mode m) noexcept;

enum class GuidanceKind : std::uint8_t { kInertialDirection = 0, kGroundStation = 1 };
const char* to_string(GuidanceKind g) noexcept;

// What STABILIZE points at with a ground-station target (docs/passes.md):
//   kTrack        the station at every step, visible or not (the paper's Example 1);
//   kHold         the station while it is visible; outside, the inertial direction of the
//                 last line of sight (before the first pass: GuidanceParams::hold_q_I, or the
//                 line of sight at the first usable step when that is zero);
//   kPreposition  as kHold, but when a pass is predicted (PassPredictor) within the horizon,
//                 the inertial direction the station will have at its AOS; preposition_lead_s
//                 before the AOS a Theorem 2 manoeuvre of the station's direction to e_B with
//                 q̇_B = 0 at t1 = AOS − aos_margin_s, so that the tracking starts on target
//                 and at the line of sight's rate before the AOS (no torque step but the
//                 plan's own end acceleration).
enum class PassPolicy : std::uint8_t { kTrack = 0, kHold = 1, kPreposition = 2 };
const char* to_string(PassPolicy p) noexcept;

// The phase of the pass policy at a step (kTrack for the kTrack policy and inertial targets).
enum class PassPhase : std::uint8_t { kTrack = 0, kHold = 1, kPreposition = 2, kSlew = 3 };
const char* to_string(PassPhase p) noexcept;

// The pointing law of STABILIZE (and of the hold after a manoeuvre's t1): the paper's
// Theorem 1 on the vector-motion model, or the traditional Lyapunov-based law on Euler's
// equations (acs/lyapunov_pointing.hpp), a peer for comparison. Both use `stabilization`.
enum class StabilizationLaw : std::uint8_t { kVectorModel = 0, kLyapunov = 1 };
const char* to_string(StabilizationLaw l) noexcept;

struct GuidanceParams {
  GuidanceKind kind = GuidanceKind::kGroundStation;
  Vec3 q_I = Vec3::UnitX();             // inertial target direction (unit)
  double station_lat_rad = 0.0;         // geodetic latitude, WGS84
  double station_lon_rad = 0.0;
  double station_height_m = 0.0;
  EarthModel earth{};
  double min_range_m = 1000.0;          // closer than this the line of sight is undefined
  // Ground station: visible when the spacecraft's elevation above the station's geodetic
  // horizon is at least this (rad; [−5°, 60°]).
  double elevation_mask_rad = 5.0 * 0.017453292519943295;
  PassPolicy policy = PassPolicy::kTrack;
  Vec3 hold_q_I = Vec3::Zero();         // kHold, kPreposition: held before the first pass
                                        // (unit), or zero: the first line of sight
  double preposition_lead_s = 300.0;    // the slew onto a pass starts this long before its AOS
  double aos_margin_s = 30.0;           // and ends this long before it (then the station is
                                        // tracked): a grazing pass's AOS is uncertain
  double aos_grace_s = 60.0;            // after a slew, the station is tracked this long past
                                        // the predicted AOS while it is not yet seen
  PassPredictorParams prediction{};     // kPreposition
};

struct ControllerParams {
  Mat3 J_B = Mat3::Identity();          // inertia tensor, kg·m², symmetric positive definite
  Vec3 e_B = Vec3::UnitZ();             // the pointed body axis (unit)
  PdGains stabilization{};              // Theorem 1 gains (k1, k2 of the Lyapunov law too)
  StabilizationLaw law = StabilizationLaw::kVectorModel;
  PdGains tracking{};                   // Theorem 2 tracking gains (83)
  Vec3 torque_limit_B_Nm = Vec3::Constant(1.0);  // per axis, > 0
  double spin_damping_per_s = 0.0;      // damping of the inertial spin q_Bᵀω_B^BI; 0 = off (as
                                        // the paper); limits.hpp, docs/errata.md
  double safe_rate_gain_per_s = 0.05;   // SAFE: M = −k J ω
  // The caller's control period (the task sets it from executive.rate_hz): the pass
  // prediction's budget must cover its horizon in time (validate()).
  double control_period_s = 0.1;
  GuidanceParams guidance{};
  PlannerLimits planner{};
  bool use_measured_q_B = false;        // q_B from the direction sensor instead of Λ and guidance
  double unit_renorm_tol = 1e-3;        // | ‖·‖−1 | renormalized up to this, rejected above
  double max_rate_rad_s = 1.0;          // ‖ω_B^BI‖ accepted
  double min_orbit_radius_m = 6.2e6;
  double max_orbit_radius_m = 5.0e7;
  double max_speed_m_s = 2.0e4;
  // A navigation sample flagged invalid (no fix) is bridged for up to this long by
  // extrapolating the last fix with the rotating-frame two-body model (48); 0 = off.
  double nav_hold_s = 2.0;
  // A time-tagged attitude or navigation fix older than this at its sample time is rejected
  // (s; ControllerInputs::attitude_t_ns, nav_t_ns).
  double max_measurement_age_s = 2.0;
  // A step without a valid attitude is bridged for up to this long (s) after the last one by
  // propagating it with the gyro rates (Λ ∘ exp(½ ω Δt) each step); 0 = off.
  double attitude_hold_s = 0.0;
  double antipodal_cone_rad = 0.0872664625997165;  // 5°: escape target used within this cone
  std::uint32_t invalid_steps_to_safe = 5;
  std::uint32_t valid_steps_to_recover = 5;
  Mode initial_mode = Mode::kStabilize;
};

// Result of validate(): the first bad field by name (a static string) and its status.
struct ValidationResult {
  Status status = Status::kOk;
  const char* field = "";
  const char* reason = "";  // a static explanation where the field's own bounds do not say it
};

// Validates the whole parameter set; nothing is changed.
ValidationResult validate(const ControllerParams& p) noexcept;

// The sample time t_ns (integer nanoseconds) in seconds, as one correctly rounded division:
// the instant 1'000'100'000'000 ns becomes the same double as the decimal 1000.1 that a
// command's t1 is written in, so the two compare exactly. (The product t_ns * 1e-9 does not:
// 1e-9 is not a double, and 10^12 · 1e-9 = 1000.0000000000001.) Exact to rounding while t_ns
// is a double, i.e. for |t_ns| <= 2^53 ns (104 days) and for every multiple of 0.1 s up to
// 2^53 · 2^8 · 5^8 ns (73 years); beyond, t_ns is rounded to 53 bits first.
constexpr double seconds_from_ns(std::int64_t t_ns) noexcept {
  return static_cast<double>(t_ns) / 1e9;
}

// One sensor sample, as the task hands it over. Validity flags come from the sensors.
struct ControllerInputs {
  std::int64_t t_ns = 0;                // sample time, ns since the mission epoch
  Vec3 omega_BI_B = Vec3::Zero();       // rad/s
  Quat lambda_IB = Quat::Identity();    // scalar first
  Vec3 q_B_meas = Vec3::UnitX();        // measured target direction in B (unit)
  Vec3 r_G_m = Vec3::Zero();            // navigation position, Greenwich frame
  Vec3 v_G_m_s = Vec3::Zero();          // navigation velocity relative to G, in G
  bool omega_valid = false;
  bool attitude_valid = false;
  bool q_B_valid = false;
  bool nav_valid = false;
  // Measurement times (the task's SENSOR_*_TIME bits). With one, the attitude (by ω_BI_B)
  // and the navigation fix (by the two-body model (48)) are propagated from their own time
  // to t_ns; a time after t_ns or older than max_measurement_age_s is rejected. Without
  // one the value is taken at t_ns.
  bool attitude_time_valid = false;
  std::int64_t attitude_t_ns = 0;
  bool nav_time_valid = false;
  std::int64_t nav_t_ns = 0;
};

struct ControllerOutputs {
  Vec3 torque_B_Nm = Vec3::Zero();      // M_u after limits: finite, |M_i| <= limit_i
  Vec3 torque_unlimited_B_Nm = Vec3::Zero();
  Mode mode = Mode::kStandby;
  Status status = Status::kOk;
  bool saturated = false;
  bool pointing_valid = false;          // psi_rad, q_B, q_B_dot meaningful
  double psi_rad = 0.0;                 // angle between q_B and the pointing goal (eq. 60)
  Vec3 q_B = Vec3::Zero();
  Vec3 q_B_dot = Vec3::Zero();
  Vec3 mu_B = Vec3::Zero();
  Vec3 u_B = Vec3::Zero();
  bool plan_active = false;             // qhat_B meaningful
  Vec3 qhat_B = Vec3::Zero();
  double time_to_go_s = 0.0;            // REORIENT: t1 − t (0 after t1)
  double range_m = 0.0;                 // ground station range
  // Ground station, whenever navigation was usable (whatever the mode): the spacecraft seen
  // from the station (guidance.hpp, StationVisibility).
  bool visibility_valid = false;
  double elevation_rad = 0.0;
  double range_rate_m_s = 0.0;
  bool visible = false;
  // The pass policy (STABILIZE with a ground station) and the last completed pass
  // prediction (kPreposition).
  PassPhase pass_phase = PassPhase::kTrack;
  bool next_aos_valid = false;          // a search found an AOS still ahead
  double next_aos_s = 0.0;              // sample time of the predicted AOS
  double next_los_s = 0.0;              // its LOS (0 when past the search's horizon)
  double next_max_elevation_rad = 0.0;
  std::uint32_t prediction_steps = 0;   // propagation steps the predictor took this step
};

struct ControllerCounters {
  std::uint64_t steps = 0;
  std::uint64_t inputs_rejected = 0;    // steps whose inputs the active mode could not use
  std::uint64_t saturated_steps = 0;
  std::uint64_t safe_entries = 0;       // automatic SAFE entries
  std::uint64_t recoveries = 0;
  std::uint64_t plans_built = 0;
  std::uint64_t plans_repaired = 0;
  std::uint64_t plans_refused = 0;
  std::uint64_t commands_accepted = 0;
  std::uint64_t commands_rejected = 0;
  std::uint64_t antipodal_escapes = 0;  // steps that used the escape target
  std::uint64_t nav_extrapolated = 0;   // steps that used an extrapolated navigation fix
  std::uint64_t attitude_propagated = 0;  // steps that used the gyro-propagated attitude
  std::uint64_t torque_holds = 0;       // unusable steps that repeated the last torque
  std::uint64_t stream_resumes = 0;     // manoeuvres decided again after resume_stream()
  std::uint64_t pass_searches = 0;      // pass predictions completed
  std::uint64_t pass_slews = 0;         // slews onto a pass planned
  std::uint64_t pass_slews_refused = 0; // refused by the planner (the station is tracked)
  std::uint64_t pass_late_acquisitions = 0;  // a pass entered without a slew (tracked at once)
};

class Controller {
 public:
  // Validates and activates a parameter set, and resets the controller state. On error the
  // previous parameters stay in force and the status names the problem (see validate()).
  ValidationResult configure(const ControllerParams& params) noexcept;

  // One control cycle.
  Status step(const ControllerInputs& in, ControllerOutputs& out) noexcept;

  // The sample stream starts again (a new sensor writer, an explicit restart of the stream,
  // or a resynchronization): its clock may start again. Forgets the sample time, the
  // navigation fix, the torque hold and the escape latch; keeps the parameters, the
  // counters and the operator's intent: the commanded mode (STANDBY and SAFE stay), the
  // fault latch (left by the usual recovery rule). A REORIENT whose t1 is ahead on the new
  // stream's clock is replanned at the next step from the state measured there; one whose
  // t1 has passed holds q_B(t1).
  void resume_stream() noexcept;

  // Commands (validated now; REORIENT is planned at the next step from the state measured
  // there, so t0 is that step's time). A rejected command changes nothing.
  Status request_mode(Mode m) noexcept;  // STANDBY, STABILIZE or SAFE
  Status request_reorient(double t1_s, const Vec3& q_B_t1, const Vec3& q_B_dot_t1) noexcept;
  Status set_pointing_axis(const Vec3& e_B) noexcept;
  // The caller (the task) has had no usable sample for its timeout: latch SAFE now, as if
  // invalid_steps_to_safe bad steps had been seen. Recovery is the usual one.
  void declare_input_loss() noexcept;
  Status set_inertial_target(const Vec3& q_I) noexcept;

  Mode mode() const noexcept { return active_; }
  Mode commanded_mode() const noexcept { return commanded_; }
  const ControllerParams& params() const noexcept { return p_; }
  const ControllerCounters& counters() const noexcept { return counters_; }
  const ReorientationPlan& plan() const noexcept { return plan_; }
  bool configured() const noexcept { return configured_; }
  // Station position in G computed at configure() (m).
  const Vec3& station_G_m() const noexcept { return s_G_; }

 private:
  struct Sanitized {
    double t_s = 0.0;
    Vec3 omega_BI_B = Vec3::Zero();
    Quat lambda_IB = Quat::Identity();
    Vec3 q_B_meas = Vec3::UnitX();
    bool omega_ok = false;
    bool attitude_ok = false;
    bool q_B_ok = false;
    bool nav_ok = false;
    bool nav_extrapolated = false;
    bool attitude_propagated = false;
    Vec3 r_G_m = Vec3::Zero();
    Vec3 v_G_m_s = Vec3::Zero();
    double r_G_norm_m = 0.0;            // ‖r_G_m‖ (nav_ok)
    bool nav_propagated = false;        // r_G_m, v_G_m_s brought forward from the fix's time
    Status first_error = Status::kOk;
  };
  // Ground station: the line of sight of a step's navigation, shared by the visibility and
  // the guidance. ok: los_G = r_G − s_G finite with range_m = ‖los_G‖ >= min_range_m.
  struct LineOfSight {
    bool ok = false;
    Vec3 los_G = Vec3::Zero();
    double range_m = 0.0;
  };

  void reset_state() noexcept;
  void apply_stream_resume(double t_s) noexcept;
  // s: freshly constructed (every field at its default).
  void sanitize(const ControllerInputs& in, Sanitized& s) noexcept;
  void line_of_sight(const Sanitized& s, LineOfSight& los) const noexcept;
  Status pointing_state(const Sanitized& s, const LineOfSight& los, VectorState& vs,
                        double& range_m) const noexcept;
  Status start_plan(double t_s, const VectorState& vs) noexcept;
  Vec3 safe_torque(const Sanitized& s) const noexcept;
  // The goal of the stabilization law: goal_B, or the antipodal escape goal near −goal_B.
  // goal_args: angle_args(vs.q_B, goal_B), for the step's psi.
  Vec3 stabilize_goal(const VectorState& vs, const Vec3& goal_B, Status& st,
                      AngleArgs& goal_args) noexcept;
  Vec3 stabilize_mu(const VectorState& vs, const Vec3& goal_B, Status& st,
                    AngleArgs& goal_args) noexcept;
  // The pass policy: the phase of this step and, for kHold/kPreposition, vs replaced by the
  // held inertial direction's state. vs holds the station's state on entry.
  Status pass_guidance(const Sanitized& s, bool visible, VectorState& vs) noexcept;
  void set_pass_phase(PassPhase p) noexcept;
  void clear_pass_state() noexcept;

  ControllerParams p_{};
  Mat3 J_inv_B_ = Mat3::Identity();
  // J_B in principal axes (every off-diagonal element zero): the step's products by J_B
  // through J_diag_B_, without the zeros (the same results).
  bool J_is_diagonal_ = true;
  Diag3 J_diag_B_{Vec3::Ones()};
  Vec3 s_G_ = Vec3::Zero();
  Vec3 up_G_ = Vec3::UnitZ();           // the station's geodetic up
  bool configured_ = false;

  Mode commanded_ = Mode::kStandby;
  Mode active_ = Mode::kStandby;
  bool fault_safe_ = false;
  std::uint32_t invalid_streak_ = 0;
  std::uint32_t valid_streak_ = 0;
  bool have_last_time_ = false;
  std::int64_t last_t_ns_ = 0;
  bool escape_latched_ = false;
  bool have_nav_ = false;               // last valid navigation fix, for nav_hold_s
  double nav_t_s_ = 0.0;
  Vec3 nav_r_G_m_ = Vec3::Zero();
  Vec3 nav_v_G_m_s_ = Vec3::Zero();
  bool have_att_ = false;               // the attitude estimate, for attitude_hold_s
  double att_meas_t_s_ = 0.0;           // the last valid attitude's time
  double att_t_s_ = 0.0;                // the estimate's time
  Quat att_lambda_IB_ = Quat::Identity();
  bool have_hold_torque_ = false;       // last pointing torque, for the zero-order hold
  Vec3 hold_torque_B_Nm_ = Vec3::Zero();
  Vec3 escape_goal_B_ = Vec3::Zero();

  bool reorient_pending_ = false;
  bool resume_pending_ = false;         // resume_stream() with a plan: decide at next step
  double pending_t1_s_ = 0.0;
  Vec3 pending_q_B_t1_ = Vec3::UnitX();
  Vec3 pending_q_B_dot_t1_ = Vec3::Zero();
  ReorientationPlan plan_{};
  Vec3 hold_goal_B_ = Vec3::UnitZ();    // REORIENT after t1

  // Pass policy.
  PassPredictor predictor_{};
  PassPhase pass_phase_ = PassPhase::kTrack;
  bool have_hold_q_I_ = false;
  Vec3 hold_q_I_ = Vec3::UnitX();       // the inertial direction held (kHold, kPreposition)
  bool in_pass_ = false;                // the last usable step saw the station visible
  bool slew_for_aos_ = false;           // a slew was planned for the AOS at slew_aos_s_
  double slew_aos_s_ = 0.0;
  ReorientationPlan pass_plan_{};

  ControllerCounters counters_{};
};

}  // namespace acs
