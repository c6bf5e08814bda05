// SPDX-License-Identifier: Apache-2.0
// The task's wake-up lateness histogram (src/task/lateness_histogram.hpp): its quantiles
// against the exact nearest-rank quantiles of the same samples, sorted independently.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <random>
#include <vector>

#include "acs/task/lateness_histogram.hpp"

namespace {

using acs::task::LatenessHistogram;

std::int64_t exact(std::vector<std::int64_t> v, double p) {
  std::sort(v.begin(), v.end());
  const std::size_t rank = std::max<std::size_t>(
      1, static_cast<std::size_t>(std::ceil(p * static_cast<double>(v.size()))));
  return v[rank - 1];
}

// Bin width at a value: 1 µs below 2 ms, 100 µs below 100 ms.
std::int64_t width(std::int64_t ns) { return ns < 2'000'000 ? 1000 : 100'000; }

TEST(LatenessHistogram, EmptyReportsZero) {
  const LatenessHistogram h;
  EXPECT_EQ(h.count(), 0u);
  EXPECT_EQ(h.quantile_ns(0.5), 0);
}

TEST(LatenessHistogram, QuantilesAreWithinOneBinAboveTheExactOnes) {
  std::mt19937_64 rng(7);
  // Mostly tens of µs, a tail into milliseconds, a few beyond 100 ms (overflow bin), a few
  // negative (clamped to the first bin).
  std::lognormal_distribution<double> body(std::log(60e3), 0.6);
  std::vector<std::int64_t> v;
  LatenessHistogram h;
  for (int i = 0; i < 20000; ++i) {
    std::int64_t ns = static_cast<std::int64_t>(body(rng));
    if (i % 1000 == 3) ns = 5'000'000 + i * 100;   // 5 ms tail
    if (i % 5000 == 7) ns = 150'000'000 + i;       // beyond 100 ms
    if (i % 4000 == 11) ns = -500;                 // woken "early"
    v.push_back(ns);
    h.add(ns);
  }
  EXPECT_EQ(h.count(), v.size());
  EXPECT_EQ(h.max_ns(), *std::max_element(v.begin(), v.end()));
  for (double p : {0.0, 0.01, 0.25, 0.5, 0.9, 0.99, 0.995, 0.999}) {
    const std::int64_t e = std::max<std::int64_t>(0, exact(v, p));
    const std::int64_t q = h.quantile_ns(p);
    if (e >= 100'000'000) {
      EXPECT_EQ(q, h.max_ns()) << p;
    } else {
      EXPECT_GE(q, e) << p;
      EXPECT_LE(q, e + width(e)) << p;
    }
  }
  EXPECT_EQ(h.quantile_ns(1.0), h.max_ns());
}

TEST(LatenessHistogram, BinEdges) {
  LatenessHistogram h;
  h.add(999);        // [0, 1 µs)
  EXPECT_EQ(h.quantile_ns(0.5), 1000);
  LatenessHistogram g;
  g.add(1'999'999);  // last fine bin
  EXPECT_EQ(g.quantile_ns(0.5), 2'000'000);
  LatenessHistogram c;
  c.add(2'000'000);  // first coarse bin [2.0, 2.1) ms
  EXPECT_EQ(c.quantile_ns(0.5), 2'100'000);
  LatenessHistogram o;
  o.add(99'999'999);  // last coarse bin
  EXPECT_EQ(o.quantile_ns(0.5), 100'000'000);
}

}  // namespace
