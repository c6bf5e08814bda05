// Init-time only: toml++ allocates while parsing; nothing here runs in the control loop.
#define TOML_HEADER_ONLY 1
#define TOML_EXCEPTIONS 0
#define TOML_ENABLE_FORMATTERS 0
#include "config.hpp"
#include "toml_guard.hpp"

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <string_view>
#include <toml++/toml.h>

namespace acs::task {

namespace {

constexpr double kDeg = 3.14159265358979323846 / 180.0;

struct KeySpec {
  const char* section;
  const char* key;
  bool required;
};

// The whole schema: every key the file may hold. Anything else is an error.
constexpr KeySpec kSchema[] = {
    {"executive", "rate_hz", true},
    {"executive", "sample_timeout_s", true},
    {"executive", "max_sample_age_s", true},
    {"executive", "health_every_cycles", false},
    {"executive", "mlockall", false},
    {"executive", "realtime_priority", false},
    {"executive", "initial_mode", true},
    {"vehicle", "inertia_kg_m2", true},
    {"vehicle", "pointing_axis_B", true},
    {"stabilization", "k1", true},
    {"stabilization", "k2", true},
    {"stabilization", "law", false},
    {"tracking", "k1", true},
    {"tracking", "k2", true},
    {"limits", "torque_Nm", true},
    {"limits", "spin_damping_per_s", false},
    {"limits", "safe_rate_gain_per_s", false},
    {"guidance", "kind", true},
    {"guidance", "station_lat_deg", false},
    {"guidance", "station_lon_deg", false},
    {"guidance", "station_height_m", false},
    {"guidance", "inertial_target_I", false},
    {"guidance", "earth_mu_m3_s2", false},
    {"guidance", "earth_rate_rad_s", false},
    {"guidance", "theta0_deg", false},
    {"guidance", "min_range_m", false},
    {"guidance", "use_measured_q_B", false},
    {"planner", "delta_min", false},
    {"planner", "min_duration_s", false},
    {"planner", "max_duration_s", false},
    {"planner", "max_rate_per_s", false},
    {"planner", "allow_via_point", false},
    {"validation", "unit_renorm_tol", false},
    {"validation", "max_rate_rad_s", false},
    {"validation", "min_orbit_radius_m", false},
    {"validation", "max_orbit_radius_m", false},
    {"validation", "max_speed_m_s", false},
    {"validation", "nav_hold_s", false},
    {"validation", "antipodal_cone_deg", false},
    {"validation", "invalid_steps_to_safe", false},
    {"validation", "valid_steps_to_recover", false},
    {"dds", "domain_id", false},
    {"dds", "reliability", false},
    {"dds", "history_depth", false},
    {"dds", "deadline_s", false},
    {"dds", "liveliness_lease_s", false},
};

class Reader {
 public:
  Reader(const toml::table& root, const char* source, ConfigError& err)
      : root_(root), source_(source), err_(err) {}

  bool failed() const { return failed_; }

  void fail(const toml::source_region& where, const char* key, const char* fmt, double value,
            bool with_value) {
    if (failed_) {
      return;
    }
    failed_ = true;
    err_.line = where.begin.line;
    err_.column = where.begin.column;
    char reason[256];
    if (with_value) {
      std::snprintf(reason, sizeof reason, fmt, value);
    } else {
      std::snprintf(reason, sizeof reason, "%s", fmt);
    }
    std::snprintf(err_.message, ConfigError::kCapacity, "%s:%u:%u: %s: %s", source_,
                  err_.line, err_.column, key, reason);
  }
  void fail(const toml::source_region& where, const char* key, const char* reason) {
    fail(where, key, reason, 0.0, false);
  }

  // Unknown sections and keys, and missing required ones.
  void check_schema() {
    for (const auto& [name, node] : root_) {
      const toml::table* t = node.as_table();
      if (t == nullptr) {
        fail(node.source(), std::string(name.str()).c_str(),
             "unknown top-level key (every key belongs to a [section])");
        return;
      }
      bool known_section = false;
      for (const KeySpec& k : kSchema) {
        known_section = known_section || name.str() == k.section;
      }
      if (!known_section) {
        fail(node.source(), std::string(name.str()).c_str(), "unknown section");
        return;
      }
      for (const auto& [key, value] : *t) {
        bool known = false;
        for (const KeySpec& k : kSchema) {
          known = known || (name.str() == k.section && key.str() == k.key);
        }
        if (!known) {
          const std::string full = std::string(name.str()) + "." + std::string(key.str());
          fail(value.source(), full.c_str(), "unknown key");
          return;
        }
      }
    }
    for (const KeySpec& k : kSchema) {
      if (!k.required) {
        continue;
      }
      const toml::table* t = root_[k.section].as_table();
      if (t == nullptr || !t->contains(k.key)) {
        const std::string full = std::string(k.section) + "." + k.key;
        fail(t != nullptr ? t->source() : root_.source(), full.c_str(), "missing required key");
        return;
      }
    }
  }

  const toml::node* find(const char* section, const char* key) const {
    const toml::table* t = root_[section].as_table();
    return t == nullptr ? nullptr : t->get(key);
  }

  static std::string name(const char* section, const char* key) {
    return std::string(section) + "." + key;
  }

  void number(const char* section, const char* key, double& out) {
    const toml::node* n = find(section, key);
    if (n == nullptr || failed_) {
      return;
    }
    const std::optional<double> v = n->value<double>();
    if (!n->is_number() || !v) {
      fail(n->source(), name(section, key).c_str(), "expected a number");
      return;
    }
    if (!std::isfinite(*v)) {
      fail(n->source(), name(section, key).c_str(), "must be finite, got %g", *v, true);
      return;
    }
    out = *v;
  }

  // A number that must satisfy lo <= v <= hi (open bounds when open_lo/open_hi).
  void number_in(const char* section, const char* key, double& out, double lo, double hi,
                 bool open_lo = false) {
    const toml::node* n = find(section, key);
    double v = out;
    number(section, key, v);
    if (n == nullptr || failed_) {
      return;
    }
    if (v < lo || v > hi || (open_lo && v == lo)) {
      char reason[160];
      std::snprintf(reason, sizeof reason, "%%g is out of range %s%g, %g]", open_lo ? "(" : "[",
                    lo, hi);
      fail(n->source(), name(section, key).c_str(), reason, v, true);
      return;
    }
    out = v;
  }

  void integer_in(const char* section, const char* key, std::int64_t& out, std::int64_t lo,
                  std::int64_t hi) {
    const toml::node* n = find(section, key);
    if (n == nullptr || failed_) {
      return;
    }
    if (!n->is_integer()) {
      fail(n->source(), name(section, key).c_str(), "expected an integer");
      return;
    }
    const std::int64_t v = *n->value<std::int64_t>();
    if (v < lo || v > hi) {
      char reason[160];
      std::snprintf(reason, sizeof reason, "%lld is out of range [%lld, %lld]",
                    static_cast<long long>(v), static_cast<long long>(lo),
                    static_cast<long long>(hi));
      fail(n->source(), name(section, key).c_str(), reason);
      return;
    }
    out = v;
  }

  void boolean(const char* section, const char* key, bool& out) {
    const toml::node* n = find(section, key);
    if (n == nullptr || failed_) {
      return;
    }
    if (!n->is_boolean()) {
      fail(n->source(), name(section, key).c_str(), "expected true or false");
      return;
    }
    out = *n->value<bool>();
  }

  // One of `choices` (static strings); returns its index, or -1 when absent.
  int choice(const char* section, const char* key, const char* const* choices, int count) {
    const toml::node* n = find(section, key);
    if (n == nullptr || failed_) {
      return -1;
    }
    const std::optional<std::string_view> v = n->value<std::string_view>();
    if (!n->is_string() || !v) {
      fail(n->source(), name(section, key).c_str(), "expected a string");
      return -1;
    }
    for (int i = 0; i < count; ++i) {
      if (*v == choices[i]) {
        return i;
      }
    }
    std::string reason = "unknown value \"" + std::string(*v) + "\"; expected one of";
    for (int i = 0; i < count; ++i) {
      reason += std::string(i == 0 ? " " : ", ") + choices[i];
    }
    fail(n->source(), name(section, key).c_str(), reason.c_str());
    return -1;
  }

  bool array_of(const toml::node& n, const char* full, double* out, std::size_t count) {
    const toml::array* a = n.as_array();
    if (a == nullptr || a->size() != count) {
      char reason[96];
      std::snprintf(reason, sizeof reason, "expected an array of %zu numbers", count);
      fail(n.source(), full, reason);
      return false;
    }
    for (std::size_t i = 0; i < count; ++i) {
      const toml::node& e = (*a)[i];
      const std::optional<double> v = e.value<double>();
      if (!e.is_number() || !v || !std::isfinite(*v)) {
        fail(e.source(), full, "every element must be a finite number");
        return false;
      }
      out[i] = *v;
    }
    return true;
  }

  void vec3(const char* section, const char* key, Vec3& out) {
    const toml::node* n = find(section, key);
    if (n == nullptr || failed_) {
      return;
    }
    double v[3];
    if (array_of(*n, name(section, key).c_str(), v, 3)) {
      out = Vec3(v[0], v[1], v[2]);
    }
  }

  // A vector whose every element must be > 0.
  void positive_vec3(const char* section, const char* key, Vec3& out) {
    Vec3 v = out;
    vec3(section, key, v);
    const toml::node* n = find(section, key);
    if (n == nullptr || failed_) {
      return;
    }
    for (int i = 0; i < 3; ++i) {
      if (!(v[i] > 0.0)) {
        fail((*n->as_array())[static_cast<std::size_t>(i)].source(), name(section, key).c_str(),
             "every element must be > 0, got %g", v[i], true);
        return;
      }
    }
    out = v;
  }

  void unit_vec3(const char* section, const char* key, Vec3& out) {
    Vec3 v = out;
    vec3(section, key, v);
    const toml::node* n = find(section, key);
    if (n == nullptr || failed_) {
      return;
    }
    if (std::fabs(v.norm() - 1.0) > 1e-6) {
      fail(n->source(), name(section, key).c_str(),
           "must be a unit vector (|norm - 1| <= 1e-6), norm is %.12g", v.norm(), true);
      return;
    }
    out = v.normalized();
  }

  void mat3(const char* section, const char* key, Mat3& out) {
    const toml::node* n = find(section, key);
    if (n == nullptr || failed_) {
      return;
    }
    const std::string full = name(section, key);
    const toml::array* rows = n->as_array();
    if (rows == nullptr || rows->size() != 3) {
      fail(n->source(), full.c_str(), "expected 3 rows of 3 numbers");
      return;
    }
    Mat3 m;
    for (std::size_t r = 0; r < 3; ++r) {
      double v[3];
      if (!array_of((*rows)[r], full.c_str(), v, 3)) {
        return;
      }
      m.row(static_cast<Eigen::Index>(r)) << v[0], v[1], v[2];
    }
    out = m;
  }

  const toml::source_region& where(const char* section, const char* key) const {
    const toml::node* n = find(section, key);
    if (n != nullptr) {
      return n->source();
    }
    const toml::table* t = root_[section].as_table();
    return t != nullptr ? t->source() : root_.source();
  }

 private:
  const toml::table& root_;
  const char* source_;
  ConfigError& err_;
  bool failed_ = false;
};

// Where in the file a controller parameter named by validate() lives.
struct FieldMap {
  const char* field;
  const char* section;
  const char* key;
};
constexpr FieldMap kFieldMap[] = {
    {"J_B", "vehicle", "inertia_kg_m2"},
    {"e_B", "vehicle", "pointing_axis_B"},
    {"stabilization.k1", "stabilization", "k1"},
    {"stabilization.k2", "stabilization", "k2"},
    {"law", "stabilization", "law"},
    {"tracking.k1", "tracking", "k1"},
    {"tracking.k2", "tracking", "k2"},
    {"torque_limit_B_Nm", "limits", "torque_Nm"},
    {"spin_damping_per_s", "limits", "spin_damping_per_s"},
    {"safe_rate_gain_per_s", "limits", "safe_rate_gain_per_s"},
    {"guidance.q_I", "guidance", "inertial_target_I"},
    {"guidance.station_lat_rad", "guidance", "station_lat_deg"},
    {"guidance.station_lon_rad", "guidance", "station_lon_deg"},
    {"guidance.station_height_m", "guidance", "station_height_m"},
    {"guidance.earth.mu_m3_s2", "guidance", "earth_mu_m3_s2"},
    {"guidance.earth.rate_rad_s", "guidance", "earth_rate_rad_s"},
    {"guidance.earth.theta0_rad", "guidance", "theta0_deg"},
    {"guidance.min_range_m", "guidance", "min_range_m"},
    {"planner.delta_min", "planner", "delta_min"},
    {"planner.min_duration_s", "planner", "min_duration_s"},
    {"planner.max_duration_s", "planner", "max_duration_s"},
    {"planner.max_rate", "planner", "max_rate_per_s"},
    {"unit_renorm_tol", "validation", "unit_renorm_tol"},
    {"max_rate_rad_s", "validation", "max_rate_rad_s"},
    {"min_orbit_radius_m", "validation", "min_orbit_radius_m"},
    {"max_orbit_radius_m", "validation", "max_orbit_radius_m"},
    {"max_speed_m_s", "validation", "max_speed_m_s"},
    {"nav_hold_s", "validation", "nav_hold_s"},
    {"antipodal_cone_rad", "validation", "antipodal_cone_deg"},
    {"invalid_steps_to_safe", "validation", "invalid_steps_to_safe"},
    {"valid_steps_to_recover", "validation", "valid_steps_to_recover"},
    {"initial_mode", "executive", "initial_mode"},
};

bool read_all(const toml::table& root, const char* source, TaskConfig& out, ConfigError& err) {
  Reader r(root, source, err);
  r.check_schema();
  if (r.failed()) {
    return false;
  }
  TaskConfig c;
  ControllerParams& p = c.controller;

  ExecutiveConfig& ex = c.executive;
  r.number_in("executive", "rate_hz", ex.rate_hz, 0.0, 10000.0, true);
  r.number_in("executive", "sample_timeout_s", ex.sample_timeout_s, 0.0, 3600.0, true);
  r.number_in("executive", "max_sample_age_s", ex.max_sample_age_s, 0.0, 3600.0, true);
  std::int64_t n = ex.health_every_cycles;
  r.integer_in("executive", "health_every_cycles", n, 1, 1000000);
  ex.health_every_cycles = static_cast<std::uint32_t>(n);
  r.boolean("executive", "mlockall", ex.mlockall);
  n = ex.realtime_priority;
  r.integer_in("executive", "realtime_priority", n, 0, 99);
  ex.realtime_priority = static_cast<int>(n);
  static constexpr const char* kModes[] = {"STANDBY", "STABILIZE", "SAFE"};
  static constexpr Mode kModeValues[] = {Mode::kStandby, Mode::kStabilize, Mode::kSafe};
  const int mode = r.choice("executive", "initial_mode", kModes, 3);
  if (mode >= 0) {
    p.initial_mode = kModeValues[mode];
  }

  r.mat3("vehicle", "inertia_kg_m2", p.J_B);
  r.unit_vec3("vehicle", "pointing_axis_B", p.e_B);
  r.positive_vec3("stabilization", "k1", p.stabilization.k1);
  r.positive_vec3("stabilization", "k2", p.stabilization.k2);
  static constexpr const char* kLaws[] = {"vector_model", "lyapunov"};
  static constexpr StabilizationLaw kLawValues[] = {StabilizationLaw::kVectorModel,
                                                    StabilizationLaw::kLyapunov};
  const int law = r.choice("stabilization", "law", kLaws, 2);
  if (law >= 0) {
    p.law = kLawValues[law];
  }
  r.positive_vec3("tracking", "k1", p.tracking.k1);
  r.positive_vec3("tracking", "k2", p.tracking.k2);
  r.positive_vec3("limits", "torque_Nm", p.torque_limit_B_Nm);
  r.number_in("limits", "spin_damping_per_s", p.spin_damping_per_s, 0.0, 100.0);
  r.number_in("limits", "safe_rate_gain_per_s", p.safe_rate_gain_per_s, 0.0, 100.0);

  static constexpr const char* kKinds[] = {"inertial_direction", "ground_station"};
  const int kind = r.choice("guidance", "kind", kKinds, 2);
  GuidanceParams& g = p.guidance;
  if (kind >= 0) {
    g.kind = static_cast<GuidanceKind>(kind);
  }
  const bool station = g.kind == GuidanceKind::kGroundStation;
  if (!r.failed() && station) {
    for (const char* key : {"station_lat_deg", "station_lon_deg"}) {
      if (r.find("guidance", key) == nullptr) {
        r.fail(r.where("guidance", "kind"), (std::string("guidance.") + key).c_str(),
               "missing: required when kind = \"ground_station\"");
      }
    }
  }
  if (!r.failed() && !station && r.find("guidance", "inertial_target_I") == nullptr) {
    r.fail(r.where("guidance", "kind"), "guidance.inertial_target_I",
           "missing: required when kind = \"inertial_direction\"");
  }
  double lat_deg = g.station_lat_rad / kDeg;
  double lon_deg = g.station_lon_rad / kDeg;
  r.number_in("guidance", "station_lat_deg", lat_deg, -90.0, 90.0);
  r.number_in("guidance", "station_lon_deg", lon_deg, -360.0, 360.0);
  g.station_lat_rad = lat_deg * kDeg;
  g.station_lon_rad = lon_deg * kDeg;
  r.number_in("guidance", "station_height_m", g.station_height_m, -1.0e4, 1.0e5);
  r.unit_vec3("guidance", "inertial_target_I", g.q_I);
  r.number_in("guidance", "earth_mu_m3_s2", g.earth.mu_m3_s2, 0.0, 1e20, true);
  r.number_in("guidance", "earth_rate_rad_s", g.earth.rate_rad_s, -1e-3, 1e-3);
  double theta0_deg = g.earth.theta0_rad / kDeg;
  r.number("guidance", "theta0_deg", theta0_deg);
  g.earth.theta0_rad = theta0_deg * kDeg;
  r.number_in("guidance", "min_range_m", g.min_range_m, 0.0, 1e9, true);
  r.boolean("guidance", "use_measured_q_B", p.use_measured_q_B);

  PlannerLimits& pl = p.planner;
  r.number_in("planner", "delta_min", pl.delta_min, 0.0, 1.0, true);
  r.number_in("planner", "min_duration_s", pl.min_duration_s, 0.0, 1e7, true);
  r.number_in("planner", "max_duration_s", pl.max_duration_s, 0.0, 1e7, true);
  r.number_in("planner", "max_rate_per_s", pl.max_rate, 0.0, 100.0, true);
  r.boolean("planner", "allow_via_point", pl.allow_via_point);

  r.number_in("validation", "unit_renorm_tol", p.unit_renorm_tol, 0.0, 0.1, true);
  r.number_in("validation", "max_rate_rad_s", p.max_rate_rad_s, 0.0, 100.0, true);
  r.number_in("validation", "min_orbit_radius_m", p.min_orbit_radius_m, 0.0, 1e10, true);
  r.number_in("validation", "max_orbit_radius_m", p.max_orbit_radius_m, 0.0, 1e10, true);
  r.number_in("validation", "max_speed_m_s", p.max_speed_m_s, 0.0, 1e6, true);
  r.number_in("validation", "nav_hold_s", p.nav_hold_s, 0.0, 60.0);
  double cone_deg = p.antipodal_cone_rad / kDeg;
  r.number_in("validation", "antipodal_cone_deg", cone_deg, 0.0, 45.0);
  p.antipodal_cone_rad = cone_deg * kDeg;
  n = p.invalid_steps_to_safe;
  r.integer_in("validation", "invalid_steps_to_safe", n, 1, 1000000);
  p.invalid_steps_to_safe = static_cast<std::uint32_t>(n);
  n = p.valid_steps_to_recover;
  r.integer_in("validation", "valid_steps_to_recover", n, 1, 1000000);
  p.valid_steps_to_recover = static_cast<std::uint32_t>(n);

  DdsConfig& d = c.dds;
  n = d.domain_id;
  r.integer_in("dds", "domain_id", n, 0, 232);
  d.domain_id = static_cast<std::uint32_t>(n);
  static constexpr const char* kRel[] = {"best_effort", "reliable"};
  const int rel = r.choice("dds", "reliability", kRel, 2);
  if (rel >= 0) {
    d.reliability = static_cast<Reliability>(rel);
  }
  n = d.history_depth;
  r.integer_in("dds", "history_depth", n, 1, 1000);
  d.history_depth = static_cast<std::uint32_t>(n);
  // Cyclone 0.10.2 mishandles a deadline of 0: it must be strictly positive.
  r.number_in("dds", "deadline_s", d.deadline_s, 0.0, 3600.0, true);
  r.number_in("dds", "liveliness_lease_s", d.liveliness_lease_s, 0.0, 3600.0, true);
  if (r.failed()) {
    return false;
  }

  // Cross-field checks, reported at the key that the person must change.
  if (ex.max_sample_age_s > ex.sample_timeout_s) {
    r.fail(r.where("executive", "max_sample_age_s"), "executive.max_sample_age_s",
           "must not exceed executive.sample_timeout_s (%g s)", ex.sample_timeout_s, true);
    return false;
  }
  const ValidationResult v = validate(p);
  if (v.status != Status::kOk) {
    const char* section = "executive";
    const char* key = "initial_mode";
    for (const FieldMap& f : kFieldMap) {
      if (std::strcmp(f.field, v.field) == 0) {
        section = f.section;
        key = f.key;
      }
    }
    const char* why = "";
    switch (v.status) {
      case Status::kBadInertia: why = "must be symmetric positive definite, not near singular; "; break;
      case Status::kBadGain: why = "gains must be finite and > 0; "; break;
      case Status::kBadLimit: why = "outside its allowed range; "; break;
      case Status::kNotUnit: why = "must be a unit vector; "; break;
      case Status::kBadMode:
        why = std::strcmp(v.field, "law") == 0 ? "unknown law; " : "REORIENT is entered by command only; ";
        break;
      default: break;
    }
    const std::string reason = std::string(why) + "rejected by the controller (" +
                               to_string(v.status) + ", parameter " + v.field + ")";
    r.fail(r.where(section, key), Reader::name(section, key).c_str(), reason.c_str());
    return false;
  }
  out = c;
  return true;
}

bool parse_impl(std::string_view text, const char* source_name, TaskConfig& out,
                ConfigError& err) {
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
  const bool ok = read_all(result.table(), source_name, out, err);
  if (!ok) {
    make_one_line(err.message);  // a key name may hold escaped control characters
  }
  return ok;
}

}  // namespace

bool parse_task_config(const char* text, std::uint32_t length, const char* source_name,
                       TaskConfig& out, ConfigError& err) noexcept {
  return parse_impl(std::string_view(text, length), source_name, out, err);
}

bool load_task_config(const char* path, TaskConfig& out, ConfigError& err) noexcept {
  err = ConfigError{};
  std::FILE* f = std::fopen(path, "rb");
  if (f == nullptr) {
    std::snprintf(err.message, ConfigError::kCapacity, "%s: cannot open: %s", path,
                  std::strerror(errno));
    return false;
  }
  std::string text;
  char buf[4096];
  std::size_t got = 0;
  while ((got = std::fread(buf, 1, sizeof buf, f)) > 0) {
    text.append(buf, got);
    if (text.size() > (1u << 20)) {
      std::fclose(f);
      std::snprintf(err.message, ConfigError::kCapacity, "%s: larger than 1 MiB", path);
      return false;
    }
  }
  const bool read_error = std::ferror(f) != 0;
  std::fclose(f);
  if (read_error) {
    std::snprintf(err.message, ConfigError::kCapacity, "%s: read error", path);
    return false;
  }
  return parse_impl(text, path, out, err);
}

}  // namespace acs::task
