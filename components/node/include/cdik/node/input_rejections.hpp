#pragma once
// Refused inputs (bad poses, maps, joint states): each one is counted, logged (the first of a burst at once,
// then at most one line a second per input and kind of mistake) and made the "last rejected input" of the status topic.
// Called from DDS callbacks and intake threads, never from the loop.

#include <atomic>
#include <cstdint>
#include <map>
#include <mutex>
#include <string>

#include "cdik/node/latest_value_slot.hpp"

namespace cdik::node {

/// Where anything that refuses an input reports it (the obstacle pipeline gets one too).
class RejectionReporter {
 public:
  virtual ~RejectionReporter() = default;
  /// `input` names what was refused (a topic, e.g. "/arm/target_pose"); `reason` says why, with the value.
  virtual void reportRejection(const std::string& input, const std::string& reason) = 0;
};

struct RejectionRecord {
  char input[96] = {};
  char reason[320] = {};
  std::int64_t time_realtime_ns = 0;
};

class InputRejections final : public RejectionReporter {
 public:
  void reportRejection(const std::string& input, const std::string& reason) override;

  std::uint64_t count() const { return count_.load(std::memory_order_relaxed); }

  /// Status thread (the one consumer): the last rejection, if any.
  bool last(RejectionRecord& record);

 private:
  struct LogThrottle {
    std::int64_t last_log_ns = 0;
    std::uint64_t suppressed = 0;
  };
  std::atomic<std::uint64_t> count_{0};
  SharedLatestValueSlot<RejectionRecord> last_;
  bool any_ = false;  // consumer side
  std::mutex throttle_mutex_;
  std::map<std::string, LogThrottle> throttle_;
};

}  // namespace cdik::node
