// SPDX-License-Identifier: Apache-2.0
// Wake-up lateness of the realtime loop as a fixed-size histogram (no heap, O(1) add):
// 1 µs bins below 2 ms, 100 µs bins below 100 ms, one overflow bin. Quantiles are the upper
// edge of the bin that holds the nearest-rank sample (so at most one bin width above the
// exact value; the overflow bin reports the largest sample seen).
#pragma once

#include <cmath>
#include <cstdint>

namespace acs::task {

class LatenessHistogram {
 public:
  static constexpr int kFineBins = 2000;     // 1 µs each: [0, 2 ms)
  static constexpr int kCoarseBins = 980;    // 100 µs each: [2 ms, 100 ms)
  static constexpr int kBins = kFineBins + kCoarseBins + 1;

  void add(std::int64_t late_ns) noexcept {
    const std::int64_t us = late_ns > 0 ? late_ns / 1000 : 0;
    const std::int64_t bin = us < kFineBins          ? us
                             : us < 100'000          ? kFineBins + (us - 2000) / 100
                                                     : kBins - 1;
    ++bins_[bin];
    ++count_;
    if (count_ == 1 || late_ns > max_ns_) {
      max_ns_ = late_ns;
    }
  }

  std::uint64_t count() const noexcept { return count_; }
  std::int64_t max_ns() const noexcept { return max_ns_; }

  // The p-quantile (0 <= p <= 1, clamped), ns; 0 when empty.
  std::int64_t quantile_ns(double p) const noexcept {
    if (count_ == 0) {
      return 0;
    }
    const double clamped = p < 0.0 ? 0.0 : (p > 1.0 ? 1.0 : p);
    std::uint64_t rank =
        static_cast<std::uint64_t>(std::ceil(clamped * static_cast<double>(count_)));
    rank = rank == 0 ? 1 : rank;
    std::uint64_t cum = 0;
    for (int i = 0; i < kBins; ++i) {
      cum += bins_[i];
      if (cum >= rank) {
        if (i < kFineBins) {
          return static_cast<std::int64_t>(i + 1) * 1000;
        }
        if (i < kBins - 1) {
          return 2'000'000LL + static_cast<std::int64_t>(i - kFineBins + 1) * 100'000LL;
        }
        return max_ns_;
      }
    }
    return max_ns_;
  }

 private:
  std::uint32_t bins_[kBins] = {};
  std::uint64_t count_ = 0;
  std::int64_t max_ns_ = 0;
};

}  // namespace acs::task
