#pragma once
// Settling the start state before the loop takes the operator: a start state may be closer to an obstacle
// than the clearance (the collision-free IK lets the tool's last link touch a surface the target lies on; a
// measured /joint_states or initial_q can be anywhere). Handed to the loop as it is, the first cycles push it
// out while the operator's first pose pulls it in: the demo saw 2.65 mm against a 10 mm clearance. Here the
// motion core runs offline from that state (start-up thread, before the loop exists; it may allocate and take
// milliseconds), toward the operator's first poses (chains without one hold), with the scene's obstacles and
// the static maps, until every distance keeps its clearance and the arm is at rest. The loop then starts at
// the constrained equilibrium of the pose the operator is holding, so its first cycles have nothing to undo.
//
// Only for the internal state started from the IK of the first poses: a measured robot, initial_q and the
// default posture are where the robot is (the loop's own push-out applies, within the joint limits).

#include <array>

#include "cdik/core/controller_config.hpp"
#include "cdik/core/dynamic_obstacles.hpp"
#include "cdik/core/motion_core.hpp"

namespace cdik::node {

struct SettleResult {
  core::SceneVector q;
  int cycles = 0;             ///< offline cycles run
  double min_distance = 0.0;  ///< smallest link-obstacle distance at q, m
  double min_self_distance = 0.0;
  double max_speed = 0.0;  ///< max |qd| of the last cycle, rad/s (m/s)
  bool settled = false;    ///< distances within `tolerance` of their clearances and at rest
};

/// `tolerance`: m below the clearance still counted as settled (the equilibrium is approached exponentially);
/// `max_cycles`: at most this many loop periods of simulated time.
SettleResult settleStartState(const core::SceneModel& model, const core::ControllerConfig& config,
                              const core::SceneVector& q_start,
                              const std::array<core::ChainTarget, core::kMaxChains>& targets,
                              const core::DynamicObstacleSource* dynamic_obstacles, double tolerance = 5e-5,
                              int max_cycles = 1250);

}  // namespace cdik::node
