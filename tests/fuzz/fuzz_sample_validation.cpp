// The DDS sample path of the ACS task without the bus: acs_msg_SensorSample (the idlc type)
// and acs_msg_ModeCommand sequences through the executive's pure functions, in the order
// Executive::process_sample and handle_commands use them: publisher-restart detection
// (sequence 1 after a history → gate reset and Controller::restart), SampleGate::check,
// to_inputs, Controller::step, fill_torque; apply_mode_command for commands (with the
// executive's counter rule); declare_input_loss for the link timeout.
//
// Input: u8 configuration (acs.toml, acs-example2.toml, acs-realistic.toml), then up to 500
// operations. Properties (abort on violation):
//   * gate: accepted + duplicates + out_of_order == checks; every verdict and the missing
//     count equal a reference model of the rule in sample_gate.hpp;
//   * controller: the contract of every step (fuzz_common.hpp check_step);
//   * fill_torque: the TorqueCommand carries the same finite, limited torque, the mode and
//     status as bytes of valid values, and the answered sample's sequence and time;
//   * apply_mode_command: a documented Status (kBadMode for an unknown kind).
#include <cstring>

#include "fuzz_common.hpp"
#include "fuzz_inputs.hpp"
#include "task/executive.hpp"
#include "task/sample_gate.hpp"

using namespace acs;
using acs::fuzz::Bytes;

namespace {

// The gate's rule, written independently.
struct GateModel {
  bool have = false;
  std::uint64_t seq = 0;
  std::int64_t t = 0;
  std::uint64_t checks = 0;
  std::uint64_t missing = 0;
  task::SampleVerdict check(std::uint64_t s, std::int64_t t_ns) {
    ++checks;
    if (have && s == seq) return task::SampleVerdict::kDuplicate;
    if (have && s < seq) return task::SampleVerdict::kOutOfOrder;
    if (have && t_ns <= t) return task::SampleVerdict::kTimeNotIncreasing;
    if (have) missing += s - seq - 1;
    have = true;
    seq = s;
    t = t_ns;
    return task::SampleVerdict::kAccept;
  }
};

void put(const Vec3& v, double out[3]) {
  out[0] = v.x();
  out[1] = v.y();
  out[2] = v.z();
}

acs_msg_SensorSample make_sample(Bytes& b, std::uint64_t& seq, std::int64_t& t_ns) {
  acs_msg_SensorSample s{};
  const std::uint8_t k = b.u8();
  if (k < 200) {
    seq += 1 + (k < 180 ? 0 : b.u8());  // the next one, or a gap
  } else if (k < 215) {
    seq = 1;                            // the publisher restarted
  } else if (k < 230) {
    seq -= b.u8();                      // a repeat or an older one (wraps below 0)
  } else {
    seq = b.u64();
  }
  s.sequence_number = seq;
  t_ns = fuzz::next_time(b, t_ns);
  s.t_ns = t_ns;
  const fuzz::PlausibleSample p = fuzz::plausible_sample(b);
  put(p.omega, s.omega_BI_B);
  s.lambda_IB[0] = p.lambda.w();
  s.lambda_IB[1] = p.lambda.x();
  s.lambda_IB[2] = p.lambda.y();
  s.lambda_IB[3] = p.lambda.z();
  put(p.q_B, s.q_B);
  put(p.r_G, s.r_G_m);
  put(p.v_G, s.v_G_m_s);
  const std::uint8_t f = b.u8();
  s.flags = (f & 0x80) ? b.u32() : 0x0fu;  // mostly all valid; else any 32 bits
  return s;
}

acs_msg_ModeCommand make_command(Bytes& b, std::uint64_t& counter, std::int64_t t_ns) {
  acs_msg_ModeCommand m{};
  const std::uint8_t k = b.u8();
  counter = k < 220 ? counter + 1 : b.u64();
  m.counter = counter;
  static constexpr std::uint8_t kKinds[] = {acs_msg_MODE_STANDBY, acs_msg_MODE_STABILIZE,
                                            acs_msg_MODE_REORIENT, acs_msg_MODE_SAFE,
                                            acs_msg_TARGET_POINTING_AXIS, acs_msg_TARGET_INERTIAL};
  const std::uint8_t kind = b.u8();
  m.kind = kind < 240 ? kKinds[kind % 6] : kind;
  m.t1_s = static_cast<double>(t_ns) * 1e-9 + 1.0 + 3000.0 * (0.5 + 0.5 * b.unit_interval());
  const Vec3 q = fuzz::plausible_unit(b);
  put(q, m.q_B_t1);
  put(q, m.vector);
  std::uint32_t mask = (k & 1) ? b.u32() : 0u;
  m.t1_s = fuzz::maybe_raw(b, mask, m.t1_s);
  for (int i = 0; i < 3; ++i) m.q_B_t1[i] = fuzz::maybe_raw(b, mask, m.q_B_t1[i]);
  for (int i = 0; i < 3; ++i) m.q_B_dot_t1[i] = fuzz::maybe_raw(b, mask, 0.0);
  for (int i = 0; i < 3; ++i) m.vector[i] = fuzz::maybe_raw(b, mask, m.vector[i]);
  return m;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  Bytes b(data, size);
  Controller c;
  FUZZ_CHECK(c.configure(fuzz::base_params(b.u8())).status == Status::kOk);
  task::SampleGate gate;
  GateModel model;
  std::uint64_t seq = 0;
  std::int64_t t_ns = 0;
  std::uint64_t counter = 0;
  std::uint64_t last_counter = 0;
  bool have_counter = false;
  std::uint64_t torque_sequence = 0;
  ControllerOutputs out;

  for (int n = 0; n < 500 && !b.empty(); ++n) {
    const std::uint8_t op = b.u8();
    if (op < 220) {
      const acs_msg_SensorSample s = make_sample(b, seq, t_ns);
      // Executive::process_sample, without the bus and the age check.
      if (s.sequence_number == 1 && gate.last_sequence() > 1) {
        gate.reset();
        c.restart();
        model.have = false;
      }
      const task::SampleVerdict v = gate.check(s.sequence_number, s.t_ns);
      const task::SampleVerdict expected = model.check(s.sequence_number, s.t_ns);
      FUZZ_CHECK(v == expected);
      const task::GateCounters& g = gate.counters();
      FUZZ_CHECK(g.accepted + g.duplicates + g.out_of_order == model.checks);
      FUZZ_CHECK(g.missing == model.missing);
      FUZZ_CHECK(gate.last_sequence() == model.seq);
      if (v != task::SampleVerdict::kAccept) {
        continue;
      }
      const Status st = c.step(task::to_inputs(s), out);
      fuzz::check_step(c, st, out);
      acs_msg_TorqueCommand cmd;
      task::fill_torque(out, ++torque_sequence, s, cmd);
      FUZZ_CHECK(cmd.sequence_number == torque_sequence);
      FUZZ_CHECK(cmd.sample_sequence == s.sequence_number && cmd.t_ns == s.t_ns);
      const Vec3& lim = c.params().torque_limit_B_Nm;
      for (int i = 0; i < 3; ++i) {
        FUZZ_CHECK(std::isfinite(cmd.torque_B_Nm[i]) && std::fabs(cmd.torque_B_Nm[i]) <= lim[i]);
        FUZZ_CHECK(cmd.torque_B_Nm[i] == out.torque_B_Nm[i]);
      }
      FUZZ_CHECK(cmd.mode < kModeCount);
      FUZZ_CHECK(fuzz::documented(static_cast<Status>(cmd.status)));
      FUZZ_CHECK(cmd.status == static_cast<std::uint8_t>(st));
    } else if (op < 250) {
      const acs_msg_ModeCommand m = make_command(b, counter, t_ns);
      // Executive::handle_commands: a repeated or older counter is refused before the
      // controller sees it.
      if (have_counter && m.counter <= last_counter) {
        continue;
      }
      have_counter = true;
      last_counter = m.counter;
      const Status st = task::apply_mode_command(c, m);
      FUZZ_CHECK(fuzz::documented(st));
      const bool known = m.kind <= acs_msg_MODE_SAFE || m.kind == acs_msg_TARGET_POINTING_AXIS ||
                         m.kind == acs_msg_TARGET_INERTIAL;
      if (!known) {
        FUZZ_CHECK(st == Status::kBadMode);
      }
      FUZZ_CHECK(fuzz::valid_mode(c.mode()));
    } else {
      c.declare_input_loss();  // Executive::check_link after sample_timeout_s
      FUZZ_CHECK(fuzz::valid_mode(c.mode()));
    }
  }
  return 0;
}
