#pragma once
// A fixed-bucket histogram of microsecond latencies (the loop's wake-up lateness): 1 us buckets up to 2 ms,
// 100 us buckets up to 100 ms, one overflow bucket. One writer (the loop: record() is a relaxed atomic
// increment, no allocation), any number of readers computing percentiles while it runs.

#include <array>
#include <atomic>
#include <cstdint>

namespace cdik::node {

class LatencyHistogram {
 public:
  static constexpr int kFineBuckets = 2000;   // [0, 2000) us by 1 us
  static constexpr int kCoarseBuckets = 980;  // [2000, 100000) us by 100 us
  static constexpr int kBuckets = kFineBuckets + kCoarseBuckets + 1;

  /// Writer only.
  void record(double micros) noexcept {
    const double clamped = micros < 0.0 ? 0.0 : micros;
    int bucket = 0;
    if (clamped < kFineBuckets) {
      bucket = static_cast<int>(clamped);
    } else if (clamped < 100000.0) {
      bucket = kFineBuckets + static_cast<int>((clamped - kFineBuckets) / 100.0);
    } else {
      bucket = kBuckets - 1;
    }
    counts_[static_cast<std::size_t>(bucket)].fetch_add(1, std::memory_order_relaxed);
    total_.fetch_add(1, std::memory_order_relaxed);
    if (clamped > max_.load(std::memory_order_relaxed)) max_.store(clamped, std::memory_order_relaxed);
  }

  std::uint64_t count() const noexcept { return total_.load(std::memory_order_relaxed); }
  double max() const noexcept { return max_.load(std::memory_order_relaxed); }

  /// Upper edge of the bucket holding the p-quantile (0 < p <= 1), in us; 0 when empty.
  double percentile(double p) const noexcept {
    const std::uint64_t total = count();
    if (total == 0) return 0.0;
    const auto rank = static_cast<std::uint64_t>(p * static_cast<double>(total) + 0.999999);
    std::uint64_t seen = 0;
    for (int bucket = 0; bucket < kBuckets; ++bucket) {
      seen += counts_[static_cast<std::size_t>(bucket)].load(std::memory_order_relaxed);
      if (seen >= rank) return upperEdge(bucket);
    }
    return max();
  }

 private:
  static double upperEdge(int bucket) noexcept {
    if (bucket < kFineBuckets) return bucket + 1.0;
    if (bucket < kFineBuckets + kCoarseBuckets) return kFineBuckets + (bucket - kFineBuckets + 1) * 100.0;
    return 100000.0;
  }

  std::array<std::atomic<std::uint32_t>, kBuckets> counts_{};
  std::atomic<std::uint64_t> total_{0};
  std::atomic<double> max_{0.0};
};

}  // namespace cdik::node
