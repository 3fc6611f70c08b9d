#pragma once
// Where the loop starts. In order: the measured state from /joint_states (state.source: joint_states, waiting
// up to startup.joint_states_wait); the scene's initial_q (per chain); with the internal state and
// startup.ik_first_pose, a collision-free IK of the first operator poses (waiting up to
// startup.first_pose_wait for the first, then collecting startup.first_poses_window of them: the branch keeps
// every link's clearance along them, core/ik_search.hpp); the chains' default postures. Start-up only: it may allocate,
// block and take milliseconds (the IK search).

#include <atomic>
#include <functional>
#include <string>
#include <vector>

#include "cdik/core/motion_core.hpp"
#include "cdik/core/scene_file.hpp"
#include "cdik/node/input_intake.hpp"
#include "cdik/node/node_config.hpp"

namespace cdik::node {

struct StartState {
  core::SceneVector q;
  std::string origin;  ///< where q came from, for the log
  /// q is the IK of the operator's first poses, not where a robot is known to be: the start-up settle may move
  /// it (startup_settle.hpp); a measured state, initial_q or the default posture stay where they are.
  bool from_first_pose_ik = false;
  double min_distance = 0.0;  ///< smallest obstacle / self distance at q, m (negative: overlapping)
};

struct StartupInputs {
  const core::SceneFile* scene = nullptr;
  const core::SceneModel* model = nullptr;
  core::ControllerConfig config;
  const NodeConfig* node_config = nullptr;
  JointStateIntake* joint_states = nullptr;          ///< null without state.source joint_states
  std::vector<PoseIntake*> poses;                    ///< one per chain, model order
  const std::atomic<bool>* stop = nullptr;           ///< abandon the waits when set
  std::function<void(const std::string&)> on_phase;  ///< what start-up is doing now (for the status)
};

/// Never throws for missing inputs (it falls back as above); throws std::runtime_error only when the scene's
/// initial_q has the wrong length.
StartState chooseStartState(const StartupInputs& inputs);

}  // namespace cdik::node
