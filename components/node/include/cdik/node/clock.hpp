#pragma once
// The two clocks of the node. Monotonic time (CLOCK_MONOTONIC) schedules the loop, measures ages and
// latencies; realtime (CLOCK_REALTIME) is what ROS stamps carry. All values in integer nanoseconds.

#include <time.h>

#include <cstdint>

namespace cdik::node {

inline constexpr std::int64_t kNanosPerSecond = 1'000'000'000;

inline std::int64_t monotonicNs() noexcept {
  timespec now{};
  clock_gettime(CLOCK_MONOTONIC, &now);
  return static_cast<std::int64_t>(now.tv_sec) * kNanosPerSecond + now.tv_nsec;
}

inline std::int64_t realtimeNs() noexcept {
  timespec now{};
  clock_gettime(CLOCK_REALTIME, &now);
  return static_cast<std::int64_t>(now.tv_sec) * kNanosPerSecond + now.tv_nsec;
}

inline timespec toTimespec(std::int64_t ns) noexcept {
  timespec ts{};
  ts.tv_sec = static_cast<time_t>(ns / kNanosPerSecond);
  ts.tv_nsec = static_cast<long>(ns % kNanosPerSecond);
  return ts;
}

/// A ROS builtin_interfaces/Time (int32 sec, uint32 nanosec) as nanoseconds.
inline std::int64_t rosTimeToNs(std::int32_t sec, std::uint32_t nanosec) noexcept {
  return static_cast<std::int64_t>(sec) * kNanosPerSecond + static_cast<std::int64_t>(nanosec);
}

inline double nsToSeconds(std::int64_t ns) noexcept {
  return static_cast<double>(ns) * 1e-9;
}
inline double nsToMicros(std::int64_t ns) noexcept {
  return static_cast<double>(ns) * 1e-3;
}
inline std::int64_t secondsToNs(double seconds) noexcept {
  return static_cast<std::int64_t>(seconds * static_cast<double>(kNanosPerSecond) + (seconds >= 0 ? 0.5 : -0.5));
}

}  // namespace cdik::node
