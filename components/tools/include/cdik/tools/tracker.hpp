#pragma once
// Offline tracking: runs the very step() the DDS node runs (or a baseline, baselines.hpp), at the configured loop
// period in simulated time, on a sampled trajectory (each cycle uses the latest sample with time <= now).

#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "cdik/core/motion_core.hpp"
#include "cdik/tools/baselines.hpp"
#include "cdik/tools/trajectory_csv.hpp"

namespace cdik::tools {

struct TrackerOptions {
  double settle = 2.0;                         ///< s of tracking the first samples before t = 0 (not reported)
  std::optional<core::SceneVector> initial_q;  ///< else: collision-free IK of the first samples
  /// s: the IK branch keeps every link's clearance along the samples of this long (as the node's
  /// startup.first_poses_window, core/ik_search.hpp); 0: the first sample alone
  double first_poses_window = 0.5;
  /// s: standard deviation of a noise added to the samples' stamps where the target's velocity is estimated from
  /// them (the positions stay sampled at their true times): a device whose stamps jitter. 0: exact stamps.
  double stamp_jitter = 0.0;
  double end_time = -1.0;                                          ///< s; < 0: the last sample's time
  const core::DynamicObstacleSource* dynamic_obstacles = nullptr;  ///< e.g. an OctoMap snapshot; may be null
  /// What commands the robot: core::step(), or a baseline (the same start state; it ignores dynamic_obstacles).
  Method method = Method::kCdik;
  VelocityDamperOptions damper;  ///< for the velocity dampers
};

/// One cycle of one chain, as reported.
struct TrackedRow {
  double t = 0.0;
  int chain = 0;
  const core::StepOutput* output = nullptr;  ///< the whole cycle's output
};

struct TrackerSummary {
  core::SceneVector initial_q;
  std::string initial_q_origin;  ///< "given" or "collision-free IK (n starts, m solutions)"
  double initial_min_distance = 0.0;
  long cycles = 0;
  long non_ok_cycles = 0;
};

/// Runs the tracking; `on_row` is called for every cycle at t >= 0 and every chain. Throws at start-up only
/// (no start state, a chain without samples is allowed: it keeps its default posture).
TrackerSummary runTracker(const core::SceneModel& model, const core::ControllerConfig& config,
                          const std::vector<PoseSample>& samples, const TrackerOptions& options,
                          const std::function<void(const TrackedRow&)>& on_row,
                          const std::function<void(double)>& on_progress = {});

}  // namespace cdik::tools
