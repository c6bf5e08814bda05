// SPDX-License-Identifier: Apache-2.0
// Shared helpers of the libFuzzer harnesses: a byte reader that never fails (an exhausted
// input reads as zeros), raw-bit doubles, and the property check that aborts so that
// libFuzzer reports the input.
#pragma once

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>

#include "acs/controller.hpp"
#include "acs/status.hpp"

namespace acs::fuzz {

// Set by a harness to print the decoded input when a property fails (nullptr: nothing).
inline void (*g_describe)() = nullptr;

[[noreturn]] inline void fail(const char* file, int line, const char* what) {
  std::fprintf(stderr, "\nFUZZ PROPERTY VIOLATED at %s:%d: %s\n", file, line, what);
  if (g_describe != nullptr) {
    g_describe();
  }
  std::fflush(stderr);
  std::abort();
}

#define FUZZ_CHECK(cond)                              \
  do {                                                \
    if (!(cond)) {                                    \
      ::acs::fuzz::fail(__FILE__, __LINE__, #cond);   \
    }                                                 \
  } while (0)

class Bytes {
 public:
  Bytes(const std::uint8_t* data, std::size_t size) : p_(data), n_(size) {}

  bool empty() const { return n_ == 0; }
  std::size_t left() const { return n_; }

  void take(void* out, std::size_t k) {
    std::memset(out, 0, k);
    const std::size_t m = k < n_ ? k : n_;
    std::memcpy(out, p_, m);
    p_ += m;
    n_ -= m;
  }
  template <class T>
  T get() {
    T v;
    take(&v, sizeof v);
    return v;
  }
  std::uint8_t u8() { return get<std::uint8_t>(); }
  std::uint16_t u16() { return get<std::uint16_t>(); }
  std::uint32_t u32() { return get<std::uint32_t>(); }
  std::uint64_t u64() { return get<std::uint64_t>(); }
  std::int64_t i64() { return get<std::int64_t>(); }
  // Every bit pattern: NaN (quiet, signalling, any payload), ±Inf, ±0, denormals, huge.
  double raw_double() { return get<double>(); }
  // A value in [-1, 1] from 16 bits.
  double unit_interval() { return static_cast<double>(get<std::int16_t>()) / 32767.0; }

  // One of the values that break numerics most often, or raw bits.
  double special_or_raw() {
    static constexpr double kSpecial[] = {
        0.0, -0.0, 1.0, -1.0, 1e-300, -1e-300, 4.9406564584124654e-324, 2.2250738585072014e-308,
        1e300, -1e300, 1.7976931348623157e308, HUGE_VAL, -HUGE_VAL, NAN, 1e-9, 1e9, 0.5, 2.0};
    const std::uint8_t k = u8();
    if (k < sizeof kSpecial / sizeof kSpecial[0]) {
      return kSpecial[k];
    }
    return raw_double();
  }

 private:
  const std::uint8_t* p_;
  std::size_t n_;
};

// The documented Status values (status.hpp): everything from kOk to kNotInitialized.
inline bool documented(Status s) {
  return static_cast<std::uint8_t>(s) <= static_cast<std::uint8_t>(Status::kNotInitialized) &&
         std::strcmp(to_string(s), "unknown") != 0;
}

inline bool valid_mode(Mode m) { return static_cast<std::uint8_t>(m) < kModeCount; }

// The controller's output contract after one step.
inline void check_step(const Controller& c, Status returned, const ControllerOutputs& out) {
  FUZZ_CHECK(documented(returned));
  FUZZ_CHECK(returned == out.status);
  FUZZ_CHECK(valid_mode(out.mode));
  FUZZ_CHECK(out.mode == c.mode());
  const Vec3& lim = c.params().torque_limit_B_Nm;
  for (int i = 0; i < 3; ++i) {
    FUZZ_CHECK(std::isfinite(out.torque_B_Nm[i]));
    FUZZ_CHECK(std::fabs(out.torque_B_Nm[i]) <= lim[i]);
  }
  if (out.mode == Mode::kStandby) {
    FUZZ_CHECK(out.torque_B_Nm.isZero(0.0));  // STANDBY: zero torque
  }
  if (c.configured()) {
    FUZZ_CHECK(returned != Status::kNotInitialized);
  }
}

// ControllerParams::law (the second stabilization law) when the header has it: the harness
// builds with and without it.
template <class P>
void set_law(P& p, std::uint8_t value) {
  if constexpr (requires { p.law; }) {
    p.law = static_cast<decltype(p.law)>(value);
  } else {
    (void)p;
    (void)value;
  }
}

}  // namespace acs::fuzz
