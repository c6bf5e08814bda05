// SPDX-License-Identifier: Apache-2.0
// Scenario loader. Every key of a scenario file is one row of kRows below
// (acs/task/config_schema.hpp, shared with the task's loader): section, key, member, type,
// bounds, unit, required, default, description. The file is checked in three passes: the
// schema (unknown sections and keys first: a misspelt key is then reported as such rather
// than as the missing key it should have been), then one reader per table in a fixed order
// (each reads its rows, then checks what the rows cannot say: forms, cross-checks with the
// controller configuration), then the truth model's and the engine's own checks (a dry run).
// A problem throws a Failure internally; load_scenario() turns it into the one-line message.
// Rules: docs/configuration.md; the generated reference: docs/scenario-reference.md.
#define TOML_HEADER_ONLY 1
#define TOML_EXCEPTIONS 0  // parse_result, as the task loader: the same toml++ instantiation
#define TOML_ENABLE_FORMATTERS 0
#include "acs_sim/scenario.hpp"

#include <erfa.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <memory>
#include <optional>
#include <toml++/toml.h>

#include <Eigen/Eigenvalues>

#include "acs/controller.hpp"
#include "acs/task/config_schema_toml.hpp"
#include "acs_sim/inprocess_port.hpp"
#include "acs/task/toml_guard.hpp"

namespace acs::sim {

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kDeg = kPi / 180.0;
constexpr double kTheta0Tol_rad = 1e-9;
// A run has at most this many control steps (one telemetry row each; ~4 GB of CSV).
constexpr double kMaxScenarioSteps = 1e7;

struct Failure {
  std::uint32_t line = 0;
  std::uint32_t column = 0;
  std::string key;
  std::string reason;
  std::string verbatim;  // a complete message from elsewhere (the task loader)
};

std::string fmt_g(double v, int digits = 17) { return config::fmt_num(v, digits); }

[[noreturn]] void fail_at(const toml::source_region& where, const std::string& key,
                          const std::string& reason) {
  Failure f;
  f.line = std::max<std::uint32_t>(where.begin.line, 1);
  f.column = std::max<std::uint32_t>(where.begin.column, 1);
  f.key = key;
  f.reason = reason;
  throw f;
}

void must(const config::Problem& p) {
  if (p.failed) {
    fail_at(p.where, p.key, p.reason);
  }
}

// ---------------------------------------------------------------------------------------------
// What the rows fill: the scenario, plus the values that are converted before they reach it.
struct Input {
  ScenarioSpec spec;
  std::string controller_config;      // as written
  KeplerElements el{};                // [orbit] Keplerian form
  Vec3 r_I_m = Vec3::Zero();          // [orbit] state-vector form
  Vec3 v_I_m_s = Vec3::Zero();
  double theta0_deg = 0.0;            // [earth]
  std::string epoch_utc;              // [earth], a string (a TOML date-time is read apart)
  TimedCommand cmd{};                 // the [[command]] being read
};

using config::Kind;
using config::Need;
using config::Value;
using Row = config::Row<Input>;

constexpr const char* kTargetKinds[] = {"ground_station", "inertial_direction", nullptr};
constexpr TargetSpec::Kind kTargetKindValues[] = {TargetSpec::Kind::kGroundStation,
                                                  TargetSpec::Kind::kInertialDirection};
constexpr const char* kModes[] = {"STANDBY", "STABILIZE", "SAFE", "REORIENT", nullptr};
constexpr TimedCommand::Kind kModeValues[] = {TimedCommand::Kind::kStandby,
                                              TimedCommand::Kind::kStabilize,
                                              TimedCommand::Kind::kSafe,
                                              TimedCommand::Kind::kReorient};

using config::index_of;

#define ACS_REAL(m)                                                           \
  .member = #m, .kind = Kind::kReal,                                          \
  .set = [](Input& in, const Value& v) { in.m = v.x[0]; },                    \
  .get = [](const Input& in, Value& v) { v.x[0] = in.m; v.count = 1; }
#define ACS_DEG(m)                                                            \
  .member = #m " (rad)", .kind = Kind::kReal,                                 \
  .set = [](Input& in, const Value& v) { in.m = v.x[0] * kDeg; },             \
  .get = [](const Input& in, Value& v) { v.x[0] = in.m / kDeg; v.count = 1; }
#define ACS_BOOL(m)                                                           \
  .member = #m, .kind = Kind::kBoolean,                                       \
  .set = [](Input& in, const Value& v) { in.m = v.b; },                       \
  .get = [](const Input& in, Value& v) { v.b = in.m; }
#define ACS_STRING(m)                                                         \
  .member = #m, .kind = Kind::kString,                                        \
  .set = [](Input& in, const Value& v) { in.m = v.s; },                       \
  .get = [](const Input& in, Value& v) { v.s = in.m; }
#define ACS_CHOICE(m, values)                                                 \
  .member = #m, .kind = Kind::kChoice,                                        \
  .set = [](Input& in, const Value& v) { in.m = values[static_cast<std::size_t>(v.choice)]; }, \
  .get = [](const Input& in, Value& v) { v.choice = index_of(values, in.m); }
#define ACS_VEC3(m, k)                                                        \
  .member = #m, .kind = k,                                                    \
  .set = [](Input& in, const Value& v) { in.m = Vec3(v.x[0], v.x[1], v.x[2]); }, \
  .get = [](const Input& in, Value& v) {                                      \
    for (int i = 0; i < 3; ++i) v.x[i] = in.m[i];                             \
    v.count = 3;                                                              \
  }
#define ACS_TIMING(sensor)                                                    \
  {.section = "sensors." #sensor, .key = "rate_hz",                           \
   ACS_REAL(spec.sim.sensors.sensor.timing.rate_hz), .min = 0.0, .max = 1000.0, .unit = "Hz", \
   .need = Need::kOptional,                                                   \
   .doc = "update rate, 0 = every control step; at most 1 kHz (faster hangs the update schedule)"}, \
  {.section = "sensors." #sensor, .key = "latency_s",                         \
   ACS_REAL(spec.sim.sensors.sensor.timing.latency_s), .min = 0.0, .max = 10.0, .unit = "s", \
   .need = Need::kOptional, .doc = "the measurement is of the truth this long ago"}, \
  {.section = "sensors." #sensor, .key = "dropout_probability",               \
   ACS_REAL(spec.sim.sensors.sensor.timing.dropout_probability), .min = 0.0, .max = 1.0, \
   .need = Need::kOptional, .doc = "each update independently invalid with this chance"}

// The whole schema: every key a scenario may hold. Anything else is an error.
const Row kRows[] = {
    // [scenario]
    {.section = "scenario", .key = "name", ACS_STRING(spec.name), .need = Need::kRequired,
     .doc = "1 to 128 of A-Z a-z 0-9 _ - . (names the output directory)"},
    {.section = "scenario", .key = "controller_config", ACS_STRING(controller_config),
     .need = Need::kRequired,
     .doc = "the controller configuration, relative to the scenario file's directory"},
    {.section = "scenario", .key = "duration_s", ACS_REAL(spec.sim.duration_s), .min = 0.0,
     .max = kMaxDurationS, .min_open = true, .unit = "s", .need = Need::kRequired,
     .doc = "simulated time; at least one control period, at most 1e7 of them",
     .dyn_min = [](const Input& in) { return in.spec.sim.control_period_s; },
     .dyn_min_text = "one control period, 1 / executive.rate_hz",
     .dyn_max = [](const Input& in) { return kMaxScenarioSteps * in.spec.sim.control_period_s; },
     .dyn_max_text = "1e7 control periods"},
    {.section = "scenario", .key = "seed", .member = "spec.sim.seed", .kind = Kind::kInteger,
     .set = [](Input& in, const Value& v) { in.spec.sim.seed = static_cast<std::uint64_t>(v.i); },
     .get = [](const Input& in, Value& v) { v.i = static_cast<std::int64_t>(in.spec.sim.seed); },
     .imin = 0, .imax = INT64_MAX, .need = Need::kOptional,
     .doc = "sensor noise generator (--seed overrides)"},
    {.section = "scenario", .key = "psi_threshold_deg", ACS_REAL(spec.sim.psi_threshold_deg),
     .min = 0.0, .max = 180.0, .min_open = true, .unit = "deg", .need = Need::kOptional,
     .doc = "settle threshold of the pointing error"},
    // [initial]
    {.section = "initial", .key = "lambda_IB", .member = "spec.sim.initial.lambda_IB",
     .kind = Kind::kQuat,
     .set = [](Input& in, const Value& v) { in.spec.sim.initial.lambda_IB = Quat(v.x[0], v.x[1], v.x[2], v.x[3]); },
     .get = nullptr, .need = Need::kRequired, .doc = "attitude Λ_IB(t0)"},
    {.section = "initial", .key = "omega_BI_B", ACS_VEC3(spec.sim.initial.omega_BI_B, Kind::kVec3),
     .min = -10.0, .max = 10.0, .unit = "rad/s", .need = Need::kRequired,
     .doc = "body rate ω_B^BI(t0); |ω| <= 10 rad/s"},
    // [orbit]
    {.section = "orbit", .key = "a_m", ACS_REAL(el.a_m), .min = 0.0, .max = 1e9, .min_open = true,
     .unit = "m", .need = Need::kConditional,
     .doc = "semi-major axis (Keplerian form); periapsis above the Earth"},
    {.section = "orbit", .key = "e", ACS_REAL(el.e), .min = 0.0, .max = 1.0, .max_open = true,
     .need = Need::kConditional, .doc = "eccentricity (Keplerian form), elliptic orbits only"},
    {.section = "orbit", .key = "i_rad", ACS_REAL(el.i_rad), .min = 0.0, .max = kPi,
     .unit = "radians", .need = Need::kConditional, .doc = "inclination (Keplerian form)"},
    {.section = "orbit", .key = "raan_rad", ACS_REAL(el.raan_rad), .min = -2 * kPi, .max = 2 * kPi,
     .unit = "radians", .need = Need::kConditional,
     .doc = "right ascension of the ascending node (Keplerian form)"},
    {.section = "orbit", .key = "argp_rad", ACS_REAL(el.argp_rad), .min = -2 * kPi, .max = 2 * kPi,
     .unit = "radians", .need = Need::kConditional, .doc = "argument of periapsis (Keplerian form)"},
    {.section = "orbit", .key = "mean_anomaly_rad", ACS_REAL(el.mean_anomaly_rad), .min = -2 * kPi,
     .max = 2 * kPi, .unit = "radians", .need = Need::kConditional,
     .doc = "mean anomaly at t0 (Keplerian form)"},
    {.section = "orbit", .key = "r_I_m", ACS_VEC3(r_I_m, Kind::kVec3), .min = -1e9, .max = 1e9,
     .unit = "m", .need = Need::kConditional,
     .doc = "position in I (state-vector form); outside the Earth"},
    {.section = "orbit", .key = "v_I_m_s", ACS_VEC3(v_I_m_s, Kind::kVec3), .min = -2e4, .max = 2e4,
     .unit = "m/s", .need = Need::kConditional,
     .doc = "velocity in I (state-vector form); |v| <= 20 km/s"},
    {.section = "orbit", .key = "j2", ACS_BOOL(spec.sim.plant.j2), .need = Need::kOptional,
     .doc = "J2 zonal term in the truth"},
    {.section = "orbit", .key = "mu_m3_s2", ACS_REAL(spec.sim.plant.mu), .min = 1e9, .max = 1e18,
     .unit = "m³/s²", .need = Need::kOptional, .doc = "gravitational parameter of the truth"},
    // [earth]
    {.section = "earth", .key = "theta0_deg", ACS_REAL(theta0_deg), .min = -360.0, .max = 360.0,
     .unit = "deg", .need = Need::kConditional,
     .doc = "Earth rotation angle at t0 (or epoch_utc); must equal the controller's"},
    {.section = "earth", .key = "epoch_utc", .member = "epoch_utc", .kind = Kind::kEpoch,
     .set = [](Input& in, const Value& v) { in.epoch_utc = v.s; }, .need = Need::kConditional,
     .doc = "UTC epoch of t0 (or theta0_deg): ERA by ERFA with dUT1 = 0"},
    // [target]
    {.section = "target", .key = "kind", ACS_CHOICE(spec.sim.target.kind, kTargetKindValues),
     .need = Need::kRequired, .doc = "the truth target", .choices = kTargetKinds},
    {.section = "target", .key = "lat_deg", ACS_DEG(spec.sim.target.lat_rad), .min = -90.0,
     .max = 90.0, .unit = "deg", .need = Need::kConditional,
     .doc = "geodetic latitude, WGS84 (ground_station only, required)"},
    {.section = "target", .key = "lon_deg", ACS_DEG(spec.sim.target.lon_rad), .min = -360.0,
     .max = 360.0, .unit = "deg", .need = Need::kConditional,
     .doc = "longitude (ground_station only, required)"},
    {.section = "target", .key = "height_m", ACS_REAL(spec.sim.target.height_m), .min = -1e4,
     .max = 1e5, .unit = "m", .need = Need::kConditional,
     .doc = "height above the ellipsoid (ground_station only, optional)"},
    {.section = "target", .key = "elevation_mask_deg", ACS_DEG(spec.sim.target.elevation_mask_rad),
     .min = -5.0, .max = 60.0, .unit = "deg", .need = Need::kConditional,
     .doc = "visible at or above this elevation over the station's geodetic horizon: the "
            "summary's passes (ground_station only, optional; 5)"},
    {.section = "target", .key = "q_I", ACS_VEC3(spec.sim.target.q_I, Kind::kUnitVec3),
     .need = Need::kConditional, .doc = "direction in I (inertial_direction only, required)"},
    // [vehicle]
    {.section = "vehicle", .key = "inertia_kg_m2", .member = "spec.sim.plant.J_B",
     .kind = Kind::kInertia,
     .set = [](Input& in, const Value& v) {
       in.spec.sim.plant.J_B << v.x[0], v.x[1], v.x[2], v.x[3], v.x[4], v.x[5], v.x[6], v.x[7], v.x[8];
     },
     .get = nullptr, .min = 1e-4, .max = 1e6, .unit = "kg·m²", .need = Need::kOptional,
     .doc = "truth inertia: symmetric positive definite, triangle inequality",
     .default_text = "the controller's vehicle.inertia_kg_m2"},
    // [[command]]
    {.section = "command", .key = "t_s", ACS_REAL(cmd.t_s), .min = 0.0, .max = kMaxDurationS,
     .unit = "s", .need = Need::kRequired,
     .doc = "sent before the first control step at or after t_s; commands in time order"},
    {.section = "command", .key = "mode", ACS_CHOICE(cmd.kind, kModeValues), .need = Need::kRequired,
     .doc = "the commanded mode", .choices = kModes},
    {.section = "command", .key = "t1_s", ACS_REAL(cmd.t1_s), .min = 0.0, .max = kMaxDurationS,
     .unit = "s", .need = Need::kConditional,
     .doc = "REORIENT only (required): terminal time, absolute, after t_s"},
    {.section = "command", .key = "q_B_t1", ACS_VEC3(cmd.q_B_t1, Kind::kUnitVec3),
     .need = Need::kConditional, .doc = "REORIENT only (required): terminal direction in B"},
    {.section = "command", .key = "q_B_dot_t1", ACS_VEC3(cmd.q_B_dot_t1, Kind::kVec3), .min = -100.0,
     .max = 100.0, .unit = "1/s", .need = Need::kConditional,
     .doc = "REORIENT only (optional, 0): terminal rate of q_B"},
    // [sensors.*]
    ACS_TIMING(gyro),
    {.section = "sensors.gyro", .key = "noise_sigma_rad_s",
     ACS_REAL(spec.sim.sensors.gyro.noise_sigma_rad_s), .min = 0.0, .max = 1.0, .unit = "rad/s",
     .need = Need::kOptional, .doc = "white noise per axis, per measurement"},
    {.section = "sensors.gyro", .key = "bias_rad_s",
     ACS_VEC3(spec.sim.sensors.gyro.bias_rad_s, Kind::kVec3), .min = -1.0, .max = 1.0,
     .unit = "rad/s", .need = Need::kOptional, .doc = "initial bias"},
    {.section = "sensors.gyro", .key = "bias_walk_sigma_rad_s_sqrt_s",
     ACS_REAL(spec.sim.sensors.gyro.bias_walk_sigma_rad_s_sqrt_s), .min = 0.0, .max = 1.0,
     .unit = "rad/s/√s", .need = Need::kOptional, .doc = "bias random walk"},
    {.section = "sensors.gyro", .key = "quantization_rad_s",
     ACS_REAL(spec.sim.sensors.gyro.quantization_rad_s), .min = 0.0, .max = 1.0,
     .unit = "rad/s", .need = Need::kOptional, .doc = "quantization step, 0 = none"},
    ACS_TIMING(star_tracker),
    {.section = "sensors.star_tracker", .key = "noise_sigma_rad",
     ACS_VEC3(spec.sim.sensors.star_tracker.noise_sigma_rad, Kind::kRealOrVec3), .min = 0.0,
     .max = kPi, .unit = "rad", .need = Need::kOptional,
     .doc = "attitude noise about each body axis (a number: every axis)"},
    {.section = "sensors.star_tracker", .key = "time_tagged",
     ACS_BOOL(spec.sim.sensors.star_tracker.time_tagged), .need = Need::kOptional,
     .doc = "the sample carries the attitude's measurement time (SENSOR_ATTITUDE_TIME): the "
            "controller propagates it to the sample time; false: taken as current"},
    ACS_TIMING(direction),
    {.section = "sensors.direction", .key = "noise_sigma_rad",
     ACS_REAL(spec.sim.sensors.direction.noise_sigma_rad), .min = 0.0, .max = kPi, .unit = "rad",
     .need = Need::kOptional, .doc = "direction noise"},
    {.section = "sensors.direction", .key = "boresight_B",
     ACS_VEC3(spec.sim.sensors.direction.boresight_B, Kind::kUnitVec3), .need = Need::kOptional,
     .doc = "boresight in B"},
    {.section = "sensors.direction", .key = "fov_half_angle_rad",
     ACS_REAL(spec.sim.sensors.direction.fov_half_angle_rad), .min = 0.0, .max = 2 * kPi,
     .unit = "rad", .need = Need::kOptional, .doc = "field of view half angle; above π: unlimited"},
    ACS_TIMING(navigation),
    {.section = "sensors.navigation", .key = "position_sigma_m",
     ACS_REAL(spec.sim.sensors.navigation.position_sigma_m), .min = 0.0, .max = 1e5, .unit = "m",
     .need = Need::kOptional, .doc = "position noise per axis"},
    {.section = "sensors.navigation", .key = "velocity_sigma_m_s",
     ACS_REAL(spec.sim.sensors.navigation.velocity_sigma_m_s), .min = 0.0, .max = 1e3,
     .unit = "m/s", .need = Need::kOptional, .doc = "velocity noise per axis"},
    {.section = "sensors.navigation", .key = "time_tagged",
     ACS_BOOL(spec.sim.sensors.navigation.time_tagged), .need = Need::kOptional,
     .doc = "the sample carries the fix's time (SENSOR_NAV_TIME): the controller propagates "
            "it to the sample time; false: taken as current"},
    // [actuator]
    {.section = "actuator", .key = "torque_limit_Nm",
     ACS_VEC3(spec.sim.actuator.torque_limit_Nm, Kind::kRealOrVec3), .min = 0.0, .max = 1e4,
     .min_open = true, .unit = "N·m", .need = Need::kOptional,
     .doc = "per-axis limit, clipped (a number: every axis)"},
    {.section = "actuator", .key = "lag_time_constant_s",
     ACS_REAL(spec.sim.actuator.lag_time_constant_s), .min = 0.0, .max = 100.0, .unit = "s",
     .need = Need::kOptional, .doc = "first-order lag, 0 = none"},
    {.section = "actuator", .key = "command_timeout_s",
     ACS_REAL(spec.sim.actuator.command_timeout_s), .min = 0.0, .max = 3600.0, .min_open = true,
     .unit = "s", .need = Need::kOptional, .doc = "no command for this long: torque 0"},
    // [integrator]
    {.section = "integrator", .key = "abs_tol", ACS_REAL(spec.sim.plant.abs_tol), .min = 1e-15,
     .max = 1e-3, .need = Need::kOptional,
     .doc = "odeint absolute tolerance (smaller stalls the step control)"},
    {.section = "integrator", .key = "rel_tol", ACS_REAL(spec.sim.plant.rel_tol), .min = 1e-14,
     .max = 1e-3, .need = Need::kOptional,
     .doc = "odeint relative tolerance (above the double precision's 2.2e-16)"},
    {.section = "integrator", .key = "max_step_s", ACS_REAL(spec.sim.plant.max_step_s),
     .min = 1e-3, .max = 100.0, .unit = "s", .need = Need::kOptional,
     .doc = "largest internal step (smaller makes a run never end)"},
};
constexpr std::size_t kRowCount = sizeof kRows / sizeof kRows[0];

#undef ACS_REAL
#undef ACS_DEG
#undef ACS_BOOL
#undef ACS_STRING
#undef ACS_CHOICE
#undef ACS_VEC3
#undef ACS_TIMING

// The tables: every one a row of kRows names, whether it is required, and how it is written.
struct TableInfo {
  const char* path;
  bool required;
  const char* doc;
};
constexpr TableInfo kTables[] = {
    {"scenario", true, "[scenario]"},
    {"initial", true, "[initial]"},
    {"orbit", true, "[orbit]: the Keplerian elements or the state vector"},
    {"earth", false, "[earth] (optional; without it the controller's guidance.theta0_deg)"},
    {"target", true, "[target]"},
    {"vehicle", false, "[vehicle] (optional)"},
    {"command", false, "[[command]] (optional, any number, in time order)"},
    {"sensors", false, "[sensors] holds only the sensor tables"},
    {"sensors.gyro", false, "[sensors.gyro] (optional; ideal by default)"},
    {"sensors.star_tracker", false, "[sensors.star_tracker] (optional; ideal by default)"},
    {"sensors.direction", false, "[sensors.direction] (optional; ideal by default)"},
    {"sensors.navigation", false, "[sensors.navigation] (optional; ideal by default)"},
    {"actuator", false, "[actuator] (optional)"},
    {"integrator", false, "[integrator] (optional)"},
};

const TableInfo* find_table(std::string_view path) {
  for (const TableInfo& t : kTables) {
    if (path == t.path) return &t;
  }
  return nullptr;
}

void check_keys(const toml::table& t, const char* section, const std::string& path) {
  config::Problem p;
  config::check_keys(t, section, path, kRows, kRowCount, p);
  must(p);
}

void check_schema(const toml::table& root) {
  for (const auto& [key, node] : root) {
    const std::string name(key.str());
    const TableInfo* s = find_table(name);
    if (s == nullptr || name.find('.') != std::string::npos) {
      if (node.is_table() || node.is_array_of_tables()) {
        std::string known;
        for (const TableInfo& t : kTables) {
          if (std::strchr(t.path, '.') == nullptr) {
            known += (known.empty() ? "" : ", ") + std::string(t.path);
          }
        }
        fail_at(node.source(), name, "unknown section (known: " + known + ")");
      }
      fail_at(node.source(), name, "unknown top-level key (every key belongs to a [section])");
    }
    if (name == "command") {
      if (!node.is_array_of_tables()) {
        fail_at(node.source(), name, "must be an array of tables, written [[command]]");
      }
      std::size_t i = 0;
      for (const toml::node& e : *node.as_array()) {
        check_keys(*e.as_table(), "command", "command[" + std::to_string(i++) + "]");
      }
      continue;
    }
    const toml::table* t = node.as_table();
    if (t == nullptr) {
      fail_at(node.source(), name, "must be a table, written [" + name + "]");
    }
    if (name == "sensors") {
      for (const auto& [sub, subnode] : *t) {
        const std::string sub_path = name + "." + std::string(sub.str());
        if (find_table(sub_path) == nullptr) {
          fail_at(subnode.source(), sub_path,
                  subnode.is_table() ? "unknown section (known: [sensors.gyro], "
                                       "[sensors.star_tracker], [sensors.direction], "
                                       "[sensors.navigation])"
                                     : "unknown key ([sensors] holds only the sensor tables)");
        }
        if (!subnode.is_table()) {
          fail_at(subnode.source(), sub_path, "must be a table, written [" + sub_path + "]");
        }
        check_keys(*subnode.as_table(), sub_path.c_str(), sub_path);
      }
      continue;
    }
    check_keys(*t, name.c_str(), name);
  }
  for (const TableInfo& s : kTables) {
    if (s.required && !root.contains(s.path)) {
      fail_at(root.source(), s.path, std::string("missing required section [") + s.path + "]");
    }
  }
}

// ---------------------------------------------------------------------------------------------
// One table of the file, with its dotted path for messages.
class Table {
 public:
  Table(const toml::table* t, const char* section, std::string path,
        const toml::source_region& fallback)
      : t_(t), section_(section), path_(std::move(path)), fallback_(fallback) {}

  bool present() const { return t_ != nullptr; }
  bool has(const char* key) const { return t_ != nullptr && t_->contains(key); }
  const toml::node* node(const char* key) const { return t_ == nullptr ? nullptr : t_->get(key); }
  std::string name(const char* key) const { return path_ + "." + key; }
  const std::string& path() const { return path_; }
  const toml::source_region& where() const { return t_ != nullptr ? t_->source() : fallback_; }
  const toml::source_region& where(const char* key) const {
    const toml::node* n = node(key);
    return n != nullptr ? n->source() : where();
  }
  [[noreturn]] void fail(const char* key, const std::string& reason) const {
    fail_at(where(key), name(key), reason);
  }
  void require(const char* key, const std::string& why = "") const {
    if (!has(key)) {
      fail_at(where(), name(key), "missing required key" + why);
    }
  }
  void forbid(const char* key, const std::string& reason) const {
    if (has(key)) {
      fail(key, reason);
    }
  }

  // Every row of this table present in the file, read into `in`.
  void read(Input& in) const {
    config::Problem p;
    config::read_table(t_, section_, path_, kRows, kRowCount, in, fallback_, p);
    must(p);
  }
  // One row only (a key other checks depend on).
  void read(const char* key, Input& in) const {
    for (const Row& r : kRows) {
      if (std::strcmp(r.section, section_) == 0 && std::strcmp(r.key, key) == 0) {
        config::Problem p;
        config::read_table(t_, section_, path_, &r, 1, in, fallback_, p);
        must(p);
      }
    }
  }
  // The bounds relative to other keys (Row::dyn_min, dyn_max).
  void check_relative(const Input& in) const {
    config::Problem p;
    config::check_relative(t_, section_, path_, kRows, kRowCount, in, fallback_, p);
    must(p);
  }

 private:
  const toml::table* t_;
  const char* section_;
  std::string path_;
  const toml::source_region& fallback_;
};

Table table(const toml::table& root, const char* name) {
  return Table(root[name].as_table(), name, name, root.source());
}


// ---------------------------------------------------------------------------------------------
bool parse_iso_utc(std::string_view s, int& y, int& mo, int& d, int& h, int& mi, double& sec,
                   std::string& why) {
  // YYYY-MM-DDTHH:MM:SS[.fff][Z|+00:00|-00:00]
  auto digits = [&](std::size_t pos, std::size_t n, int& out) {
    if (pos + n > s.size()) {
      return false;
    }
    int v = 0;
    for (std::size_t i = pos; i < pos + n; ++i) {
      if (s[i] < '0' || s[i] > '9') {
        return false;
      }
      v = v * 10 + (s[i] - '0');
    }
    out = v;
    return true;
  };
  int isec = 0;
  const bool shape = s.size() >= 19 && digits(0, 4, y) && s[4] == '-' && digits(5, 2, mo) &&
                     s[7] == '-' && digits(8, 2, d) && (s[10] == 'T' || s[10] == 't' || s[10] == ' ') &&
                     digits(11, 2, h) && s[13] == ':' && digits(14, 2, mi) && s[16] == ':' &&
                     digits(17, 2, isec);
  if (!shape) {
    why = "expected an ISO 8601 UTC time \"YYYY-MM-DDTHH:MM:SS[.fff]Z\"";
    return false;
  }
  std::size_t pos = 19;
  double frac = 0.0;
  if (pos < s.size() && s[pos] == '.') {
    double scale = 0.1;
    ++pos;
    const std::size_t start = pos;
    while (pos < s.size() && s[pos] >= '0' && s[pos] <= '9') {
      frac += scale * (s[pos] - '0');
      scale *= 0.1;
      ++pos;
    }
    if (pos == start) {
      why = "expected digits after the decimal point of the seconds";
      return false;
    }
  }
  const std::string_view zone = s.substr(pos);
  if (!(zone.empty() || zone == "Z" || zone == "z" || zone == "+00:00" || zone == "-00:00")) {
    why = "the epoch must be given in UTC (suffix Z or +00:00), got \"" + std::string(zone) + "\"";
    return false;
  }
  sec = isec + frac;
  return true;
}

}  // namespace

bool earth_rotation_angle_utc(std::string_view iso_utc, double& era_rad, std::string& why) {
  int y = 0, mo = 0, d = 0, h = 0, mi = 0;
  double sec = 0.0;
  if (!parse_iso_utc(iso_utc, y, mo, d, h, mi, sec, why)) {
    return false;
  }
  double utc1 = 0.0, utc2 = 0.0;
  const int st = eraDtf2d("UTC", y, mo, d, h, mi, sec, &utc1, &utc2);
  if (st < 0) {
    static const char* const kWhy[] = {"", "bad year", "bad month", "bad day", "bad hour",
                                       "bad minute", "bad second"};
    why = std::string("invalid UTC date/time (ERFA eraDtf2d: ") + kWhy[std::min(-st, 6)] + ")";
    return false;
  }
  if (st == 3 || st == 2) {
    why = "invalid UTC time: the seconds run past the end of that day";
    return false;
  }
  double ut11 = 0.0, ut12 = 0.0;
  // UT1 = UTC + dUT1 with dUT1 = 0 (documented: |dUT1| < 0.9 s).
  if (eraUtcut1(utc1, utc2, 0.0, &ut11, &ut12) < 0) {
    why = "UTC date outside the range ERFA accepts";
    return false;
  }
  era_rad = eraEra00(ut11, ut12);
  return true;
}

const char* command_mode_name(TimedCommand::Kind k) {
  switch (k) {
    case TimedCommand::Kind::kStandby: return "STANDBY";
    case TimedCommand::Kind::kStabilize: return "STABILIZE";
    case TimedCommand::Kind::kSafe: return "SAFE";
    case TimedCommand::Kind::kReorient: return "REORIENT";
  }
  return "?";
}

namespace {

std::string wrap_rad(double a) { return fmt_g(a, 17) + " rad (" + fmt_g(a / kDeg, 17) + " deg)"; }

struct Context {
  const toml::table& root;
  const std::string& source;
  const std::string& base_dir;
  Input in;
  bool own_inertia = false;
};

// [scenario], then the controller configuration it names (the task loader's own messages).
void read_scenario(Context& x) {
  const Table sc = table(x.root, "scenario");
  sc.read(x.in);
  ScenarioSpec& spec = x.in.spec;
  SimulationConfig& c = spec.sim;
  const bool name_ok =
      !spec.name.empty() && spec.name.size() <= 128 && spec.name != "." && spec.name != ".." &&
      std::all_of(spec.name.begin(), spec.name.end(), [](char ch) {
        return (ch >= 'a' && ch <= 'z') || (ch >= 'A' && ch <= 'Z') || (ch >= '0' && ch <= '9') ||
               ch == '_' || ch == '-' || ch == '.';
      });
  if (!name_ok) {
    sc.fail("name", "must be 1 to 128 of the characters A-Z a-z 0-9 _ - . (it names the output "
                    "directory), got \"" + spec.name + "\"");
  }
  c.name = spec.name;
  const std::string& ctrl = x.in.controller_config;
  if (ctrl.empty()) {
    sc.fail("controller_config", "must name a controller configuration file");
  }
  std::filesystem::path cp(ctrl);
  if (cp.is_relative()) {
    cp = std::filesystem::path(x.base_dir.empty() ? "." : x.base_dir) / cp;
  }
  {
    std::error_code ec;
    const std::filesystem::path abs = std::filesystem::absolute(cp, ec);
    spec.controller_config_path = (ec ? cp : abs).lexically_normal().string();
  }
  {
    std::error_code ec;
    if (!std::filesystem::is_regular_file(spec.controller_config_path, ec)) {
      sc.fail("controller_config", "cannot read the controller configuration \"" +
                                       spec.controller_config_path + "\" (" +
                                       (std::filesystem::exists(spec.controller_config_path, ec)
                                            ? "not a regular file"
                                            : "no such file") +
                                       "; a relative path is resolved from the scenario file's "
                                       "directory)");
    }
  }
  acs::task::ConfigError cerr;
  if (!acs::task::load_task_config(spec.controller_config_path.c_str(), spec.task, cerr)) {
    if (cerr.line == 0) {  // no position in the controller file: point at the scenario's key
      sc.fail("controller_config", cerr.message);
    }
    Failure f;
    const toml::source_region& w = sc.where("controller_config");
    f.verbatim = std::string(cerr.message) + "\n" + x.source + ":" +
                 std::to_string(w.begin.line) + ":" + std::to_string(w.begin.column) +
                 ": scenario.controller_config: the controller configuration named here is invalid";
    throw f;
  }
  c.e_B = spec.task.controller.e_B;
  c.control_period_s = 1.0 / spec.task.executive.rate_hz;
  sc.check_relative(x.in);
}

void read_initial(Context& x) {
  const Table in = table(x.root, "initial");
  in.read(x.in);
  PlantState& s = x.in.spec.sim.initial;
  if (s.omega_BI_B.norm() > 10.0) {
    in.fail("omega_BI_B", "|omega| = " + fmt_g(s.omega_BI_B.norm(), 6) +
                              " rad/s is not a plausible spacecraft rate (limit 10 rad/s)");
  }
  s.t_s = 0.0;
}

void read_orbit(Context& x) {
  const Table orb = table(x.root, "orbit");
  SimulationConfig& c = x.in.spec.sim;
  const acs::ControllerParams& cp = x.in.spec.task.controller;
  static const char* const kKepler[] = {"a_m",      "e",        "i_rad",
                                        "raan_rad", "argp_rad", "mean_anomaly_rad"};
  static const char* const kCart[] = {"r_I_m", "v_I_m_s"};
  const char* first_kepler = nullptr;
  const char* first_cart = nullptr;
  for (const char* k : kKepler) {
    first_kepler = first_kepler != nullptr ? first_kepler : (orb.has(k) ? k : nullptr);
  }
  for (const char* k : kCart) {
    first_cart = first_cart != nullptr ? first_cart : (orb.has(k) ? k : nullptr);
  }
  const std::string forms =
      "give either the Keplerian elements (a_m, e, i_rad, raan_rad, argp_rad, "
      "mean_anomaly_rad) or the state vector (r_I_m, v_I_m_s)";
  if (first_kepler != nullptr && first_cart != nullptr) {
    const bool cart_later = orb.where(first_cart).begin > orb.where(first_kepler).begin;
    orb.fail(cart_later ? first_cart : first_kepler, forms + ", not both");
  }
  if (first_kepler == nullptr && first_cart == nullptr) {
    fail_at(orb.where(), "orbit", forms);
  }
  if (first_kepler != nullptr) {
    for (const char* k : kKepler) {
      orb.require(k, " (the Keplerian form needs a_m, e, i_rad, raan_rad, argp_rad, "
                     "mean_anomaly_rad)");
    }
  } else {
    for (const char* k : kCart) {
      orb.require(k, " (the state-vector form needs r_I_m and v_I_m_s)");
    }
  }
  orb.read(x.in);
  const double r_min = c.plant.earth_radius_m;
  if (first_kepler != nullptr) {
    const KeplerElements& el = x.in.el;
    if (el.a_m * (1.0 - el.e) <= r_min) {
      orb.fail("a_m", "the periapsis radius a (1 - e) = " + fmt_g(el.a_m * (1.0 - el.e), 8) +
                          " m is inside the Earth (radius " + fmt_g(r_min, 8) +
                          " m); a_m is in metres");
    }
    kepler_to_cartesian(el, c.plant.mu, c.initial.r_I_m, c.initial.v_I_m_s);
  } else {
    c.initial.r_I_m = x.in.r_I_m;
    c.initial.v_I_m_s = x.in.v_I_m_s;
    if (c.initial.r_I_m.norm() <= r_min) {
      orb.fail("r_I_m", "|r| = " + fmt_g(c.initial.r_I_m.norm(), 8) +
                            " m is inside the Earth (radius " + fmt_g(r_min, 8) + " m)");
    }
    if (c.initial.v_I_m_s.norm() > 2.0e4) {
      orb.fail("v_I_m_s", "|v| = " + fmt_g(c.initial.v_I_m_s.norm(), 8) +
                              " m/s is not an Earth orbit (limit 20 km/s)");
    }
  }
  if (c.plant.mu != cp.guidance.earth.mu_m3_s2) {
    x.in.spec.warnings.push_back("orbit.mu_m3_s2 = " + fmt_g(c.plant.mu) +
                                 " differs from the controller's guidance.earth_mu_m3_s2 = " +
                                 fmt_g(cp.guidance.earth.mu_m3_s2));
  }
  if (c.plant.earth_rate_rad_s != cp.guidance.earth.rate_rad_s) {
    x.in.spec.warnings.push_back("the truth Earth rate " + fmt_g(c.plant.earth_rate_rad_s) +
                                 " rad/s differs from the controller's guidance.earth_rate_rad_s = " +
                                 fmt_g(cp.guidance.earth.rate_rad_s));
  }
}

void read_earth(Context& x) {
  ScenarioSpec& spec = x.in.spec;
  PlantConfig& plant = spec.sim.plant;
  const double ctrl_theta0 = spec.task.controller.guidance.earth.theta0_rad;
  const Table ea = table(x.root, "earth");
  if (!ea.present()) {
    plant.theta0_rad = ctrl_theta0;
    spec.theta0_source = "controller guidance.theta0_deg";
    return;
  }
  const bool th = ea.has("theta0_deg");
  const bool ep = ea.has("epoch_utc");
  if (th && ep) {
    const bool ep_later = ea.where("epoch_utc").begin > ea.where("theta0_deg").begin;
    ea.fail(ep_later ? "epoch_utc" : "theta0_deg", "give either theta0_deg or epoch_utc, not both");
  }
  if (!th && !ep) {
    fail_at(ea.where(), "earth",
            "give theta0_deg or epoch_utc (or leave out [earth] to use the controller's "
            "guidance.theta0_deg)");
  }
  ea.read(x.in);
  const char* key = th ? "theta0_deg" : "epoch_utc";
  if (th) {
    plant.theta0_rad = x.in.theta0_deg * kDeg;
    spec.theta0_source = "scenario earth.theta0_deg";
  } else {
    const toml::node& n = *ea.node("epoch_utc");
    std::string iso = x.in.epoch_utc;
    if (n.is_date_time()) {
      const toml::date_time dt = n.as_date_time()->get();
      if (dt.offset && dt.offset->minutes != 0) {
        ea.fail("epoch_utc", "the epoch must be given in UTC (offset Z)");
      }
      char b[64];
      std::snprintf(b, sizeof b, "%04d-%02d-%02dT%02d:%02d:%02d.%09uZ", int(dt.date.year),
                    int(dt.date.month), int(dt.date.day), int(dt.time.hour),
                    int(dt.time.minute), int(dt.time.second), unsigned(dt.time.nanosecond));
      iso = b;
    }
    double era = 0.0;
    std::string why;
    if (!earth_rotation_angle_utc(iso, era, why)) {
      ea.fail("epoch_utc", why);
    }
    plant.theta0_rad = era;
    spec.theta0_source = "scenario earth.epoch_utc = " + iso;
  }
  const double diff = std::remainder(plant.theta0_rad - ctrl_theta0, 2.0 * kPi);
  if (!(std::fabs(diff) <= kTheta0Tol_rad)) {
    ea.fail(key, "the Earth rotation angle at t0 from the scenario, " +
                     wrap_rad(plant.theta0_rad) +
                     ", disagrees with the controller's guidance.theta0_deg = " +
                     fmt_g(ctrl_theta0 / kDeg) + " deg (" + fmt_g(ctrl_theta0) + " rad) in " +
                     spec.controller_config_path + "; they must agree within 1e-9 rad");
  }
}

void read_target(Context& x) {
  const Table tg = table(x.root, "target");
  ScenarioSpec& spec = x.in.spec;
  TargetSpec& target = spec.sim.target;
  tg.read("kind", x.in);
  const bool station = target.kind == TargetSpec::Kind::kGroundStation;
  if (station) {
    tg.forbid("q_I", "only for kind = \"inertial_direction\"");
    tg.require("lat_deg");
    tg.require("lon_deg");
  } else {
    for (const char* k : {"lat_deg", "lon_deg", "height_m", "elevation_mask_deg"}) {
      tg.forbid(k, "only for kind = \"ground_station\"");
    }
    tg.require("q_I");
  }
  tg.read(x.in);
  const acs::GuidanceParams& g = spec.task.controller.guidance;
  if (station) {
    if (g.kind != acs::GuidanceKind::kGroundStation) {
      spec.warnings.push_back("the truth target is a ground station but the controller's "
                              "guidance.kind is inertial_direction");
    } else if (std::fabs(std::remainder(g.station_lat_rad - target.lat_rad, 2 * kPi)) > 1e-12 ||
               std::fabs(std::remainder(g.station_lon_rad - target.lon_rad, 2 * kPi)) > 1e-12 ||
               std::fabs(g.station_height_m - target.height_m) > 1e-6) {
      spec.warnings.push_back("the truth ground station differs from the controller's "
                              "guidance.station_*");
    }
  } else {
    if (g.kind != acs::GuidanceKind::kInertialDirection) {
      spec.warnings.push_back("the truth target is an inertial direction but the controller's "
                              "guidance.kind is ground_station");
    } else if (std::atan2(g.q_I.cross(target.q_I).norm(), g.q_I.dot(target.q_I)) > 1e-12) {
      spec.warnings.push_back("the truth target.q_I differs from the controller's "
                              "guidance.inertial_target_I");
    }
  }
}

void read_vehicle(Context& x) {
  const Table ve = table(x.root, "vehicle");
  x.own_inertia = ve.has("inertia_kg_m2");
  x.in.spec.sim.plant.J_B = x.in.spec.task.controller.J_B;
  ve.read(x.in);
}

void read_commands(Context& x) {
  SimulationConfig& c = x.in.spec.sim;
  const acs::ControllerParams& cp = x.in.spec.task.controller;
  auto ctl = std::make_unique<acs::Controller>();
  const bool ctl_ok = ctl->configure(cp).status == acs::Status::kOk;
  const toml::array* cmds = x.root["command"].as_array();
  const std::size_t n = cmds == nullptr ? 0 : cmds->size();
  for (std::size_t i = 0; i < n; ++i) {
    const Table cm((*cmds)[i].as_table(), "command", "command[" + std::to_string(i) + "]",
                   x.root.source());
    x.in.cmd = TimedCommand{};
    cm.read("t_s", x.in);
    TimedCommand& tc = x.in.cmd;
    if (!c.commands.empty() && tc.t_s < c.commands.back().t_s) {
      cm.fail("t_s", "commands must be in time order (the previous one is at t = " +
                         fmt_g(c.commands.back().t_s) + " s)");
    }
    cm.read("mode", x.in);
    if (tc.kind != TimedCommand::Kind::kReorient) {
      for (const char* k : {"t1_s", "q_B_t1", "q_B_dot_t1"}) {
        cm.forbid(k, "only for mode = \"REORIENT\"");
      }
    } else {
      cm.require("t1_s");
      cm.read("t1_s", x.in);
      if (tc.t1_s <= tc.t_s) {
        cm.fail("t1_s", "the terminal time must be after the command time t_s = " +
                            fmt_g(tc.t_s) + " s, got " + fmt_g(tc.t1_s));
      }
      const acs::PlannerLimits& pl = cp.planner;
      const double span = tc.t1_s - tc.t_s;
      if (span < pl.min_duration_s || span > pl.max_duration_s) {
        cm.fail("t1_s", "the manoeuvre time t1_s - t_s = " + fmt_g(span) +
                            " s is outside the controller's planner limits [" +
                            fmt_g(pl.min_duration_s) + ", " + fmt_g(pl.max_duration_s) +
                            "] s (planner.min_duration_s, planner.max_duration_s)");
      }
      cm.require("q_B_t1");
    }
    cm.read(x.in);
    if (tc.kind == TimedCommand::Kind::kReorient && ctl_ok) {
      const acs::Status st = ctl->request_reorient(tc.t1_s, tc.q_B_t1, tc.q_B_dot_t1);
      if (st != acs::Status::kOk) {
        std::string hint;
        if (st == acs::Status::kOutOfRange) {
          hint = " (|q_B_dot_t1| = " + fmt_g(tc.q_B_dot_t1.norm(), 6) +
                 " 1/s exceeds the controller's planner.max_rate_per_s = " +
                 fmt_g(cp.planner.max_rate, 6) + ")";
        }
        fail_at(cm.where(), cm.path(),
                std::string("REORIENT rejected by the controller: ") + acs::to_string(st) + hint);
      }
    }
    c.commands.push_back(tc);
  }
}

void read_sensors(Context& x) {
  const toml::table* sensors = x.root["sensors"].as_table();
  for (const char* name : {"gyro", "star_tracker", "direction", "navigation"}) {
    const toml::table* t = sensors == nullptr ? nullptr : (*sensors)[name].as_table();
    const std::string path = std::string("sensors.") + name;
    const TableInfo* info = find_table(path);
    Table(t, info->path, path, x.root.source()).read(x.in);
  }
}

void read_actuator(Context& x) { table(x.root, "actuator").read(x.in); }

void read_integrator(Context& x) { table(x.root, "integrator").read(x.in); }

// The largest angular acceleration the truth can see: the largest torque that reaches it
// (the actuator clips, the controller limits) over the smallest principal moment. Above
// this the error-controlled integrator takes steps so small that a run does not end.
constexpr double kMaxAngularAccel_rad_s2 = 100.0;

// The truth model's and the engine's own checks (a dry run of configure()).
void check_models(Context& x) {
  SimulationConfig& c = x.in.spec.sim;
  {
    const Eigen::SelfAdjointEigenSolver<Mat3> eig(0.5 * (c.plant.J_B + c.plant.J_B.transpose()),
                                                  Eigen::EigenvaluesOnly);
    const double j_min = eig.eigenvalues().minCoeff();
    const double torque =
        c.actuator.torque_limit_Nm.cwiseMin(x.in.spec.task.controller.torque_limit_B_Nm).maxCoeff();
    if (eig.info() == Eigen::Success && j_min > 0.0 &&
        torque / j_min > kMaxAngularAccel_rad_s2) {
      const std::string why =
          "the largest torque reaching the truth, " + fmt_g(torque, 6) +
          " N·m (actuator.torque_limit_Nm and the controller's limits.torque_Nm), over the "
          "smallest principal moment, " + fmt_g(j_min, 6) + " kg·m², is " +
          fmt_g(torque / j_min, 6) + " rad/s², above " + fmt_g(kMaxAngularAccel_rad_s2, 6) +
          " rad/s² (the truth integrator would stall)";
      if (x.own_inertia) {
        table(x.root, "vehicle").fail("inertia_kg_m2", why);
      }
      fail_at(table(x.root, "scenario").where("controller_config"), "scenario.controller_config",
              why);
    }
  }
  {
    Plant plant;
    std::string why;
    if (!plant.configure(c.plant, c.initial, &why)) {
      if (x.own_inertia) {
        table(x.root, "vehicle").fail("inertia_kg_m2", why);
      }
      fail_at(table(x.root, "scenario").where("controller_config"), "scenario.controller_config",
              "the truth model rejects the controller's vehicle.inertia_kg_m2 (used because "
              "[vehicle] gives none): " + why);
    }
  }
  auto port = std::make_unique<InProcessPort>();
  auto sim = std::make_unique<Simulation>();
  std::string why;
  if (!port->configure(x.in.spec.task.controller)) {
    fail_at(table(x.root, "scenario").where("controller_config"), "scenario.controller_config",
            "the controller rejects this configuration");
  }
  if (!sim->configure(c, *port, &why)) {
    Failure f;
    f.verbatim = x.source + ": the simulator rejects this scenario: " + why;
    throw f;
  }
}

void read_all(const toml::table& root, const std::string& source, const std::string& base_dir,
              ScenarioSpec& out) {
  check_schema(root);
  Context x{root, source, base_dir, Input{}};
  x.in.spec.path = source;
  // One reader per table, in this order (a later table may depend on an earlier one).
  read_scenario(x);
  read_initial(x);
  read_orbit(x);
  read_earth(x);
  read_target(x);
  read_vehicle(x);
  read_commands(x);
  read_sensors(x);
  read_actuator(x);
  read_integrator(x);
  check_models(x);
  out = std::move(x.in.spec);
}

}  // namespace

std::string scenario_reference_markdown() {
  std::string s =
      "# Scenario file reference\n\n"
      "Generated from the table in `sim/scenario/src/scenario.cpp` by "
      "`acs_print_reference scenario`; do not edit (the test `scenario_reference_in_sync` "
      "compares it). Rules: [configuration.md](configuration.md); the cross-checks against "
      "the controller configuration: `sim/scenario/README.md`.\n\n"
      "Bounds are inclusive unless marked `>` or `<`; vector bounds apply to every element, "
      "an inertia's to every principal moment. \"conditional\": required or allowed "
      "depending on another key (see the description).\n\n## Tables\n\n";
  for (const TableInfo& t : kTables) {
    s += std::string("- `") + t.path + "`" + (t.required ? " (required): " : ": ") + t.doc + "\n";
  }
  s += "\n## Keys\n\n" + config::markdown_header();
  const Input defaults{};
  config::append_markdown(s, kRows, kRowCount, defaults);
  return s;
}

bool parse_scenario(std::string_view text, const std::string& source_name,
                    const std::string& base_dir, ScenarioSpec& out, std::string& error) {
  acs::task::TomlGuardError bad;
  if (!acs::task::toml_text_is_safe(text, bad)) {  // toml++ 3.3.0 would reach undefined behaviour
    error = source_name + ":" + std::to_string(bad.line) + ":" + std::to_string(bad.column) +
            ": syntax: non-ASCII character outside a string or comment";
    return false;
  }
  toml::parse_result result = toml::parse(text, std::string_view(source_name));
  if (!result) {
    const toml::parse_error& e = result.error();
    error = source_name + ":" + std::to_string(e.source().begin.line) + ":" +
            std::to_string(e.source().begin.column) + ": syntax: " +
            std::string(e.description());
    for (char& ch : error) ch = acs::task::printable(ch);  // one line
    return false;
  }
  try {
    read_all(result.table(), source_name, base_dir, out);
  } catch (const Failure& f) {
    if (!f.verbatim.empty()) {
      error = f.verbatim;  // the task loader's line (already one line), '\n', the scenario's
      for (char& ch : error) ch = ch == '\n' ? ch : acs::task::printable(ch);
    } else {
      error = source_name + ":" + std::to_string(f.line) + ":" + std::to_string(f.column) + ": " +
              f.key + ": " + f.reason;
      for (char& ch : error) ch = acs::task::printable(ch);  // a key may hold escapes
    }
    return false;
  } catch (const std::exception& ex) {  // e.g. kepler_to_cartesian on a value missed above
    error = source_name + ": " + ex.what();
    for (char& ch : error) ch = acs::task::printable(ch);
    return false;
  }
  return true;
}

bool load_scenario(const std::string& path, ScenarioSpec& out, std::string& error) {
  std::string text;
  std::string why;
  // A regular file of at most 4 MiB, checked with fstat before a byte is read (a directory,
  // a FIFO or /dev/zero is refused at once).
  if (!config::read_regular_file(path.c_str(), kMaxScenarioBytes, text, why)) {
    error = path + ": " + why + (why.rfind("cannot open", 0) == 0 ? "" : "; not a scenario file");
    for (char& ch : error) ch = acs::task::printable(ch);
    return false;
  }
  const std::string base = std::filesystem::path(path).parent_path().string();
  return parse_scenario(text, path, base, out, error);
}

}  // namespace acs::sim
