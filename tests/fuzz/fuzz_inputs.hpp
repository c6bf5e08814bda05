// SPDX-License-Identifier: Apache-2.0
// Input builders shared by the controller and sample-validation harnesses: the base
// parameter sets (the repository's controller configurations) and physically plausible
// sensor values that the fuzzer then corrupts field by field with raw bit patterns.
#pragma once

#include <cstdio>

#include "fuzz_common.hpp"
#include "acs/task/config.hpp"

namespace acs::fuzz {

// config/acs.toml (ground station), acs-example2.toml (inertial direction) and
// acs-realistic.toml, loaded once with the task's own loader.
inline const ControllerParams& base_params(std::uint8_t which) {
  static ControllerParams bases[3];
  static bool loaded = false;
  if (!loaded) {
    const char* files[3] = {ACS_SOURCE_DIR "/config/acs.toml",
                            ACS_SOURCE_DIR "/config/acs-example2.toml",
                            ACS_SOURCE_DIR "/config/acs-realistic.toml"};
    for (int i = 0; i < 3; ++i) {
      task::TaskConfig cfg;
      task::ConfigError err;
      if (!task::load_task_config(files[i], cfg, err)) {
        std::fprintf(stderr, "fuzz: cannot load the base configuration: %s\n", err.message);
        std::abort();
      }
      bases[i] = cfg.controller;
    }
    loaded = true;
  }
  return bases[which % 3];
}

// A unit vector from 3 × 16 bits (the x axis when all are zero).
inline Vec3 plausible_unit(Bytes& b) {
  Vec3 v(b.unit_interval(), b.unit_interval(), b.unit_interval());
  const double n = v.norm();
  return n > 1e-3 ? Vec3(v / n) : Vec3(Vec3::UnitX());
}

inline Quat plausible_quat(Bytes& b) {
  Quat q(b.unit_interval(), b.unit_interval(), b.unit_interval(), b.unit_interval());
  const double n = q.norm();
  if (n < 1e-3) {
    return Quat::Identity();
  }
  q.coeffs() /= n;
  return q;
}

// A value that is either physically plausible (`plausible`) or, when the corruption mask
// selects it, any bit pattern of a double.
inline double maybe_raw(Bytes& b, std::uint32_t& mask, double plausible) {
  const bool corrupt = (mask & 1u) != 0;
  mask >>= 1;
  return corrupt ? b.special_or_raw() : plausible;
}

// Sensor values near an orbit at 6600–8000 km, rates up to ~0.03 rad/s; a 32-bit mask picks
// the components replaced with raw bit patterns (a fresh mask per group of fields).
struct PlausibleSample {
  Vec3 omega = Vec3::Zero();
  Quat lambda = Quat::Identity();
  Vec3 q_B = Vec3::UnitX();
  Vec3 r_G = Vec3::Zero();
  Vec3 v_G = Vec3::Zero();
};

inline PlausibleSample plausible_sample(Bytes& b) {
  PlausibleSample s;
  s.omega = Vec3(b.unit_interval(), b.unit_interval(), b.unit_interval()) * 0.02;
  s.lambda = plausible_quat(b);
  s.q_B = plausible_unit(b);
  const Vec3 dir = plausible_unit(b);
  s.r_G = dir * (6.6e6 + 1.4e6 * (0.5 + 0.5 * b.unit_interval()));
  Vec3 t = dir.cross(plausible_unit(b));
  if (t.norm() < 1e-6) {
    t = dir.cross(Vec3::UnitZ().cross(dir).norm() > 1e-6 ? Vec3(Vec3::UnitZ()) : Vec3(Vec3::UnitX()));
  }
  s.v_G = t.normalized() * 7.5e3;
  const std::uint32_t mask = b.u32();
  if (mask != 0) {
    std::uint32_t m = mask;
    for (int i = 0; i < 3; ++i) s.omega[i] = maybe_raw(b, m, s.omega[i]);
    s.lambda.w() = maybe_raw(b, m, s.lambda.w());
    s.lambda.x() = maybe_raw(b, m, s.lambda.x());
    s.lambda.y() = maybe_raw(b, m, s.lambda.y());
    s.lambda.z() = maybe_raw(b, m, s.lambda.z());
    for (int i = 0; i < 3; ++i) s.q_B[i] = maybe_raw(b, m, s.q_B[i]);
    for (int i = 0; i < 3; ++i) s.r_G[i] = maybe_raw(b, m, s.r_G[i]);
    for (int i = 0; i < 3; ++i) s.v_G[i] = maybe_raw(b, m, s.v_G[i]);
    // Bit 16: scale the whole rate (a rate just above or far above max_rate_rad_s).
    if ((mask >> 16) & 1u) s.omega *= std::ldexp(1.0, static_cast<int>(b.u8() % 64));
  }
  return s;
}

// a + b in two's complement (wraps instead of overflowing: the fuzzer goes near INT64_MAX).
inline std::int64_t add_wrap(std::int64_t a, std::int64_t b) {
  return static_cast<std::int64_t>(static_cast<std::uint64_t>(a) + static_cast<std::uint64_t>(b));
}

// The next sample time: usually a little later, sometimes equal, earlier, or any int64.
inline std::int64_t next_time(Bytes& b, std::int64_t last) {
  const std::uint8_t k = b.u8();
  const std::int64_t d = static_cast<std::int64_t>(b.u16());
  if (k < 200) {
    return add_wrap(last, (d + 1) * 1'000'000);  // 1 ms .. 65.5 s later
  }
  if (k < 215) return last;
  if (k < 230) return add_wrap(last, -d);
  if (k < 245) return add_wrap(last, (d + 1) * 1'000'000'000);  // up to 18 h later
  return b.i64();
}

}  // namespace acs::fuzz
