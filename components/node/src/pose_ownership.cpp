#include "cdik/node/pose_ownership.hpp"

#include <cstdio>

#include "cdik/node/clock.hpp"
#include "cdik/ros_dds/guid.hpp"

namespace cdik::node {

PoseOwnership::PoseOwnership(double handover_s) : handover_ns_(secondsToNs(handover_s)) {}

bool PoseOwnership::admit(const eprosima::fastrtps::rtps::GUID_t& writer, std::int64_t now_ns, std::string& reason) {
  if (handover_ns_ <= 0) return true;
  std::lock_guard<std::mutex> lock(mutex_);
  if (!has_owner_ || writer == owner_ || now_ns - owner_last_ns_ > handover_ns_) {
    has_owner_ = true;
    owner_ = writer;
    owner_last_ns_ = now_ns;
    return true;
  }
  char text[96];
  std::snprintf(text, sizeof(text), "; it may take over after %.3f s without poses from the driving one (input.",
                nsToSeconds(handover_ns_));
  reason = "publisher " + ros_dds::guidHex(writer) + " while " + ros_dds::guidHex(owner_) + " drives the chain" + text +
           "operator_handover)";
  return false;
}

}  // namespace cdik::node
