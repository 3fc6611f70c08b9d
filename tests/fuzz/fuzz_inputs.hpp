#pragma once
// The input layouts of the fuzz targets (targets/fuzz_*.cpp), shared with the seed writer (write_seeds.cpp) so a
// seed is always a valid input of its target.

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace cdik::fuzz {

/// The targets' "now" (CLOCK_REALTIME ns): fixed, so that a pose's stamp check is reproducible.
constexpr std::int64_t kNowRealtimeNs = 1'800'000'000LL * 1'000'000'000LL;

/// The scene the pose checks are built on: the two UR5 of bimanual_ur5 and one fixed frame, turned about all axes.
inline const char* const kPoseSceneYaml = R"yaml(
extends: bimanual_ur5
fixed_frames:
  table: {xyz: [0.6, 0.0, -0.05], rpy: [0.1, -0.2, 0.785]}
)yaml";

/// pose_validation: byte 0 selects, the rest is a serialized geometry_msgs/PoseStamped (CDR, encapsulation first).
constexpr std::uint8_t kPoseSecondChain = 1u;   ///< the target of chain 1 (right) instead of chain 0 (left)
constexpr std::uint8_t kPoseNoStampCheck = 2u;  ///< input.max_pose_age 0: stamps are not checked

/// joint_state_validation: up to kMaxJointStateSamples samples, each a 2-byte little-endian length and that many
/// bytes of a serialized sensor_msgs/JointState, merged in turn into the state of these scene joints.
constexpr std::size_t kMaxJointStateSamples = 8;
inline std::vector<std::string> jointStateSceneJoints() {
  std::vector<std::string> names;
  for (const char* chain : {"left", "right"}) {
    for (const char* joint : {"shoulder_pan_joint", "shoulder_lift_joint", "elbow_joint", "wrist_1_joint",
                              "wrist_2_joint", "wrist_3_joint"}) {
      names.push_back(std::string(chain) + "_" + joint);
    }
  }
  return names;
}

/// parameter_request: byte 0 selects, the rest is the request's payload as the service reader receives it (CDR,
/// encapsulation first; rmw_cyclonedds's 16-byte request header after it when kParameterCyclone).
constexpr std::uint8_t kParameterCyclone = 1u;     ///< the rmw_cyclonedds layout (else rmw_fastrtps's)
constexpr std::uint8_t kParameterAtomically = 2u;  ///< a set_parameters_atomically request (else set_parameters)

}  // namespace cdik::fuzz
