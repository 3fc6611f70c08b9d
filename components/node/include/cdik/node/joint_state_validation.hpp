#pragma once
// The checks of a /joint_states sample and its merge into the scene's measured state, without DDS: the joint-state
// intake (input_intake.cpp) runs them in its listener, the fuzz target (tests/fuzz) on decoded bytes. A sample is
// refused, with a reason, when its position list (or a non-empty velocity list) is not as long as its name list,
// or when a position or velocity is not finite. Names that are not scene joints are ignored (grippers, other
// robots); a name given twice in one sample takes its last value.

#include <cstdint>
#include <string>
#include <unordered_map>
#include <vector>

#include "cdik/core/limits.hpp"

namespace cdik::node {

/// The measured state, assembled by the joint-state intake (names matched to scene joints).
struct JointStateSample {
  core::SceneVector q;   ///< rad (m)
  core::SceneVector qd;  ///< rad/s (m/s); valid when has_velocity
  bool has_velocity = false;
  bool complete = false;              ///< every scene joint has been received at least once
  std::int64_t oldest_update_ns = 0;  ///< monotonic ns of the least recently updated joint
};

/// Empty when a sample with these lists may be merged; otherwise why not (the sizes, or a value not finite).
std::string checkJointState(const std::vector<std::string>& names, const std::vector<double>& positions,
                            const std::vector<double>& velocities);

/// The scene's measured state, built up from samples that may each carry only some of its joints.
class JointStateAssembler {
 public:
  explicit JointStateAssembler(const std::vector<std::string>& scene_joint_names);

  /// Merges a sample that passed checkJointState(), received at monotonic `now_ns`.
  void merge(const std::vector<std::string>& names, const std::vector<double>& positions,
             const std::vector<double>& velocities, std::int64_t now_ns);

  const JointStateSample& state() const { return state_; }

 private:
  std::unordered_map<std::string, int> index_by_name_;
  JointStateSample state_;
  std::vector<std::int64_t> updated_ns_;
  std::vector<bool> seen_;
  std::vector<bool> seen_velocity_;
};

}  // namespace cdik::node
