// SPDX-License-Identifier: Apache-2.0
// Fault injection between the simulator and a controller across a bus (issue: robustness).
// FaultInjectingPort wraps the port to the task and, from its own seeded generator, does to
// the sample stream what a bad link or a bad sensor would do:
//   drop      a sample is never sent (random rate, and bursts of several in a row);
//   delay     a sample is held back 1..delay_steps_max control steps and sent late, after
//             newer ones (a delay with jitter, in control steps: in lockstep the simulator
//             owns time, so a late sample is one that arrives after a newer one);
//   reorder   a sample is held and sent right after the next one (delay of one step);
//   duplicate a sample is sent a second time right after the first;
//   corrupt   ω or Λ of a sample is replaced by NaN, ±Inf, a huge value, an over-range rate
//             or a non-unit quaternion (random rate, and bursts long enough to force SAFE);
//   torque    the torque answering a sample is lost on its way back (not applied);
//   outage    the simulator sends nothing for outage_s wall seconds at simulated time
//             outage_at_s (the task must declare the link lost, go SAFE and recover);
//   glitch    before a step's sample, a copy with a corrupt sequence or time is sent (no
//             answer awaited): a sequence far ahead (2^64-1-k) or a time a year ahead (the
//             task refuses a jump), an older sequence or an earlier time (out of order);
//   second    before a step's sample, a copy is published by a second sensor writer (the
//             task uses the first writer and counts the other's samples);
//   second controller  before a step's sample, a second TorqueCommand writer answers it with
//             a marker torque (the simulator's port refuses and counts it, never applies it).
// The glitch and second-writer draws are taken only when their rate is above 0, so that the
// other faults of a seed fall where they fell before these existed.
// It also predicts, independently of the task's code, what the task must count (the rule of
// docs/task.md for one writer): a delivered sample whose sequence is not above the last one
// the task used is refused as out of order (duplicates included); one above it reaches the
// controller, which rejects it if corrupted (the task then does not use it, so it moves
// nothing but counts as seen) or uses it; the sequence numbers between a used sample and
// the highest one seen or used before it, never delivered, are missing. The fault tests
// compare these expectations with the task's ControllerHealth.
#pragma once

#include <cstdint>
#include <deque>
#include <random>
#include <string>

#include "acs_sim/sample.hpp"

namespace acs::sim {

struct FaultConfig {
  std::uint64_t seed = 1;
  double drop_rate = 0.0;              // probability per sample
  double drop_burst_rate = 0.0;        // probability per sample that a burst starts
  std::uint32_t drop_burst_length = 5; // samples per burst
  double delay_rate = 0.0;             // probability per sample
  std::uint32_t delay_steps_max = 3;   // a delayed sample is held 1..this many steps
  double reorder_rate = 0.0;
  double duplicate_rate = 0.0;
  double corrupt_rate = 0.0;
  double corrupt_burst_rate = 0.0;
  std::uint32_t corrupt_burst_length = 8;
  double torque_loss_rate = 0.0;       // probability per answered sample
  double outage_at_s = -1.0;           // simulated time of the outage (< 0: none)
  double outage_s = 0.0;               // wall seconds without samples
  double glitch_rate = 0.0;            // probability per step of a corrupt-sequence/time copy
  double second_writer_rate = 0.0;     // probability per step of a second writer's copy
  double second_controller_rate = 0.0; // probability per step of a second controller's torque

  bool any() const;
  // Checks ranges; false with "key: reason" in *error.
  bool validate(std::string* error) const;
};

// Per-step fault bits (telemetry column "faults").
enum FaultBit : std::uint32_t {
  kFaultDropped = 1u << 0,
  kFaultDelayed = 1u << 1,     // this step's sample was held back
  kFaultReordered = 1u << 2,
  kFaultDuplicated = 1u << 3,
  kFaultCorrupted = 1u << 4,
  kFaultTorqueLost = 1u << 5,
  kFaultOutage = 1u << 6,      // the outage happened before this step
  kFaultLateSent = 1u << 7,    // one or more held samples were sent at this step
  kFaultGlitch = 1u << 8,      // a corrupt-sequence or corrupt-time copy went before it
  kFaultSecondWriter = 1u << 9,  // a second writer's copy went before it
  kFaultSecondController = 1u << 10,  // a second controller's torque for it was sent
};

struct FaultCounts {
  // What was injected.
  std::uint64_t steps = 0;
  std::uint64_t dropped = 0;           // never sent (single drops and bursts)
  std::uint64_t dropped_in_bursts = 0;
  std::uint64_t delayed = 0;
  std::uint64_t reordered = 0;
  std::uint64_t duplicated = 0;
  std::uint64_t corrupted = 0;         // corrupted samples sent (in order or not)
  std::uint64_t torques_lost = 0;
  std::uint64_t outages = 0;
  std::uint64_t glitches = 0;          // corrupt-sequence or corrupt-time copies sent
  std::uint64_t second_writer_samples = 0;
  std::uint64_t second_controller_torques = 0;  // the simulator's port must refuse them all
  std::uint64_t samples_written = 0;   // every write, duplicates and late ones included
  // What the task must count (the bookkeeping described above).
  std::uint64_t expect_received = 0;
  std::uint64_t expect_out_of_order = 0;
  std::uint64_t expect_missing = 0;
  std::uint64_t expect_rejected = 0;
  std::uint64_t expect_link_losses = 0;
  std::uint64_t expect_sequence_jumps = 0;
  std::uint64_t expect_other_writer = 0;
  // What the simulator saw: steps without a torque, by cause.
  std::uint64_t steps_without_torque = 0;
  std::uint64_t replies_missing_unexpected = 0;  // no answer though the sample went in order
};

class FaultInjectingPort final : public ControllerPort {
 public:
  // inner must support send_unanswered(). false with a reason otherwise or on a bad config.
  bool configure(const FaultConfig& cfg, ControllerPort& inner, std::string* error);
  void exchange(const SensorSample& sample, TorqueReply& reply) override;
  bool command(const TimedCommand& cmd) override { return inner_->command(cmd); }
  bool send_unanswered(const SensorSample& sample) override;

  // Sends the samples still held back (at the end of a run), so that nothing is lost.
  void flush();
  const FaultCounts& counts() const { return counts_; }
  std::uint32_t last_step_faults() const { return last_faults_; }

 private:
  struct Held {
    SensorSample sample;
    bool corrupted = false;
    std::uint64_t release_step = 0;
  };
  bool chance(double p);
  void corrupt(SensorSample& s);
  void deliver(const SensorSample& s, bool corrupted);  // bookkeeping of one write
  void send_glitch(const SensorSample& s);              // a corrupt-sequence/time copy
  void release_due(std::uint64_t step);

  FaultConfig cfg_{};
  ControllerPort* inner_ = nullptr;
  std::mt19937_64 rng_{};
  std::uniform_real_distribution<double> uniform_{0.0, 1.0};
  FaultCounts counts_{};
  std::uint32_t last_faults_ = 0;
  std::uint64_t step_ = 0;
  std::uint32_t drop_burst_left_ = 0;
  std::uint32_t corrupt_burst_left_ = 0;
  bool outage_done_ = false;
  bool have_used_ = false;            // the task has used a sample of this run
  std::uint64_t last_used_ = 0;        // the sequence of the last sample the task used
  std::uint64_t highest_seen_ = 0;     // the highest sequence it saw in order since then
  std::deque<Held> held_;
};

}  // namespace acs::sim
