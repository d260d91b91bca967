#pragma once
// Wake-up latency of a periodic loop: a histogram in 1 us bins (no allocation while recording), p50/p99/max.

#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>

namespace pta::emulator {

class LatencyHistogram {
public:
  static constexpr int bins = 20000; ///< 1 us each; later wake-ups land in the last bin
  void record(double seconds) {
    const auto us = static_cast<long>(seconds * 1e6);
    ++counts_[static_cast<std::size_t>(us < 0 ? 0 : (us >= bins ? bins - 1 : us))];
    ++total_;
    if (seconds > max_) max_ = seconds;
  }
  /// Adds another histogram's samples.
  void merge(const LatencyHistogram& other) {
    for (std::size_t k = 0; k < counts_.size(); ++k) counts_[k] += other.counts_[k];
    total_ += other.total_;
    if (other.max_ > max_) max_ = other.max_;
  }
  /// The q-quantile in s, to the bin's upper edge.
  [[nodiscard]] double quantile(double q) const {
    if (total_ == 0) return 0.0;
    const auto rank = static_cast<std::uint64_t>(q * static_cast<double>(total_ - 1));
    std::uint64_t seen = 0;
    for (int k = 0; k < bins; ++k) {
      seen += counts_[static_cast<std::size_t>(k)];
      if (seen > rank) return (k + 1) * 1e-6;
    }
    return max_;
  }
  /// Wake-ups later than `seconds` (to the bin: a bin counts when its lower edge is at or beyond it).
  [[nodiscard]] std::uint64_t later_than(double seconds) const {
    std::uint64_t count = 0;
    for (auto k = static_cast<long>(std::ceil(seconds * 1e6)); k < bins; ++k)
      count += counts_[static_cast<std::size_t>(k)];
    return count;
  }
  [[nodiscard]] double max() const { return max_; }
  [[nodiscard]] std::uint64_t total() const { return total_; }

private:
  std::array<std::uint32_t, bins> counts_{};
  std::uint64_t total_ = 0;
  double max_ = 0.0;
};

} // namespace pta::emulator
