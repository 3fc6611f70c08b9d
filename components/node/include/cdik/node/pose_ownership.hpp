#pragma once
// One operator drives a chain at a time. Two publishers on one target topic would otherwise interleave their
// poses and the arm would jump between two targets at the loop rate (measured once: a pose-triggered node
// commanding at 292 Hz on two operators' poses). The publisher whose poses the chain follows owns it while it keeps
// sending; a pose from another publisher is refused with the reason until the owner has sent nothing for the
// handover time, after which the first publisher to send takes the chain over.
//
// Called from the pose readers' listeners (never the loop); thread-safe.

#include <fastdds/rtps/common/Guid.h>

#include <cstdint>
#include <mutex>
#include <string>

namespace cdik::node {

class PoseOwnership {
 public:
  /// `handover_s`: how long the owner must be silent before another publisher may take over (s); 0: every
  /// publisher's poses are taken (the newest received wins).
  explicit PoseOwnership(double handover_s);

  /// true: the pose of `writer`, received at `now_ns` (monotonic), drives the chain (and `writer` owns it now);
  /// false: refused, `reason` says who owns it and when it may be taken over.
  bool admit(const eprosima::fastrtps::rtps::GUID_t& writer, std::int64_t now_ns, std::string& reason);

 private:
  std::int64_t handover_ns_;
  std::mutex mutex_;
  bool has_owner_ = false;
  eprosima::fastrtps::rtps::GUID_t owner_;
  std::int64_t owner_last_ns_ = 0;
};

}  // namespace cdik::node
