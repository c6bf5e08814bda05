// SPDX-License-Identifier: Apache-2.0
// Runs a fixed number of the executive's lockstep cycles on the in-memory bus for callgrind,
// to count what the executive costs per cycle beside the controller it calls:
//   valgrind --tool=callgrind --toggle-collect='acs::task::Executive::lockstep_cycle*' \
//     build/tests/bench/count_executive_cycles 10000     (the whole cycle)
//   valgrind --tool=callgrind --toggle-collect='acs::Controller::step*' \
//     build/tests/bench/count_executive_cycles 10000     (the controller within it)
// executive instructions/cycle = (first - second) / N: the sample gate, the clock checks,
// the conversions, the torque and the bus takes and writes (health every 10th cycle).
#include <cstdio>
#include <cstdlib>
#include <memory>

#include "acs/task/executive.hpp"
#include "acs/task/in_memory_bus.hpp"
#include "core_fixtures.hpp"

namespace {

class StepClock final : public acs::task::Clock {
 public:
  std::int64_t monotonic_ns() noexcept override { return t; }
  std::int64_t t = 0;
};

acs::task::SensorSampleMsg to_msg(const acs::ControllerInputs& in, std::uint64_t seq) {
  acs::task::SensorSampleMsg m;
  m.sequence = seq;
  m.t_ns = in.t_ns;
  m.omega_BI_B = in.omega_BI_B;
  m.lambda_IB = in.lambda_IB;
  m.q_B = in.q_B_meas;
  m.r_G_m = in.r_G_m;
  m.v_G_m_s = in.v_G_m_s;
  m.flags = acs::task::kSensorOmegaValid | acs::task::kSensorAttitudeValid |
            acs::task::kSensorQBValid | acs::task::kSensorNavValid;
  return m;
}

}  // namespace

int main(int argc, char** argv) {
  const long n = argc == 2 ? std::strtol(argv[1], nullptr, 10) : 0;
  if (n <= 0) {
    std::fprintf(stderr, "usage: %s N   (N > 0 lockstep cycles)\n", argv[0]);
    return 2;
  }
  acs::task::TaskConfig cfg;
  cfg.controller = acs::bench::example1_params();
  auto bus = std::make_unique<acs::task::InMemoryBus>();
  auto exec = std::make_unique<acs::task::Executive>();
  StepClock clock;
  if (!exec->init(cfg, *bus, clock)) {
    std::fprintf(stderr, "executive init failed\n");
    return 1;
  }
  acs::task::TorqueCommandMsg torques[acs::task::InMemoryBus::kCapacity];
  double checksum = 0.0;
  std::uint64_t answered = 0;
  for (long k = 0; k < n + 10; ++k) {
    const acs::ControllerInputs in = acs::bench::sample(k);
    clock.t = in.t_ns;
    bus->set_wall_time_ns(in.t_ns);
    bus->push_sample(to_msg(in, static_cast<std::uint64_t>(k + 1)), 1, in.t_ns);
    exec->lockstep_cycle();
    const int m = bus->take_torques(torques, acs::task::InMemoryBus::kCapacity);
    for (int i = 0; i < m; ++i) {
      checksum += torques[i].torque_B_Nm.sum();
      answered += torques[i].sample_sequence != 0 ? 1U : 0U;
    }
  }
  if (answered != static_cast<std::uint64_t>(n + 10) || exec->health().samples_rejected != 0) {
    std::fprintf(stderr, "not every sample was answered with valid data (%llu of %ld)\n",
                 static_cast<unsigned long long>(answered), n + 10);
    return 1;
  }
  std::printf("cycles %ld checksum %.17g\n", n + 10, checksum);
  return 0;
}
