// SPDX-License-Identifier: Apache-2.0
// One table row per configuration key, shared by the task's configuration loader
// (src/task/config.cpp) and the simulator's scenario loader (sim/scenario): the row declares
// the key (section, key, the member it fills, type, bounds, unit, whether it is required, its
// default and a one-line description) and drives the schema check (unknown and missing
// keys), the reading (type and range, "file:line:column: section.key: reason"), the mapping
// from the controller's validate() field back to the key, and the generated reference
// (docs/config-reference.md, docs/scenario-reference.md). Rules: docs/configuration.md.
//
// This header knows nothing of TOML (acs/task/config_schema_toml.hpp reads toml++ nodes with
// these rows). Init-time code only (the loaders run before the control loop starts, and
// --print-config-reference exits): it allocates (std::string), never throws, no RTTI.
#pragma once

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <limits>
#include <string>
#include <string_view>

namespace acs::config {

// The position of `v` in a choice row's value list (for writing the current value back as its
// name), or -1. Shared by both loaders' tables.
template <class E, std::size_t N>
int index_of(const E (&values)[N], E v) {
  for (std::size_t i = 0; i < N; ++i) {
    if (values[i] == v) return static_cast<int>(i);
  }
  return -1;
}

inline constexpr double kNoBound = std::numeric_limits<double>::infinity();

enum class Kind : std::uint8_t {
  kReal,        // a number (TOML integer or float), finite
  kInteger,     // a TOML integer
  kBoolean,
  kChoice,      // one of Row::choices (a string)
  kString,
  kVec3,        // 3 numbers, each within [min, max]
  kUnitVec3,    // 3 numbers of norm 1 (|norm - 1| <= 1e-6), stored normalized
  kQuat,        // 4 numbers, scalar first, of norm 1 (|norm - 1| <= 1e-6)
  kInertia,     // 3 rows of 3 numbers: symmetric, principal moments within [min, max] and
                // satisfying the triangle inequality (a rigid body)
  kRealOrVec3,  // a number (every axis) or 3 numbers
  kEpoch,       // an ISO 8601 UTC string or a TOML date-time (read by the loader itself)
};

enum class Need : std::uint8_t {
  kRequired,     // missing → "missing required key"
  kOptional,     // missing → the default
  kConditional,  // required or allowed depending on another key (the row's doc says when)
};

// A value read from the file, before it is stored through Row::set.
struct Value {
  double x[9] = {};         // numbers (count of them in `count`), row-major for kInertia
  std::uint32_t count = 0;
  std::int64_t i = 0;       // kInteger
  bool b = false;           // kBoolean
  int choice = -1;          // kChoice: index into Row::choices
  std::string s;            // kString, kEpoch
};

template <class T>
struct Row {
  const char* section;       // "executive", "sensors.gyro", "command" ([[command]])
  const char* key;
  const char* member;        // what the key fills, for the reference
  Kind kind;
  void (*set)(T&, const Value&) = nullptr;  // stores a value read from the file
  void (*get)(const T&, Value&) = nullptr;  // reads it back (the default from T{}, relative bounds)
  double min = -kNoBound;    // per element; per principal moment for kInertia
  double max = kNoBound;
  bool min_open = false;     // min < v instead of min <= v
  bool max_open = false;
  std::int64_t imin = 0;     // kInteger bounds
  std::int64_t imax = 0;
  const char* unit = "";
  Need need = Need::kRequired;
  const char* doc = "";
  const char* const* choices = nullptr;     // kChoice: nullptr-terminated
  const char* default_text = nullptr;       // overrides the default taken from get()
  // The controller's validate() field (ValidationResult::field) this key sets, or nullptr.
  const char* field = nullptr;
  // Bounds relative to other keys, checked after every key is read, reported at this key.
  double (*dyn_min)(const T&) = nullptr;
  const char* dyn_min_text = nullptr;       // e.g. "3 / executive.rate_hz"
  double (*dyn_max)(const T&) = nullptr;
  const char* dyn_max_text = nullptr;
};

// ---------------------------------------------------------------------------------------------
// Text.
inline std::string fmt_num(double v, int digits = 17) {
  char b[64];
  std::snprintf(b, sizeof b, "%.*g", digits, v);
  return b;
}

inline std::string fmt_int(std::int64_t v) {
  char b[32];
  std::snprintf(b, sizeof b, "%lld", static_cast<long long>(v));
  return b;
}

inline std::string with_unit(const std::string& s, const char* unit) {
  return unit == nullptr || *unit == '\0' ? s : s + " " + unit;
}

template <class T>
bool has_range(const Row<T>& r) {
  return r.kind == Kind::kInteger || std::isfinite(r.min) || std::isfinite(r.max);
}

// "[0.1, 1000] Hz", "(0, 1e+04] N·m", ">= 0 rad/s".
template <class T>
std::string range_text(const Row<T>& r) {
  if (r.kind == Kind::kInteger) {
    return "[" + fmt_int(r.imin) + ", " + fmt_int(r.imax) + "]";
  }
  std::string s;
  if (std::isfinite(r.min) && std::isfinite(r.max)) {
    s = std::string(r.min_open ? "(" : "[") + fmt_num(r.min, 6) + ", " + fmt_num(r.max, 6) +
        (r.max_open ? ")" : "]");
  } else if (std::isfinite(r.min)) {
    s = std::string(r.min_open ? "> " : ">= ") + fmt_num(r.min, 6);
  } else if (std::isfinite(r.max)) {
    s = std::string(r.max_open ? "< " : "<= ") + fmt_num(r.max, 6);
  }
  return with_unit(s, r.unit);
}

// The reason a number is outside the row's static range, or "" when it is inside:
// "must be in [0.1, 1000] Hz (>= 0.1), got 1e-10".
template <class T>
std::string out_of_range(const Row<T>& r, double v) {
  const bool low = v < r.min || (r.min_open && v == r.min);
  const bool high = v > r.max || (r.max_open && v == r.max);
  if (!low && !high) {
    return "";
  }
  std::string bound = low ? std::string(r.min_open ? "> " : ">= ") + fmt_num(r.min, 6)
                          : std::string(r.max_open ? "< " : "<= ") + fmt_num(r.max, 6);
  if (std::isfinite(r.min) && std::isfinite(r.max)) {
    return "must be in " + range_text(r) + " (" + bound + "), got " + fmt_num(v);
  }
  return "must be " + range_text(r) + ", got " + fmt_num(v);
}

template <class T>
std::string int_out_of_range(const Row<T>& r, std::int64_t v) {
  if (v >= r.imin && v <= r.imax) {
    return "";
  }
  return "must be in " + range_text(r) + ", got " + fmt_int(v);
}

template <class T>
std::string choices_text(const Row<T>& r) {
  std::string s;
  for (const char* const* c = r.choices; c != nullptr && *c != nullptr; ++c) {
    s += (s.empty() ? "" : ", ") + std::string(*c);
  }
  return s;
}

template <class T>
std::string kind_text(const Row<T>& r) {
  switch (r.kind) {
    case Kind::kReal: return "number";
    case Kind::kInteger: return "integer";
    case Kind::kBoolean: return "boolean";
    case Kind::kChoice: return "one of " + choices_text(r);
    case Kind::kString: return "string";
    case Kind::kVec3: return "3 numbers";
    case Kind::kUnitVec3: return "unit vector (3 numbers)";
    case Kind::kQuat: return "unit quaternion, scalar first (4 numbers)";
    case Kind::kInertia: return "3x3 inertia tensor";
    case Kind::kRealOrVec3: return "number or 3 numbers";
    case Kind::kEpoch: return "ISO 8601 UTC string or date-time";
  }
  return "?";
}

// A rigid body's inertia tensor, row-major: symmetric (to 1e-9 of its largest element),
// principal moments within [lo, hi] and satisfying the triangle inequality
// J1 <= J2 + J3 (to 1e-9 of the largest moment). Returns "" or the reason.
// (Defined in src/task/config.cpp, library acs_task_config.)
std::string inertia_problem(const double m[9], double lo, double hi, const char* unit);

// ---------------------------------------------------------------------------------------------
// The reference: one markdown table row per key.
inline std::string markdown_header() {
  return "| section | key | member | type | min | max | unit | required | default | description |\n"
         "|---|---|---|---|---|---|---|---|---|---|\n";
}

inline std::string md_escape(std::string s) {
  std::string out;
  for (char c : s) {
    if (c == '|') {
      out += "\\|";
    } else {
      out += c;
    }
  }
  return out;
}

template <class T>
std::string default_text(const Row<T>& r, const T& defaults) {
  if (r.default_text != nullptr) {
    return r.default_text;
  }
  if (r.need == Need::kRequired) {
    return "—";
  }
  if (r.get == nullptr) {
    return "";
  }
  Value v;
  r.get(defaults, v);
  switch (r.kind) {
    case Kind::kReal: return fmt_num(v.x[0], 15);
    case Kind::kInteger: return fmt_int(v.i);
    case Kind::kBoolean: return v.b ? "true" : "false";
    case Kind::kChoice: {
      int i = 0;
      for (const char* const* c = r.choices; c != nullptr && *c != nullptr; ++c, ++i) {
        if (i == v.choice) {
          return std::string("\"") + *c + "\"";
        }
      }
      return "";
    }
    case Kind::kString:
    case Kind::kEpoch: return v.s.empty() ? "" : "\"" + v.s + "\"";
    default: break;
  }
  std::string s = "[";
  for (std::uint32_t k = 0; k < v.count; ++k) {
    if (r.kind == Kind::kInertia && k % 3 == 0) {
      s += k == 0 ? "[" : "], [";
    } else if (k > 0) {
      s += ", ";
    }
    s += fmt_num(v.x[k], 15);
  }
  return s + (r.kind == Kind::kInertia ? "]]" : "]");
}

template <class T>
void append_markdown(std::string& out, const Row<T>* rows, std::size_t count,
                     const T& defaults) {
  for (std::size_t i = 0; i < count; ++i) {
    const Row<T>& r = rows[i];
    std::string lo;
    std::string hi;
    if (r.kind == Kind::kInteger) {
      lo = fmt_int(r.imin);
      hi = fmt_int(r.imax);
    } else {
      if (std::isfinite(r.min)) lo = (r.min_open ? "> " : "") + fmt_num(r.min, 6);
      if (std::isfinite(r.max)) hi = (r.max_open ? "< " : "") + fmt_num(r.max, 6);
    }
    if (r.dyn_min_text != nullptr) lo += (lo.empty() ? ">= " : "; >= ") + std::string(r.dyn_min_text);
    if (r.dyn_max_text != nullptr) hi += (hi.empty() ? "<= " : "; <= ") + std::string(r.dyn_max_text);
    if (r.kind == Kind::kInertia && !lo.empty()) {
      lo += " (each principal moment)";
    }
    const char* need = r.need == Need::kRequired ? "yes"
                       : r.need == Need::kOptional ? "no" : "conditional";
    out += "| `" + std::string(r.section) + "` | `" + r.key + "` | `" + r.member + "` | " +
           md_escape(kind_text(r)) + " | " + md_escape(lo) + " | " + md_escape(hi) + " | " +
           r.unit + " | " + need + " | " + md_escape(default_text(r, defaults)) + " | " +
           md_escape(r.doc) + " |\n";
  }
}

// ---------------------------------------------------------------------------------------------
// Reads a configuration file: a regular file of at most `max_bytes`, refused otherwise with
// the reason ("is a directory", "is a FIFO", "is a character device", "is N bytes, larger
// than ..."). Opened with O_NONBLOCK (a FIFO or a device cannot block the open) and checked
// with fstat on that descriptor before a byte is read, so /dev/zero, a FIFO and a directory
// are refused at once. On failure `why` holds "cannot open: <strerror>" or the reason.
// (Defined in src/task/config.cpp, library acs_task_config.)
bool read_regular_file(const char* path, std::size_t max_bytes, std::string& text,
                       std::string& why);

}  // namespace acs::config
