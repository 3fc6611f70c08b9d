#include "cdik/node/input_rejections.hpp"

#include <spdlog/spdlog.h>

#include <cstring>

#include "cdik/node/clock.hpp"

namespace cdik::node {
namespace {

constexpr std::int64_t kLogInterval = kNanosPerSecond;  // at most one summary line a second per input

void copyText(char* destination, std::size_t capacity, const std::string& text) {
  const std::size_t length = std::min(text.size(), capacity - 1);
  std::memcpy(destination, text.data(), length);
  destination[length] = '\0';
}

}  // namespace

void InputRejections::reportRejection(const std::string& input, const std::string& reason) {
  count_.fetch_add(1, std::memory_order_relaxed);
  const std::int64_t now_realtime = realtimeNs();
  last_.publishWith([&](RejectionRecord& record) {
    copyText(record.input, sizeof(record.input), input);
    copyText(record.reason, sizeof(record.reason), reason);
    record.time_realtime_ns = now_realtime;
  });
  // A bad publisher sends the same mistake at 125 Hz: log the first at once, then one line a second, per
  // input and kind of mistake (the reason's text up to its first ':').
  const std::int64_t now = monotonicNs();
  std::uint64_t suppressed = 0;
  {
    std::lock_guard<std::mutex> lock(throttle_mutex_);
    LogThrottle& throttle = throttle_[input + " " + reason.substr(0, reason.find(':'))];
    if (throttle.last_log_ns != 0 && now - throttle.last_log_ns < kLogInterval) {
      ++throttle.suppressed;
      return;
    }
    suppressed = throttle.suppressed;
    throttle.suppressed = 0;
    throttle.last_log_ns = now;
  }
  if (suppressed > 0) {
    spdlog::warn("rejected {}: {} ({} more rejected in the last second)", input, reason, suppressed);
  } else {
    spdlog::warn("rejected {}: {}", input, reason);
  }
}

bool InputRejections::last(RejectionRecord& record) {
  if (last_.update()) any_ = true;
  if (!any_) return false;
  record = last_.front();
  return true;
}

}  // namespace cdik::node
