// SPDX-License-Identifier: Apache-2.0
// ns/step of the flight core. Run: build/tests/bench/bench_core (Release build for figures).
#include <benchmark/benchmark.h>

#include <array>
#include <cstddef>

#include "acs/reorientation.hpp"
#include "core_fixtures.hpp"

namespace {

// Inputs are computed before timing so that only the step is measured.
constexpr std::int64_t kSamples = 4096;
const std::array<acs::ControllerInputs, kSamples>& samples() {
  static const auto table = [] {
    std::array<acs::ControllerInputs, kSamples> t{};
    for (std::int64_t i = 0; i < kSamples; ++i) {
      t[static_cast<std::size_t>(i)] = acs::bench::sample(i);
    }
    return t;
  }();
  return table;
}

// Sample i of an endless sequence: the table repeats with time still increasing.
// Time advances by 1 ms a step so that a long benchmark stays inside one manoeuvre.
acs::ControllerInputs at(std::int64_t i) {
  acs::ControllerInputs in = samples()[static_cast<std::size_t>(i % kSamples)];
  in.t_ns = i * 1'000'000LL;
  return in;
}

// Controller::step in STABILIZE with parameter set p, one sample per iteration.
void step_stabilize(benchmark::State& state, const acs::ControllerParams& p) {
  acs::Controller c;
  (void)c.configure(p);
  acs::ControllerOutputs out;
  std::int64_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(c.step(at(i++), out));
    benchmark::DoNotOptimize(out.torque_B_Nm.data());
  }
}

void BM_StepStabilizeGroundStation(benchmark::State& state) {
  step_stabilize(state, acs::bench::example1_params());
}
BENCHMARK(BM_StepStabilizeGroundStation);

// The traditional peer (issue 6): the same step with the Lyapunov law on Euler's equations.
void BM_StepStabilizeGroundStationLyapunov(benchmark::State& state) {
  acs::ControllerParams p = acs::bench::example1_params();
  p.law = acs::StabilizationLaw::kLyapunov;
  step_stabilize(state, p);
}
BENCHMARK(BM_StepStabilizeGroundStationLyapunov);

// STABILIZE with guidance.policy "preposition": the pass prediction's propagation steps
// (prediction.steps_per_cycle = 4 by default) are part of every step.
void BM_StepPreposition(benchmark::State& state) {
  acs::ControllerParams p = acs::bench::example1_params();
  p.guidance.policy = acs::PassPolicy::kPreposition;
  step_stabilize(state, p);
}
BENCHMARK(BM_StepPreposition);

void BM_StepReorient(benchmark::State& state) {
  acs::Controller c;
  (void)c.configure(acs::bench::example1_params());
  acs::ControllerOutputs out;
  std::int64_t i = 0;
  (void)c.step(acs::bench::sample(i++), out);
  // A manoeuvre long enough that every timed step is inside the plan.
  (void)c.request_reorient(8.0e4, acs::bench::example1_params().e_B, acs::Vec3::Zero());
  (void)c.step(acs::bench::sample(i++), out);
  for (auto _ : state) {
    benchmark::DoNotOptimize(c.step(at(i++), out));
    benchmark::DoNotOptimize(out.torque_B_Nm.data());
  }
  state.counters["plan_active"] = out.plan_active ? 1.0 : 0.0;
}
BENCHMARK(BM_StepReorient);

void BM_PlanBuild(benchmark::State& state) {
  const acs::BoundaryConditions bc = acs::bench::example2_boundary();
  const acs::PlannerLimits lim;
  acs::ReorientationPlan plan;
  for (auto _ : state) {
    benchmark::DoNotOptimize(plan.build(bc, lim));
  }
}
BENCHMARK(BM_PlanBuild);

void BM_PlanEvaluate(benchmark::State& state) {
  acs::ReorientationPlan plan;
  (void)plan.build(acs::bench::example2_boundary(), acs::PlannerLimits{});
  acs::PlanPoint pp;
  double t = 0.0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(plan.evaluate(t, pp));
    t = t > 999.0 ? 0.0 : t + 0.1;
  }
}
BENCHMARK(BM_PlanEvaluate);

}  // namespace

BENCHMARK_MAIN();
