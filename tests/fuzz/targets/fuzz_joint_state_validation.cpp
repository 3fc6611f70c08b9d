// libFuzzer target of the joint-state checks and merge (components/node/src/joint_state_validation.cpp) on what a peer
// can send. Input: up to 8 framed serialized sensor_msgs/JointState samples (fuzz_inputs.hpp), each decoded by the
// node's type support (TolerantPubSubType over the generated one) as Fast DDS decodes a received sample, checked, and
// merged when accepted, as JointStateIntake does. Asserts: no crash or undefined behaviour; a refused sample has a
// reason; an accepted one has as many positions (and velocities, when any) as names, all finite; after each merge the
// state equals a reference model: every scene joint holds the last value any accepted sample gave it, complete and
// has_velocity say whether every joint has had a position and a velocity, oldest_update_ns is the least recent update.
#include <fastdds/rtps/common/SerializedPayload.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include "cdik/node/joint_state_validation.hpp"
#include "cdik/ros_dds/tolerant_type_support.hpp"
#include "fuzz_inputs.hpp"
#include "sensor_msgs/msg/JointStatePubSubTypes.h"

namespace {

/// What the merged state must be, kept the obvious way.
struct ReferenceJoint {
  double q = 0.0;
  double qd = 0.0;
  bool seen = false;
  bool seen_velocity = false;
  std::int64_t updated_ns = 0;
};

[[noreturn]] void finding(const char* what, std::size_t sample) {
  std::fprintf(stderr, "joint-state finding in sample %zu: %s\n", sample, what);
  std::abort();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const std::vector<std::string> scene_joints = cdik::fuzz::jointStateSceneJoints();
  cdik::node::JointStateAssembler assembler(scene_joints);
  std::vector<ReferenceJoint> reference(scene_joints.size());
  cdik::ros_dds::TolerantPubSubType<sensor_msgs::msg::dds_::JointState_PubSubType> type;
  std::size_t offset = 0;
  for (std::size_t index = 0; index < cdik::fuzz::kMaxJointStateSamples && offset + 2 <= size; ++index) {
    const std::size_t length = std::min<std::size_t>(data[offset] | (data[offset + 1] << 8), size - offset - 2);
    offset += 2;
    if (length == 0) continue;
    eprosima::fastrtps::rtps::SerializedPayload_t payload(static_cast<std::uint32_t>(length));
    std::memcpy(payload.data, data + offset, length);
    payload.length = static_cast<std::uint32_t>(length);
    offset += length;
    sensor_msgs::msg::dds_::JointState_ sample;
    if (!type.deserialize(&payload, &sample)) continue;

    const std::string refusal = cdik::node::checkJointState(sample.name(), sample.position(), sample.velocity());
    const std::size_t names = sample.name().size();
    bool finite = true;
    for (double value : sample.position()) finite = finite && std::isfinite(value);
    for (double value : sample.velocity()) finite = finite && std::isfinite(value);
    const bool well_formed =
        sample.position().size() == names && (sample.velocity().empty() || sample.velocity().size() == names) && finite;
    if (!refusal.empty()) {
      if (well_formed) finding("a well-formed sample was refused", index);
      continue;
    }
    if (!well_formed) finding("an ill-formed sample was accepted", index);

    const std::int64_t now_ns = 1'000'000'000LL + static_cast<std::int64_t>(index) * 8'000'000LL;
    assembler.merge(sample.name(), sample.position(), sample.velocity(), now_ns);
    for (std::size_t i = 0; i < names; ++i) {
      for (std::size_t j = 0; j < scene_joints.size(); ++j) {
        if (scene_joints[j] != sample.name()[i]) continue;
        reference[j].q = sample.position()[i];
        reference[j].seen = true;
        reference[j].updated_ns = now_ns;
        if (!sample.velocity().empty()) {
          reference[j].qd = sample.velocity()[i];
          reference[j].seen_velocity = true;
        }
      }
    }
    const cdik::node::JointStateSample& state = assembler.state();
    bool complete = true;
    bool has_velocity = true;
    std::int64_t oldest = now_ns;
    for (std::size_t j = 0; j < scene_joints.size(); ++j) {
      const auto at = static_cast<Eigen::Index>(j);
      if (state.q[at] != reference[j].q || state.qd[at] != reference[j].qd) finding("a joint's value is wrong", index);
      complete = complete && reference[j].seen;
      has_velocity = has_velocity && reference[j].seen_velocity;
      oldest = std::min(oldest, reference[j].updated_ns);
    }
    if (!state.q.allFinite() || !state.qd.allFinite()) finding("the state is not finite", index);
    if (state.complete != complete || state.has_velocity != has_velocity) finding("complete or has_velocity", index);
    if (state.oldest_update_ns != oldest) finding("oldest_update_ns is wrong", index);
  }
  return 0;
}
