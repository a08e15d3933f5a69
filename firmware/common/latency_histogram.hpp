// Fixed-size latency histogram for tick timing: 1 us bins up to 20 ms, plus an overflow
// count and the exact maximum. Percentiles without storing samples (no heap).
#pragma once

#include <cstdint>

namespace walkreach {

class LatencyHistogram {
 public:
  static constexpr int kBins = 20000;  // [us]

  void add(double microseconds) {
    if (!(microseconds >= 0.0)) microseconds = 0.0;
    const auto bin = static_cast<std::uint32_t>(microseconds);
    if (bin < static_cast<std::uint32_t>(kBins)) ++bins_[bin]; else ++overflow_;
    if (microseconds > max_) max_ = microseconds;
    sum_ += microseconds;
    ++count_;
  }
  // Upper edge of the bin holding quantile p in [0, 1]; the max for samples past 20 ms.
  double percentile(double p) const {
    if (count_ == 0) return 0.0;
    const double target = p * static_cast<double>(count_);
    std::uint64_t seen = 0;
    for (int i = 0; i < kBins; ++i) {
      seen += bins_[i];
      if (static_cast<double>(seen) >= target && bins_[i] > 0) return static_cast<double>(i) + 1.0;
    }
    return max_;
  }
  double max() const { return max_; }
  double mean() const { return count_ ? sum_ / static_cast<double>(count_) : 0.0; }
  std::uint64_t count() const { return count_; }
  std::uint64_t count_above(double microseconds) const {
    std::uint64_t n = overflow_;
    for (int i = static_cast<int>(microseconds) + 1; i < kBins && i >= 0; ++i) n += bins_[i];
    return n;
  }

 private:
  std::uint32_t bins_[kBins] = {};
  std::uint64_t overflow_ = 0;
  std::uint64_t count_ = 0;
  double max_ = 0.0;
  double sum_ = 0.0;
};

}  // namespace walkreach
