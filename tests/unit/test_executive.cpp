// SPDX-License-Identifier: Apache-2.0
// The executive as a unit: every gate, timeout, restart and command rule, driven through the
// in-memory bus with a fake clock (no DDS, no processes). The defects of issue 12 that lived
// here each have a test below (named in its comment).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <limits>
#include <memory>
#include <random>
#include <set>
#include <string>
#include <vector>
#include <cstring>

#include "acs/task/convert.hpp"
#include "acs/task/events.hpp"
#include "acs/task/parse.hpp"
#include "acs/task/executive.hpp"
#include "acs/task/in_memory_bus.hpp"
#include "acs/task/sample_gate.hpp"
#ifndef ACS_NO_ALLOC_COUNT
#include "../support/alloc_counter.hpp"
#endif

namespace {

using acs::Mode;
using acs::Quat;
using acs::Status;
using acs::Vec3;
using namespace acs::task;

constexpr double kDeg = 3.14159265358979323846 / 180.0;
constexpr std::int64_t kPeriod = 100'000'000;  // 10 Hz
constexpr WriterId kSensor = 11;
constexpr WriterId kOther = 12;
constexpr WriterId kOperator = 21;

class FakeClock final : public Clock {
 public:
  std::int64_t monotonic_ns() noexcept override { return t; }
  std::int64_t t = 1'000'000'000'000;
};

TaskConfig config() {
  TaskConfig c;
  acs::ControllerParams& p = c.controller;
  p.J_B = Vec3(195.0, 121.0, 189.0).asDiagonal();
  p.e_B = Vec3(0.25, 0.433012701892219, -0.866025403784439);
  p.guidance.kind = acs::GuidanceKind::kGroundStation;
  p.guidance.station_lat_rad = 45.0 * kDeg;
  p.guidance.station_lon_rad = 60.0 * kDeg;
  p.torque_limit_B_Nm = Vec3(0.5, 0.4, 0.3);
  c.executive.rate_hz = 10.0;
  c.executive.sample_timeout_s = 1.0;
  c.executive.max_sample_age_s = 0.5;
  c.executive.max_clock_ahead_s = 0.5;
  c.executive.resync_window_s = 1.0;
  return c;
}

SensorSampleMsg sample(std::uint64_t seq, std::int64_t t_ns) {
  SensorSampleMsg s;
  s.sequence = seq;
  s.t_ns = t_ns;
  s.omega_BI_B = Vec3(0.0, 0.001, 0.0);
  s.lambda_IB = Quat(0.670900566645541, -0.077273729904976, -0.1628015368791540,
                     -0.719316939833235);
  s.q_B = Vec3(0.0, 0.0, 1.0);
  s.r_G_m = Vec3(4.0e6, 5.0e6, 2.5e6);
  s.v_G_m_s = Vec3(-5.0e3, 3.0e3, 4.0e3);
  s.flags = kSensorOmegaValid | kSensorAttitudeValid | kSensorQBValid | kSensorNavValid;
  return s;
}

SensorSampleMsg nan_sample(std::uint64_t seq, std::int64_t t_ns) {
  SensorSampleMsg s = sample(seq, t_ns);
  s.omega_BI_B.x() = std::numeric_limits<double>::quiet_NaN();
  return s;
}

// An executive on an in-memory bus with a fake clock; the bus's wall clock follows it.
struct Rig {
  FakeClock clock;
  std::unique_ptr<InMemoryBus> bus = std::make_unique<InMemoryBus>();
  std::unique_ptr<Executive> exec = std::make_unique<Executive>();
  TorqueCommandMsg torques[InMemoryBus::kCapacity];
  std::uint64_t seq = 0;
  std::int64_t t_ns = 0;  // the well-behaved writer's sample time
  std::uint64_t counter = 0;

  explicit Rig(const TaskConfig& c = config()) {
    bus->set_wall_time_ns(clock.t);
    EXPECT_TRUE(exec->init(c, *bus, clock));
  }
  void advance(std::int64_t dt) {
    clock.t += dt;
    bus->set_wall_time_ns(clock.t);
  }
  void push(const SensorSampleMsg& s, WriterId w = kSensor, std::int64_t ahead_ns = 0) {
    bus->push_sample(s, w, clock.t + ahead_ns);
  }
  // One period later, the well-behaved writer's next sample, one lockstep cycle; returns the
  // torque that answers it (sample_sequence 0 if none did).
  TorqueCommandMsg good_step(WriterId w = kSensor) {
    advance(kPeriod);
    ++seq;
    t_ns += kPeriod;
    push(sample(seq, t_ns), w);
    exec->lockstep_cycle();
    return answer(seq);
  }
  TorqueCommandMsg answer(std::uint64_t s) {
    TorqueCommandMsg a;
    const int n = bus->take_torques(torques, InMemoryBus::kCapacity);
    for (int i = 0; i < n; ++i) {
      EXPECT_TRUE(torques[i].torque_B_Nm.allFinite());
      EXPECT_LE(torques[i].torque_B_Nm.cwiseAbs().maxCoeff(), 0.5);
      if (torques[i].sample_sequence == s && s != 0) {
        a = torques[i];
      }
    }
    return a;
  }
  // Sends a command from `w` (counter: the next one, or the given one) and returns its ack.
  ControllerHealthMsg command(std::uint8_t kind, WriterId w = kOperator, std::uint64_t c = 0) {
    ModeCommandMsg m;
    m.kind = kind;
    m.counter = c != 0 ? c : ++counter;
    bus->push_command(m, w, clock.t);
    exec->lockstep_cycle();
    const ControllerHealthMsg& h = bus->latest_health();
    EXPECT_EQ(h.last_command_counter, m.counter);
    EXPECT_EQ(h.last_command_writer, w);
    return h;
  }
  const TaskHealth& health() const { return exec->health(); }
};

// ------------------------------------------------------------------------ the ordinary path

TEST(Executive, AnswersEverySampleOfOneWriterInLockstep) {
  Rig r;
  for (int i = 0; i < 20; ++i) {
    const TorqueCommandMsg a = r.good_step();
    EXPECT_EQ(a.sample_sequence, r.seq);
    EXPECT_EQ(a.t_ns, r.t_ns);
    EXPECT_EQ(a.sequence, static_cast<std::uint64_t>(i + 1));
    EXPECT_EQ(a.mode, static_cast<std::uint8_t>(Mode::kStabilize));
  }
  EXPECT_EQ(r.health().cycles, 20u);
  EXPECT_EQ(r.health().samples_received, 20u);
  EXPECT_EQ(r.health().samples_missing, 0u);
  EXPECT_EQ(r.health().sample_writers_seen, 1u);
  EXPECT_EQ(r.health().torques_published, 20u);
  EXPECT_TRUE(r.health().link_ok);
}

TEST(Executive, CountsGapsDuplicatesAndOlderSamples) {
  Rig r;
  r.good_step();
  r.good_step();
  // A duplicate and an older one are refused; a gap of 3 is counted missing.
  r.push(sample(r.seq, r.t_ns));
  r.push(sample(r.seq - 1, r.t_ns + 1));
  r.exec->lockstep_cycle();
  EXPECT_EQ(r.health().samples_out_of_order, 2u);
  r.seq += 3;
  r.good_step();
  EXPECT_EQ(r.health().samples_missing, 3u);
  // Time not increasing with a higher sequence.
  r.push(sample(r.seq + 1, r.t_ns));
  r.exec->lockstep_cycle();
  EXPECT_EQ(r.health().samples_out_of_order, 3u);
  EXPECT_EQ(r.health().cycles, 3u);
}

TEST(Executive, RefusesAConfigurationItCannotSchedule) {
  // Issue 12 defect 4: rate_hz below ~1.1e-10 overflowed the int64 period and the loop
  // published ~49 000 zero torques per second.
  for (const double rate : {1e-10, 0.0, -1.0, 1e6, std::numeric_limits<double>::quiet_NaN()}) {
    TaskConfig c = config();
    c.executive.rate_hz = rate;
    FakeClock clock;
    InMemoryBus bus;
    Executive exec;
    EXPECT_FALSE(exec.init(c, bus, clock)) << rate;
  }
  TaskConfig c = config();
  c.executive.sample_timeout_s = 0.01;  // shorter than a period
  FakeClock clock;
  InMemoryBus bus;
  Executive exec;
  EXPECT_FALSE(exec.init(c, bus, clock));
}

// -------------------------------------------------------- defect 1: one sample locks it out

// Issue 12 defect 1: one sample with sequence 2^64−1 and time 9e18 from another writer made
// every later sample of the real publisher "out of order" and the missing counter wrapped.
TEST(Executive, ASampleFromAnotherWriterCannotLockTheRealOneOut) {
  for (const bool nan_data : {true, false}) {
    Rig r;
    r.good_step();
    const SensorSampleMsg evil = nan_data ? nan_sample(~0ULL, 9'000'000'000'000'000'000LL)
                                          : sample(~0ULL, 9'000'000'000'000'000'000LL);
    r.push(evil, kOther);
    r.exec->lockstep_cycle();
    for (int i = 0; i < 10; ++i) {
      EXPECT_EQ(r.good_step().sample_sequence, r.seq) << "nan " << nan_data << " step " << i;
    }
    EXPECT_EQ(r.health().samples_other_writer, 1u);
    EXPECT_EQ(r.health().samples_missing, 0u);
    EXPECT_EQ(r.health().sample_writers_seen, 2u);
    EXPECT_EQ(r.health().cycles, 11u);
    EXPECT_EQ(r.exec->controller().mode(), Mode::kStabilize);
  }
}

// The same sample from the real writer itself (a glitching sensor counter or clock): with
// bad data it moves nothing; with valid data it is a jump, refused, and costs that sample
// only. A writer that restarts its numbering lower without the restart flag is refused for
// the resync window at most, then resynchronized.
TEST(Executive, AGlitchOfTheWritersOwnSequenceCostsOneSampleAndARealRenumberingTheWindow) {
  {
    Rig r;
    r.good_step();
    r.push(nan_sample(~0ULL, 9'000'000'000'000'000'000LL));
    r.exec->lockstep_cycle();
    EXPECT_EQ(r.good_step().sample_sequence, r.seq);  // at once: the stream did not advance
    EXPECT_EQ(r.health().samples_rejected + r.health().sequence_jumps, 1u);
    EXPECT_EQ(r.exec->sample_gate().active_writer(), kSensor);
    EXPECT_EQ(r.health().samples_missing, 0u);
    EXPECT_EQ(r.health().resyncs, 0u);
  }
  for (const bool time_glitch : {false, true}) {
    Rig r;
    r.good_step();
    const std::uint64_t seq = time_glitch ? r.seq + 1 : ~0ULL;
    const std::int64_t t = time_glitch ? 9'000'000'000'000'000'000LL : r.t_ns + 1;
    r.push(sample(seq, t));  // valid data
    r.exec->lockstep_cycle();
    EXPECT_EQ(r.health().sequence_jumps, 1u);
    EXPECT_EQ(r.health().cycles, 1u);  // refused before the controller
    for (int i = 0; i < 5; ++i) {
      EXPECT_EQ(r.good_step().sample_sequence, r.seq) << "time glitch " << time_glitch;
    }
    EXPECT_EQ(r.health().samples_missing, 0u);  // no wrap-around
    EXPECT_EQ(r.health().resyncs, 0u);
  }
  {
    Rig r;
    r.seq = 5000;
    for (int i = 0; i < 5; ++i) r.good_step();
    r.seq = 0;  // renumbered from 1, no restart flag
    int refused = 0;
    while (r.good_step().sample_sequence != r.seq) {
      ++refused;
      ASSERT_LT(refused, 100);
    }
    // Refused for the resync window (1 s = 10 periods) at most, then resynchronized.
    EXPECT_LE(refused, 11);
    EXPECT_GE(refused, 9);
    EXPECT_EQ(r.health().resyncs, 1u);
    EXPECT_EQ(r.health().samples_missing, 0u);
    for (int i = 0; i < 5; ++i) {
      EXPECT_EQ(r.good_step().sample_sequence, r.seq);
    }
  }
}

TEST(Executive, RealtimeDoesNotStayInSafeAfterAGlitch) {
  // In realtime the task stayed in SAFE indefinitely after the glitch.
  Rig r;
  std::int64_t wake = r.clock.t;
  auto tick = [&](const SensorSampleMsg& s) {
    r.advance(kPeriod);
    wake += kPeriod;
    r.push(s, kSensor);
    r.exec->realtime_tick(wake);
  };
  for (int i = 0; i < 5; ++i) {
    ++r.seq;
    r.t_ns += kPeriod;
    tick(sample(r.seq, r.t_ns));
  }
  tick(sample(~0ULL, 9'000'000'000'000'000'000LL));
  const std::uint64_t cycles_before = r.health().cycles;
  for (int i = 0; i < 20; ++i) {
    ++r.seq;
    r.t_ns += kPeriod;
    tick(sample(r.seq, r.t_ns));
  }
  EXPECT_EQ(r.health().cycles, cycles_before + 20);  // every tick after the glitch stepped
  EXPECT_EQ(r.health().sequence_jumps, 1u);
  EXPECT_EQ(r.health().samples_missing, 0u);
  EXPECT_TRUE(r.health().link_ok);
  EXPECT_EQ(r.exec->controller().mode(), Mode::kStabilize);
}

// ------------------------------------------------------------- writers: two at once, switch

TEST(Executive, TwoWritersAtOnceTheFirstIsUsedAndTheOtherCounted) {
  Rig r;
  for (int i = 0; i < 30; ++i) {
    r.advance(kPeriod);
    ++r.seq;
    r.t_ns += kPeriod;
    r.push(sample(r.seq, r.t_ns), kSensor);
    r.push(sample(1000 + r.seq, r.t_ns + 7), kOther);  // a well-formed competitor
    r.exec->lockstep_cycle();
    EXPECT_EQ(r.answer(r.seq).sample_sequence, r.seq);
  }
  EXPECT_EQ(r.health().cycles, 30u);
  EXPECT_EQ(r.health().samples_other_writer, 30u);
  EXPECT_EQ(r.health().sample_writers_seen, 2u);
  EXPECT_EQ(r.health().sample_writer_switches, 0u);
  EXPECT_EQ(r.exec->sample_gate().active_writer(), kSensor);
}

TEST(Executive, RealtimeAnswersTheActiveWriterWhenACompetitorSendsLast) {
  Rig r;
  std::int64_t wake = r.clock.t;
  for (int i = 0; i < 10; ++i) {
    r.advance(kPeriod);
    wake += kPeriod;
    ++r.seq;
    r.t_ns += kPeriod;
    r.push(sample(r.seq, r.t_ns), kSensor);
    r.push(sample(r.seq, r.t_ns), kOther);  // newest in the batch, refused
    r.exec->realtime_tick(wake);
    EXPECT_EQ(r.answer(r.seq).sample_sequence, r.seq);
  }
  EXPECT_EQ(r.health().cycles, 10u);
  EXPECT_EQ(r.health().samples_other_writer, 10u);
}

// Issue 12 defect 2: any sample with sequence 1 called Controller::restart() and returned to
// initial_mode, overriding the operator. A new writer (a restarted sensor process) now takes
// over when the old one has gone or fallen silent, and the commanded mode stays.
TEST(Executive, ASensorRestartKeepsTheOperatorsMode) {
  for (const std::uint8_t kind : {kCommandStandby, kCommandSafe}) {
    for (const bool old_gone : {true, false}) {
      Rig r;
      for (int i = 0; i < 5; ++i) r.good_step();
      EXPECT_EQ(r.command(kind).last_command_status, 0);
      const Mode want = kind == kCommandStandby ? Mode::kStandby : Mode::kSafe;
      if (old_gone) {
        r.bus->disconnect_writer(kSensor);  // the old process ended: the bus says so
      } else {
        r.advance(1'200'000'000);  // it fell silent for longer than the window
      }
      // The restarted sensor: a new writer, sequence 1, its clock at 0.
      r.seq = 0;
      r.t_ns = 0;
      const TorqueCommandMsg a = r.good_step(kOther);
      EXPECT_EQ(a.sample_sequence, 1u);
      EXPECT_EQ(r.health().sample_writer_switches, 1u);
      EXPECT_EQ(r.exec->controller().mode(), want);
      EXPECT_EQ(r.exec->controller().commanded_mode(), want);
      for (int i = 0; i < 10; ++i) r.good_step(kOther);
      EXPECT_EQ(r.exec->controller().mode(), want);
    }
  }
}

TEST(Executive, ASensorRestartReplansAReorientWhoseT1IsAhead) {
  Rig r;
  for (int i = 0; i < 5; ++i) r.good_step();
  ModeCommandMsg m;
  m.kind = kCommandReorient;
  m.counter = ++r.counter;
  m.t1_s = 300.0;
  m.q_B_t1 = Vec3(1.0, 1.0, 0.0).normalized();
  m.q_B_dot_t1 = Vec3::Zero();
  r.bus->push_command(m, kOperator, r.clock.t);
  r.exec->lockstep_cycle();
  ASSERT_EQ(r.bus->latest_health().last_command_status, 0);
  r.good_step();
  ASSERT_TRUE(r.exec->controller().plan().valid());
  const std::uint64_t built = r.exec->controller().counters().plans_built;
  r.bus->disconnect_writer(kSensor);
  r.seq = 0;
  r.t_ns = 10'000'000'000;  // the new stream's clock: t1 = 300 s is ahead
  r.good_step(kOther);
  EXPECT_EQ(r.exec->controller().mode(), Mode::kReorient);
  EXPECT_TRUE(r.exec->controller().plan().valid());
  EXPECT_EQ(r.exec->controller().counters().plans_built, built + 1);
  EXPECT_NEAR(r.exec->controller().plan().t0_s(), 10.1, 1e-9);
}

// A new run's operator commands a REORIENT timed on the new run's clock before its first
// sample: with the old sensor writer gone, it is judged without the old stream's time.
TEST(Executive, ACommandAfterTheSensorWriterLeftIsJudgedWithoutItsClock) {
  Rig r;
  r.t_ns = 900'000'000'000;  // the first run ended at 900 s
  for (int i = 0; i < 5; ++i) r.good_step();
  r.bus->disconnect_writer(kSensor);
  ModeCommandMsg m;
  m.kind = kCommandReorient;
  m.counter = 1;
  m.t1_s = 300.0;  // in the past on the old clock, ahead on the new one
  m.q_B_t1 = Vec3(1.0, 1.0, 0.0).normalized();
  r.bus->push_command(m, 99, r.clock.t);
  r.exec->lockstep_cycle();
  EXPECT_EQ(r.bus->latest_health().last_command_status, 0);
  r.seq = 0;
  r.t_ns = 0;
  r.good_step(kOther);
  EXPECT_EQ(r.exec->controller().mode(), Mode::kReorient);
  EXPECT_TRUE(r.exec->controller().plan().valid());
  EXPECT_NEAR(r.exec->controller().plan().t0_s(), 0.1, 1e-9);
  EXPECT_EQ(r.health().sample_writer_switches, 1u);
}

TEST(Executive, SequenceOneAloneIsNoRestartButTheExplicitFlagIs) {
  Rig r;
  for (int i = 0; i < 5; ++i) r.good_step();
  r.push(sample(1, 100));  // "sequence 1" from the same writer: out of order
  r.exec->lockstep_cycle();
  EXPECT_EQ(r.health().samples_out_of_order, 1u);
  EXPECT_EQ(r.health().stream_restarts, 0u);
  ASSERT_EQ(r.command(kCommandStandby).last_command_status, 0);
  SensorSampleMsg s = sample(1, 100);
  s.flags |= kSensorStreamRestart;
  r.advance(kPeriod);
  r.push(s);
  r.exec->lockstep_cycle();
  EXPECT_EQ(r.answer(1).sample_sequence, 1u);
  EXPECT_EQ(r.health().stream_restarts, 1u);
  EXPECT_EQ(r.exec->controller().mode(), Mode::kStandby);  // the operator's mode stays
  // An explicit restart with bad data is not honoured.
  SensorSampleMsg bad = nan_sample(1, 50);
  bad.flags |= kSensorStreamRestart;
  r.advance(kPeriod);
  r.push(bad);
  r.exec->lockstep_cycle();
  EXPECT_EQ(r.health().stream_restarts, 1u);
  r.advance(kPeriod);
  r.push(sample(2, 200));  // the stream continues from the honoured restart
  r.exec->lockstep_cycle();
  EXPECT_EQ(r.answer(2).sample_sequence, 2u);
}

// ------------------------------------------------------------------------ defect 10: clocks

// Issue 12 defect 10: a source timestamp in the future always counted as fresh.
TEST(Executive, ASourceClockAheadOfTheReceptionClockIsRefused) {
  Rig r;
  r.good_step();
  r.advance(kPeriod);
  r.push(sample(++r.seq, r.t_ns += kPeriod), kSensor, 600'000'000);  // 0.6 s ahead > 0.5 s
  r.exec->lockstep_cycle();
  EXPECT_EQ(r.health().samples_ahead, 1u);
  EXPECT_EQ(r.answer(r.seq).sample_sequence, 0u);
  r.advance(kPeriod);
  r.push(sample(++r.seq, r.t_ns += kPeriod), kSensor, 400'000'000);  // within the bound
  r.exec->lockstep_cycle();
  EXPECT_EQ(r.answer(r.seq).sample_sequence, r.seq);
  EXPECT_EQ(r.health().samples_missing, 0u);  // the refused one was seen, not missing
}

// A writer picks its source timestamp freely: the extremes neither overflow nor pass.
TEST(Executive, ExtremeSourceTimestampsAreRefusedWithoutOverflow) {
  Rig r;
  r.good_step();
  r.advance(kPeriod);
  r.bus->push_sample(sample(++r.seq, r.t_ns += kPeriod), kSensor,
                     std::numeric_limits<std::int64_t>::max());
  r.exec->lockstep_cycle();
  EXPECT_EQ(r.health().samples_ahead, 1u);
  // INT64_MIN as the source time: the age overflows an int64; realtime calls it stale.
  r.advance(kPeriod);
  r.bus->push_sample(sample(++r.seq, r.t_ns += kPeriod), kSensor,
                     std::numeric_limits<std::int64_t>::min());
  r.exec->realtime_tick(r.clock.t);
  EXPECT_EQ(r.health().samples_stale, 1u);
  EXPECT_EQ(r.good_step().sample_sequence, r.seq);
}

TEST(Executive, RealtimeRefusesASampleOlderThanItsMaximumAge) {
  Rig r;
  r.advance(kPeriod);
  r.push(sample(1, 100), kSensor, -600'000'000);  // written 0.6 s ago
  r.exec->realtime_tick(r.clock.t);
  EXPECT_EQ(r.health().cycles, 0u);
  EXPECT_EQ(r.health().samples_stale, 1u);
  r.advance(kPeriod);
  r.push(sample(2, 200), kSensor, -100'000'000);
  r.exec->realtime_tick(r.clock.t);
  EXPECT_EQ(r.health().cycles, 1u);
}

// --------------------------------------------------------------------------- link timeouts

TEST(Executive, StartUpTimeoutIsNotALinkLossAndALossIsCountedOnce) {
  Rig r;
  r.advance(1'100'000'000);
  r.exec->lockstep_cycle();
  EXPECT_EQ(r.health().startup_timeouts, 1u);
  EXPECT_EQ(r.health().link_losses, 0u);
  EXPECT_FALSE(r.health().link_ok);
  EXPECT_EQ(r.bus->latest_health().mode, static_cast<std::uint8_t>(Mode::kSafe));
  EXPECT_EQ(r.exec->controller().counters().safe_entries, 0u);  // no stream lost: no latch
  TorqueCommandMsg zero[InMemoryBus::kCapacity];
  const int n = r.bus->take_torques(zero, InMemoryBus::kCapacity);
  ASSERT_GE(n, 1);
  EXPECT_EQ(zero[n - 1].torque_B_Nm, Vec3::Zero());
  EXPECT_EQ(zero[n - 1].mode, static_cast<std::uint8_t>(Mode::kSafe));
  // The first sample after the start-up timeout is flown in the commanded mode, exactly as
  // without the timeout (a simulator that took 1.1 s to start gives the same run).
  Rig quick;
  const TorqueCommandMsg late = r.good_step();
  const TorqueCommandMsg prompt = quick.good_step();
  EXPECT_EQ(late.mode, static_cast<std::uint8_t>(Mode::kStabilize));
  EXPECT_EQ(late.status, static_cast<std::uint8_t>(Status::kOk));
  EXPECT_EQ(late.torque_B_Nm, prompt.torque_B_Nm);
  for (int i = 0; i < 9; ++i) r.good_step();
  EXPECT_TRUE(r.health().link_ok);
  r.advance(1'100'000'000);
  r.exec->lockstep_cycle();
  r.advance(1'100'000'000);
  r.exec->lockstep_cycle();
  EXPECT_EQ(r.health().link_losses, 1u);  // once per loss
  EXPECT_EQ(r.health().startup_timeouts, 1u);
  EXPECT_EQ(r.exec->controller().counters().safe_entries, 1u);  // a loss latches SAFE
  EXPECT_EQ(r.good_step().mode, static_cast<std::uint8_t>(Mode::kSafe));
  for (int i = 0; i < 9; ++i) r.good_step();
  EXPECT_TRUE(r.health().link_ok);
  EXPECT_EQ(r.exec->controller().mode(), Mode::kStabilize);  // recovered
}

// --------------------------------------------------------------------- commands per writer

// Issue 12 defect 5: the ModeCommand counter was one global, never reset: a restarted
// operator was refused as a repeat, and one command with counter 2^64−1 locked every
// operator out for good.
TEST(Executive, CommandCountersArePerWriterAndNoneLocksAnotherOut) {
  Rig r;
  r.good_step();
  ControllerHealthMsg h = r.command(kCommandStandby, kOperator, ~0ULL);
  EXPECT_EQ(h.last_command_status, 0);
  // A new operator writer (a restarted console or simulator) starts fresh at counter 1.
  h = r.command(kCommandStabilize, kOther, 1);
  EXPECT_EQ(h.last_command_status, 0);
  EXPECT_EQ(r.exec->controller().mode(), Mode::kStabilize);
  // A repeat from the same writer is refused and acknowledged as such.
  h = r.command(kCommandStandby, kOther, 1);
  EXPECT_EQ(h.last_command_status, static_cast<std::uint8_t>(Status::kRepeatedCommand));
  EXPECT_EQ(r.exec->controller().mode(), Mode::kStabilize);
  h = r.command(kCommandStandby, kOther, 2);
  EXPECT_EQ(h.last_command_status, 0);
  EXPECT_EQ(r.health().commands_accepted, 3u);
  EXPECT_EQ(r.health().commands_replayed, 1u);
  EXPECT_EQ(r.health().command_writers_seen, 2u);
  // A refused command (unknown kind) is acknowledged with its status, not as accepted.
  h = r.command(99, kOther, 3);
  EXPECT_EQ(h.last_command_status, static_cast<std::uint8_t>(Status::kBadMode));
  EXPECT_EQ(r.health().commands_rejected, 1u);
}

TEST(Executive, ManyOperatorWritersReuseSlotsWithoutLockingAnyoneOut) {
  Rig r;
  for (WriterId w = 100; w < 100 + 3 * CommandGate::kMaxWriters; ++w) {
    EXPECT_EQ(r.command(kCommandStabilize, w, 5).last_command_status, 0) << w;
  }
  EXPECT_EQ(r.command(kCommandStandby, 100, 6).last_command_status, 0);
  EXPECT_EQ(r.health().commands_replayed, 0u);
}

// ------------------------------------------------------------------- any prefix, then a good writer

// The property the fuzzer checks on every input, here over seeded random prefixes: whatever
// several writers sent before (wrapping sequences, far-future and backward times, bad data,
// restarts), a well-behaved writer that starts afterwards is used within the resync window
// (plus one period), and every torque is finite and within its limits.
TEST(Executive, AWellBehavedWriterIsUsedWithinTheWindowAfterAnyPrefix) {
  std::mt19937_64 rng(12345);
  for (int trial = 0; trial < 200; ++trial) {
    Rig r;
    const int prefix = static_cast<int>(rng() % 60);
    for (int i = 0; i < prefix; ++i) {
      const WriterId w = 1 + rng() % 5;
      const std::uint64_t choice = rng() % 6;
      const std::uint64_t seq = choice == 0 ? ~0ULL - rng() % 3 : rng() % 1000;
      const std::int64_t t = choice == 1   ? std::numeric_limits<std::int64_t>::max() - 1
                             : choice == 2 ? -static_cast<std::int64_t>(rng() % 1'000'000'000)
                                           : static_cast<std::int64_t>(rng() % 100'000'000'000);
      SensorSampleMsg s = choice == 3 ? nan_sample(seq, t) : sample(seq, t);
      if (rng() % 8 == 0) s.flags |= kSensorStreamRestart;
      r.push(s, w, static_cast<std::int64_t>(rng() % 3) * 400'000'000 - 400'000'000);
      if (rng() % 3 == 0) r.exec->lockstep_cycle();
      if (rng() % 4 == 0) r.advance(static_cast<std::int64_t>(rng() % kPeriod));
      if (rng() % 10 == 0) {
        ModeCommandMsg m;
        m.kind = static_cast<std::uint8_t>(rng() % 4);
        m.counter = rng() % 2 == 0 ? ~0ULL : rng() % 10;
        r.bus->push_command(m, 50 + rng() % 3, r.clock.t);
      }
    }
    r.exec->lockstep_cycle();
    r.answer(0);
    // The writers of the prefix fall silent; the good one starts from sequence 1, time 0.
    r.seq = 0;
    r.t_ns = 0;
    int refused = 0;
    while (r.good_step(77).sample_sequence != r.seq) {
      ++refused;
      ASSERT_LE(refused, 11) << "trial " << trial;
    }
    const std::uint64_t rejected = r.health().samples_rejected;
    for (int i = 0; i < 3; ++i) {
      EXPECT_EQ(r.good_step(77).sample_sequence, r.seq) << "trial " << trial;
    }
    EXPECT_EQ(r.health().samples_rejected, rejected) << "trial " << trial;
    EXPECT_EQ(r.exec->sample_gate().active_writer(), 77u) << "trial " << trial;
  }
}

// The simulator waits for a health showing that the torque writer has matched its reader
// before the first sample (matching is per side: the simulator cannot see the task's). The
// executive publishes a health on the first cycle that sees the count change, not a second
// later (a restarted simulator would otherwise wait past the task's sample timeout).
TEST(Executive, HealthAnnouncesTheFirstTorqueReaderAtOnce) {
  Rig r;
  r.bus->set_torque_readers(0);
  r.exec->lockstep_cycle();  // idle, no reader: nothing to announce yet
  ControllerHealthMsg h;
  EXPECT_FALSE(r.bus->take_health(h));
  r.advance(10'000'000);     // 10 ms: far below the 1 s idle health period
  r.bus->set_torque_readers(2);
  r.exec->lockstep_cycle();
  ASSERT_TRUE(r.bus->take_health(h));
  EXPECT_EQ(h.torque_readers_matched, 2u);
  r.advance(10'000'000);
  r.exec->lockstep_cycle();  // announced once: no health every cycle
  EXPECT_FALSE(r.bus->take_health(h));
  // The reader goes (the simulator stopped) and a new one comes: each announced at once.
  r.bus->set_torque_readers(0);
  r.advance(10'000'000);
  r.exec->lockstep_cycle();
  ASSERT_TRUE(r.bus->take_health(h));
  EXPECT_EQ(h.torque_readers_matched, 0u);
  r.bus->set_torque_readers(1);
  r.advance(10'000'000);
  r.exec->lockstep_cycle();
  ASSERT_TRUE(r.bus->take_health(h));
  EXPECT_EQ(h.torque_readers_matched, 1u);
}

// ------------------------------------------------------------------------------- events
// Issue 14 item 6: what the executive reports as events, checked against the counters and
// the health it also publishes (a second, independent record of the same history).

std::vector<EventMsg> take_events(Rig& r) {
  std::vector<EventMsg> out;
  EventMsg buf[InMemoryBus::kCapacity];
  const int n = r.bus->take_events(buf, InMemoryBus::kCapacity);
  out.assign(buf, buf + n);
  return out;
}
int count(const std::vector<EventMsg>& ev, EventCode c) {
  int n = 0;
  for (const EventMsg& e : ev) {
    n += e.code == c ? 1 : 0;
  }
  return n;
}
const EventMsg* find_event(const std::vector<EventMsg>& ev, EventCode c) {
  for (const EventMsg& e : ev) {
    if (e.code == c) {
      return &e;
    }
  }
  return nullptr;
}

TEST(ExecutiveEvents, ACleanRunReportsTheStreamAndNoLossNorSafe) {
  Rig r;
  for (int i = 0; i < 50; ++i) r.good_step();
  const std::vector<EventMsg> ev = take_events(r);
  ASSERT_EQ(count(ev, EventCode::kStreamStarted), 1);
  EXPECT_EQ(find_event(ev, EventCode::kStreamStarted)->a[0], static_cast<std::int64_t>(kSensor));
  EXPECT_EQ(count(ev, EventCode::kLinkLost), 0);
  EXPECT_EQ(count(ev, EventCode::kSafeEntered), 0);
  EXPECT_EQ(count(ev, EventCode::kNoSamplesYet), 0);
  EXPECT_EQ(r.health().link_losses, 0u);
  EXPECT_EQ(r.health().startup_timeouts, 0u);
  // Numbered 1, 2, ... by the bus; the executive counted each.
  for (std::size_t i = 0; i < ev.size(); ++i) EXPECT_EQ(ev[i].sequence, i + 1);
  EXPECT_EQ(r.health().events, ev.size());
  EXPECT_EQ(r.health().events_dropped, 0u);
}

TEST(ExecutiveEvents, ASlowSimulatorAtStartIsNoLinkLossAndNoSafe) {
  Rig r;
  r.advance(3'000'000'000LL);  // three timeouts before the first sample
  r.exec->lockstep_cycle();
  r.advance(3'000'000'000LL);
  r.exec->lockstep_cycle();
  for (int i = 0; i < 10; ++i) r.good_step();
  const std::vector<EventMsg> ev = take_events(r);
  EXPECT_EQ(count(ev, EventCode::kNoSamplesYet), 1);  // once, a notice
  EXPECT_EQ(severity_of(EventCode::kNoSamplesYet), Severity::kNotice);
  EXPECT_EQ(count(ev, EventCode::kLinkLost), 0);
  EXPECT_EQ(count(ev, EventCode::kSafeEntered), 0);
  EXPECT_EQ(count(ev, EventCode::kSafeExited), 0);
  EXPECT_EQ(count(ev, EventCode::kStreamStarted), 1);
  EXPECT_EQ(r.health().link_losses, 0u);
}

TEST(ExecutiveEvents, LinkLossAndRecoveryCarryTheirCausesAndDurations) {
  TaskConfig c = config();
  Rig r(c);
  for (int i = 0; i < 20; ++i) r.good_step();
  (void)take_events(r);
  // 2.5 s of silence: lost once (timeout 1 s), SAFE with cause link-loss.
  for (int i = 0; i < 25; ++i) {
    r.advance(kPeriod);
    r.exec->lockstep_cycle();
  }
  std::vector<EventMsg> ev = take_events(r);
  ASSERT_EQ(count(ev, EventCode::kLinkLost), 1);
  const EventMsg* lost = find_event(ev, EventCode::kLinkLost);
  EXPECT_EQ(lost->severity, Severity::kWarning);
  EXPECT_EQ(lost->a[0], 1);
  EXPECT_GT(lost->x[0], 1.0);   // silent longer than the timeout
  EXPECT_LT(lost->x[0], 1.25);  // and detected within two periods of it
  ASSERT_EQ(count(ev, EventCode::kSafeEntered), 1);
  const EventMsg* safe = find_event(ev, EventCode::kSafeEntered);
  EXPECT_EQ(safe->a[0], static_cast<std::int64_t>(EventCause::kLinkLoss));
  EXPECT_EQ(safe->a[1], static_cast<std::int64_t>(Mode::kStabilize));
  EXPECT_EQ(safe->mode, static_cast<std::uint8_t>(Mode::kSafe));
  EXPECT_EQ(r.exec->last_health().mode, static_cast<std::uint8_t>(Mode::kSafe));
  // Samples again: recovered (outage ~2.6 s), then SAFE left after the recovery steps.
  for (std::uint32_t i = 0; i < c.controller.valid_steps_to_recover + 2; ++i) r.good_step();
  ev = take_events(r);
  ASSERT_EQ(count(ev, EventCode::kLinkRecovered), 1);
  EXPECT_NEAR(find_event(ev, EventCode::kLinkRecovered)->x[0], 2.6, 0.11);
  ASSERT_EQ(count(ev, EventCode::kSafeExited), 1);
  const EventMsg* back = find_event(ev, EventCode::kSafeExited);
  EXPECT_EQ(back->a[0], static_cast<std::int64_t>(EventCause::kRecovery));
  EXPECT_EQ(back->a[1], static_cast<std::int64_t>(Mode::kStabilize));
  EXPECT_EQ(r.health().link_losses, 1u);
}

TEST(ExecutiveEvents, AWriterThatLeftTheBusEndsTheStreamItIsNoLinkLoss) {
  Rig r;
  for (int i = 0; i < 20; ++i) r.good_step();
  (void)take_events(r);
  // The simulator finished: its writer is gone (deleted), then the timeout passes.
  r.bus->disconnect_writer(kSensor);
  for (int i = 0; i < 15; ++i) {
    r.advance(kPeriod);
    r.exec->lockstep_cycle();
  }
  std::vector<EventMsg> ev = take_events(r);
  EXPECT_EQ(count(ev, EventCode::kLinkLost), 0);
  ASSERT_EQ(count(ev, EventCode::kStreamEnded), 1);
  EXPECT_EQ(find_event(ev, EventCode::kStreamEnded)->a[0], static_cast<std::int64_t>(kSensor));
  EXPECT_EQ(find_event(ev, EventCode::kStreamEnded)->severity, Severity::kNotice);
  ASSERT_EQ(count(ev, EventCode::kSafeEntered), 1);  // the torque is zero all the same
  EXPECT_EQ(find_event(ev, EventCode::kSafeEntered)->a[0],
            static_cast<std::int64_t>(EventCause::kStreamEnded));
  EXPECT_EQ(r.health().link_losses, 0u);
  EXPECT_EQ(r.health().stream_ends, 1u);
  EXPECT_FALSE(r.health().link_ok);
  EXPECT_EQ(r.exec->last_health().mode, static_cast<std::uint8_t>(Mode::kSafe));
  // A silent writer that is still on the bus is a loss (the test above), not an end.
}

TEST(ExecutiveEvents, InvalidInputsLatchSafeWithTheInputFaultCause) {
  TaskConfig c = config();
  Rig r(c);
  for (int i = 0; i < 10; ++i) r.good_step();
  (void)take_events(r);
  for (std::uint32_t i = 0; i < c.controller.invalid_steps_to_safe + 1; ++i) {
    r.advance(kPeriod);
    r.t_ns += kPeriod;
    r.push(nan_sample(++r.seq, r.t_ns));
    r.exec->lockstep_cycle();
  }
  const std::vector<EventMsg> ev = take_events(r);
  ASSERT_EQ(count(ev, EventCode::kSafeEntered), 1);
  EXPECT_EQ(find_event(ev, EventCode::kSafeEntered)->a[0],
            static_cast<std::int64_t>(EventCause::kInputFault));
  EXPECT_EQ(r.exec->controller().counters().safe_entries, 1u);
}

TEST(ExecutiveEvents, EveryCommandIsAcknowledgedWithItsCounterWriterAndResult) {
  Rig r;
  for (int i = 0; i < 5; ++i) r.good_step();
  (void)take_events(r);
  r.command(kCommandSafe, kOperator, 1000);
  r.command(kCommandStabilize, kOperator, 1001);
  r.command(kCommandStabilize, kOperator, 1001);  // a replay
  ModeCommandMsg bad;
  bad.kind = kCommandPointingAxis;
  bad.counter = 1002;
  bad.vector = Vec3(0.0, 0.0, 2.0);  // not unit
  r.bus->push_command(bad, kOperator, r.clock.t);
  r.exec->lockstep_cycle();
  const std::vector<EventMsg> ev = take_events(r);
  std::vector<const EventMsg*> acks;
  for (const EventMsg& e : ev) {
    if (e.code == EventCode::kCommandAccepted || e.code == EventCode::kCommandRefused) acks.push_back(&e);
  }
  ASSERT_EQ(acks.size(), 4u);
  EXPECT_EQ(acks[0]->code, EventCode::kCommandAccepted);
  EXPECT_EQ(acks[0]->a[0], 1000);
  EXPECT_EQ(acks[0]->a[1], static_cast<std::int64_t>(kOperator));
  EXPECT_EQ(acks[0]->a[2], kCommandSafe);
  EXPECT_EQ(acks[0]->mode, static_cast<std::uint8_t>(Mode::kSafe));
  EXPECT_EQ(acks[1]->code, EventCode::kCommandAccepted);
  EXPECT_EQ(acks[2]->code, EventCode::kCommandRefused);
  EXPECT_EQ(acks[2]->a[3], static_cast<std::int64_t>(Status::kRepeatedCommand));
  EXPECT_EQ(acks[3]->code, EventCode::kCommandRefused);
  EXPECT_EQ(acks[3]->a[0], 1002);
  EXPECT_NE(acks[3]->a[3], static_cast<std::int64_t>(Status::kOk));
  EXPECT_EQ(acks[3]->a[3], r.bus->latest_health().last_command_status);  // the health agrees
  // The SAFE command's mode changes, with the command as their cause.
  const EventMsg* in = find_event(ev, EventCode::kSafeEntered);
  const EventMsg* out = find_event(ev, EventCode::kSafeExited);
  ASSERT_NE(in, nullptr);
  ASSERT_NE(out, nullptr);
  EXPECT_EQ(in->a[0], static_cast<std::int64_t>(EventCause::kCommand));
  EXPECT_EQ(out->a[0], static_cast<std::int64_t>(EventCause::kCommand));
  EXPECT_LT(in->sequence, acks[0]->sequence);  // the change, then its acknowledgement
}

TEST(ExecutiveEvents, AManoeuvreReportsItsPlanAndModeChange) {
  Rig r;
  for (int i = 0; i < 5; ++i) r.good_step();
  (void)take_events(r);
  ModeCommandMsg m;
  m.kind = kCommandReorient;
  m.counter = ++r.counter;
  m.t1_s = 200.0;
  m.q_B_t1 = Vec3(0.0, 1.0, 0.0);
  m.q_B_dot_t1 = Vec3::Zero();
  r.bus->push_command(m, kOperator, r.clock.t);
  r.exec->lockstep_cycle();
  for (int i = 0; i < 3; ++i) r.good_step();
  const std::vector<EventMsg> ev = take_events(r);
  ASSERT_EQ(count(ev, EventCode::kModeChanged), 1);
  const EventMsg* mc = find_event(ev, EventCode::kModeChanged);
  EXPECT_EQ(mc->a[0], static_cast<std::int64_t>(Mode::kStabilize));
  EXPECT_EQ(mc->a[1], static_cast<std::int64_t>(Mode::kReorient));
  EXPECT_EQ(mc->a[2], static_cast<std::int64_t>(EventCause::kCommand));
  ASSERT_EQ(count(ev, EventCode::kPlanBuilt), 1);
  const EventMsg* plan = find_event(ev, EventCode::kPlanBuilt);
  EXPECT_DOUBLE_EQ(plan->x[0], 200.0);
  EXPECT_EQ(plan->a[0], static_cast<std::int64_t>(r.exec->controller().counters().plans_built));
  EXPECT_EQ(count(ev, EventCode::kPlanRefused), 0);
}

TEST(ExecutiveEvents, ACompetingSensorWriterIsReportedOnce) {
  Rig r;
  for (int i = 0; i < 5; ++i) r.good_step();
  for (int i = 0; i < 5; ++i) {
    r.push(sample(1000 + static_cast<std::uint64_t>(i), 5), kOther);
    r.good_step();
  }
  const std::vector<EventMsg> ev = take_events(r);
  ASSERT_EQ(count(ev, EventCode::kSensorWriterCompeting), 1);
  const EventMsg* e = find_event(ev, EventCode::kSensorWriterCompeting);
  EXPECT_EQ(e->a[0], 2);
  EXPECT_EQ(e->a[1], static_cast<std::int64_t>(kSensor));
  EXPECT_GT(r.health().samples_other_writer, 0u);
}

TEST(ExecutiveEvents, AFloodOfCommandsLosesEventsCountedNeverSilently) {
  Rig r;
  r.good_step();
  (void)take_events(r);
  const std::uint64_t before = r.health().events;  // taken already
  // 5 cycles of 16 commands (each acknowledged by an event) without the other side reading:
  // more than the bus keeps.
  for (int k = 0; k < 5; ++k) {
    for (int i = 0; i < 16; ++i) {
      ModeCommandMsg m;
      m.kind = kCommandStabilize;
      m.counter = ++r.counter;
      r.bus->push_command(m, kOperator, r.clock.t);
    }
    r.advance(kPeriod);
    r.exec->lockstep_cycle();
  }
  const std::vector<EventMsg> ev = take_events(r);
  EXPECT_EQ(ev.size(), InMemoryBus::kCapacity);
  EXPECT_EQ(r.health().events - before, 80u);  // one acknowledgement per command
  EXPECT_EQ(r.health().events_dropped, r.health().events - before - InMemoryBus::kCapacity);
  EXPECT_GT(r.health().events_dropped, 0u);
  // The newest are kept, numbered without a gap among themselves.
  for (std::size_t i = 1; i < ev.size(); ++i) EXPECT_EQ(ev[i].sequence, ev[i - 1].sequence + 1);
  EXPECT_EQ(ev.back().sequence, r.health().events);
}

TEST(Events, EveryCodeHasANameASeverityAndALine) {
  const EventCode all[] = {
#define ACS_EVENT_LIST(name, code, sev, doc) EventCode::name,
      ACS_TASK_EVENTS(ACS_EVENT_LIST)
#undef ACS_EVENT_LIST
  };
  std::set<std::string> names;
  for (EventCode c : all) {
    const std::string n = to_string(c);
    EXPECT_NE(n, "UNKNOWN");
    EXPECT_TRUE(names.insert(n).second) << n;
    EXPECT_NE(std::string(describe(c)), "");
    EventMsg e;
    e.code = c;
    e.severity = severity_of(c);
    e.t_ns = 12'345'000'000;
    char line[512];
    const int len = format_event(e, line, sizeof line);
    EXPECT_GT(len, 0);
    EXPECT_LT(len, static_cast<int>(sizeof line));
    EXPECT_NE(std::string(line).find(n), std::string::npos) << line;
    EXPECT_NE(std::string(line).find("t=12.345 s"), std::string::npos) << line;
  }
  EXPECT_EQ(std::string(to_string(EventCode::kSafeEntered)), "SAFE_ENTERED");
  EXPECT_EQ(std::string(to_string(EventCode::kLossOfSignal)), "LOSS_OF_SIGNAL");
  EXPECT_EQ(std::string(to_string(static_cast<EventCode>(999))), "UNKNOWN");
  // A small buffer is cut, not overrun.
  EventMsg e;
  e.code = EventCode::kCommandRefused;
  char tiny[8];
  std::memset(tiny, 'x', sizeof tiny);
  format_event(e, tiny, sizeof tiny);
  EXPECT_EQ(tiny[7], '\0');
}

TEST(ParseDecimal, DigitsOnlyWithinTheBoundNoOverflow) {
  std::uint64_t v = 7;
  EXPECT_TRUE(parse_decimal("230", 230, v));
  EXPECT_EQ(v, 230u);
  EXPECT_TRUE(parse_decimal("0", 0, v));
  EXPECT_EQ(v, 0u);
  EXPECT_TRUE(parse_decimal("18446744073709551615", UINT64_MAX, v));
  EXPECT_EQ(v, UINT64_MAX);
  v = 7;
  for (const char* bad : {"231", "", " 5", "5 ", "+5", "-1", "0x5", "1e3", "18446744073709551616",
                          "99999999999999999999999"}) {
    EXPECT_FALSE(parse_decimal(bad, bad[0] == '1' && bad[1] == '8' ? UINT64_MAX : 230, v)) << bad;
  }
  EXPECT_FALSE(parse_decimal(nullptr, 230, v));
  EXPECT_FALSE(parse_decimal("5", 4, v));
  EXPECT_FALSE(parse_decimal("1", 0, v));
  EXPECT_EQ(v, 7u);  // untouched on refusal
}

TEST(Events, Fnv1a64MatchesItsPublishedVectors) {
  // The FNV test suite: "" and "a" and "foobar" for FNV-1a 64.
  EXPECT_EQ(fnv1a64("", 0), 0xcbf29ce484222325ULL);
  EXPECT_EQ(fnv1a64("a", 1), 0xaf63dc4c8601ec8cULL);
  EXPECT_EQ(fnv1a64("foobar", 6), 0x85944171f73967e8ULL);
  // Incremental = whole.
  EXPECT_EQ(fnv1a64("bar", 3, fnv1a64("foo", 3)), fnv1a64("foobar", 6));
}

#ifndef ACS_NO_ALLOC_COUNT
TEST(Executive, NoHeapAfterInit) {
  Rig r;
  for (int i = 0; i < 50; ++i) r.good_step();
  acs::test::start_counting_allocations();
  for (int i = 0; i < 5000; ++i) {
    r.good_step();
    if (i % 100 == 0) {
      r.push(sample(~0ULL, 5), kOther);
      r.command(kCommandStabilize);
    }
  }
  r.advance(2'000'000'000);
  r.exec->lockstep_cycle();
  EXPECT_EQ(acs::test::stop_counting_allocations(), 0u);
}
#endif

}  // namespace
