// libFuzzer target of the operator pose checks (PoseValidator, components/node/src/pose_validation.cpp) on what a peer
// can send. Input: a selector byte (fuzz_inputs.hpp: which chain's target, stamps checked or not), then a serialized
// geometry_msgs/PoseStamped, decoded by the node's type support (TolerantPubSubType over the generated one) as Fast DDS
// decodes a received sample, and turned into a PoseInput as PoseIntake does (a zero stamp is "now"). Asserts: no crash
// or undefined behaviour; a refused pose has a kind and a reason; an accepted one had finite values, a quaternion
// within the tolerance of unit norm, a frame the validator accepts and a stamp within max_pose_age of now, and gives a
// finite X_ST whose rotation is orthonormal and right-handed.
#include <fastdds/rtps/common/SerializedPayload.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include "cdik/core/scene_builder.hpp"
#include "cdik/core/scene_file.hpp"
#include "cdik/node/clock.hpp"
#include "cdik/node/pose_validation.hpp"
#include "cdik/ros_dds/tolerant_type_support.hpp"
#include "fuzz_inputs.hpp"
#include "geometry_msgs/msg/PoseStampedPubSubTypes.h"

namespace {

using cdik::node::PoseCheckLimits;
using cdik::node::PoseInput;
using cdik::node::PoseRejection;
using cdik::node::PoseValidator;

constexpr double kQuaternionTolerance = 1e-3;
constexpr double kMaxAge = 0.1;

struct Fixture {
  cdik::core::SceneFile scene = cdik::core::parseSceneYaml(cdik::fuzz::kPoseSceneYaml, "fuzz pose scene", "");
  cdik::core::SceneModel model = cdik::core::buildScene(scene.spec);
  // [chain][stamps checked]
  PoseValidator validators[2][2] = {{PoseValidator(scene, model, 0, {kQuaternionTolerance, 0.0}),
                                     PoseValidator(scene, model, 0, {kQuaternionTolerance, kMaxAge})},
                                    {PoseValidator(scene, model, 1, {kQuaternionTolerance, 0.0}),
                                     PoseValidator(scene, model, 1, {kQuaternionTolerance, kMaxAge})}};

  /// The frames chain `chain`'s target may be given in (pose_validation.hpp).
  std::vector<std::string> acceptedFrames(int chain) const {
    std::vector<std::string> frames = {"", scene.scene_frame};
    for (const auto& entry : scene.fixed_frames) frames.push_back(entry.first);
    frames.push_back(model.chains[static_cast<std::size_t>(chain)].link_names.front());
    for (const auto& other : model.chains) frames.push_back(other.name + "/" + other.link_names.front());
    return frames;
  }
};

const Fixture& fixture() {
  static const Fixture instance;
  return instance;
}

[[noreturn]] void finding(const char* what, const PoseInput& pose) {
  std::fprintf(stderr, "pose finding: %s (frame '%s', stamp %lld, p %g %g %g, q %g %g %g %g)\n", what,
               pose.frame_id.c_str(), static_cast<long long>(pose.stamp_ns), pose.position[0], pose.position[1],
               pose.position[2], pose.orientation_xyzw[0], pose.orientation_xyzw[1], pose.orientation_xyzw[2],
               pose.orientation_xyzw[3]);
  std::abort();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 2) return 0;
  const Fixture& f = fixture();
  const int chain = (data[0] & cdik::fuzz::kPoseSecondChain) != 0 ? 1 : 0;
  const bool stamps_checked = (data[0] & cdik::fuzz::kPoseNoStampCheck) == 0;

  eprosima::fastrtps::rtps::SerializedPayload_t payload(static_cast<std::uint32_t>(size - 1));
  std::memcpy(payload.data, data + 1, size - 1);
  payload.length = static_cast<std::uint32_t>(size - 1);
  cdik::ros_dds::TolerantPubSubType<geometry_msgs::msg::dds_::PoseStamped_PubSubType> type;
  geometry_msgs::msg::dds_::PoseStamped_ sample;
  if (!type.deserialize(&payload, &sample)) return 0;

  PoseInput pose = cdik::node::poseInputOf(sample);
  if (pose.stamp_ns == 0) pose.stamp_ns = cdik::fuzz::kNowRealtimeNs;

  Eigen::Isometry3d X_ST = Eigen::Isometry3d::Identity();
  PoseRejection kind = PoseRejection::kNone;
  std::string reason;
  const bool accepted =
      f.validators[chain][stamps_checked ? 1 : 0].check(pose, cdik::fuzz::kNowRealtimeNs, X_ST, kind, reason);
  if (!accepted) {
    if (kind == PoseRejection::kNone || reason.empty()) finding("refused without a kind or a reason", pose);
    return 0;
  }
  if (kind != PoseRejection::kNone) finding("accepted with a rejection kind", pose);

  bool finite = true;
  for (double value : pose.position) finite = finite && std::isfinite(value);
  for (double value : pose.orientation_xyzw) finite = finite && std::isfinite(value);
  if (!finite) finding("accepted a value that is not finite", pose);
  const double* q = pose.orientation_xyzw;
  const double norm = std::sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
  if (!(std::abs(norm - 1.0) <= kQuaternionTolerance)) finding("accepted a quaternion off unit norm", pose);
  bool known_frame = false;
  for (const std::string& frame : f.acceptedFrames(chain)) known_frame = known_frame || frame == pose.frame_id;
  if (!known_frame) finding("accepted an unknown frame", pose);
  if (stamps_checked) {
    const double age = cdik::node::nsToSeconds(cdik::fuzz::kNowRealtimeNs - pose.stamp_ns);
    if (!(std::abs(age) <= kMaxAge)) finding("accepted a stale or future stamp", pose);
  }
  if (!X_ST.matrix().allFinite()) finding("accepted a pose whose scene-frame target is not finite", pose);
  const Eigen::Matrix3d R = X_ST.linear();
  if (!(R.transpose() * R).isApprox(Eigen::Matrix3d::Identity(), 1e-9) || !(std::abs(R.determinant() - 1.0) < 1e-9)) {
    finding("accepted a pose whose scene-frame rotation is not a rotation", pose);
  }
  return 0;
}
