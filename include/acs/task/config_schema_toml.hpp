// SPDX-License-Identifier: Apache-2.0
// The rows of acs/task/config_schema.hpp applied to toml++ nodes: type and range checks of
// one key, the rows of one table (missing required keys, unknown keys), and the bounds
// relative to other keys. Include after <toml++/toml.h> (header-only, TOML_EXCEPTIONS 0, as
// both loaders do). No exceptions; problems are returned in a Problem (the first one wins).
#pragma once

#ifndef TOMLPLUSPLUS_H
#error "include <toml++/toml.h> (TOML_HEADER_ONLY 1, TOML_EXCEPTIONS 0) before this header"
#endif

#include <cmath>
#include <optional>
#include <string>
#include <string_view>

#include "acs/task/config_schema.hpp"

namespace acs::config {

struct Problem {
  bool failed = false;
  toml::source_region where{};
  std::string key;     // "section.key"
  std::string reason;
};

inline void report(Problem& p, const toml::source_region& where, std::string key,
                   std::string reason) {
  if (p.failed) {
    return;
  }
  p.failed = true;
  p.where = where;
  p.key = std::move(key);
  p.reason = std::move(reason);
}

inline const char* type_name(const toml::node& n) {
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

// A finite number (a TOML integer or float).
inline bool number_of(const toml::node& n, double& out, std::string& why) {
  const std::optional<double> v = n.value<double>();
  if (!n.is_number() || !v) {
    why = std::string("expected a number, got ") + type_name(n);
    return false;
  }
  if (!std::isfinite(*v)) {
    why = "must be finite, got " + fmt_num(*v);
    return false;
  }
  out = *v;
  return true;
}

// `count` numbers of an array into v.x, each within the row's range.
template <class T>
bool numbers_of(const toml::node& n, const Row<T>& r, const std::string& full,
                std::uint32_t count, double* out, Problem& p) {
  const toml::array* a = n.as_array();
  if (a == nullptr || a->size() != count) {
    const std::string got = a == nullptr ? std::string(type_name(n))
                                         : "an array of " + fmt_int(static_cast<std::int64_t>(a->size()));
    report(p, n.source(), full,
           "expected an array of " + fmt_int(count) + " numbers, got " + got);
    return false;
  }
  for (std::uint32_t i = 0; i < count; ++i) {
    const toml::node& e = (*a)[i];
    std::string why;
    if (!number_of(e, out[i], why)) {
      report(p, e.source(), full, why);
      return false;
    }
    const std::string range = out_of_range(r, out[i]);
    if (!range.empty()) {
      report(p, e.source(), full, "every element " + range);
      return false;
    }
  }
  return true;
}

// Reads node `n` as row `r` (full name `full` for messages) into `v`. kEpoch is the
// loader's own business: v.s is set for a string, nothing for a date-time.
template <class T>
bool read_node(const toml::node& n, const Row<T>& r, const std::string& full, Value& v,
               Problem& p) {
  std::string why;
  switch (r.kind) {
    case Kind::kReal: {
      if (!number_of(n, v.x[0], why)) {
        report(p, n.source(), full, why);
        return false;
      }
      v.count = 1;
      const std::string range = out_of_range(r, v.x[0]);
      if (!range.empty()) {
        report(p, n.source(), full, range);
        return false;
      }
      return true;
    }
    case Kind::kInteger: {
      if (!n.is_integer()) {
        report(p, n.source(), full, std::string("expected an integer, got ") + type_name(n));
        return false;
      }
      v.i = *n.value<std::int64_t>();
      const std::string range = int_out_of_range(r, v.i);
      if (!range.empty()) {
        report(p, n.source(), full, range);
        return false;
      }
      return true;
    }
    case Kind::kBoolean:
      if (!n.is_boolean()) {
        report(p, n.source(), full, std::string("expected true or false, got ") + type_name(n));
        return false;
      }
      v.b = *n.value<bool>();
      return true;
    case Kind::kChoice:
    case Kind::kString:
    case Kind::kEpoch: {
      if (r.kind == Kind::kEpoch && n.is_date_time()) {
        return true;
      }
      const std::optional<std::string_view> s = n.value<std::string_view>();
      if (!n.is_string() || !s) {
        report(p, n.source(), full, std::string("expected a string, got ") + type_name(n));
        return false;
      }
      v.s = std::string(*s);
      if (r.kind != Kind::kChoice) {
        return true;
      }
      int i = 0;
      for (const char* const* c = r.choices; c != nullptr && *c != nullptr; ++c, ++i) {
        if (v.s == *c) {
          v.choice = i;
          return true;
        }
      }
      report(p, n.source(), full,
             "unknown value \"" + v.s + "\"; expected one of " + choices_text(r));
      return false;
    }
    case Kind::kRealOrVec3:
      if (n.is_number()) {
        if (!number_of(n, v.x[0], why)) {
          report(p, n.source(), full, why);
          return false;
        }
        const std::string range = out_of_range(r, v.x[0]);
        if (!range.empty()) {
          report(p, n.source(), full, range);
          return false;
        }
        v.x[1] = v.x[2] = v.x[0];
        v.count = 3;
        return true;
      }
      if (!n.is_array()) {
        report(p, n.source(), full,
               std::string("expected a number or an array of 3 numbers, got ") + type_name(n));
        return false;
      }
      [[fallthrough]];
    case Kind::kVec3:
      v.count = 3;
      return numbers_of(n, r, full, 3, v.x, p);
    case Kind::kUnitVec3:
    case Kind::kQuat: {
      const std::uint32_t count = r.kind == Kind::kQuat ? 4u : 3u;
      v.count = count;
      if (!numbers_of(n, r, full, count, v.x, p)) {
        return false;
      }
      double sq = 0.0;
      for (std::uint32_t i = 0; i < count; ++i) sq += v.x[i] * v.x[i];
      const double norm = std::sqrt(sq);
      if (!(std::fabs(norm - 1.0) <= 1e-6)) {
        report(p, n.source(), full,
               std::string(r.kind == Kind::kQuat ? "must be a unit quaternion, scalar first"
                                                 : "must be a unit vector") +
                   " (|norm - 1| <= 1e-6), norm is " + fmt_num(norm, 12));
        return false;
      }
      if (r.kind == Kind::kUnitVec3) {
        for (std::uint32_t i = 0; i < count; ++i) v.x[i] /= norm;
      }
      return true;
    }
    case Kind::kInertia: {
      const toml::array* rows = n.as_array();
      if (rows == nullptr || rows->size() != 3) {
        report(p, n.source(), full,
               "expected 3 rows of 3 numbers, [[Jxx, Jxy, Jxz], [...], [...]]");
        return false;
      }
      Row<T> plain = r;  // the elements: finite; the moments are checked below
      plain.min = -kNoBound;
      plain.max = kNoBound;
      for (std::uint32_t k = 0; k < 3; ++k) {
        if (!numbers_of((*rows)[k], plain, full, 3, v.x + 3 * k, p)) {
          return false;
        }
      }
      v.count = 9;
      const std::string bad = inertia_problem(v.x, r.min, r.max, r.unit);
      if (!bad.empty()) {
        report(p, n.source(), full, bad);
        return false;
      }
      return true;
    }
  }
  return false;
}

inline std::string full_name(std::string_view path, const char* key) {
  return std::string(path) + "." + key;
}

// Every key of `t` must have a row of `section`; `path` names the table in messages
// ("command[2]" for the third [[command]]).
template <class T>
bool check_keys(const toml::table& t, const char* section, std::string_view path,
                const Row<T>* rows, std::size_t count, Problem& p) {
  for (const auto& [key, node] : t) {
    bool known = false;
    std::string allowed;
    for (std::size_t i = 0; i < count; ++i) {
      if (std::strcmp(rows[i].section, section) == 0) {
        known = known || key.str() == rows[i].key;
        allowed += (allowed.empty() ? "" : ", ") + std::string(rows[i].key);
      }
    }
    if (!known) {
      report(p, node.source(), std::string(path) + "." + std::string(key.str()),
             "unknown key (allowed in [" + std::string(path) + "]: " + allowed + ")");
      return false;
    }
  }
  return true;
}

// Reads every key of `section` present in `t` (null: the table is absent) into `target`;
// a missing required key is reported at the table (or at `fallback`).
template <class T>
bool read_table(const toml::table* t, const char* section, std::string_view path,
                const Row<T>* rows, std::size_t count, T& target,
                const toml::source_region& fallback, Problem& p) {
  for (std::size_t i = 0; i < count && !p.failed; ++i) {
    const Row<T>& r = rows[i];
    if (std::strcmp(r.section, section) != 0) {
      continue;
    }
    const toml::node* n = t == nullptr ? nullptr : t->get(r.key);
    if (n == nullptr) {
      if (r.need == Need::kRequired) {
        report(p, t != nullptr ? t->source() : fallback, full_name(path, r.key),
               "missing required key");
      }
      continue;
    }
    Value v;
    if (read_node(*n, r, full_name(path, r.key), v, p) && r.set != nullptr) {
      r.set(target, v);
    }
  }
  return !p.failed;
}

// The bounds relative to other keys (Row::dyn_min, dyn_max) of `section`, on the values in
// `target` (to 1e-12 relative: a bound is computed, the value is written in decimal):
// reported at the key, or at the table for a default that does not fit.
template <class T>
bool check_relative(const toml::table* t, const char* section, std::string_view path,
                    const Row<T>* rows, std::size_t count, const T& target,
                    const toml::source_region& fallback, Problem& p) {
  for (std::size_t i = 0; i < count && !p.failed; ++i) {
    const Row<T>& r = rows[i];
    if (std::strcmp(r.section, section) != 0 || r.get == nullptr ||
        (r.dyn_min == nullptr && r.dyn_max == nullptr)) {
      continue;
    }
    const toml::node* n = t == nullptr ? nullptr : t->get(r.key);
    Value v;
    r.get(target, v);
    const std::uint32_t elems = v.count == 0 ? 1u : v.count;
    for (std::uint32_t k = 0; k < elems && !p.failed; ++k) {
      const double x = v.x[k];
      const toml::source_region& where =
          n == nullptr ? (t != nullptr ? t->source() : fallback)
          : (n->is_array() && n->as_array()->size() == elems ? (*n->as_array())[k].source()
                                                              : n->source());
      const std::string which = n == nullptr ? "the default " : (elems > 1 ? "every element " : "");
      if (r.dyn_min != nullptr) {
        const double lo = r.dyn_min(target);
        if (x < lo - 1e-12 * std::fabs(lo)) {  // 3 / 10 is 0.30000000000000004
          report(p, where, full_name(path, r.key),
                 which + "must be >= " + with_unit(fmt_num(lo, 6), r.unit) + " (" +
                     r.dyn_min_text + "), got " + fmt_num(x));
        }
      }
      if (!p.failed && r.dyn_max != nullptr) {
        const double hi = r.dyn_max(target);
        if (x > hi + 1e-12 * std::fabs(hi)) {
          report(p, where, full_name(path, r.key),
                 which + "must be <= " + with_unit(fmt_num(hi, 6), r.unit) + " (" +
                     r.dyn_max_text + "), got " + fmt_num(x));
        }
      }
    }
  }
  return !p.failed;
}

}  // namespace acs::config
