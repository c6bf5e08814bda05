// SPDX-License-Identifier: Apache-2.0
// A kernel with a known number of floating-point operations, for checking tests/bench/flops.py
// (flops_selftest.py): each iteration of kernel() performs exactly 5 (mul, add, add, div,
// sqrt); compiled without vectorization or contraction so that each is one scalar instruction.
#include <cmath>
#include <cstdio>
#include <cstdlib>

extern "C" __attribute__((noinline)) double flops_kernel(const double* a, int n) {
  double s = 1.0;
  for (int i = 0; i < n; ++i) {
    s = std::sqrt(s * a[i] + a[i] / (a[i] + 1.0));
  }
  return s;
}

int main(int argc, char** argv) {
  const int n = argc > 1 ? std::atoi(argv[1]) : 1000;
  static double a[100000];
  for (int i = 0; i < 100000; ++i) a[i] = 1.0 + 1e-3 * i;
  std::printf("%.17g\n", flops_kernel(a, n < 100000 ? n : 100000));
  return 0;
}
