// SPDX-License-Identifier: Apache-2.0
#include "acs_sim/fault_injector.hpp"

#include <time.h>

#include <cmath>
#include <limits>

#include "acs/controller.hpp"  // acs::seconds_from_ns

namespace acs::sim {

namespace {

bool probability(double p) { return std::isfinite(p) && p >= 0.0 && p <= 1.0; }

void sleep_wall(double s) {
  if (!(s > 0.0)) {
    return;
  }
  timespec ts{};
  ts.tv_sec = static_cast<time_t>(s);
  ts.tv_nsec = static_cast<long>((s - static_cast<double>(ts.tv_sec)) * 1e9);
  while (nanosleep(&ts, &ts) != 0) {
  }
}

}  // namespace

bool FaultConfig::any() const {
  return drop_rate > 0.0 || drop_burst_rate > 0.0 || delay_rate > 0.0 || reorder_rate > 0.0 ||
         duplicate_rate > 0.0 || corrupt_rate > 0.0 || corrupt_burst_rate > 0.0 ||
         torque_loss_rate > 0.0 || outage_at_s >= 0.0 || glitch_rate > 0.0 ||
         second_writer_rate > 0.0 || second_controller_rate > 0.0;
}

bool FaultConfig::validate(std::string* error) const {
  auto fail = [error](const char* key, const std::string& why) {
    if (error != nullptr) {
      *error = std::string(key) + ": " + why;
    }
    return false;
  };
  const struct {
    const char* key;
    double p;
  } probs[] = {{"drop_rate", drop_rate},           {"drop_burst_rate", drop_burst_rate},
               {"delay_rate", delay_rate},         {"reorder_rate", reorder_rate},
               {"duplicate_rate", duplicate_rate}, {"corrupt_rate", corrupt_rate},
               {"corrupt_burst_rate", corrupt_burst_rate},
               {"torque_loss_rate", torque_loss_rate},
               {"glitch_rate", glitch_rate},
               {"second_writer_rate", second_writer_rate},
               {"second_controller_rate", second_controller_rate}};
  for (const auto& pr : probs) {
    if (!probability(pr.p)) {
      return fail(pr.key, "must be a probability in [0, 1], got " + std::to_string(pr.p));
    }
  }
  if (drop_burst_length < 1 || drop_burst_length > 100000) {
    return fail("drop_burst_length", "must be 1..100000, got " + std::to_string(drop_burst_length));
  }
  if (corrupt_burst_length < 1 || corrupt_burst_length > 100000) {
    return fail("corrupt_burst_length",
                "must be 1..100000, got " + std::to_string(corrupt_burst_length));
  }
  if (delay_steps_max < 1 || delay_steps_max > 1000) {
    return fail("delay_steps_max", "must be 1..1000, got " + std::to_string(delay_steps_max));
  }
  if (!std::isfinite(outage_at_s)) {
    return fail("outage_at_s", "must be finite");
  }
  if (!std::isfinite(outage_s) || outage_s < 0.0 || outage_s > 3600.0) {
    return fail("outage_s", "must be 0..3600 wall seconds, got " + std::to_string(outage_s));
  }
  return true;
}

bool FaultInjectingPort::configure(const FaultConfig& cfg, ControllerPort& inner,
                                   std::string* error) {
  if (!cfg.validate(error)) {
    return false;
  }
  cfg_ = cfg;
  inner_ = &inner;
  rng_.seed(cfg.seed);
  counts_ = FaultCounts{};
  held_.clear();
  step_ = 0;
  drop_burst_left_ = 0;
  corrupt_burst_left_ = 0;
  outage_done_ = false;
  have_used_ = false;
  last_used_ = 0;
  highest_seen_ = 0;
  return true;
}

bool FaultInjectingPort::chance(double p) {
  // One draw per decision, always, so the sequence of decisions depends only on the seed.
  const double u = uniform_(rng_);
  return u < p;
}

void FaultInjectingPort::corrupt(SensorSample& s) {
  const double inf = std::numeric_limits<double>::infinity();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const std::uint64_t kind = rng_() % 7u;
  const int axis = static_cast<int>(rng_() % 3u);
  switch (kind) {
    case 0: s.omega_BI_B[axis] = nan; break;
    case 1: s.omega_BI_B[axis] = (rng_() & 1u) != 0 ? inf : -inf; break;
    case 2: s.omega_BI_B[axis] = 1e300; break;
    case 3: s.omega_BI_B = Vec3(10.0, -10.0, 10.0); break;  // over any configured rate limit
    case 4: s.lambda_IB.coeffs()[axis] = nan; break;
    case 5: s.lambda_IB.coeffs() *= 1.5; break;             // ‖Λ‖ = 1.5
    default: s.lambda_IB.coeffs().setZero(); break;          // ‖Λ‖ = 0
  }
  // The flags still say valid: the data is bad, not missing.
  s.omega_valid = true;
  s.attitude_valid = true;
}

void FaultInjectingPort::deliver(const SensorSample& s, bool corrupted) {
  ++counts_.samples_written;
  ++counts_.expect_received;
  if (have_used_ && s.sequence <= last_used_) {
    ++counts_.expect_out_of_order;  // a repeat or older than the last one used
    return;
  }
  if (corrupted) {
    ++counts_.expect_rejected;  // reaches the controller, is refused, moves nothing
    if (have_used_ && s.sequence > highest_seen_) {
      highest_seen_ = s.sequence;
    }
    return;
  }
  if (have_used_) {
    const std::uint64_t last = highest_seen_ > last_used_ ? highest_seen_ : last_used_;
    if (s.sequence > last) {
      counts_.expect_missing += s.sequence - last - 1;
    }
  }
  have_used_ = true;
  last_used_ = s.sequence;
  highest_seen_ = s.sequence;
}

void FaultInjectingPort::send_glitch(const SensorSample& sample) {
  SensorSample g = sample;
  const std::uint64_t kind = rng_() % 4u;
  const std::uint64_t k = rng_() % 4u;
  switch (kind) {
    case 0: g.sequence = ~0ULL - k; break;                          // far ahead: a jump
    case 1: g.t_ns = sample.t_ns + 31'557'600'000'000'000LL; break;  // a year ahead: a jump
    case 2: g.sequence = last_used_ > k ? last_used_ - k : 0; break; // not above the last used
    default: g.t_ns = sample.t_ns - 3'600'000'000'000LL; break;      // an hour earlier
  }
  ++counts_.samples_written;
  ++counts_.expect_received;
  ++counts_.glitches;
  // The task's view (docs/task.md): a sequence not above the last one used, or a time not
  // above the last used sample's, is out of order; a sequence or time far ahead a jump.
  // The last used sample's time is below this step's sample time (times increase).
  if (kind == 2 || kind == 3) {
    ++counts_.expect_out_of_order;
  } else {
    ++counts_.expect_sequence_jumps;
  }
  inner_->send_unanswered(g);
  last_faults_ |= kFaultGlitch;
}

bool FaultInjectingPort::send_unanswered(const SensorSample& sample) {
  return inner_->send_unanswered(sample);
}

void FaultInjectingPort::release_due(std::uint64_t step) {
  for (auto it = held_.begin(); it != held_.end();) {
    if (it->release_step <= step) {
      deliver(it->sample, it->corrupted);
      inner_->send_unanswered(it->sample);
      last_faults_ |= kFaultLateSent;
      it = held_.erase(it);
    } else {
      ++it;
    }
  }
}

void FaultInjectingPort::flush() {
  release_due(std::numeric_limits<std::uint64_t>::max());
}

void FaultInjectingPort::exchange(const SensorSample& sample, TorqueReply& reply) {
  reply = TorqueReply{};
  last_faults_ = 0;
  ++counts_.steps;
  const std::uint64_t step = step_++;

  if (!outage_done_ && cfg_.outage_at_s >= 0.0 &&
      acs::seconds_from_ns(sample.t_ns) >= cfg_.outage_at_s) {
    outage_done_ = true;
    ++counts_.outages;
    ++counts_.expect_link_losses;
    last_faults_ |= kFaultOutage;
    sleep_wall(cfg_.outage_s);
  }

  // Every decision takes its draw, whether or not it applies, so that one fault kind's rate
  // does not change where the others fall.
  const bool burst_start = chance(cfg_.drop_burst_rate);
  const bool drop_single = chance(cfg_.drop_rate);
  const bool corrupt_burst_start = chance(cfg_.corrupt_burst_rate);
  const bool corrupt_single = chance(cfg_.corrupt_rate);
  const bool delay = chance(cfg_.delay_rate);
  const bool reorder = chance(cfg_.reorder_rate);
  const bool duplicate = chance(cfg_.duplicate_rate);
  const bool lose_torque = chance(cfg_.torque_loss_rate);
  const std::uint64_t delay_steps = 1 + rng_() % cfg_.delay_steps_max;
  const bool glitch = cfg_.glitch_rate > 0.0 && chance(cfg_.glitch_rate);
  const bool second_writer = cfg_.second_writer_rate > 0.0 && chance(cfg_.second_writer_rate);
  const bool second_controller =
      cfg_.second_controller_rate > 0.0 && chance(cfg_.second_controller_rate);

  bool drop = false;
  if (drop_burst_left_ > 0) {
    --drop_burst_left_;
    drop = true;
    ++counts_.dropped_in_bursts;
  } else if (burst_start) {
    drop_burst_left_ = cfg_.drop_burst_length - 1;
    drop = true;
    ++counts_.dropped_in_bursts;
  } else if (drop_single) {
    drop = true;
  }
  // The first sample always goes in order: for the task a late sequence 1 would be a
  // restarted publisher (it restarts on sequence 1), not a late sample.
  const bool first = sample.sequence <= 1;
  if (drop) {
    ++counts_.dropped;
    last_faults_ |= kFaultDropped;
    release_due(step);
    ++counts_.steps_without_torque;
    return;
  }

  SensorSample s = sample;
  bool corrupted = false;
  if (corrupt_burst_left_ > 0) {
    --corrupt_burst_left_;
    corrupted = true;
  } else if (corrupt_burst_start) {
    corrupt_burst_left_ = cfg_.corrupt_burst_length - 1;
    corrupted = true;
  } else if (corrupt_single) {
    corrupted = true;
  }
  if (corrupted) {
    corrupt(s);
    ++counts_.corrupted;
    last_faults_ |= kFaultCorrupted;
  }

  if (!first && (delay || reorder)) {
    Held h;
    h.sample = s;
    h.corrupted = corrupted;
    h.release_step = step + (delay ? delay_steps : 1);
    held_.push_back(h);
    if (delay) {
      ++counts_.delayed;
      last_faults_ |= kFaultDelayed;
    } else {
      ++counts_.reordered;
      last_faults_ |= kFaultReordered;
    }
    release_due(step);
    ++counts_.steps_without_torque;
    return;
  }

  // Glitches and a second writer's copies go before the step's own sample, once the task has
  // used a sample of this run (before that, a copy could become its first sample).
  if (glitch && have_used_) {
    send_glitch(s);
  }
  // Not right after the outage: the task's active writer has then been silent for longer
  // than its resynchronization window, and the copy would rightly take over.
  if (second_writer && have_used_ && !(last_faults_ & kFaultOutage) &&
      inner_->send_from_second_writer(s)) {
    ++counts_.samples_written;
    ++counts_.expect_received;
    ++counts_.expect_other_writer;
    ++counts_.second_writer_samples;
    last_faults_ |= kFaultSecondWriter;
  }
  if (second_controller && have_used_ && inner_->send_foreign_torque(s)) {
    ++counts_.second_controller_torques;
    last_faults_ |= kFaultSecondController;
  }
  deliver(s, corrupted);
  inner_->exchange(s, reply);
  if (!reply.received) {
    ++counts_.replies_missing_unexpected;  // an in-order sample must be answered
  }
  if (duplicate) {
    deliver(s, corrupted);
    inner_->send_unanswered(s);
    ++counts_.duplicated;
    last_faults_ |= kFaultDuplicated;
  }
  if (reply.received && lose_torque) {
    reply = TorqueReply{};
    ++counts_.torques_lost;
    last_faults_ |= kFaultTorqueLost;
  }
  release_due(step);
  if (!reply.received) {
    ++counts_.steps_without_torque;
  }
}

}  // namespace acs::sim
