#include "cdik/node/startup_settle.hpp"

#include <algorithm>
#include <cmath>

namespace cdik::node {

SettleResult settleStartState(const core::SceneModel& model, const core::ControllerConfig& config,
                              const core::SceneVector& q_start,
                              const std::array<core::ChainTarget, core::kMaxChains>& targets,
                              const core::DynamicObstacleSource* dynamic_obstacles, double tolerance, int max_cycles) {
  constexpr double kRestSpeed = 1e-3;  // rad/s: at rest for the loop's purposes
  core::Workspace workspace(model);
  core::StepInput input;
  core::StepOutput output;
  input.targets = targets;
  input.q = q_start;
  input.qd = core::SceneVector::Zero(model.total_dof);
  input.dynamic_obstacles = dynamic_obstacles;
  bool any_target = false;
  for (std::size_t c = 0; c < model.chains.size(); ++c) any_target = any_target || targets[c].valid;
  input.hold = !any_target;

  SettleResult result;
  result.q = q_start;
  int settled_in_a_row = 0;
  for (int cycle = 0; cycle < max_cycles; ++cycle) {
    core::step(model, config, workspace, input, output);
    input.q = output.q_command;
    input.qd = output.qd_command;
    result.cycles = cycle + 1;
    double distance = INFINITY;
    double self_distance = INFINITY;
    for (std::size_t c = 0; c < model.chains.size(); ++c) {
      distance = std::min(distance, output.chains[c].min_distance);
      self_distance = std::min(self_distance, output.chains[c].min_self_distance);
    }
    result.q = output.q_command;
    result.min_distance = distance;
    result.min_self_distance = self_distance;
    result.max_speed = output.qd_command.size() > 0 ? output.qd_command.cwiseAbs().maxCoeff() : 0.0;
    // The distances are measured at the cycle's start state, not at q_command: a second settled cycle in a row
    // confirms them for the q returned.
    result.settled = distance >= config.clearance - tolerance && self_distance >= config.self_clearance - tolerance &&
                     result.max_speed < kRestSpeed;
    settled_in_a_row = result.settled ? settled_in_a_row + 1 : 0;
    if (settled_in_a_row >= 2) break;
  }
  return result;
}

}  // namespace cdik::node
