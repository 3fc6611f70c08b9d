#include "cdik/node/joint_state_validation.hpp"

#include <algorithm>
#include <cmath>

namespace cdik::node {

std::string checkJointState(const std::vector<std::string>& names, const std::vector<double>& positions,
                            const std::vector<double>& velocities) {
  const std::size_t count = names.size();
  if (positions.size() != count || (!velocities.empty() && velocities.size() != count)) {
    return "sizes differ: " + std::to_string(count) + " names, " + std::to_string(positions.size()) + " positions, " +
           std::to_string(velocities.size()) + " velocities";
  }
  bool finite = true;
  for (double value : positions) finite = finite && std::isfinite(value);
  for (double value : velocities) finite = finite && std::isfinite(value);
  if (!finite) return "a position or velocity is not finite";
  return {};
}

JointStateAssembler::JointStateAssembler(const std::vector<std::string>& scene_joint_names) {
  const auto count = static_cast<Eigen::Index>(scene_joint_names.size());
  for (std::size_t i = 0; i < scene_joint_names.size(); ++i) index_by_name_[scene_joint_names[i]] = static_cast<int>(i);
  state_.q = core::SceneVector::Zero(count);
  state_.qd = core::SceneVector::Zero(count);
  updated_ns_.assign(scene_joint_names.size(), 0);
  seen_.assign(scene_joint_names.size(), false);
  seen_velocity_.assign(scene_joint_names.size(), false);
}

void JointStateAssembler::merge(const std::vector<std::string>& names, const std::vector<double>& positions,
                                const std::vector<double>& velocities, std::int64_t now_ns) {
  for (std::size_t i = 0; i < names.size(); ++i) {
    const auto found = index_by_name_.find(names[i]);
    if (found == index_by_name_.end()) continue;
    const auto index = static_cast<std::size_t>(found->second);
    state_.q[found->second] = positions[i];
    if (!velocities.empty()) {
      state_.qd[found->second] = velocities[i];
      seen_velocity_[index] = true;
    }
    updated_ns_[index] = now_ns;
    seen_[index] = true;
  }
  bool complete = true;
  bool velocity = true;
  std::int64_t oldest = now_ns;
  for (std::size_t i = 0; i < seen_.size(); ++i) {
    complete = complete && seen_[i];
    velocity = velocity && seen_velocity_[i];
    oldest = std::min(oldest, updated_ns_[i]);
  }
  state_.complete = complete;
  state_.has_velocity = velocity;
  state_.oldest_update_ns = oldest;
}

}  // namespace cdik::node
