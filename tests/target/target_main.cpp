// SPDX-License-Identifier: Apache-2.0
// Cortex-M7 test program (bare metal, QEMU -M mps2-an500, semihosting): replays the committed
// Controller::step test vectors (vectors.inc) through the core built for the target, requires
// agreement with the host core's results to 1e-12 relative (vector_cases.hpp), and prints
// the cost of each step in instructions and the stack that step() uses.
//
// Instruction counts: SysTick (processor clock, 24-bit, overflow counter; toolchains/
// cortex-m7/startup.c) under qemu -icount shift=N, where each instruction advances the
// virtual clock by 2^N ns: exact and repeatable. The ticks per instruction are calibrated at
// start with a loop of known length, so the figure holds for any shift (shift >= 6 resolves
// single instructions: 1.6 ticks per instruction at the board's 25 MHz SysTick clock).
// Exit status: 0 when every step agrees, 1 otherwise (3 on a fault, from startup.c).
#include <cstdint>
#include <cstdio>

#include "board.h"
#include "vectors.hpp"

namespace {

using namespace acs::target;

// Startup checks (toolchains/cortex-m7/startup.c): .data copied from its load address, .bss
// zeroed, static constructors run (__libc_init_array). QEMU loads only the load image, so
// without the copy g_data_probe would read 0 in RAM.
volatile std::uint32_t g_data_probe = 0x5A5A1234u;
volatile std::uint32_t g_bss_probe;
struct ConstructorProbe {
  // Depends on an address known at link time only: initialized dynamically, not folded into
  // .data by the compiler.
  ConstructorProbe()
      : value(static_cast<std::uint32_t>(reinterpret_cast<std::uintptr_t>(this)) | 1u) {}
  volatile std::uint32_t value;
};
ConstructorProbe g_ctor_probe;

bool startup_ok() {
  const bool data = g_data_probe == 0x5A5A1234u;
  const bool bss = g_bss_probe == 0u;
  const bool ctor = g_ctor_probe.value ==
      (static_cast<std::uint32_t>(reinterpret_cast<std::uintptr_t>(&g_ctor_probe)) | 1u);
  std::printf("startup: .data %s, .bss %s, static constructors %s\n",
              data ? "copied" : "NOT COPIED", bss ? "zeroed" : "NOT ZEROED",
              ctor ? "run" : "NOT RUN");
  return data && bss && ctor;
}

struct Calibration {
  double ticks_per_insn = 0.0;
  double overhead_ticks = 0.0;  // two back-to-back acs_ticks() calls
};

Calibration calibrate() {
  Calibration c;
  std::uint64_t a = acs_ticks();
  std::uint64_t b = acs_ticks();
  c.overhead_ticks = static_cast<double>(b - a);
  constexpr std::uint32_t kLoops = 1000000;  // 2 000 001 instructions, and the call
  a = acs_ticks();
  acs_spin_instructions(kLoops);
  b = acs_ticks();
  c.ticks_per_insn = (static_cast<double>(b - a) - c.overhead_ticks) / (2.0 * kLoops + 2.0);
  return c;
}

struct CaseCost {
  double sum = 0.0;
  double min = 1e300;
  double max = 0.0;
  unsigned n = 0;
  void add(double v) {
    sum += v;
    min = v < min ? v : min;
    max = v > max ? v : max;
    ++n;
  }
};

// Lowest stack address written while every case runs once (no printing), by painting the
// stack below the current frame first.
constexpr std::uint32_t kPaint = 0xA5C3E1F0u;
constexpr unsigned kPaintWords = 16 * 1024;  // 64 KiB below the current frame

__attribute__((noinline)) std::uint32_t* current_sp() {
  std::uint32_t* sp;
  __asm__ volatile("mov %0, sp" : "=r"(sp));
  return sp;
}

__attribute__((noinline)) unsigned stack_used_by_cases() {
  volatile std::uint32_t* top = current_sp() - 64;  // leave this function's frame alone
  volatile std::uint32_t* bottom = top - kPaintWords;
  for (volatile std::uint32_t* p = bottom; p < top; ++p) *p = kPaint;
  (void)run_cases(kVectorCases, kVectorCaseCount, kVectorSteps,
                  [](const VectorCase&, unsigned, const VectorStep&, const StepResult&) {},
                  [](const VectorCase&, unsigned, bool) {});
  volatile std::uint32_t* p = bottom;
  while (p < top && *p == kPaint) ++p;
  return static_cast<unsigned>((top - p) * sizeof(std::uint32_t));
}

}  // namespace

int main() {
  acs_systick_start();
  const Calibration cal = calibrate();
  std::printf("acs target vectors: Cortex-M7 (qemu mps2-an500), %u cases, %u steps\n",
              kVectorCaseCount, kVectorStepCount);
  const bool started = startup_ok();
  std::printf("SysTick calibration: %.4f ticks per instruction, read overhead %.0f ticks\n",
              cal.ticks_per_insn, cal.overhead_ticks);

  CaseCost cost[kVectorCaseCount];
  double plan_step = 0.0;
  std::uint64_t t0 = 0;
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
                      static_cast<unsigned>(out_flags(r.out)), static_cast<unsigned>(s.out_flags),
                      r.torque.abs, r.torque.rel, r.psi_err);
          std::printf("  torque got (%.17g, %.17g, %.17g) want (%.17g, %.17g, %.17g)\n",
                      r.out.torque_B_Nm[0], r.out.torque_B_Nm[1], r.out.torque_B_Nm[2],
                      s.torque_B_Nm[0], s.torque_B_Nm[1], s.torque_B_Nm[2]);
        }
      },
      [&](const VectorCase& vc, unsigned i, bool start) {
        const std::uint64_t t = acs_ticks();
        if (start) {
          t0 = t;
          return;
        }
        const double insns =
            (static_cast<double>(t - t0) - cal.overhead_ticks) / cal.ticks_per_insn;
        if (vc.params == ParamSet::kExample2 && i == 0) {
          plan_step = insns;  // REORIENT's first step builds the plan
        }
        cost[&vc - kVectorCases].add(insns);
      });

  std::printf("instructions per Controller::step (mean / min / max over the case):\n");
  for (unsigned c = 0; c < kVectorCaseCount; ++c) {
    std::printf("  %-26s %8.1f %8.1f %8.1f  (%u steps)\n", kVectorCases[c].name,
                cost[c].sum / cost[c].n, cost[c].min, cost[c].max, cost[c].n);
  }
  std::printf("  reorient plan-building step %8.1f\n", plan_step);
  std::printf("stack used by Controller::step and the replay loop: %u bytes\n",
              stack_used_by_cases());
  std::printf("worst torque difference %.3g N m, %.3g relative (%.3g of the tolerance "
              "1e-12 rel + 1e-15 N m); worst psi difference %.3g relative\n",
              worst_torque.abs, worst_torque.rel, worst_torque.ratio, worst_psi);
  std::printf("target vectors (Cortex-M7): %u passed, %u failed\n", kVectorStepCount - failed,
              failed);
  return failed == 0 && started ? 0 : 1;
}
