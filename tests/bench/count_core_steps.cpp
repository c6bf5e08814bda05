// SPDX-License-Identifier: Apache-2.0
// Runs a fixed number of Controller::step calls for callgrind:
//   valgrind --tool=callgrind --toggle-collect='acs::Controller::step*' \
//     build/tests/bench/count_core_steps stabilize 10000
// instructions/step = Ir collected / steps. Modes: stabilize, reorient, plan, lyapunov
// (STABILIZE with the traditional peer law, StabilizationLaw::kLyapunov) and preposition
// (STABILIZE with guidance.policy "preposition": the pass prediction's 4 propagation steps
// per cycle included).
#include <cstdio>
#include <cstdlib>
#include <cstring>

#include "acs/reorientation.hpp"
#include "core_fixtures.hpp"

int main(int argc, char** argv) {
  if (argc != 3) {
    std::fprintf(stderr, "usage: %s stabilize|lyapunov|preposition|reorient|plan N\n", argv[0]);
    return 2;
  }
  const long n = std::strtol(argv[2], nullptr, 10);
  if (n <= 0) {
    std::fprintf(stderr, "N must be a positive integer, got '%s'\n", argv[2]);
    return 2;
  }
  double checksum = 0.0;
  if (std::strcmp(argv[1], "plan") == 0) {
    const acs::BoundaryConditions bc = acs::bench::example2_boundary();
    acs::ReorientationPlan plan;
    for (long i = 0; i < n; ++i) {
      checksum += static_cast<double>(plan.build(bc, acs::PlannerLimits{}));
      checksum += plan.delta_min();
    }
  } else {
    const bool reorient = std::strcmp(argv[1], "reorient") == 0;
    const bool lyapunov = std::strcmp(argv[1], "lyapunov") == 0;
    const bool preposition = std::strcmp(argv[1], "preposition") == 0;
    if (!reorient && !lyapunov && !preposition && std::strcmp(argv[1], "stabilize") != 0) {
      std::fprintf(stderr, "unknown mode '%s'\n", argv[1]);
      return 2;
    }
    acs::Controller c;
    acs::ControllerParams params = acs::bench::example1_params();
    if (lyapunov) {
      params.law = acs::StabilizationLaw::kLyapunov;
    }
    if (preposition) {
      params.guidance.policy = acs::PassPolicy::kPreposition;
    }
    if (c.configure(params).status != acs::Status::kOk) {
      std::fprintf(stderr, "configure failed\n");
      return 1;
    }
    acs::ControllerOutputs out;
    std::int64_t i = 0;
    (void)c.step(acs::bench::sample(i++), out);
    if (reorient) {
      (void)c.request_reorient(5.0e4, acs::bench::example1_params().e_B, acs::Vec3::Zero());
      (void)c.step(acs::bench::sample(i++), out);  // builds the plan (not counted below)
    }
    for (long k = 0; k < n; ++k) {
      const acs::ControllerInputs in = acs::bench::sample(i++);
      (void)c.step(in, out);
      checksum += out.torque_B_Nm.sum();
    }
    if (reorient && !out.plan_active) {
      std::fprintf(stderr, "plan not active\n");
      return 1;
    }
    if (preposition && c.counters().pass_searches == 0) {
      std::fprintf(stderr, "no pass prediction completed\n");
      return 1;
    }
  }
  std::printf("%s %ld checksum %.17g\n", argv[1], n, checksum);
  return 0;
}
