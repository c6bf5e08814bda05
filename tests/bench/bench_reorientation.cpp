// SPDX-License-Identifier: Apache-2.0
// The analytic planner (Theorem 2) against the numerical peer (IPOPT, direct transcription)
// on Example 2. Run: build-bench/tests/bench/bench_reorientation (Release for figures).
// The IPOPT benchmarks report the solver's own wall time (UseManualTime): the warm start's
// closed-loop flight of the analytic plan is not counted.
#include <benchmark/benchmark.h>

#include "acs/reorientation.hpp"
#include "core_fixtures.hpp"
#include "ipopt_reorientation.hpp"

namespace {

void BM_AnalyticPlanBuild(benchmark::State& state) {
  const acs::BoundaryConditions bc = acs::bench::example2_boundary();
  const acs::PlannerLimits lim;
  acs::ReorientationPlan plan;
  for (auto _ : state) {
    benchmark::DoNotOptimize(plan.build(bc, lim));
  }
}
BENCHMARK(BM_AnalyticPlanBuild);

void ipopt(benchmark::State& state, bool warm) {
  const acs::bench::ReorientationProblem p = acs::bench::example2_problem();
  acs::bench::SolveOptions o;
  o.intervals = static_cast<int>(state.range(0));
  o.warm_start = warm;
  int iterations = 0;
  bool ok = true;
  for (auto _ : state) {
    const acs::bench::NumericalSolution s = acs::bench::solve_numerical(p, o);
    state.SetIterationTime(s.solve_s);
    iterations = s.iterations;
    ok = ok && s.ok;
  }
  state.counters["ipopt_iterations"] = iterations;
  state.counters["ok"] = ok ? 1.0 : 0.0;
}
void BM_IpoptSolveWarm(benchmark::State& state) { ipopt(state, true); }
void BM_IpoptSolveCold(benchmark::State& state) { ipopt(state, false); }
BENCHMARK(BM_IpoptSolveWarm)->Arg(100)->UseManualTime()->Unit(benchmark::kMillisecond)->Iterations(5);
BENCHMARK(BM_IpoptSolveCold)->Arg(100)->UseManualTime()->Unit(benchmark::kMillisecond)->Iterations(5);

}  // namespace

BENCHMARK_MAIN();
