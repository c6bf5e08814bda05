// SPDX-License-Identifier: Apache-2.0
// Init-time only: toml++ allocates while parsing; nothing here runs in the control loop.
//
// Every key of the file is one row of kRows below (acs/task/config_schema.hpp): section, key,
// member, type, bounds, unit, required, default, description, and the controller's
// validate() field it sets. The rows drive the schema check, the reading, the location of a
// value validate() rejects and the reference (docs/config-reference.md,
// acs_task --print-config-reference). Rules: docs/configuration.md.
#define TOML_HEADER_ONLY 1
#define TOML_EXCEPTIONS 0
#define TOML_ENABLE_FORMATTERS 0
#include "acs/task/config.hpp"
#include "acs/task/toml_guard.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <Eigen/Eigenvalues>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <string_view>
#include <toml++/toml.h>

#include "acs/task/config_schema_toml.hpp"

namespace acs::task {

namespace {

using config::Kind;
using config::Need;
using config::Value;

constexpr double kDeg = 3.14159265358979323846 / 180.0;

constexpr const char* kModes[] = {"STANDBY", "STABILIZE", "SAFE", nullptr};
constexpr Mode kModeValues[] = {Mode::kStandby, Mode::kStabilize, Mode::kSafe};
constexpr const char* kLaws[] = {"vector_model", "lyapunov", nullptr};
constexpr StabilizationLaw kLawValues[] = {StabilizationLaw::kVectorModel,
                                           StabilizationLaw::kLyapunov};
constexpr const char* kKinds[] = {"inertial_direction", "ground_station", nullptr};
constexpr GuidanceKind kKindValues[] = {GuidanceKind::kInertialDirection,
                                        GuidanceKind::kGroundStation};
constexpr const char* kPolicies[] = {"track", "hold", "preposition", nullptr};
constexpr PassPolicy kPolicyValues[] = {PassPolicy::kTrack, PassPolicy::kHold,
                                        PassPolicy::kPreposition};
constexpr const char* kReliabilities[] = {"best_effort", "reliable", nullptr};
constexpr Reliability kReliabilityValues[] = {Reliability::kBestEffort, Reliability::kReliable};

using config::index_of;

// Accessors of one member (m is an expression on TaskConfig c).
#define ACS_REAL(m)                                                          \
  .member = #m, .kind = Kind::kReal,                                         \
  .set = [](TaskConfig& c, const Value& v) { c.m = v.x[0]; },                \
  .get = [](const TaskConfig& c, Value& v) { v.x[0] = c.m; v.count = 1; }
// A value given in degrees, stored in radians.
#define ACS_DEG(m)                                                           \
  .member = #m " (rad)", .kind = Kind::kReal,                                \
  .set = [](TaskConfig& c, const Value& v) { c.m = v.x[0] * kDeg; },         \
  .get = [](const TaskConfig& c, Value& v) { v.x[0] = c.m / kDeg; v.count = 1; }
#define ACS_INT(m, type)                                                     \
  .member = #m, .kind = Kind::kInteger,                                      \
  .set = [](TaskConfig& c, const Value& v) { c.m = static_cast<type>(v.i); }, \
  .get = [](const TaskConfig& c, Value& v) { v.i = static_cast<std::int64_t>(c.m); }
#define ACS_BOOL(m)                                                          \
  .member = #m, .kind = Kind::kBoolean,                                      \
  .set = [](TaskConfig& c, const Value& v) { c.m = v.b; },                   \
  .get = [](const TaskConfig& c, Value& v) { v.b = c.m; }
#define ACS_CHOICE(m, values)                                                \
  .member = #m, .kind = Kind::kChoice,                                       \
  .set = [](TaskConfig& c, const Value& v) { c.m = values[static_cast<std::size_t>(v.choice)]; }, \
  .get = [](const TaskConfig& c, Value& v) { v.choice = index_of(values, c.m); }
#define ACS_VEC3(m, k)                                                       \
  .member = #m, .kind = k,                                                   \
  .set = [](TaskConfig& c, const Value& v) { c.m = Vec3(v.x[0], v.x[1], v.x[2]); }, \
  .get = [](const TaskConfig& c, Value& v) {                                 \
    for (int i = 0; i < 3; ++i) v.x[i] = c.m[i];                             \
    v.count = 3;                                                             \
  }
#define ACS_MAT3(m)                                                          \
  .member = #m, .kind = Kind::kInertia,                                      \
  .set = [](TaskConfig& c, const Value& v) {                                 \
    c.m << v.x[0], v.x[1], v.x[2], v.x[3], v.x[4], v.x[5], v.x[6], v.x[7], v.x[8]; \
  },                                                                         \
  .get = [](const TaskConfig& c, Value& v) {                                 \
    for (int i = 0; i < 9; ++i) v.x[i] = c.m(i / 3, i % 3);                  \
    v.count = 9;                                                             \
  }

double period(const TaskConfig& c) { return 1.0 / c.executive.rate_hz; }

// The whole schema: every key the file may hold. Anything else is an error.
constexpr TaskRow kRows[] = {
    // [executive]
    {.section = "executive", .key = "rate_hz", ACS_REAL(executive.rate_hz), .min = 0.1,
     .max = 1000.0, .unit = "Hz", .need = Need::kRequired,
     .doc = "control rate; within what the executive can schedule (period 1 ms .. 10 s, an int64 of ns)",
     .field = "control_period_s"},
    {.section = "executive", .key = "sample_timeout_s", ACS_REAL(executive.sample_timeout_s),
     .min = 0.002, .max = 3600.0, .unit = "s", .need = Need::kRequired,
     .doc = "no valid sample for this long: SAFE; at least two control periods",
     .dyn_min = [](const TaskConfig& c) { return 2.0 * period(c); },
     .dyn_min_text = "2 / executive.rate_hz"},
    {.section = "executive", .key = "max_sample_age_s", ACS_REAL(executive.max_sample_age_s),
     .min = 0.001, .max = 3600.0, .unit = "s", .need = Need::kRequired,
     .doc = "a sample older than this at its tick is stale; at least one period, at most the timeout",
     .dyn_min = [](const TaskConfig& c) { return period(c); },
     .dyn_min_text = "1 / executive.rate_hz",
     .dyn_max = [](const TaskConfig& c) { return c.executive.sample_timeout_s; },
     .dyn_max_text = "executive.sample_timeout_s"},
    {.section = "executive", .key = "max_clock_ahead_s", ACS_REAL(executive.max_clock_ahead_s),
     .min = 0.001, .max = 60.0, .unit = "s", .need = Need::kOptional,
     .doc = "a sample whose source time is ahead of the reception clock by more is refused"},
    {.section = "executive", .key = "resync_window_s", ACS_REAL(executive.resync_window_s),
     .min = 0.002, .max = 10.0, .unit = "s", .need = Need::kOptional,
     .doc = "a sensor writer refused this long is resynchronized; at least two control periods",
     .dyn_min = [](const TaskConfig& c) { return 2.0 * period(c); },
     .dyn_min_text = "2 / executive.rate_hz"},
    {.section = "executive", .key = "health_every_cycles",
     ACS_INT(executive.health_every_cycles, std::uint32_t), .imin = 1, .imax = 1000000,
     .unit = "cycles", .need = Need::kOptional, .doc = "ControllerHealth every N control cycles"},
    {.section = "executive", .key = "mlockall", ACS_BOOL(executive.mlockall),
     .need = Need::kOptional, .doc = "lock memory where permitted"},
    {.section = "executive", .key = "realtime_priority", ACS_INT(executive.realtime_priority, int),
     .imin = 0, .imax = 99, .need = Need::kOptional,
     .doc = "SCHED_FIFO priority, 0 = normal scheduling"},
    {.section = "executive", .key = "initial_mode", ACS_CHOICE(controller.initial_mode, kModeValues),
     .need = Need::kRequired, .doc = "mode at start (REORIENT is entered by command only)",
     .choices = kModes, .field = "initial_mode"},
    // [vehicle]
    {.section = "vehicle", .key = "inertia_kg_m2", ACS_MAT3(controller.J_B), .min = 1e-4,
     .max = 1e6, .unit = "kg·m²", .need = Need::kRequired,
     .doc = "inertia tensor in B: symmetric positive definite, triangle inequality of the principal moments",
     .field = "J_B"},
    {.section = "vehicle", .key = "pointing_axis_B", ACS_VEC3(controller.e_B, Kind::kUnitVec3),
     .need = Need::kRequired, .doc = "the pointed body axis e_B", .field = "e_B"},
    // [stabilization]
    {.section = "stabilization", .key = "k1", ACS_VEC3(controller.stabilization.k1, Kind::kVec3),
     .min = 0.0, .max = 100.0, .min_open = true, .unit = "1/s²", .need = Need::kRequired,
     .doc = "Theorem 1 position gain per axis; k1·T² <= 0.1 keeps the sampled loop near its design",
     .field = "stabilization.k1",
     .dyn_max = [](const TaskConfig& c) { return 0.1 * c.executive.rate_hz * c.executive.rate_hz; },
     .dyn_max_text = "0.1 · executive.rate_hz²"},
    {.section = "stabilization", .key = "k2", ACS_VEC3(controller.stabilization.k2, Kind::kVec3),
     .min = 0.0, .max = 100.0, .min_open = true, .unit = "1/s", .need = Need::kRequired,
     .doc = "Theorem 1 rate gain per axis; k2·T <= 0.5", .field = "stabilization.k2",
     .dyn_max = [](const TaskConfig& c) { return 0.5 * c.executive.rate_hz; },
     .dyn_max_text = "0.5 · executive.rate_hz"},
    {.section = "stabilization", .key = "law", ACS_CHOICE(controller.law, kLawValues),
     .need = Need::kOptional,
     .doc = "pointing law: the paper's Theorem 1 or the Lyapunov peer on Euler's equations",
     .choices = kLaws, .field = "law"},
    // [tracking]
    {.section = "tracking", .key = "k1", ACS_VEC3(controller.tracking.k1, Kind::kVec3),
     .min = 0.0, .max = 100.0, .min_open = true, .unit = "1/s²", .need = Need::kRequired,
     .doc = "Theorem 2 tracking position gain per axis; k1·T² <= 0.1", .field = "tracking.k1",
     .dyn_max = [](const TaskConfig& c) { return 0.1 * c.executive.rate_hz * c.executive.rate_hz; },
     .dyn_max_text = "0.1 · executive.rate_hz²"},
    {.section = "tracking", .key = "k2", ACS_VEC3(controller.tracking.k2, Kind::kVec3),
     .min = 0.0, .max = 100.0, .min_open = true, .unit = "1/s", .need = Need::kRequired,
     .doc = "Theorem 2 tracking rate gain per axis; k2·T <= 0.5", .field = "tracking.k2",
     .dyn_max = [](const TaskConfig& c) { return 0.5 * c.executive.rate_hz; },
     .dyn_max_text = "0.5 · executive.rate_hz"},
    // [limits]
    {.section = "limits", .key = "torque_Nm", ACS_VEC3(controller.torque_limit_B_Nm, Kind::kVec3),
     .min = 0.0, .max = 1e4, .min_open = true, .unit = "N·m", .need = Need::kRequired,
     .doc = "per-axis torque limit (direction-preserving scaling above it); wheels to large CMGs",
     .field = "torque_limit_B_Nm"},
    {.section = "limits", .key = "spin_damping_per_s", ACS_REAL(controller.spin_damping_per_s),
     .min = 0.0, .max = 100.0, .unit = "1/s", .need = Need::kOptional,
     .doc = "damping of the inertial spin q_B·ω_BI about q_B, 0 = off (as the paper); k·T <= 0.5",
     .field = "spin_damping_per_s",
     .dyn_max = [](const TaskConfig& c) { return 0.5 * c.executive.rate_hz; },
     .dyn_max_text = "0.5 · executive.rate_hz"},
    {.section = "limits", .key = "safe_rate_gain_per_s", ACS_REAL(controller.safe_rate_gain_per_s),
     .min = 0.0, .max = 100.0, .unit = "1/s", .need = Need::kOptional,
     .doc = "SAFE rate damping M = -k J ω; k·T <= 0.5", .field = "safe_rate_gain_per_s",
     .dyn_max = [](const TaskConfig& c) { return 0.5 * c.executive.rate_hz; },
     .dyn_max_text = "0.5 · executive.rate_hz"},
    // [guidance]
    {.section = "guidance", .key = "kind", ACS_CHOICE(controller.guidance.kind, kKindValues),
     .need = Need::kRequired, .doc = "the target: a direction fixed in I or a ground station",
     .choices = kKinds, .field = "guidance.kind"},
    {.section = "guidance", .key = "station_lat_deg", ACS_DEG(controller.guidance.station_lat_rad),
     .min = -90.0, .max = 90.0, .unit = "deg", .need = Need::kConditional,
     .doc = "geodetic latitude, WGS84; required when kind = \"ground_station\"",
     .field = "guidance.station_lat_rad"},
    {.section = "guidance", .key = "station_lon_deg", ACS_DEG(controller.guidance.station_lon_rad),
     .min = -360.0, .max = 360.0, .unit = "deg", .need = Need::kConditional,
     .doc = "longitude; required when kind = \"ground_station\"",
     .field = "guidance.station_lon_rad"},
    {.section = "guidance", .key = "station_height_m", ACS_REAL(controller.guidance.station_height_m),
     .min = -1e4, .max = 1e5, .unit = "m", .need = Need::kOptional,
     .doc = "height above the WGS84 ellipsoid", .field = "guidance.station_height_m"},
    {.section = "guidance", .key = "inertial_target_I",
     ACS_VEC3(controller.guidance.q_I, Kind::kUnitVec3), .need = Need::kConditional,
     .doc = "target direction in I; required when kind = \"inertial_direction\"",
     .field = "guidance.q_I"},
    {.section = "guidance", .key = "earth_mu_m3_s2", ACS_REAL(controller.guidance.earth.mu_m3_s2),
     .min = 1e9, .max = 1e18, .unit = "m³/s²", .need = Need::kOptional,
     .doc = "gravitational parameter (a planet or moon, Ceres to Jupiter)",
     .field = "guidance.earth.mu_m3_s2"},
    {.section = "guidance", .key = "earth_rate_rad_s", ACS_REAL(controller.guidance.earth.rate_rad_s),
     .min = -1e-3, .max = 1e-3, .min_open = true, .max_open = true, .unit = "rad/s",
     .need = Need::kOptional, .doc = "rotation rate of the Earth frame G",
     .field = "guidance.earth.rate_rad_s"},
    {.section = "guidance", .key = "theta0_deg", ACS_DEG(controller.guidance.earth.theta0_rad),
     .min = -360.0, .max = 360.0, .unit = "deg", .need = Need::kOptional,
     .doc = "Earth rotation angle at t = 0 (G = I when 0)", .field = "guidance.earth.theta0_rad"},
    {.section = "guidance", .key = "min_range_m", ACS_REAL(controller.guidance.min_range_m),
     .min = 1.0, .max = 1e5, .unit = "m", .need = Need::kOptional,
     .doc = "closer than this the line of sight is undefined; below any orbit's altitude",
     .field = "guidance.min_range_m"},
    {.section = "guidance", .key = "elevation_mask_deg", ACS_DEG(controller.guidance.elevation_mask_rad),
     .min = -5.0, .max = 60.0, .unit = "deg", .need = Need::kOptional,
     .doc = "ground station: visible at or above this elevation over the local geodetic horizon",
     .field = "guidance.elevation_mask_rad"},
    {.section = "guidance", .key = "policy", ACS_CHOICE(controller.guidance.policy, kPolicyValues),
     .need = Need::kOptional,
     .doc = "ground station: what STABILIZE points at: the station always (track, the paper's), "
            "the last line of sight outside passes (hold), or the next pass's AOS direction with "
            "a slew onto it (preposition); docs/passes.md",
     .choices = kPolicies, .field = "guidance.policy"},
    {.section = "guidance", .key = "hold_initial_I", ACS_VEC3(controller.guidance.hold_q_I, Kind::kUnitVec3),
     .need = Need::kOptional,
     .doc = "hold, preposition: the inertial direction held before the first pass (default: the "
            "line of sight at the first usable sample)",
     .field = "guidance.hold_q_I"},
    {.section = "guidance", .key = "preposition_lead_s", ACS_REAL(controller.guidance.preposition_lead_s),
     .min = 1.0, .max = 3600.0, .unit = "s", .need = Need::kOptional,
     .doc = "preposition: the slew onto a pass (Theorem 2, t1 = AOS) starts this long before the "
            "predicted AOS; at least planner.min_duration_s",
     .field = "guidance.preposition_lead_s"},
    {.section = "guidance", .key = "aos_margin_s", ACS_REAL(controller.guidance.aos_margin_s),
     .min = 0.0, .max = 3600.0, .unit = "s", .need = Need::kOptional,
     .doc = "preposition: the slew onto a pass ends this long before the predicted AOS (then "
            "the station is tracked); at most preposition_lead_s - planner.min_duration_s",
     .field = "guidance.aos_margin_s"},
    {.section = "guidance", .key = "aos_grace_s", ACS_REAL(controller.guidance.aos_grace_s),
     .min = 0.0, .max = 600.0, .unit = "s", .need = Need::kOptional,
     .doc = "after a slew, the station is tracked this long past the predicted AOS while not yet "
            "visible (then hold)",
     .field = "guidance.aos_grace_s"},
    {.section = "guidance", .key = "prediction_horizon_s",
     ACS_REAL(controller.guidance.prediction.horizon_s), .min = 600.0, .max = 86400.0,
     .unit = "s", .need = Need::kOptional,
     .doc = "preposition: how far ahead the pass prediction looks; its budget must cover it "
            "(2 search latencies <= horizon - preposition_lead_s)",
     .field = "guidance.prediction.horizon_s"},
    {.section = "guidance", .key = "prediction_step_s", ACS_REAL(controller.guidance.prediction.step_s),
     .min = 1.0, .max = 120.0, .unit = "s", .need = Need::kOptional,
     .doc = "preposition: the pass prediction's Runge-Kutta step (two-body)",
     .field = "guidance.prediction.step_s"},
    {.section = "guidance", .key = "prediction_steps_per_cycle",
     ACS_INT(controller.guidance.prediction.steps_per_cycle, std::uint32_t), .imin = 1, .imax = 256,
     .unit = "steps", .need = Need::kOptional,
     .doc = "preposition: the prediction's budget, propagation steps per control cycle",
     .field = "guidance.prediction.steps_per_cycle"},
    {.section = "guidance", .key = "use_measured_q_B", ACS_BOOL(controller.use_measured_q_B),
     .need = Need::kOptional, .doc = "q_B from the direction sensor instead of navigation and attitude"},
    // [planner]
    {.section = "planner", .key = "delta_min", ACS_REAL(controller.planner.delta_min), .min = 0.0,
     .max = 1.0, .min_open = true, .max_open = true, .need = Need::kOptional,
     .doc = "smallest |x(t)| accepted; below it a via point", .field = "planner.delta_min"},
    {.section = "planner", .key = "min_duration_s", ACS_REAL(controller.planner.min_duration_s),
     .min = 0.0, .max = 1e7, .min_open = true, .unit = "s", .need = Need::kOptional,
     .doc = "shortest manoeuvre time t1 - t0", .field = "planner.min_duration_s"},
    {.section = "planner", .key = "max_duration_s", ACS_REAL(controller.planner.max_duration_s),
     .min = 0.0, .max = 1e7, .min_open = true, .unit = "s", .need = Need::kOptional,
     .doc = "longest manoeuvre time t1 - t0 (> min_duration_s)",
     .field = "planner.max_duration_s"},
    {.section = "planner", .key = "max_rate_per_s", ACS_REAL(controller.planner.max_rate),
     .min = 0.0, .max = 100.0, .min_open = true, .unit = "1/s", .need = Need::kOptional,
     .doc = "|q_dot| accepted at the boundaries", .field = "planner.max_rate"},
    {.section = "planner", .key = "allow_via_point", ACS_BOOL(controller.planner.allow_via_point),
     .need = Need::kOptional, .doc = "insert a via point when |x(t)| < delta_min"},
    // [validation]
    {.section = "validation", .key = "unit_renorm_tol", ACS_REAL(controller.unit_renorm_tol),
     .min = 0.0, .max = 0.1, .min_open = true, .need = Need::kOptional,
     .doc = "| |v| - 1 | renormalized up to this, rejected above", .field = "unit_renorm_tol"},
    {.section = "validation", .key = "max_rate_rad_s", ACS_REAL(controller.max_rate_rad_s),
     .min = 0.0, .max = 100.0, .min_open = true, .unit = "rad/s", .need = Need::kOptional,
     .doc = "largest |ω| accepted", .field = "max_rate_rad_s"},
    {.section = "validation", .key = "min_orbit_radius_m", ACS_REAL(controller.min_orbit_radius_m),
     .min = 1e6, .max = 1e10, .unit = "m", .need = Need::kOptional,
     .doc = "smallest orbit radius accepted", .field = "min_orbit_radius_m"},
    {.section = "validation", .key = "max_orbit_radius_m", ACS_REAL(controller.max_orbit_radius_m),
     .min = 1e6, .max = 1e10, .unit = "m", .need = Need::kOptional,
     .doc = "largest orbit radius accepted (> min_orbit_radius_m)", .field = "max_orbit_radius_m"},
    {.section = "validation", .key = "max_speed_m_s", ACS_REAL(controller.max_speed_m_s),
     .min = 1.0, .max = 1e5, .unit = "m/s", .need = Need::kOptional,
     .doc = "largest navigation speed accepted", .field = "max_speed_m_s"},
    {.section = "validation", .key = "nav_hold_s", ACS_REAL(controller.nav_hold_s), .min = 0.0,
     .max = 60.0, .unit = "s", .need = Need::kOptional,
     .doc = "a missing navigation fix is bridged this long (two-body extrapolation), 0 = off",
     .field = "nav_hold_s"},
    {.section = "validation", .key = "max_measurement_age_s",
     ACS_REAL(controller.max_measurement_age_s), .min = 0.0, .max = 60.0, .min_open = true,
     .unit = "s", .need = Need::kOptional,
     .doc = "a time-tagged attitude or navigation fix older than this at its sample is rejected",
     .field = "max_measurement_age_s"},
    {.section = "validation", .key = "attitude_hold_s", ACS_REAL(controller.attitude_hold_s),
     .min = 0.0, .max = 10.0, .unit = "s", .need = Need::kOptional,
     .doc = "a missing attitude is bridged this long after the last one by propagating it with "
            "the gyro rates, 0 = off",
     .field = "attitude_hold_s"},
    {.section = "validation", .key = "antipodal_cone_deg", ACS_DEG(controller.antipodal_cone_rad),
     .min = 0.0, .max = 45.0, .unit = "deg", .need = Need::kOptional,
     .doc = "Theorem 1 escape target used within this cone of -e_B", .field = "antipodal_cone_rad"},
    {.section = "validation", .key = "invalid_steps_to_safe",
     ACS_INT(controller.invalid_steps_to_safe, std::uint32_t), .imin = 1, .imax = 1000000,
     .unit = "steps", .need = Need::kOptional,
     .doc = "consecutive unusable samples before SAFE", .field = "invalid_steps_to_safe"},
    {.section = "validation", .key = "valid_steps_to_recover",
     ACS_INT(controller.valid_steps_to_recover, std::uint32_t), .imin = 1, .imax = 1000000,
     .unit = "steps", .need = Need::kOptional,
     .doc = "consecutive good samples to leave an automatic SAFE", .field = "valid_steps_to_recover"},
    // [dds]
    {.section = "dds", .key = "domain_id", ACS_INT(dds.domain_id, std::uint32_t), .imin = 0,
     .imax = 230, .need = Need::kOptional,
     .doc = "DDS domain (overridden by --domain); the security permissions cover 0..230"},
    {.section = "dds", .key = "reliability", ACS_CHOICE(dds.reliability, kReliabilityValues),
     .need = Need::kOptional, .doc = "QoS reliability of every reader and writer",
     .choices = kReliabilities},
    {.section = "dds", .key = "history_depth", ACS_INT(dds.history_depth, std::uint32_t),
     .imin = 1, .imax = 1000, .unit = "samples", .need = Need::kOptional,
     .doc = "KEEP_LAST depth of the readers and writers"},
    {.section = "dds", .key = "deadline_s", ACS_REAL(dds.deadline_s), .min = 0.003, .max = 3600.0,
     .unit = "s", .need = Need::kOptional,
     .doc = "deadline QoS; at least three control periods (shorter wedges Cyclone's event thread)",
     .dyn_min = [](const TaskConfig& c) { return 3.0 * period(c); },
     .dyn_min_text = "3 / executive.rate_hz"},
    {.section = "dds", .key = "liveliness_lease_s", ACS_REAL(dds.liveliness_lease_s),
     .min = 0.003, .max = 3600.0, .unit = "s", .need = Need::kOptional,
     .doc = "automatic liveliness lease; at least three control periods",
     .dyn_min = [](const TaskConfig& c) { return 3.0 * period(c); },
     .dyn_min_text = "3 / executive.rate_hz"},
    {.section = "dds", .key = "shared_memory", ACS_BOOL(dds.shared_memory),
     .need = Need::kOptional,
     .doc = "samples and torques eligible for Cyclone's shared-memory transport (iceoryx): no "
            "deadline QoS on them (deadline_s unused); the Cyclone XML enables the transport, "
            "iox-roudi must run; both sides must agree"},
};
constexpr std::size_t kRowCount = sizeof kRows / sizeof kRows[0];

#undef ACS_REAL
#undef ACS_DEG
#undef ACS_INT
#undef ACS_BOOL
#undef ACS_CHOICE
#undef ACS_VEC3
#undef ACS_MAT3

bool known_section(std::string_view name) {
  for (const TaskRow& r : kRows) {
    if (name == r.section) return true;
  }
  return false;
}

// The sections in table order, each once.
template <class F>
void for_each_section(F&& f) {
  for (std::size_t i = 0; i < kRowCount; ++i) {
    bool first = true;
    for (std::size_t k = 0; k < i; ++k) {
      first = first && std::strcmp(kRows[k].section, kRows[i].section) != 0;
    }
    if (first) f(kRows[i].section);
  }
}

void to_error(const config::Problem& p, const char* source, ConfigError& err) {
  err.line = p.where.begin.line > 0 ? p.where.begin.line : 1;
  err.column = p.where.begin.column > 0 ? p.where.begin.column : 1;
  std::snprintf(err.message, ConfigError::kCapacity, "%s:%u:%u: %s: %s", source, err.line,
                err.column, p.key.c_str(), p.reason.c_str());
}

const toml::source_region& where_of(const toml::table& root, const char* section,
                                    const char* key) {
  const toml::table* t = root[section].as_table();
  const toml::node* n = t == nullptr ? nullptr : t->get(key);
  return n != nullptr ? n->source() : (t != nullptr ? t->source() : root.source());
}

bool read_all(const toml::table& root, const char* source, TaskConfig& out, ConfigError& err,
              detail::Validator validator) {
  config::Problem p;
  // Unknown sections and keys first: a misspelt key is reported as such rather than as the
  // missing key it should have been.
  for (const auto& [name, node] : root) {
    const toml::table* t = node.as_table();
    if (t == nullptr) {
      config::report(p, node.source(), std::string(name.str()),
                     "unknown top-level key (every key belongs to a [section])");
      break;
    }
    if (!known_section(name.str())) {
      std::string known;
      for_each_section([&](const char* s) { known += (known.empty() ? "" : ", ") + std::string(s); });
      config::report(p, node.source(), std::string(name.str()),
                     "unknown section (known: " + known + ")");
      break;
    }
    const std::string section(name.str());
    if (!config::check_keys(*t, section.c_str(), section, kRows, kRowCount, p)) {
      break;
    }
  }
  TaskConfig c;
  for_each_section([&](const char* s) {
    config::read_table(root[s].as_table(), s, s, kRows, kRowCount, c, root.source(), p);
  });
  // Keys required by another key's value.
  if (!p.failed) {
    const GuidanceParams& g = c.controller.guidance;
    const toml::table* gt = root["guidance"].as_table();
    const bool station = g.kind == GuidanceKind::kGroundStation;
    static constexpr const char* kStationKeys[] = {"station_lat_deg", "station_lon_deg"};
    static constexpr const char* kInertialKeys[] = {"inertial_target_I", nullptr};
    for (const char* key : station ? kStationKeys : kInertialKeys) {
      if (key != nullptr && (gt == nullptr || !gt->contains(key))) {
        config::report(p, where_of(root, "guidance", "kind"), std::string("guidance.") + key,
                       std::string("missing: required when kind = \"") +
                           (station ? "ground_station" : "inertial_direction") + "\"");
      }
    }
  }
  // Bounds relative to other keys, reported at the key that the person must change.
  for_each_section([&](const char* s) {
    config::check_relative(root[s].as_table(), s, s, kRows, kRowCount, c, root.source(), p);
  });
  if (p.failed) {
    to_error(p, source, err);
    return false;
  }
  c.controller.control_period_s = period(c);  // derived: the pass prediction's budget check
  const ValidationResult v = validator(c.controller);
  if (v.status != Status::kOk) {
    const char* field = v.field != nullptr ? v.field : "";
    const TaskRow* row = task_config_row_for_field(field);
    if (row == nullptr) {
      // Never blame another key: say that the table lacks the row.
      config::report(p, root.source(), std::string("controller.") + field,
                     std::string("rejected by the controller (") + to_string(v.status) +
                         ", parameter " + field +
                         "), but no configuration key maps this parameter (no row in the "
                         "table of src/task/config.cpp)");
    } else {
      const bool why = v.reason != nullptr && *v.reason != '\0';
      config::report(p, where_of(root, row->section, row->key),
                     config::full_name(row->section, row->key),
                     std::string("rejected by the controller's validate() (") +
                         to_string(v.status) + ", parameter " + field + ")" +
                         (why ? std::string(": ") + v.reason : std::string()));
    }
    to_error(p, source, err);
    return false;
  }
  out = c;
  return true;
}

bool parse_impl(std::string_view text, const char* source_name, TaskConfig& out,
                ConfigError& err, detail::Validator validator) {
  err = ConfigError{};
  TomlGuardError bad;
  if (!toml_text_is_safe(text, bad)) {  // toml++ 3.3.0 would reach undefined behaviour
    err.line = bad.line;
    err.column = bad.column;
    std::snprintf(err.message, ConfigError::kCapacity,
                  "%s:%u:%u: syntax: non-ASCII character outside a string or comment",
                  source_name, err.line, err.column);
    return false;
  }
  toml::parse_result result = toml::parse(text, std::string_view(source_name));
  if (!result) {
    const toml::parse_error& e = result.error();
    err.line = e.source().begin.line;
    err.column = e.source().begin.column;
    const std::string_view d = e.description();
    std::snprintf(err.message, ConfigError::kCapacity, "%s:%u:%u: syntax: %.*s", source_name,
                  err.line, err.column, static_cast<int>(d.size()), d.data());
    make_one_line(err.message);
    return false;
  }
  const bool ok = read_all(result.table(), source_name, out, err, validator);
  if (!ok) {
    make_one_line(err.message);  // a key name may hold escaped control characters
  }
  return ok;
}

}  // namespace

const TaskRow* task_config_rows(std::size_t& count) noexcept {
  count = kRowCount;
  return kRows;
}

const TaskRow* task_config_row_for_field(const char* field) noexcept {
  if (field == nullptr || *field == '\0') {
    return nullptr;
  }
  for (const TaskRow& r : kRows) {
    if (r.field != nullptr && std::strcmp(r.field, field) == 0) {
      return &r;
    }
  }
  return nullptr;
}

std::string config_reference_markdown() {
  std::string s =
      "# ACS task configuration reference\n\n"
      "Generated from the table in `src/task/config.cpp` by `acs_task "
      "--print-config-reference`; do not edit (the test `config_reference_in_sync` compares "
      "it). Rules: [configuration.md](configuration.md).\n\n"
      "Bounds are inclusive unless marked `>` or `<`; vector bounds apply to every element, "
      "an inertia's to every principal moment. A bound written in terms of another key is "
      "checked after every key is read and reported at this key.\n\n";
  s += config::markdown_header();
  config::append_markdown(s, kRows, kRowCount, TaskConfig{});
  return s;
}

bool print_config_reference(std::FILE* out) noexcept {
  const std::string s = config_reference_markdown();
  return std::fwrite(s.data(), 1, s.size(), out) == s.size() && std::fflush(out) == 0;
}

bool parse_task_config(const char* text, std::uint32_t length, const char* source_name,
                       TaskConfig& out, ConfigError& err) noexcept {
  return parse_impl(std::string_view(text, length), source_name, out, err, &validate);
}

namespace detail {
bool parse_task_config_with(const char* text, std::uint32_t length, const char* source_name,
                            TaskConfig& out, ConfigError& err, Validator validator) noexcept {
  return parse_impl(std::string_view(text, length), source_name, out, err, validator);
}
}  // namespace detail

bool load_task_config(const char* path, TaskConfig& out, ConfigError& err) noexcept {
  err = ConfigError{};
  std::string text;
  std::string why;
  if (!config::read_regular_file(path, kMaxConfigBytes, text, why)) {
    std::snprintf(err.message, ConfigError::kCapacity, "%s: %s", path, why.c_str());
    make_one_line(err.message);
    return false;
  }
  return parse_impl(text, path, out, err, &validate);
}

}  // namespace acs::task

namespace acs::config {

// A rigid body's inertia tensor, row-major: symmetric (to 1e-9 of its largest element),
// principal moments within [lo, hi] and satisfying the triangle inequality
// J1 <= J2 + J3 (to 1e-9 of the largest moment). Returns "" or the reason.
std::string inertia_problem(const double m[9], double lo, double hi,
                                   const char* unit) {
  Eigen::Matrix3d j;
  j << m[0], m[1], m[2], m[3], m[4], m[5], m[6], m[7], m[8];
  const double scale = j.cwiseAbs().maxCoeff();
  if (!(scale > 0.0)) {
    return "must be positive definite, got a zero matrix";
  }
  if ((j - j.transpose()).cwiseAbs().maxCoeff() > 1e-9 * scale) {
    return "must be symmetric (J = J^T within 1e-9 of its largest element)";
  }
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(j, Eigen::EigenvaluesOnly);
  if (eig.info() != Eigen::Success) {
    return "its principal moments cannot be computed";
  }
  const Eigen::Vector3d p = eig.eigenvalues();  // ascending
  const std::string moments = "principal moments " + fmt_num(p[0], 6) + ", " +
                              fmt_num(p[1], 6) + ", " + fmt_num(p[2], 6);
  if (!(p[0] > 0.0)) {
    return "must be positive definite, " + moments;
  }
  if (p[0] < lo || p[2] > hi) {
    return "every principal moment must be in [" + fmt_num(lo, 6) + ", " + fmt_num(hi, 6) +
           "] " + unit + ", " + moments;
  }
  if (p[2] > p[0] + p[1] + 1e-9 * p[2]) {
    return "violates the triangle inequality of a rigid body (the largest principal moment " +
           fmt_num(p[2], 6) + " exceeds the sum of the other two, " +
           fmt_num(p[0] + p[1], 6) + ")";
  }
  return "";
}

bool read_regular_file(const char* path, std::size_t max_bytes, std::string& text,
                              std::string& why) {
  const int fd = ::open(path, O_RDONLY | O_NONBLOCK | O_NOCTTY | O_CLOEXEC);
  if (fd < 0) {
    why = std::string("cannot open: ") + std::strerror(errno);
    return false;
  }
  struct stat st {};
  if (::fstat(fd, &st) != 0) {
    why = std::string("cannot stat: ") + std::strerror(errno);
    ::close(fd);
    return false;
  }
  const char* what = nullptr;
  if (S_ISDIR(st.st_mode)) what = "is a directory";
  else if (S_ISFIFO(st.st_mode)) what = "is a FIFO (named pipe)";
  else if (S_ISCHR(st.st_mode)) what = "is a character device";
  else if (S_ISBLK(st.st_mode)) what = "is a block device";
  else if (S_ISSOCK(st.st_mode)) what = "is a socket";
  else if (!S_ISREG(st.st_mode)) what = "is not a regular file";
  if (what != nullptr) {
    why = std::string(what) + ", not a regular file";
    ::close(fd);
    return false;
  }
  if (st.st_size < 0 || static_cast<std::uint64_t>(st.st_size) > max_bytes) {
    why = "is " + fmt_int(static_cast<std::int64_t>(st.st_size)) +
          " bytes, larger than the limit of " + fmt_int(static_cast<std::int64_t>(max_bytes)) +
          " bytes";
    ::close(fd);
    return false;
  }
  // The file is regular: O_NONBLOCK has no effect on it. Read at most max_bytes + 1 (it may
  // grow after fstat).
  text.clear();
  text.reserve(static_cast<std::size_t>(st.st_size));
  char buf[4096];
  for (;;) {
    const ssize_t got = ::read(fd, buf, sizeof buf);
    if (got < 0) {
      if (errno == EINTR) continue;
      why = std::string("read error: ") + std::strerror(errno);
      ::close(fd);
      return false;
    }
    if (got == 0) break;
    text.append(buf, static_cast<std::size_t>(got));
    if (text.size() > max_bytes) {
      why = "grew beyond the limit of " + fmt_int(static_cast<std::int64_t>(max_bytes)) +
            " bytes while being read";
      ::close(fd);
      return false;
    }
  }
  ::close(fd);
  return true;
}

}  // namespace acs::config
