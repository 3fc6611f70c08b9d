#pragma once
// The start state: a collision-free inverse-kinematics solution of the operator's first poses. Multi-start,
// because the branch nearest to the default posture can pass through an obstacle, or run a link into one as
// soon as the operator moves. Start-up only (allocates, may take tens of milliseconds).

#include <optional>
#include <string>
#include <vector>

#include "cdik/core/controller_config.hpp"
#include "cdik/core/motion_core.hpp"

namespace cdik::core {

struct IkSearchOptions {
  int random_starts = 200;              ///< starts beyond the default posture and its wrist/elbow flips
  int iterations_per_start = 300;       ///< damped Newton steps per start
  double position_tolerance = 1e-5;     ///< m
  double orientation_tolerance = 1e-4;  ///< rad
  double branch_separation = 0.05;      ///< rad; converged solutions closer than this (every joint) are one branch
  double path_step = 0.005;             ///< m of tool travel between the poses a branch is followed through
  double path_step_angle = 0.05;        ///< rad of tool rotation, likewise
  double max_joint_jump = 0.5;          ///< rad; a branch whose joint moves more between two such poses fails
  unsigned seed = 1;
};

/// The operator's first poses, oldest first; one entry per sample, every chain's target in it.
using FirstPoses = std::vector<std::array<ChainTarget, kMaxChains>>;

struct IkSearchResult {
  SceneVector q;                  ///< the chosen branch at the first pose
  SceneVector q_latest;           ///< the same branch followed to the last pose (equal to q for one pose)
  double min_distance = 0.0;      ///< smallest obstacle or self distance at q, m
  double posture_distance = 0.0;  ///< |q - default posture|, rad
  /// Smallest (distance - the pair's clearance) over the non-tool links' pairs along the first poses, m:
  /// >= 0 when the branch keeps every clearance along them.
  double path_margin = 0.0;
  bool keeps_clearance_along_path = false;
  int branch_rank = 0;  ///< 0: the branch nearest to the default posture was chosen; k: k nearer ones failed
  int branches = 0;     ///< distinct collision-free branches at the first pose
  int starts_tried = 0;
  int solutions_found = 0;  ///< converged starts (collision-free or not)
  int path_poses = 0;       ///< poses each branch was followed through (after thinning by path_step)
};

/// Chooses among the IK branches of the first pose, by this criterion:
/// 1. at the first pose no pair overlaps and every pair keeps its clearance, except that the last link of a
///    targeted chain may be closer (not overlapping): a target on an obstacle's surface cannot be reached at
///    the clearance, the controller pushes that link out during the settle time;
/// 2. followed through the later poses (IK continuation, no joint jumping more than max_joint_jump), every
///    link but the targeted chains' last keeps its clearance (config.clearance to obstacles,
///    self_clearance within a chain, chain_clearance between chains): the operator drives the tool, a link behind it
///    must not be driven into an obstacle by the branch;
/// 3. among the branches meeting 1 and 2, the nearest to the default posture; if none meets 2, the one with the
///    largest path_margin.
/// Chains without a valid target keep their default posture. Nothing when no branch meets 1; `why` then says
/// what was found.
std::optional<IkSearchResult> findCollisionFreeIk(const SceneModel& model, const ControllerConfig& config,
                                                  const FirstPoses& first_poses, const IkSearchOptions& options,
                                                  std::string& why);

/// The same for a single first pose.
std::optional<IkSearchResult> findCollisionFreeIk(const SceneModel& model, const ControllerConfig& config,
                                                  const std::array<ChainTarget, kMaxChains>& targets,
                                                  const IkSearchOptions& options, std::string& why);

}  // namespace cdik::core
