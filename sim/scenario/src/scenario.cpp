// Scenario loader. The file is checked in three passes: the schema (unknown sections and keys
// first: a misspelt key is then reported as such rather than as the missing key it should
// have been), then every value in file order of sections, then the cross-checks (controller
// configuration, θ0, commands, a dry-run Simulation::configure). A problem throws a Failure
// internally; load_scenario() turns it into the one-line message.
#define TOML_HEADER_ONLY 1
#define TOML_EXCEPTIONS 0  // parse_result, as the task loader: the same toml++ instantiation
#define TOML_ENABLE_FORMATTERS 0
#include "acs_sim/scenario.hpp"

#include <erfa.h>

#include <algorithm>
#include <array>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <memory>
#include <optional>
#include <sstream>
#include <toml++/toml.h>

#include "acs/controller.hpp"
#include "acs_sim/inprocess_port.hpp"
#include "task/toml_guard.hpp"

namespace acs::sim {

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kDeg = kPi / 180.0;
constexpr double kTheta0Tol_rad = 1e-9;
constexpr double kUnitTol = 1e-6;  // the engine's and the plant's tolerance

struct Failure {
  std::uint32_t line = 0;
  std::uint32_t column = 0;
  std::string key;
  std::string reason;
  std::string verbatim;  // a complete message from elsewhere (the task loader)
};

std::string fmt_g(double v, int digits = 17) {
  char b[64];
  std::snprintf(b, sizeof b, "%.*g", digits, v);
  return b;
}

[[noreturn]] void fail_at(const toml::source_region& where, const std::string& key,
                          const std::string& reason) {
  Failure f;
  f.line = std::max<std::uint32_t>(where.begin.line, 1);
  f.column = std::max<std::uint32_t>(where.begin.column, 1);
  f.key = key;
  f.reason = reason;
  throw f;
}

// ---------------------------------------------------------------------------------------------
// Schema: every table and the keys it may hold.
struct TableSchema {
  const char* path;
  std::vector<const char*> keys;
  bool required;
};

const std::vector<TableSchema>& schema() {
  static const std::vector<TableSchema> s = {
      {"scenario", {"name", "controller_config", "duration_s", "seed", "psi_threshold_deg"}, true},
      {"initial", {"lambda_IB", "omega_BI_B"}, true},
      {"orbit",
       {"a_m", "e", "i_rad", "raan_rad", "argp_rad", "mean_anomaly_rad", "r_I_m", "v_I_m_s", "j2",
        "mu_m3_s2"},
       true},
      {"earth", {"theta0_deg", "epoch_utc"}, false},
      {"target", {"kind", "lat_deg", "lon_deg", "height_m", "q_I"}, true},
      {"vehicle", {"inertia_kg_m2"}, false},
      {"command", {"t_s", "mode", "t1_s", "q_B_t1", "q_B_dot_t1"}, false},  // [[command]]
      {"sensors", {"gyro", "star_tracker", "direction", "navigation"}, false},
      {"sensors.gyro",
       {"rate_hz", "latency_s", "dropout_probability", "noise_sigma_rad_s", "bias_rad_s",
        "bias_walk_sigma_rad_s_sqrt_s", "quantization_rad_s"},
       false},
      {"sensors.star_tracker", {"rate_hz", "latency_s", "dropout_probability", "noise_sigma_rad"},
       false},
      {"sensors.direction",
       {"rate_hz", "latency_s", "dropout_probability", "noise_sigma_rad", "boresight_B",
        "fov_half_angle_rad"},
       false},
      {"sensors.navigation",
       {"rate_hz", "latency_s", "dropout_probability", "position_sigma_m", "velocity_sigma_m_s"},
       false},
      {"actuator", {"torque_limit_Nm", "lag_time_constant_s", "command_timeout_s"}, false},
      {"integrator", {"abs_tol", "rel_tol", "max_step_s"}, false},
  };
  return s;
}

const TableSchema* find_schema(std::string_view path) {
  for (const TableSchema& t : schema()) {
    if (path == t.path) {
      return &t;
    }
  }
  return nullptr;
}

bool has_key(const TableSchema& t, std::string_view key) {
  return std::any_of(t.keys.begin(), t.keys.end(), [&](const char* k) { return key == k; });
}

std::string known_keys(const TableSchema& t) {
  std::string s;
  for (const char* k : t.keys) {
    s += (s.empty() ? "" : ", ") + std::string(k);
  }
  return s;
}

void check_table_keys(const toml::table& t, const std::string& path, const TableSchema& s) {
  for (const auto& [key, node] : t) {
    if (!has_key(s, key.str())) {
      fail_at(node.source(), path + "." + std::string(key.str()),
              "unknown key (allowed in [" + path + "]: " + known_keys(s) + ")");
    }
  }
}

void check_schema(const toml::table& root) {
  for (const auto& [key, node] : root) {
    const std::string name(key.str());
    const TableSchema* s = find_schema(name);
    if (s == nullptr || name.find('.') != std::string::npos) {
      if (node.is_table() || node.is_array_of_tables()) {
        std::string known;
        for (const TableSchema& t : schema()) {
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
        check_table_keys(*e.as_table(), "command[" + std::to_string(i++) + "]", *s);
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
        const TableSchema* ss = find_schema(sub_path);
        if (ss == nullptr) {
          fail_at(subnode.source(), sub_path,
                  subnode.is_table() ? "unknown section (known: [sensors.gyro], "
                                       "[sensors.star_tracker], [sensors.direction], "
                                       "[sensors.navigation])"
                                     : "unknown key ([sensors] holds only the sensor tables)");
        }
        if (!subnode.is_table()) {
          fail_at(subnode.source(), sub_path, "must be a table, written [" + sub_path + "]");
        }
        check_table_keys(*subnode.as_table(), sub_path, *ss);
      }
      continue;
    }
    check_table_keys(*t, name, *s);
  }
  for (const TableSchema& s : schema()) {
    if (s.required && !root.contains(s.path)) {
      fail_at(root.source(), s.path, std::string("missing required section [") + s.path + "]");
    }
  }
}

// ---------------------------------------------------------------------------------------------
// Typed access to one table, with the table's dotted path for messages.
class Section {
 public:
  Section(const toml::table* t, std::string path, const toml::source_region& fallback)
      : t_(t), path_(std::move(path)), fallback_(fallback) {}

  bool present() const { return t_ != nullptr; }
  bool has(const char* key) const { return t_ != nullptr && t_->contains(key); }
  const toml::node* node(const char* key) const { return t_ == nullptr ? nullptr : t_->get(key); }
  std::string name(const char* key) const { return path_ + "." + key; }
  const toml::source_region& where() const { return t_ != nullptr ? t_->source() : fallback_; }
  const toml::source_region& where(const char* key) const {
    const toml::node* n = node(key);
    return n != nullptr ? n->source() : where();
  }
  const std::string& path() const { return path_; }

  [[noreturn]] void fail(const char* key, const std::string& reason) const {
    fail_at(where(key), name(key), reason);
  }

  const toml::node& require(const char* key) const {
    const toml::node* n = node(key);
    if (n == nullptr) {
      fail_at(where(), name(key), "missing required key");
    }
    return *n;
  }

  double number(const char* key) const { return to_number(require(key), name(key)); }
  double number_or(const char* key, double dflt) const {
    return has(key) ? number(key) : dflt;
  }

  // lo <= v <= hi; open_lo: lo < v.
  double number_in(const char* key, double lo, double hi, bool open_lo, double dflt,
                   bool required, const char* hint = "") const {
    if (!required && !has(key)) {
      return dflt;
    }
    const double v = number(key);
    if (v < lo || v > hi || (open_lo && v == lo)) {
      std::string range;
      if (std::isinf(hi)) {
        range = open_lo ? "must be > " + fmt_g(lo, 6) : "must be >= " + fmt_g(lo, 6);
      } else {
        range = std::string("must be in ") + (open_lo ? "(" : "[") + fmt_g(lo, 6) + ", " +
                fmt_g(hi, 6) + "]";
      }
      fail(key, range + ", got " + fmt_g(v) + hint);
    }
    return v;
  }
  double non_negative(const char* key, double dflt) const {
    return number_in(key, 0.0, INFINITY, false, dflt, false);
  }
  double probability(const char* key, double dflt) const {
    return number_in(key, 0.0, 1.0, false, dflt, false);
  }

  std::int64_t integer(const char* key, std::int64_t lo, std::int64_t hi) const {
    const toml::node& n = require(key);
    if (!n.is_integer()) {
      fail(key, std::string("expected an integer, got ") + type_name(n));
    }
    const std::int64_t v = *n.value<std::int64_t>();
    if (v < lo || v > hi) {
      fail(key, "must be in [" + std::to_string(lo) + ", " + std::to_string(hi) + "], got " +
                    std::to_string(v));
    }
    return v;
  }

  bool boolean_or(const char* key, bool dflt) const {
    if (!has(key)) {
      return dflt;
    }
    const toml::node& n = require(key);
    if (!n.is_boolean()) {
      fail(key, std::string("expected true or false, got ") + type_name(n));
    }
    return *n.value<bool>();
  }

  std::string string(const char* key) const {
    const toml::node& n = require(key);
    if (!n.is_string()) {
      fail(key, std::string("expected a string, got ") + type_name(n));
    }
    return std::string(n.as_string()->get());
  }

  int choice(const char* key, const std::vector<const char*>& choices) const {
    const std::string v = string(key);
    for (std::size_t i = 0; i < choices.size(); ++i) {
      if (v == choices[i]) {
        return static_cast<int>(i);
      }
    }
    std::string list;
    for (const char* c : choices) {
      list += (list.empty() ? "" : ", ") + std::string(c);
    }
    fail(key, "unknown value \"" + v + "\"; expected one of " + list);
  }

  std::vector<double> array(const char* key, std::size_t count) const {
    return to_array(require(key), name(key), count);
  }
  Vec3 vec3(const char* key) const {
    const std::vector<double> v = array(key, 3);
    return Vec3(v[0], v[1], v[2]);
  }
  Vec3 vec3_or(const char* key, const Vec3& dflt) const { return has(key) ? vec3(key) : dflt; }
  // A number (the same on every axis) or three numbers.
  Vec3 scalar_or_vec3(const char* key, const Vec3& dflt) const {
    if (!has(key)) {
      return dflt;
    }
    const toml::node& n = require(key);
    if (n.is_number()) {
      return Vec3::Constant(to_number(n, name(key)));
    }
    if (!n.is_array()) {
      fail(key, std::string("expected a number or an array of 3 numbers, got ") + type_name(n));
    }
    return vec3(key);
  }
  // Unit vector (|‖v‖ − 1| <= 1e-6), returned normalized like the task loader does.
  Vec3 unit_vec3(const char* key) const {
    const Vec3 v = vec3(key);
    if (std::fabs(v.norm() - 1.0) > kUnitTol) {
      fail(key, "must be a unit vector (|norm - 1| <= 1e-6), norm is " + fmt_g(v.norm(), 12));
    }
    return v.normalized();
  }
  // Every element >= 0 (or > 0 when strictly).
  void check_elements(const char* key, const Vec3& v, bool strictly) const {
    for (int i = 0; i < 3; ++i) {
      if (v[i] < 0.0 || (strictly && v[i] == 0.0)) {
        const toml::node& n = require(key);
        const toml::source_region& w =
            n.is_array() ? (*n.as_array())[static_cast<std::size_t>(i)].source() : n.source();
        fail_at(w, name(key),
                std::string("every element must be ") + (strictly ? "> 0" : ">= 0") + ", got " +
                    fmt_g(v[i]));
      }
    }
  }

  Mat3 mat3(const char* key) const {
    const toml::node& n = require(key);
    const toml::array* rows = n.as_array();
    if (rows == nullptr || rows->size() != 3) {
      fail(key, "expected 3 rows of 3 numbers, [[Jxx, Jxy, Jxz], [...], [...]]");
    }
    Mat3 m;
    for (std::size_t r = 0; r < 3; ++r) {
      const std::vector<double> row = to_array((*rows)[r], name(key), 3);
      m.row(static_cast<Eigen::Index>(r)) << row[0], row[1], row[2];
    }
    return m;
  }

  static const char* type_name(const toml::node& n) {
    switch (n.type()) {
      case toml::node_type::table: return "a table";
      case toml::node_type::array: return "an array";
      case toml::node_type::string: return "a string";
      case toml::node_type::integer: return "an integer";
      case toml::node_type::floating_point: return "a float";
      case toml::node_type::boolean: return "a boolean";
      case toml::node_type::date: return "a date";
      case toml::node_type::time: return "a time";
      case toml::node_type::date_time: return "a date-time";
      default: return "nothing";
    }
  }

 private:
  static double to_number(const toml::node& n, const std::string& full) {
    const std::optional<double> v = n.value<double>();
    if (!n.is_number() || !v) {
      fail_at(n.source(), full, std::string("expected a number, got ") + type_name(n));
    }
    if (!std::isfinite(*v)) {
      fail_at(n.source(), full, "must be finite, got " + fmt_g(*v));
    }
    return *v;
  }
  static std::vector<double> to_array(const toml::node& n, const std::string& full,
                                      std::size_t count) {
    const toml::array* a = n.as_array();
    if (a == nullptr || a->size() != count) {
      const std::string got = a == nullptr ? std::string(type_name(n))
                                           : "an array of " + std::to_string(a->size());
      fail_at(n.source(), full,
              "expected an array of " + std::to_string(count) + " numbers, got " + got);
    }
    std::vector<double> out(count);
    for (std::size_t i = 0; i < count; ++i) {
      out[i] = to_number((*a)[i], full);
    }
    return out;
  }

  const toml::table* t_;
  std::string path_;
  const toml::source_region& fallback_;
};

Section section(const toml::table& root, const char* name) {
  return Section(root[name].as_table(), name, root.source());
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

void read_timing(const Section& s, SensorTiming& t) {
  t.rate_hz = s.non_negative("rate_hz", t.rate_hz);
  t.latency_s = s.number_in("latency_s", 0.0, 3600.0, false, t.latency_s, false);
  t.dropout_probability = s.probability("dropout_probability", t.dropout_probability);
}

void read_all(const toml::table& root, const std::string& source, const std::string& base_dir,
              ScenarioSpec& out) {
  check_schema(root);
  ScenarioSpec spec;
  spec.path = source;
  SimulationConfig& c = spec.sim;

  // [scenario] ---------------------------------------------------------------------------------
  const Section sc = section(root, "scenario");
  spec.name = sc.string("name");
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
  const std::string ctrl = sc.string("controller_config");
  if (ctrl.empty()) {
    sc.fail("controller_config", "must name a controller configuration file");
  }
  c.duration_s = sc.number_in("duration_s", 0.0, 1.0e8, true, 0.0, true);
  c.seed = static_cast<std::uint64_t>(sc.has("seed") ? sc.integer("seed", 0, INT64_MAX) : 1);
  c.psi_threshold_deg = sc.number_in("psi_threshold_deg", 0.0, 180.0, true, 0.1, false);

  // The controller configuration (the task loader's own messages) -------------------------------
  std::filesystem::path cp(ctrl);
  if (cp.is_relative()) {
    cp = std::filesystem::path(base_dir.empty() ? "." : base_dir) / cp;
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
    f.verbatim = std::string(cerr.message) + "\n" + source + ":" +
                 std::to_string(w.begin.line) + ":" + std::to_string(w.begin.column) +
                 ": scenario.controller_config: the controller configuration named here is invalid";
    throw f;
  }
  const acs::ControllerParams& cp_params = spec.task.controller;
  c.e_B = cp_params.e_B;
  c.control_period_s = 1.0 / spec.task.executive.rate_hz;
  if (c.duration_s < c.control_period_s) {
    sc.fail("duration_s", "must be at least one control period (" +
                              fmt_g(c.control_period_s, 6) + " s, executive.rate_hz of " +
                              spec.controller_config_path + ")");
  }

  // [initial] ----------------------------------------------------------------------------------
  const Section in = section(root, "initial");
  {
    const std::vector<double> q = in.array("lambda_IB", 4);
    const Quat lam(q[0], q[1], q[2], q[3]);
    if (std::fabs(lam.norm() - 1.0) > kUnitTol) {
      in.fail("lambda_IB", "must be a unit quaternion, scalar first (|norm - 1| <= 1e-6), norm "
                           "is " + fmt_g(lam.norm(), 12));
    }
    c.initial.lambda_IB = lam;
  }
  c.initial.omega_BI_B = in.vec3("omega_BI_B");
  if (c.initial.omega_BI_B.norm() > 10.0) {
    in.fail("omega_BI_B", "|omega| = " + fmt_g(c.initial.omega_BI_B.norm(), 6) +
                              " rad/s is not a plausible spacecraft rate (limit 10 rad/s)");
  }
  c.initial.t_s = 0.0;

  // [orbit] ------------------------------------------------------------------------------------
  const Section orb = section(root, "orbit");
  {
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
      const char* later = cart_later ? first_cart : first_kepler;
      orb.fail(later, forms + ", not both");
    }
    if (first_kepler == nullptr && first_cart == nullptr) {
      fail_at(orb.where(), "orbit", forms);
    }
    c.plant.mu = orb.number_in("mu_m3_s2", 0.0, 1e20, true, c.plant.mu, false);
    c.plant.j2 = orb.boolean_or("j2", false);
    const double r_min = c.plant.earth_radius_m;
    if (first_kepler != nullptr) {
      for (const char* k : kKepler) {
        if (!orb.has(k)) {
          fail_at(orb.where(), orb.name(k),
                  "missing required key (the Keplerian form needs a_m, e, i_rad, raan_rad, "
                  "argp_rad, mean_anomaly_rad)");
        }
      }
      KeplerElements el;
      el.a_m = orb.number_in("a_m", 0.0, 1e12, true, 0.0, true);
      el.e = orb.number_in("e", 0.0, 1.0, false, 0.0, true);
      if (el.e >= 1.0) {
        orb.fail("e", "must be < 1 (elliptic orbits only), got " + fmt_g(el.e));
      }
      const char* rad_hint = " (radians)";
      el.i_rad = orb.number_in("i_rad", 0.0, kPi, false, 0.0, true, rad_hint);
      el.raan_rad = orb.number_in("raan_rad", -2 * kPi, 2 * kPi, false, 0.0, true, rad_hint);
      el.argp_rad = orb.number_in("argp_rad", -2 * kPi, 2 * kPi, false, 0.0, true, rad_hint);
      el.mean_anomaly_rad =
          orb.number_in("mean_anomaly_rad", -2 * kPi, 2 * kPi, false, 0.0, true, rad_hint);
      if (el.a_m * (1.0 - el.e) <= r_min) {
        orb.fail("a_m", "the periapsis radius a (1 - e) = " + fmt_g(el.a_m * (1.0 - el.e), 8) +
                            " m is inside the Earth (radius " + fmt_g(r_min, 8) +
                            " m); a_m is in metres");
      }
      kepler_to_cartesian(el, c.plant.mu, c.initial.r_I_m, c.initial.v_I_m_s);
    } else {
      for (const char* k : kCart) {
        if (!orb.has(k)) {
          fail_at(orb.where(), orb.name(k),
                  "missing required key (the state-vector form needs r_I_m and v_I_m_s)");
        }
      }
      c.initial.r_I_m = orb.vec3("r_I_m");
      c.initial.v_I_m_s = orb.vec3("v_I_m_s");
      if (c.initial.r_I_m.norm() <= r_min) {
        orb.fail("r_I_m", "|r| = " + fmt_g(c.initial.r_I_m.norm(), 8) +
                              " m is inside the Earth (radius " + fmt_g(r_min, 8) + " m)");
      }
      if (c.initial.v_I_m_s.norm() > 2.0e4) {
        orb.fail("v_I_m_s", "|v| = " + fmt_g(c.initial.v_I_m_s.norm(), 8) +
                                " m/s is not an Earth orbit (limit 20 km/s)");
      }
    }
    if (c.plant.mu != cp_params.guidance.earth.mu_m3_s2) {
      spec.warnings.push_back("orbit.mu_m3_s2 = " + fmt_g(c.plant.mu) +
                              " differs from the controller's guidance.earth_mu_m3_s2 = " +
                              fmt_g(cp_params.guidance.earth.mu_m3_s2));
    }
    if (c.plant.earth_rate_rad_s != cp_params.guidance.earth.rate_rad_s) {
      spec.warnings.push_back("the truth Earth rate " + fmt_g(c.plant.earth_rate_rad_s) +
                              " rad/s differs from the controller's guidance.earth_rate_rad_s = " +
                              fmt_g(cp_params.guidance.earth.rate_rad_s));
    }
  }

  // [earth] ------------------------------------------------------------------------------------
  const double ctrl_theta0 = cp_params.guidance.earth.theta0_rad;
  const Section ea = section(root, "earth");
  if (!ea.present()) {
    c.plant.theta0_rad = ctrl_theta0;
    spec.theta0_source = "controller guidance.theta0_deg";
  } else {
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
    const char* key = th ? "theta0_deg" : "epoch_utc";
    if (th) {
      c.plant.theta0_rad = ea.number("theta0_deg") * kDeg;
      spec.theta0_source = "scenario earth.theta0_deg";
    } else {
      const toml::node& n = ea.require("epoch_utc");
      std::string iso;
      if (n.is_string()) {
        iso = std::string(n.as_string()->get());
      } else if (n.is_date_time()) {
        const toml::date_time dt = n.as_date_time()->get();
        if (dt.offset && dt.offset->minutes != 0) {
          ea.fail("epoch_utc", "the epoch must be given in UTC (offset Z)");
        }
        char b[64];
        std::snprintf(b, sizeof b, "%04d-%02d-%02dT%02d:%02d:%02d.%09uZ", int(dt.date.year),
                      int(dt.date.month), int(dt.date.day), int(dt.time.hour),
                      int(dt.time.minute), int(dt.time.second), unsigned(dt.time.nanosecond));
        iso = b;
      } else {
        ea.fail("epoch_utc", std::string("expected an ISO 8601 UTC string, got ") +
                                 Section::type_name(n));
      }
      double era = 0.0;
      std::string why;
      if (!earth_rotation_angle_utc(iso, era, why)) {
        ea.fail("epoch_utc", why);
      }
      c.plant.theta0_rad = era;
      spec.theta0_source = "scenario earth.epoch_utc = " + iso;
    }
    const double diff = std::remainder(c.plant.theta0_rad - ctrl_theta0, 2.0 * kPi);
    if (!(std::fabs(diff) <= kTheta0Tol_rad)) {
      ea.fail(key, "the Earth rotation angle at t0 from the scenario, " +
                       wrap_rad(c.plant.theta0_rad) +
                       ", disagrees with the controller's guidance.theta0_deg = " +
                       fmt_g(ctrl_theta0 / kDeg) + " deg (" + fmt_g(ctrl_theta0) + " rad) in " +
                       spec.controller_config_path + "; they must agree within 1e-9 rad");
    }
  }

  // [target] -----------------------------------------------------------------------------------
  const Section tg = section(root, "target");
  {
    const int kind = tg.choice("kind", {"ground_station", "inertial_direction"});
    const bool station = kind == 0;
    const char* const station_keys[] = {"lat_deg", "lon_deg", "height_m"};
    for (const char* k : station_keys) {
      if (!station && tg.has(k)) {
        tg.fail(k, "only for kind = \"ground_station\"");
      }
    }
    if (station && tg.has("q_I")) {
      tg.fail("q_I", "only for kind = \"inertial_direction\"");
    }
    const acs::GuidanceParams& g = cp_params.guidance;
    if (station) {
      c.target.kind = TargetSpec::Kind::kGroundStation;
      c.target.lat_rad = tg.number_in("lat_deg", -90.0, 90.0, false, 0.0, true) * kDeg;
      c.target.lon_rad = tg.number_in("lon_deg", -360.0, 360.0, false, 0.0, true) * kDeg;
      c.target.height_m = tg.number_in("height_m", -1.0e4, 1.0e5, false, 0.0, false);
      if (g.kind != acs::GuidanceKind::kGroundStation) {
        spec.warnings.push_back("the truth target is a ground station but the controller's "
                                "guidance.kind is inertial_direction");
      } else if (std::fabs(std::remainder(g.station_lat_rad - c.target.lat_rad, 2 * kPi)) > 1e-12 ||
                 std::fabs(std::remainder(g.station_lon_rad - c.target.lon_rad, 2 * kPi)) > 1e-12 ||
                 std::fabs(g.station_height_m - c.target.height_m) > 1e-6) {
        spec.warnings.push_back("the truth ground station differs from the controller's "
                                "guidance.station_*");
      }
    } else {
      c.target.kind = TargetSpec::Kind::kInertialDirection;
      c.target.q_I = tg.unit_vec3("q_I");
      if (g.kind != acs::GuidanceKind::kInertialDirection) {
        spec.warnings.push_back("the truth target is an inertial direction but the controller's "
                                "guidance.kind is ground_station");
      } else if (std::atan2(g.q_I.cross(c.target.q_I).norm(), g.q_I.dot(c.target.q_I)) > 1e-12) {
        spec.warnings.push_back("the truth target.q_I differs from the controller's "
                                "guidance.inertial_target_I");
      }
    }
  }

  // [vehicle] ----------------------------------------------------------------------------------
  const Section ve = section(root, "vehicle");
  const bool own_inertia = ve.has("inertia_kg_m2");
  c.plant.J_B = own_inertia ? ve.mat3("inertia_kg_m2") : cp_params.J_B;

  // [[command]] --------------------------------------------------------------------------------
  {
    auto ctl = std::make_unique<acs::Controller>();
    const bool ctl_ok = ctl->configure(cp_params).status == acs::Status::kOk;
    const toml::array* cmds = root["command"].as_array();
    const std::size_t n = cmds == nullptr ? 0 : cmds->size();
    for (std::size_t i = 0; i < n; ++i) {
      const Section cm((*cmds)[i].as_table(), "command[" + std::to_string(i) + "]",
                       root.source());
      TimedCommand tc;
      tc.t_s = cm.number_in("t_s", 0.0, 1e8, false, 0.0, true);
      if (!c.commands.empty() && tc.t_s < c.commands.back().t_s) {
        cm.fail("t_s", "commands must be in time order (the previous one is at t = " +
                           fmt_g(c.commands.back().t_s) + " s)");
      }
      const int mode = cm.choice("mode", {"STANDBY", "STABILIZE", "SAFE", "REORIENT"});
      static const TimedCommand::Kind kKinds[] = {
          TimedCommand::Kind::kStandby, TimedCommand::Kind::kStabilize,
          TimedCommand::Kind::kSafe, TimedCommand::Kind::kReorient};
      tc.kind = kKinds[mode];
      if (tc.kind != TimedCommand::Kind::kReorient) {
        for (const char* k : {"t1_s", "q_B_t1", "q_B_dot_t1"}) {
          if (cm.has(k)) {
            cm.fail(k, "only for mode = \"REORIENT\"");
          }
        }
      } else {
        tc.t1_s = cm.number_in("t1_s", 0.0, 1e8, false, 0.0, true);
        if (tc.t1_s <= tc.t_s) {
          cm.fail("t1_s", "the terminal time must be after the command time t_s = " +
                              fmt_g(tc.t_s) + " s, got " + fmt_g(tc.t1_s));
        }
        const acs::PlannerLimits& pl = cp_params.planner;
        const double span = tc.t1_s - tc.t_s;
        if (span < pl.min_duration_s || span > pl.max_duration_s) {
          cm.fail("t1_s", "the manoeuvre time t1_s - t_s = " + fmt_g(span) +
                              " s is outside the controller's planner limits [" +
                              fmt_g(pl.min_duration_s) + ", " + fmt_g(pl.max_duration_s) +
                              "] s (planner.min_duration_s, planner.max_duration_s)");
        }
        tc.q_B_t1 = cm.unit_vec3("q_B_t1");
        tc.q_B_dot_t1 = cm.vec3_or("q_B_dot_t1", Vec3::Zero());
        if (ctl_ok) {
          const acs::Status st = ctl->request_reorient(tc.t1_s, tc.q_B_t1, tc.q_B_dot_t1);
          if (st != acs::Status::kOk) {
            std::string hint;
            if (st == acs::Status::kOutOfRange) {
              hint = " (|q_B_dot_t1| = " + fmt_g(tc.q_B_dot_t1.norm(), 6) +
                     " 1/s exceeds the controller's planner.max_rate_per_s = " +
                     fmt_g(cp_params.planner.max_rate, 6) + ")";
            }
            fail_at(cm.where(), cm.path(),
                    std::string("REORIENT rejected by the controller: ") + acs::to_string(st) +
                        hint);
          }
        }
      }
      c.commands.push_back(tc);
    }
  }

  // [sensors.*] --------------------------------------------------------------------------------
  const toml::table* sensors = root["sensors"].as_table();
  auto sub = [&](const char* name) {
    const toml::table* t = sensors == nullptr ? nullptr : (*sensors)[name].as_table();
    return Section(t, std::string("sensors.") + name, root.source());
  };
  {
    const Section s = sub("gyro");
    GyroConfig& g = c.sensors.gyro;
    read_timing(s, g.timing);
    g.noise_sigma_rad_s = s.non_negative("noise_sigma_rad_s", g.noise_sigma_rad_s);
    g.bias_rad_s = s.vec3_or("bias_rad_s", g.bias_rad_s);
    g.bias_walk_sigma_rad_s_sqrt_s =
        s.non_negative("bias_walk_sigma_rad_s_sqrt_s", g.bias_walk_sigma_rad_s_sqrt_s);
    g.quantization_rad_s = s.non_negative("quantization_rad_s", g.quantization_rad_s);
  }
  {
    const Section s = sub("star_tracker");
    StarTrackerConfig& st = c.sensors.star_tracker;
    read_timing(s, st.timing);
    st.noise_sigma_rad = s.scalar_or_vec3("noise_sigma_rad", st.noise_sigma_rad);
    if (s.has("noise_sigma_rad")) {
      s.check_elements("noise_sigma_rad", st.noise_sigma_rad, false);
    }
  }
  {
    const Section s = sub("direction");
    DirectionSensorConfig& d = c.sensors.direction;
    read_timing(s, d.timing);
    d.noise_sigma_rad = s.non_negative("noise_sigma_rad", d.noise_sigma_rad);
    if (s.has("boresight_B")) {
      d.boresight_B = s.unit_vec3("boresight_B");
    }
    d.fov_half_angle_rad = s.non_negative("fov_half_angle_rad", d.fov_half_angle_rad);
  }
  {
    const Section s = sub("navigation");
    NavigationConfig& nv = c.sensors.navigation;
    read_timing(s, nv.timing);
    nv.position_sigma_m = s.non_negative("position_sigma_m", nv.position_sigma_m);
    nv.velocity_sigma_m_s = s.non_negative("velocity_sigma_m_s", nv.velocity_sigma_m_s);
  }

  // [actuator] ---------------------------------------------------------------------------------
  {
    const Section s = section(root, "actuator");
    ActuatorConfig& a = c.actuator;
    a.torque_limit_Nm = s.scalar_or_vec3("torque_limit_Nm", a.torque_limit_Nm);
    if (s.has("torque_limit_Nm")) {
      s.check_elements("torque_limit_Nm", a.torque_limit_Nm, true);
    }
    a.lag_time_constant_s = s.number_in("lag_time_constant_s", 0.0, 1e4, false,
                                        a.lag_time_constant_s, false);
    a.command_timeout_s =
        s.number_in("command_timeout_s", 0.0, 1e6, true, a.command_timeout_s, false);
  }

  // [integrator] -------------------------------------------------------------------------------
  {
    const Section s = section(root, "integrator");
    c.plant.abs_tol = s.number_in("abs_tol", 0.0, 1.0, true, c.plant.abs_tol, false);
    c.plant.rel_tol = s.number_in("rel_tol", 0.0, 1.0, true, c.plant.rel_tol, false);
    c.plant.max_step_s = s.number_in("max_step_s", 0.0, 1e4, true, c.plant.max_step_s, false);
  }

  // The plant checks the inertia (symmetric positive definite, triangle inequality).
  {
    Plant plant;
    std::string why;
    if (!plant.configure(c.plant, c.initial, &why)) {
      if (own_inertia) {
        ve.fail("inertia_kg_m2", why);
      }
      fail_at(sc.where("controller_config"), "scenario.controller_config",
              "the truth model rejects the controller's vehicle.inertia_kg_m2 (used because "
              "[vehicle] gives none): " + why);
    }
  }
  // Last, the engine's own checks (a dry run of configure()).
  {
    auto port = std::make_unique<InProcessPort>();
    auto sim = std::make_unique<Simulation>();
    std::string why;
    if (!port->configure(cp_params)) {
      fail_at(sc.where("controller_config"), "scenario.controller_config",
              "the controller rejects this configuration");
    }
    if (!sim->configure(c, *port, &why)) {
      Failure f;
      f.verbatim = source + ": the simulator rejects this scenario: " + why;
      throw f;
    }
  }
  out = std::move(spec);
}

}  // namespace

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
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) {
    error = path + ": is a directory, not a scenario file";
    return false;
  }
  std::ifstream f(path, std::ios::binary);
  if (!f) {
    error = path + ": cannot open: " + std::strerror(errno);
    return false;
  }
  std::ostringstream ss;
  ss << f.rdbuf();
  if (f.bad()) {
    error = path + ": read error";
    return false;
  }
  const std::string text = ss.str();
  if (text.size() > (4u << 20)) {
    error = path + ": larger than 4 MiB; not a scenario file";
    return false;
  }
  const std::string base = std::filesystem::path(path).parent_path().string();
  return parse_scenario(text, path, base, out, error);
}

}  // namespace acs::sim
