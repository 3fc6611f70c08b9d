#include "cdik/node/startup_state.hpp"

#include <spdlog/spdlog.h>

#include <chrono>
#include <stdexcept>
#include <thread>

#include "cdik/core/ik_search.hpp"
#include "cdik/node/clock.hpp"

namespace cdik::node {
namespace {

bool stopRequested(const StartupInputs& inputs) {
  return inputs.stop != nullptr && inputs.stop->load();
}

/// Polls `ready` every 10 ms until it is true, `seconds` pass or a stop is requested.
template <typename Ready>
bool waitFor(const StartupInputs& inputs, double seconds, Ready&& ready) {
  const std::int64_t deadline = monotonicNs() + secondsToNs(seconds);
  for (;;) {
    if (ready()) return true;
    if (stopRequested(inputs) || monotonicNs() >= deadline) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
}

core::SceneVector defaultPosture(const core::SceneModel& model) {
  core::SceneVector q = core::SceneVector::Zero(model.total_dof);
  for (const core::ChainModel& chain : model.chains) q.segment(chain.dof_offset, chain.dof()) = chain.default_posture;
  return q;
}

}  // namespace

StartState chooseStartState(const StartupInputs& inputs) {
  const core::SceneModel& model = *inputs.model;
  const NodeConfig& config = *inputs.node_config;
  auto phase = [&](const std::string& text) {
    if (inputs.on_phase) inputs.on_phase(text);
  };
  StartState start;

  if (config.state.source == StateSource::kJointStates && inputs.joint_states != nullptr) {
    phase("waiting for a complete " + config.topics.joint_states);
    core::SceneVector q;
    if (waitFor(inputs, config.startup.joint_states_wait, [&] { return inputs.joint_states->completeState(q); })) {
      start.q = q;
      start.origin = config.topics.joint_states;
    } else {
      spdlog::warn(
          "no complete {} within startup.joint_states_wait = {} s; starting from the scene's posture, "
          "in FAULT until the joint states arrive",
          config.topics.joint_states, config.startup.joint_states_wait);
    }
  }

  if (start.origin.empty() && !inputs.scene->initial_q.empty()) {
    start.q = defaultPosture(model);
    std::string chains;
    for (const core::ChainModel& chain : model.chains) {
      const auto found = inputs.scene->initial_q.find(chain.name);
      if (found == inputs.scene->initial_q.end()) continue;
      if (static_cast<int>(found->second.size()) != chain.dof()) {
        throw std::runtime_error("scene initial_q of " + chain.name + " has " + std::to_string(found->second.size()) +
                                 " values, the chain has " + std::to_string(chain.dof()) + " joints");
      }
      for (int j = 0; j < chain.dof(); ++j) start.q[chain.dof_offset + j] = found->second[static_cast<std::size_t>(j)];
      chains += (chains.empty() ? "" : ", ") + chain.name;
    }
    start.origin = "the scene's initial_q (" + chains + ")";
  }

  if (start.origin.empty() && config.state.source == StateSource::kInternal && config.startup.ik_first_pose) {
    phase("waiting for the first operator poses");
    const bool all = waitFor(inputs, config.startup.first_pose_wait, [&] {
      for (PoseIntake* pose : inputs.poses) {
        if (!pose->anyAccepted()) return false;
      }
      return true;
    });
    core::FirstPoses first_poses;
    std::array<core::ChainTarget, core::kMaxChains> targets{};
    int with_target = 0;
    // Records the newest accepted pose of every chain when any changed; never "ready": waitFor() polls it for the
    // whole window.
    auto sample = [&] {
      bool changed = first_poses.empty();
      for (std::size_t c = 0; c < inputs.poses.size(); ++c) {
        Eigen::Isometry3d X_ST;
        if (!inputs.poses[c]->latestForStartup(X_ST)) continue;
        changed = changed || !targets[c].valid || !X_ST.isApprox(targets[c].X_ST, 0.0);
        targets[c].valid = true;
        targets[c].X_ST = X_ST;
      }
      if (changed) first_poses.push_back(targets);
      return false;
    };
    sample();
    for (const core::ChainTarget& target : targets) with_target += target.valid ? 1 : 0;
    if (!all) {
      spdlog::warn("operator poses for {} of {} chains within startup.first_pose_wait = {} s", with_target,
                   inputs.poses.size(), config.startup.first_pose_wait);
    }
    if (with_target > 0 && config.startup.first_poses_window > 0.0 && !stopRequested(inputs)) {
      phase("collecting the operator's first poses for " + std::to_string(config.startup.first_poses_window) + " s");
      waitFor(inputs, config.startup.first_poses_window, sample);
    }
    if (with_target > 0 && !stopRequested(inputs)) {
      phase("searching a collision-free IK of the first poses");
      std::string why;
      const auto t0 = monotonicNs();
      const auto ik = core::findCollisionFreeIk(model, inputs.config, first_poses, core::IkSearchOptions{}, why);
      if (ik) {
        start.q = ik->q_latest;
        start.from_first_pose_ik = true;
        std::string branch = ik->branch_rank == 0 ? "the branch nearest to the default posture"
                                                  : "branch " + std::to_string(ik->branch_rank + 1) +
                                                        " by nearness to the default posture";
        branch += " of " + std::to_string(ik->branches);
        if (ik->keeps_clearance_along_path) {
          branch += ik->branch_rank == 0 ? "" : " (the nearer ones come closer than the clearance along them)";
        } else {
          branch += ", none keeps the clearance along them: the one that comes least close";
        }
        start.origin = "a collision-free IK of the first operator poses (" + std::to_string(ik->path_poses) +
                       " poses; " + branch + "; path margin " + std::to_string(ik->path_margin) + " m; " +
                       std::to_string(ik->starts_tried) + " starts, " + std::to_string(ik->solutions_found) +
                       " converged, " + std::to_string(static_cast<int>(nsToSeconds(monotonicNs() - t0) * 1e3)) +
                       " ms)";
        if (!ik->keeps_clearance_along_path) {
          spdlog::warn("no IK branch keeps every link's clearance along the first {} operator poses (best margin {} m)",
                       ik->path_poses, ik->path_margin);
        }
      } else {
        spdlog::warn("no collision-free IK of the first operator poses ({}); starting from the default posture", why);
      }
    }
  }

  if (start.origin.empty()) {
    start.q = defaultPosture(model);
    start.origin = "the default posture";
  }
  core::Workspace workspace(model);
  start.min_distance = core::sceneMinimumDistance(model, workspace, start.q, 1.0);
  return start;
}

}  // namespace cdik::node
