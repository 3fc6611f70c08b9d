#include "cdik/node/pose_validation.hpp"

#include <cmath>
#include <cstdio>

#include "cdik/node/clock.hpp"

namespace cdik::node {

const char* toString(PoseRejection rejection) {
  switch (rejection) {
    case PoseRejection::kNone:
      return "none";
    case PoseRejection::kNotFinite:
      return "not finite";
    case PoseRejection::kNonUnitQuaternion:
      return "non-unit quaternion";
    case PoseRejection::kUnknownFrame:
      return "unknown frame";
    case PoseRejection::kStale:
      return "stale stamp";
    case PoseRejection::kFuture:
      return "stamp in the future";
    case PoseRejection::kSecondPublisher:
      return "second publisher";
  }
  return "?";
}

PoseInput poseInputOf(const geometry_msgs::msg::dds_::PoseStamped_& sample) {
  PoseInput pose;
  pose.frame_id = sample.header().frame_id();
  pose.stamp_ns = rosTimeToNs(sample.header().stamp().sec(), sample.header().stamp().nanosec());
  pose.position[0] = sample.pose().position().x();
  pose.position[1] = sample.pose().position().y();
  pose.position[2] = sample.pose().position().z();
  pose.orientation_xyzw[0] = sample.pose().orientation().x();
  pose.orientation_xyzw[1] = sample.pose().orientation().y();
  pose.orientation_xyzw[2] = sample.pose().orientation().z();
  pose.orientation_xyzw[3] = sample.pose().orientation().w();
  return pose;
}

PoseValidator::PoseValidator(const core::SceneFile& scene, const core::SceneModel& model, int chain_index,
                             const PoseCheckLimits& limits)
    : limits_(limits) {
  frames_.emplace_back("", Eigen::Isometry3d::Identity());
  frames_.emplace_back(scene.scene_frame, Eigen::Isometry3d::Identity());
  for (const auto& [name, X_SF] : scene.fixed_frames) frames_.emplace_back(name, X_SF);
  const core::ChainModel& own = model.chains.at(static_cast<std::size_t>(chain_index));
  frames_.emplace_back(own.link_names.front(), own.X_SB);
  for (const core::ChainModel& chain : model.chains) {
    frames_.emplace_back(chain.name + "/" + chain.link_names.front(), chain.X_SB);
  }
  accepted_frames_text_ = "'' or '" + scene.scene_frame + "' (scene frame)";
  for (const auto& entry : scene.fixed_frames) accepted_frames_text_ += ", '" + entry.first + "'";
  accepted_frames_text_ += ", '" + own.link_names.front() + "' (base of " + own.name + ")";
  for (const core::ChainModel& chain : model.chains) {
    accepted_frames_text_ += ", '" + chain.name + "/" + chain.link_names.front() + "'";
  }
}

const Eigen::Isometry3d* PoseValidator::findFrame(const std::string& frame_id) const {
  for (const auto& [name, X_SF] : frames_) {
    if (name == frame_id) return &X_SF;
  }
  return nullptr;
}

bool PoseValidator::check(const PoseInput& pose, std::int64_t now_realtime_ns, Eigen::Isometry3d& X_ST,
                          PoseRejection& kind, std::string& reason) const {
  char text[256];
  const double* p = pose.position;
  const double* q = pose.orientation_xyzw;
  bool finite = true;
  for (int i = 0; i < 3; ++i) finite = finite && std::isfinite(p[i]);
  for (int i = 0; i < 4; ++i) finite = finite && std::isfinite(q[i]);
  if (!finite) {
    kind = PoseRejection::kNotFinite;
    std::snprintf(text, sizeof(text), "position (%g, %g, %g) or orientation (%g, %g, %g, %g) is not finite", p[0], p[1],
                  p[2], q[0], q[1], q[2], q[3]);
    reason = text;
    return false;
  }
  const double norm = std::sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
  if (std::abs(norm - 1.0) > limits_.quaternion_tolerance) {
    kind = PoseRejection::kNonUnitQuaternion;
    std::snprintf(text, sizeof(text), "orientation quaternion has norm %.6g, off 1 by more than %g", norm,
                  limits_.quaternion_tolerance);
    reason = text;
    return false;
  }
  const Eigen::Isometry3d* X_SF = findFrame(pose.frame_id);
  if (X_SF == nullptr) {
    kind = PoseRejection::kUnknownFrame;
    reason = "frame_id '" + pose.frame_id + "' is unknown; accepted: " + accepted_frames_text_;
    return false;
  }
  if (limits_.max_age > 0.0) {
    const double age = nsToSeconds(now_realtime_ns - pose.stamp_ns);
    if (age > limits_.max_age) {
      kind = PoseRejection::kStale;
      std::snprintf(text, sizeof(text), "stamp is %.3f s old, more than input.max_pose_age = %g s", age,
                    limits_.max_age);
      reason = text;
      return false;
    }
    if (-age > limits_.max_age) {
      kind = PoseRejection::kFuture;
      std::snprintf(text, sizeof(text), "stamp is %.3f s in the future, more than input.max_pose_age = %g s", -age,
                    limits_.max_age);
      reason = text;
      return false;
    }
  }
  const Eigen::Quaterniond orientation(q[3] / norm, q[0] / norm, q[1] / norm, q[2] / norm);
  Eigen::Isometry3d X_FT = Eigen::Isometry3d::Identity();
  X_FT.linear() = orientation.toRotationMatrix();
  X_FT.translation() = Eigen::Vector3d(p[0], p[1], p[2]);
  X_ST = *X_SF * X_FT;
  kind = PoseRejection::kNone;
  return true;
}

}  // namespace cdik::node
