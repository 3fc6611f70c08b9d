#pragma once
// Checks of an operator's target pose before it may reach the loop, and its conversion into the scene frame.
// A pose is rejected, with a reason, when it is not finite, when its quaternion is not unit (| |q| - 1 | above
// the tolerance), when its frame is unknown, or when its stamp is stale (or as far in the future). Accepted
// frames for the target of chain c: "" and the scene frame name (S itself), the scene's fixed frames (X_SF),
// c's base link name and "<chain>/<base link>" of any chain (X_SB). The quaternion is renormalised.

#include <Eigen/Geometry>

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "cdik/core/scene_file.hpp"
#include "cdik/core/scene_model.hpp"
#include "geometry_msgs/msg/PoseStamped.h"

namespace cdik::node {

/// A geometry_msgs/PoseStamped as plain values (the DDS sample is converted in input_intake.cpp).
struct PoseInput {
  std::string frame_id;
  std::int64_t stamp_ns = 0;             ///< header.stamp, realtime ns
  double position[3] = {0.0, 0.0, 0.0};  ///< m, in frame_id
  double orientation_xyzw[4] = {0.0, 0.0, 0.0, 1.0};
};

/// A geometry_msgs/PoseStamped's fields as PoseInput; a stamp of 0 stays 0 (what it means is the caller's rule).
PoseInput poseInputOf(const geometry_msgs::msg::dds_::PoseStamped_& sample);

enum class PoseRejection : std::uint8_t {
  kNone = 0,
  kNotFinite,
  kNonUnitQuaternion,
  kUnknownFrame,
  kStale,
  kFuture,
  kSecondPublisher,  ///< valid, but another publisher drives the chain (pose_ownership.hpp)
};

const char* toString(PoseRejection rejection);

struct PoseCheckLimits {
  double quaternion_tolerance = 1e-3;  ///< allowed | |q| - 1 |
  double max_age = 0.1;                ///< s, allowed |now - stamp|; 0: the stamp is not checked
};

class PoseValidator {
 public:
  /// For the target of chain `chain_index` of `model` (built from `scene`).
  PoseValidator(const core::SceneFile& scene, const core::SceneModel& model, int chain_index,
                const PoseCheckLimits& limits);

  /// True with X_ST (the target tool pose in the scene frame) when the pose passes every check; else false
  /// with the kind and a reason naming the value and the limit.
  bool check(const PoseInput& pose, std::int64_t now_realtime_ns, Eigen::Isometry3d& X_ST, PoseRejection& kind,
             std::string& reason) const;

  /// The frame names this chain's target may use, for messages and documentation.
  const std::string& acceptedFramesText() const { return accepted_frames_text_; }

 private:
  const Eigen::Isometry3d* findFrame(const std::string& frame_id) const;

  PoseCheckLimits limits_;
  std::vector<std::pair<std::string, Eigen::Isometry3d>> frames_;  ///< name -> X_SF
  std::string accepted_frames_text_;
};

}  // namespace cdik::node
