#pragma once
// A collision-free inverse-kinematics solution for a start state: multi-start, because the branch nearest to
// the default posture can pass through an obstacle. Start-up only (allocates, may take milliseconds).

#include <optional>
#include <string>

#include "cdik/core/controller_config.hpp"
#include "cdik/core/motion_core.hpp"

namespace cdik::core {

struct IkSearchOptions {
  int random_starts = 200;              ///< starts beyond the default posture and its wrist/elbow flips
  int iterations_per_start = 300;       ///< damped Newton steps per start
  double position_tolerance = 1e-5;     ///< m
  double orientation_tolerance = 1e-4;  ///< rad
  unsigned seed = 1;
};

struct IkSearchResult {
  SceneVector q;
  double min_distance = 0.0;      ///< smallest obstacle or self distance at q, m
  double posture_distance = 0.0;  ///< |q - default posture|, rad
  int starts_tried = 0;
  int solutions_found = 0;  ///< converged starts (collision-free or not)
};

/// The solution nearest to the default posture among the converged starts where no pair overlaps and every
/// pair keeps its clearance, except that the last link of a targeted chain may be closer (not overlapping):
/// a target on an obstacle's surface cannot be reached at the clearance. Chains without a valid target keep their
/// default posture. Nothing when none qualifies; `why` then says what was found.
std::optional<IkSearchResult> findCollisionFreeIk(const SceneModel& model, const ControllerConfig& config,
                                                  const std::array<ChainTarget, kMaxChains>& targets,
                                                  const IkSearchOptions& options, std::string& why);

}  // namespace cdik::core
