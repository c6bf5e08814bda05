// SPDX-License-Identifier: Apache-2.0
// Host check of the Cortex-M7 test vectors: replays vectors.inc through this build's core and
// requires the same agreement as the target program (vector_cases.hpp). Fails when the core's
// results change: then regenerate the vectors (regen_target_vectors) and review the diff.
#include <cstdio>

#include "vectors.hpp"

int main() {
  using namespace acs::target;
  TorqueDiff worst_torque{};
  double worst_psi = 0.0;
  const unsigned failed = run_cases(
      kVectorCases, kVectorCaseCount, kVectorSteps,
      [&](const VectorCase& vc, unsigned i, const VectorStep& s, const StepResult& r) {
        worst_torque = worst(worst_torque, r.torque);
        worst_psi = r.psi_err > worst_psi ? r.psi_err : worst_psi;
        if (!r.ok) {
          std::printf("MISMATCH %s step %u: mode %s/%s status %s/%s flags %u/%u "
                      "torque |d| %.3g N m (rel %.3g) psi rel err %.3g\n",
                      vc.name, i, acs::to_string(r.out.mode), acs::to_string(s.mode),
                      acs::to_string(r.out.status), acs::to_string(s.status),
                      out_flags(r.out), s.out_flags, r.torque.abs, r.torque.rel, r.psi_err);
        }
      },
      [](const VectorCase&, unsigned, bool) {});
  for (unsigned c = 0; c < kVectorCaseCount; ++c) {
    std::printf("case %-26s %u steps\n", kVectorCases[c].name, kVectorCases[c].count);
  }
  std::printf("worst torque difference %.3g N m, %.3g relative (%.3g of the tolerance "
              "1e-12 rel + 1e-15 N m); worst psi difference %.3g relative\n",
              worst_torque.abs, worst_torque.rel, worst_torque.ratio, worst_psi);
  std::printf("target vectors (host core): %u passed, %u failed\n", kVectorStepCount - failed,
              failed);
  return failed == 0 ? 0 : 1;
}
