// SPDX-License-Identifier: Apache-2.0
// The ACS task's executive through the in-memory bus (the code acs_task runs, with a fake
// clock): interleaved sensor samples and mode commands from several writers, sequence
// numbers, sample times, source-time offsets and values chosen by the fuzzer (wrap-around,
// far future, backwards, NaN), clock jumps, writers that vanish, lockstep cycles and
// realtime ticks.
//
// Input: u8 configuration (acs.toml, acs-example2.toml, acs-realistic.toml), then up to 400
// operations. Properties (abort on violation), on every input:
//   * every torque written is finite and within the per-axis limits (SAFE zero torques too);
//   * counts add up: each received sample is answered (a cycle), refused (other writer, out
//     of order, jump, clock ahead) or, in realtime, stale; each command is accepted, rejected or
//     replayed; torques published = cycles + zero torques;
//   * afterwards, a well-behaved writer that starts fresh (sequence 1, its own clock) is used
//     within the resynchronization window (plus one period), and stays used.
#include <cstdlib>
#include <cstring>
#include <new>

#include "acs/task/executive.hpp"
#include "acs/task/in_memory_bus.hpp"
#include "fuzz_common.hpp"
#include "fuzz_inputs.hpp"

using namespace acs;
using acs::fuzz::Bytes;

namespace {

class FakeClock final : public task::Clock {
 public:
  std::int64_t monotonic_ns() noexcept override { return t; }
  std::int64_t t = 0;
};

struct Harness {
  FakeClock clock;
  task::InMemoryBus bus;
  task::Executive exec;
  task::TorqueCommandMsg torques[task::InMemoryBus::kCapacity];
  Vec3 limit = Vec3::Zero();
  std::uint64_t torques_seen = 0;
  std::uint64_t calls = 0;  // lockstep cycles and realtime ticks run
  std::uint64_t commands_pushed = 0;
  std::uint64_t empty_ticks = 0;

  void set_time(std::int64_t t) {
    clock.t = t;
    bus.set_wall_time_ns(t);
  }
  // Events: numbered without a gap (what the bus pushed out is counted), each of a known
  // code at its declared severity, with the mode of a known mode.
  task::EventMsg events[task::InMemoryBus::kCapacity];
  std::uint64_t events_seen = 0;
  std::uint64_t last_event_sequence = 0;
  void drain_events() {
    const int n = bus.take_events(events, task::InMemoryBus::kCapacity);
    for (int i = 0; i < n; ++i) {
      const task::EventMsg& e = events[i];
      FUZZ_CHECK(e.sequence > last_event_sequence);
      last_event_sequence = e.sequence;
      FUZZ_CHECK(std::strcmp(task::to_string(e.code), "UNKNOWN") != 0);
      FUZZ_CHECK(e.severity == task::severity_of(e.code));
      FUZZ_CHECK(e.mode < kModeCount);
      FUZZ_CHECK(std::isfinite(e.x[0]) && std::isfinite(e.x[1]));
      ++events_seen;
    }
    FUZZ_CHECK(events_seen + bus.event_overflows() == bus.events_written());
    FUZZ_CHECK(exec.health().events == bus.events_written());
    FUZZ_CHECK(exec.health().events_dropped == bus.event_overflows());
  }
  void drain() {
    drain_events();
    const int n = bus.take_torques(torques, task::InMemoryBus::kCapacity);
    for (int i = 0; i < n; ++i) {
      const task::TorqueCommandMsg& c = torques[i];
      for (int k = 0; k < 3; ++k) {
        FUZZ_CHECK(std::isfinite(c.torque_B_Nm[k]));
        FUZZ_CHECK(std::fabs(c.torque_B_Nm[k]) <= limit[k]);
      }
      FUZZ_CHECK(c.mode < kModeCount);
      ++torques_seen;
    }
  }
  void check_counts() const {
    const task::TaskHealth& h = exec.health();
    FUZZ_CHECK(h.samples_received == h.cycles + h.samples_other_writer + h.samples_out_of_order +
                                         h.sequence_jumps + h.samples_ahead +
                                         (h.samples_stale - empty_ticks));
    FUZZ_CHECK(h.samples_rejected <= h.cycles);
    // Every torque written reached the bus; beyond one per cycle, at most two SAFE zero
    // torques per executive call (the loss itself, and realtime's one per tick).
    FUZZ_CHECK(h.torques_published == torques_seen);
    FUZZ_CHECK(h.torques_published >= h.cycles);
    FUZZ_CHECK(h.torques_published - h.cycles <= 2 * calls);
    const std::uint64_t handled = h.commands_accepted + h.commands_rejected + h.commands_replayed;
    FUZZ_CHECK(handled <= commands_pushed);
    if (bus.overflows() == 0) {
      FUZZ_CHECK(handled == commands_pushed);
    }
  }
};

Harness* g_h = nullptr;

task::SensorSampleMsg make_sample(Bytes& b, std::uint64_t seq, std::int64_t t_ns) {
  const fuzz::PlausibleSample p = fuzz::plausible_sample(b);
  task::SensorSampleMsg s;
  s.sequence = seq;
  s.t_ns = t_ns;
  s.omega_BI_B = p.omega;
  s.lambda_IB = p.lambda;
  s.q_B = p.q_B;
  s.r_G_m = p.r_G;
  s.v_G_m_s = p.v_G;
  s.flags = b.u8() & 0x1FU;  // the validity bits and the stream-restart bit
  return s;
}

std::uint64_t next_sequence(Bytes& b, std::uint64_t last) {
  const std::uint8_t k = b.u8();
  if (k < 180) return last + 1;
  if (k < 200) return last + 1 + b.u8();
  if (k < 215) return last;
  if (k < 225) return last - (b.u8() % 4);
  if (k < 240) return ~0ULL - (b.u8() % 4);  // wrap-around
  return b.u64();
}

// A source time: on time, a little late or early, far ahead of the reception clock `now`,
// or any int64 at all (a writer sets it freely with dds_write_ts).
std::int64_t source_time(Bytes& b, std::int64_t now) {
  const std::uint8_t k = b.u8();
  if (k < 160) return now;
  if (k < 200) return fuzz::add_wrap(now, -static_cast<std::int64_t>(b.u16()) * 1'000'000);
  if (k < 240) return fuzz::add_wrap(now, static_cast<std::int64_t>(b.u16()) * 1'000'000);
  if (k < 250) return fuzz::add_wrap(now, b.i64() / 2);
  return b.i64();
}

void describe() {
  if (g_h == nullptr) {
    return;
  }
  const task::TaskHealth& t = g_h->exec.health();
  std::fprintf(stderr,
               "executive: cycles %llu received %llu other %llu ooo %llu ahead %llu stale %llu "
               "rejected %llu switches %llu resyncs %llu restarts %llu; active writer %llu; "
               "controller mode %d\n",
               static_cast<unsigned long long>(t.cycles),
               static_cast<unsigned long long>(t.samples_received),
               static_cast<unsigned long long>(t.samples_other_writer),
               static_cast<unsigned long long>(t.samples_out_of_order),
               static_cast<unsigned long long>(t.samples_ahead),
               static_cast<unsigned long long>(t.samples_stale),
               static_cast<unsigned long long>(t.samples_rejected),
               static_cast<unsigned long long>(t.sample_writer_switches),
               static_cast<unsigned long long>(t.resyncs),
               static_cast<unsigned long long>(t.stream_restarts),
               static_cast<unsigned long long>(g_h->exec.sample_gate().active_writer()),
               static_cast<int>(g_h->exec.controller().mode()));
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  Bytes b(data, size);
  const std::uint8_t which = b.u8();
  task::TaskConfig cfg;
  cfg.controller = fuzz::base_params(which);
  static Harness h_storage;  // large: static, reset per input
  Harness& h = h_storage;
  h.~Harness();
  new (&h) Harness();
  g_h = &h;
  fuzz::g_describe = describe;
  h.limit = cfg.controller.torque_limit_B_Nm;
  h.set_time(1'000'000'000'000);
  FUZZ_CHECK(h.exec.init(cfg, h.bus, h.clock));
  const std::int64_t period = h.exec.period_ns();
  const std::int64_t window_ns = static_cast<std::int64_t>(cfg.executive.resync_window_s * 1e9);

  std::uint64_t seq[4] = {0, 0, 0, 0};
  std::int64_t t[4] = {0, 0, 0, 0};
  std::uint64_t counter[4] = {0, 0, 0, 0};
  std::int64_t wake = h.clock.t;
  for (int op = 0; op < 400 && !b.empty(); ++op) {
    const std::uint8_t k = b.u8();
    const std::uint8_t w = static_cast<std::uint8_t>(b.u8() % 4);
    switch (k % 8) {
      case 0:
      case 1:
      case 2: {
        seq[w] = next_sequence(b, seq[w]);
        t[w] = fuzz::next_time(b, t[w]);
        const task::SensorSampleMsg s = make_sample(b, seq[w], t[w]);
        h.bus.push_sample(s, 1 + w, source_time(b, h.clock.t));
        break;
      }
      case 3: {
        task::ModeCommandMsg m;
        const std::uint8_t c = b.u8();
        counter[w] = c < 150 ? counter[w] + 1 : c < 200 ? counter[w] : c < 230 ? ~0ULL : b.u64();
        m.counter = counter[w];
        m.kind = b.u8() % 13;
        m.t1_s = b.u8() < 200 ? static_cast<double>(b.u16()) : b.special_or_raw();
        m.q_B_t1 = fuzz::plausible_unit(b);
        m.vector = fuzz::plausible_unit(b);
        h.bus.push_command(m, 100 + w, h.clock.t);  // when full the oldest is dropped, counted
        ++h.commands_pushed;
        break;
      }
      case 4: {
        const std::uint8_t c = b.u8();
        const std::int64_t dt = c < 200 ? static_cast<std::int64_t>(b.u16()) * 100'000
                                        : static_cast<std::int64_t>(b.u32()) * 1'000'000;
        h.set_time(fuzz::add_wrap(h.clock.t, dt) > h.clock.t ? h.clock.t + dt : h.clock.t);
        break;
      }
      case 5:
        h.bus.disconnect_writer(1 + w);
        break;
      case 6: {
        if (h.bus.wait_for_data(0) || b.u8() < 128) {
          h.exec.lockstep_cycle();
          ++h.calls;
        }
        break;
      }
      default: {
        wake = h.clock.t > wake ? h.clock.t : wake;
        const bool empty = h.bus.pending_samples() == 0;
        h.exec.realtime_tick(wake);
        ++h.calls;
        h.empty_ticks += empty ? 1U : 0U;
        break;
      }
    }
    h.drain();
  }
  // The prefix ends when everything it sent has been taken (a cycle takes at most
  // Bus::kMaxTake samples).
  do {
    h.exec.lockstep_cycle();
    ++h.calls;
    h.drain();
  } while (h.bus.wait_for_data(0));
  h.check_counts();

  // A well-behaved writer starts afterwards; the others fall silent.
  const task::WriterId good = 77;
  std::int64_t good_t = b.i64() / 4;
  const int max_refused = static_cast<int>(window_ns / period) + 1;
  int refused = 0;
  bool used = false;
  for (std::uint64_t s = 1; s <= static_cast<std::uint64_t>(max_refused) + 5; ++s) {
    h.set_time(h.clock.t + period);
    good_t = fuzz::add_wrap(good_t, period);
    task::SensorSampleMsg m;
    m.sequence = s;
    m.t_ns = good_t;
    m.omega_BI_B = Vec3(0.0, 0.001, 0.0);
    m.lambda_IB = Quat(0.670900566645541, -0.077273729904976, -0.1628015368791540,
                       -0.719316939833235);
    m.q_B = Vec3::UnitZ();
    m.r_G_m = Vec3(4.0e6, 5.0e6, 2.5e6);
    m.v_G_m_s = Vec3(-5.0e3, 3.0e3, 4.0e3);
    m.flags = task::kSensorOmegaValid | task::kSensorAttitudeValid | task::kSensorQBValid |
              task::kSensorNavValid;
    h.bus.push_sample(m, good, h.clock.t);
    const std::uint64_t cycles = h.exec.health().cycles;
    h.exec.lockstep_cycle();
    ++h.calls;
    h.drain();
    const bool answered = h.exec.health().cycles == cycles + 1;
    const bool committed = answered && h.exec.sample_gate().active_writer() == good;
    if (std::getenv("ACS_FUZZ_TRACE") != nullptr) {
      std::fprintf(stderr, "good %llu: answered %d committed %d status %d ", static_cast<unsigned long long>(s),
                   answered, committed, static_cast<int>(h.exec.last_outputs().status));
      describe();
    }
    if (!used && !committed) {
      ++refused;
      FUZZ_CHECK(refused <= max_refused);
    } else {
      used = true;
      FUZZ_CHECK(committed);  // once used, it stays used
    }
  }
  FUZZ_CHECK(used);
  h.check_counts();
  return 0;
}
