// SPDX-License-Identifier: Apache-2.0
// Controller::step with arbitrary parameters, inputs and commands.
//
// Input layout (all optional; an exhausted input reads as zeros):
//   u8 base (config/acs.toml, acs-example2.toml, acs-realistic.toml), u8 n_mutations,
//   n × (u8 field, u8 kind, value bytes) on the parameter set, then up to 400 operations:
//   step with a plausible sample corrupted by raw bit patterns, or a command
//   (request_mode with any byte, request_reorient with fuzzed t1/q/q̇, set_pointing_axis,
//   set_inertial_target, declare_input_loss, resume_stream).
// Properties (abort on violation):
//   * validate() rejecting the set ⇒ configure() returns the same status and field, and the
//     controller configured before behaves exactly like a twin that never saw the bad set;
//   * validate() accepting it ⇒ configure() returns kOk;
//   * after every step: the returned status is a documented Status and equals out.status,
//     out.mode is a valid Mode and the active one, the torque is finite with
//     |M_i| <= torque_limit_i, STANDBY gives zero torque;
//   * every command returns a documented Status.
#include <cstring>

#include "fuzz_common.hpp"
#include "fuzz_inputs.hpp"

using namespace acs;
using acs::fuzz::Bytes;

namespace {

double mutated(Bytes& b, double base) {
  const std::uint8_t kind = b.u8();
  switch (kind % 4) {
    case 0: return b.raw_double();
    case 1: return b.special_or_raw();
    case 2: return -base;
    default: {
      // A power-of-two scale of the valid value: mostly still accepted by validate().
      const int e = static_cast<std::int8_t>(b.u8()) / 4;
      return std::ldexp(base == 0.0 ? 1.0 : base, e);
    }
  }
}

void mutate(ControllerParams& p, Bytes& b) {
  const std::uint8_t field = b.u8();
  switch (field % 49) {
    case 0: case 1: case 2: case 3: case 4: case 5: {
      // Inertia: a symmetric pair (or a diagonal element), or one element alone.
      const int i = (field % 49) % 3;
      const int j = ((field % 49) / 3 + i) % 3;
      const double v = mutated(b, p.J_B(i, j));
      p.J_B(i, j) = v;
      if ((b.u8() & 1) == 0) p.J_B(j, i) = v;
      break;
    }
    case 6: case 7: case 8: p.e_B[field % 49 - 6] = mutated(b, p.e_B[field % 49 - 6]); break;
    case 9: case 10: case 11: p.stabilization.k1[field % 49 - 9] = mutated(b, p.stabilization.k1[field % 49 - 9]); break;
    case 12: case 13: case 14: p.stabilization.k2[field % 49 - 12] = mutated(b, p.stabilization.k2[field % 49 - 12]); break;
    case 15: case 16: case 17: p.tracking.k1[field % 49 - 15] = mutated(b, p.tracking.k1[field % 49 - 15]); break;
    case 18: case 19: case 20: p.tracking.k2[field % 49 - 18] = mutated(b, p.tracking.k2[field % 49 - 18]); break;
    case 21: case 22: case 23: p.torque_limit_B_Nm[field % 49 - 21] = mutated(b, p.torque_limit_B_Nm[field % 49 - 21]); break;
    case 24: p.spin_damping_per_s = mutated(b, p.spin_damping_per_s); break;
    case 25: p.safe_rate_gain_per_s = mutated(b, p.safe_rate_gain_per_s); break;
    case 26: p.guidance.kind = static_cast<GuidanceKind>(b.u8() % 3); break;
    case 27: {
      p.guidance.q_I = fuzz::plausible_unit(b);
      const int i = b.u8() % 3;
      if (b.u8() & 1) p.guidance.q_I[i] = mutated(b, p.guidance.q_I[i]);
      break;
    }
    case 28: p.guidance.station_lat_rad = mutated(b, p.guidance.station_lat_rad); break;
    case 29: p.guidance.station_lon_rad = mutated(b, p.guidance.station_lon_rad); break;
    case 30: p.guidance.station_height_m = mutated(b, p.guidance.station_height_m); break;
    case 31: p.guidance.earth.mu_m3_s2 = mutated(b, p.guidance.earth.mu_m3_s2); break;
    case 32: p.guidance.earth.rate_rad_s = mutated(b, p.guidance.earth.rate_rad_s); break;
    case 33: p.guidance.earth.theta0_rad = mutated(b, p.guidance.earth.theta0_rad); break;
    case 34: p.guidance.min_range_m = mutated(b, p.guidance.min_range_m); break;
    case 35: p.planner.delta_min = mutated(b, p.planner.delta_min); break;
    case 36: p.planner.min_duration_s = mutated(b, p.planner.min_duration_s); break;
    case 37: p.planner.max_duration_s = mutated(b, p.planner.max_duration_s); break;
    case 38: p.planner.unit_tol = mutated(b, p.planner.unit_tol); break;
    case 39: p.planner.max_rate = mutated(b, p.planner.max_rate); break;
    case 40: p.planner.allow_via_point = (b.u8() & 1) != 0; p.use_measured_q_B = (b.u8() & 1) != 0; break;
    case 41: p.unit_renorm_tol = mutated(b, p.unit_renorm_tol); break;
    case 42: p.max_rate_rad_s = mutated(b, p.max_rate_rad_s); break;
    case 43: p.min_orbit_radius_m = mutated(b, p.min_orbit_radius_m);
             p.max_orbit_radius_m = mutated(b, p.max_orbit_radius_m); break;
    case 44: p.max_speed_m_s = mutated(b, p.max_speed_m_s); p.nav_hold_s = mutated(b, p.nav_hold_s); break;
    case 45: p.antipodal_cone_rad = mutated(b, p.antipodal_cone_rad); break;
    case 46: p.invalid_steps_to_safe = b.u8() % 12; p.valid_steps_to_recover = b.u8() % 12; break;
    case 47:
      p.guidance.policy = static_cast<PassPolicy>(b.u8() % 4);
      p.guidance.preposition_lead_s = mutated(b, p.guidance.preposition_lead_s);
      p.guidance.prediction.steps_per_cycle = b.u8() % 9;
      break;
    default: p.initial_mode = static_cast<Mode>(b.u8() % 6); fuzz::set_law(p, b.u8() % 3); break;
  }
}

ControllerInputs make_inputs(Bytes& b, std::int64_t& t_ns) {
  ControllerInputs in;
  t_ns = fuzz::next_time(b, t_ns);
  in.t_ns = t_ns;
  const fuzz::PlausibleSample s = fuzz::plausible_sample(b);
  in.omega_BI_B = s.omega;
  in.lambda_IB = s.lambda;
  in.q_B_meas = s.q_B;
  in.r_G_m = s.r_G;
  in.v_G_m_s = s.v_G;
  const std::uint8_t flags = b.u8();
  // Mostly all valid (so the pointing modes get usable samples); the high bit picks flags.
  const std::uint8_t f = (flags & 0x80) ? flags : 0x0f;
  in.omega_valid = (f & 1) != 0;
  in.attitude_valid = (f & 2) != 0;
  in.q_B_valid = (f & 4) != 0;
  in.nav_valid = (f & 8) != 0;
  // Measurement times: mostly none; else an age from the next byte, in steps of 10 ms,
  // which may be absurd (negative: in the future; beyond max_measurement_age_s).
  if ((f & 0x10) != 0) {
    in.attitude_time_valid = true;
    // Wrapping arithmetic: t_ns may be anywhere in the int64 range.
    in.attitude_t_ns = static_cast<std::int64_t>(
        static_cast<std::uint64_t>(t_ns) -
        static_cast<std::uint64_t>(static_cast<std::int64_t>(static_cast<std::int8_t>(b.u8())) *
                                   10'000'000));
  }
  if ((f & 0x20) != 0) {
    in.nav_time_valid = true;
    in.nav_t_ns = static_cast<std::int64_t>(static_cast<std::uint64_t>(t_ns) -
                                            static_cast<std::uint64_t>(b.u8()) * 10'000'000u);
  }
  return in;
}

// Steps every controller in `cs` with the same inputs; checks the output contract and that
// the twins (when n == 2) agree to the bit.
void step_all(const ControllerInputs& in, Controller* cs[], int n) {
  ControllerOutputs first;
  for (int i = 0; i < n; ++i) {
    ControllerOutputs out;
    const Status st = cs[i]->step(in, out);
    fuzz::check_step(*cs[i], st, out);
    if (i == 0) {
      first = out;
    } else {
      FUZZ_CHECK(std::memcmp(out.torque_B_Nm.data(), first.torque_B_Nm.data(),
                             sizeof(double) * 3) == 0);
      FUZZ_CHECK(out.status == first.status);
      FUZZ_CHECK(out.mode == first.mode);
    }
  }
}

// Applies one operation to every controller in `cs` (the same operation: twins must agree).
// Returns false when the input is exhausted.
bool operate(Bytes& b, Controller* cs[], int n, std::int64_t& t_ns) {
  if (b.empty()) {
    return false;
  }
  const std::uint8_t op = b.u8();
  if (op < 160) {
    step_all(make_inputs(b, t_ns), cs, n);
    return true;
  }
  Status sts[2] = {Status::kOk, Status::kOk};
  bool has_status = true;
  switch (op % 8) {
    case 0: {
      const Mode m = static_cast<Mode>(b.u8() % 8);
      for (int i = 0; i < n; ++i) sts[i] = cs[i]->request_mode(m);
      break;
    }
    case 1: case 2: {
      // t1 relative to the last sample time (the time base the controller checks), or raw.
      const std::uint8_t k = b.u8();
      double t1 = static_cast<double>(t_ns) * 1e-9 + 1.0 + 2000.0 * (0.5 + 0.5 * b.unit_interval());
      if (k >= 200) t1 = b.special_or_raw();
      Vec3 q1 = fuzz::plausible_unit(b);
      Vec3 qd1 = Vec3(b.unit_interval(), b.unit_interval(), b.unit_interval()) * 1e-3;
      qd1 -= qd1.dot(q1) * q1;
      std::uint32_t mask = (k & 1) ? b.u32() : 0u;
      for (int i = 0; i < 3; ++i) q1[i] = fuzz::maybe_raw(b, mask, q1[i]);
      for (int i = 0; i < 3; ++i) qd1[i] = fuzz::maybe_raw(b, mask, qd1[i]);
      for (int i = 0; i < n; ++i) sts[i] = cs[i]->request_reorient(t1, q1, qd1);
      break;
    }
    case 3: {
      Vec3 e = fuzz::plausible_unit(b);
      std::uint32_t mask = b.u8();
      for (int i = 0; i < 3; ++i) e[i] = fuzz::maybe_raw(b, mask, e[i]);
      for (int i = 0; i < n; ++i) sts[i] = cs[i]->set_pointing_axis(e);
      break;
    }
    case 4: {
      Vec3 q = fuzz::plausible_unit(b);
      std::uint32_t mask = b.u8();
      for (int i = 0; i < 3; ++i) q[i] = fuzz::maybe_raw(b, mask, q[i]);
      for (int i = 0; i < n; ++i) sts[i] = cs[i]->set_inertial_target(q);
      break;
    }
    case 5:
      for (int i = 0; i < n; ++i) cs[i]->declare_input_loss();
      has_status = false;
      break;
    case 6:
      for (int i = 0; i < n; ++i) cs[i]->resume_stream();
      has_status = false;
      break;
    default: {
      // A burst of up to 31 steps.
      const std::uint8_t count = b.u8() % 32;
      for (std::uint8_t k = 0; k < count; ++k) {
        step_all(make_inputs(b, t_ns), cs, n);
      }
      has_status = false;
      break;
    }
  }
  if (has_status) {
    for (int i = 0; i < n; ++i) {
      FUZZ_CHECK(fuzz::documented(sts[i]));
      FUZZ_CHECK(sts[i] == sts[0]);
    }
  }
  for (int i = 0; i < n; ++i) {
    FUZZ_CHECK(fuzz::valid_mode(cs[i]->mode()));
    FUZZ_CHECK(fuzz::valid_mode(cs[i]->commanded_mode()));
  }
  return true;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  Bytes b(data, size);
  const ControllerParams& base = fuzz::base_params(b.u8());
  ControllerParams p = base;
  const int n_mut = b.u8() % 8;
  for (int i = 0; i < n_mut; ++i) {
    mutate(p, b);
  }

  Controller c;
  const ValidationResult v = validate(p);
  FUZZ_CHECK(fuzz::documented(v.status));
  FUZZ_CHECK(v.field != nullptr);
  std::int64_t t_ns = 0;
  if (v.status == Status::kOk) {
    const ValidationResult r = c.configure(p);
    FUZZ_CHECK(r.status == Status::kOk);
    FUZZ_CHECK(c.configured());
    Controller* cs[1] = {&c};
    for (int k = 0; k < 400 && operate(b, cs, 1, t_ns); ++k) {
    }
    return 0;
  }

  // Rejected: configure() says the same, and the controller keeps the set it had. Steps and
  // commands before the bad set, then the bad set, then more: the result must equal a twin's.
  FUZZ_CHECK(v.field[0] != '\0');
  Controller twin;
  FUZZ_CHECK(c.configure(base).status == Status::kOk);
  FUZZ_CHECK(twin.configure(base).status == Status::kOk);
  Controller* cs[2] = {&c, &twin};
  const int before = b.u8() % 16;
  for (int k = 0; k < before && operate(b, cs, 2, t_ns); ++k) {
  }
  const ValidationResult r = c.configure(p);
  FUZZ_CHECK(r.status == v.status);
  FUZZ_CHECK(std::strcmp(r.field, v.field) == 0);
  FUZZ_CHECK(c.configured());
  for (int k = 0; k < 400 && operate(b, cs, 2, t_ns); ++k) {
  }
  const ControllerCounters& a = c.counters();
  const ControllerCounters& t = twin.counters();
  FUZZ_CHECK(a.steps == t.steps && a.inputs_rejected == t.inputs_rejected &&
             a.safe_entries == t.safe_entries && a.plans_built == t.plans_built &&
             a.commands_accepted == t.commands_accepted);
  return 0;
}
