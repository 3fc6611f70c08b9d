#pragma once
// Honest edges of tracking: per chain, when the tool has stopped following its target for a reason the operator
// cannot see in the tool's own contact. Two conditions, each reported only after it has held for kEnterTime and
// cleared after it has been absent for kLeaveTime (one episode, not a flicker):
// - blocked: the tool error is over kStallError, the command moves the tool towards the target at under
//   kProgressFraction of the speed CLIK asks for, and a contact of a link other than the tool's holds the chain
//   (lambda > 0). The pair with the largest multiplier is the one named.
// - out of reach: the target is farther from the chain's first joint than its reach bound (chainReach), or, with
//   no contact holding the chain, the command makes under kProgressFraction of the asked progress: a stretched
//   (singular) or joint-limited posture. The damped least squares of CLIK already stops the arm there without
//   whipping through the singularity; this says why it stopped.
// A stall with the tool's own contact holding it (a target on or behind an obstacle: tracking at the clearance)
// is neither. Runs at the end of step(): allocation-free, from what the cycle computed.

#include <cstdint>

#include "cdik/core/controller_config.hpp"
#include "cdik/core/limits.hpp"
#include "cdik/core/scene_model.hpp"

namespace cdik::core {

enum class TrackingCondition : std::uint8_t {
  kTracking = 0,  ///< following, or stalled only against the tool's own contact
  kBlocked,       ///< a non-tool link's contact holds the chain while the tool error stays large
  kOutOfReach,    ///< the target is beyond the chain's reach, or no joint motion brings the tool closer
};

const char* toString(TrackingCondition condition);

struct TrackingThresholds {
  static constexpr double kStallError = 0.02;        ///< m, tool position error under which nothing is reported
  static constexpr double kProgressFraction = 0.25;  ///< of the tool speed towards the target that CLIK asks for
  static constexpr double kEnterTime = 0.25;         ///< s, a condition holds this long before it is reported
  static constexpr double kLeaveTime = 0.25;         ///< s, and is absent this long before it is cleared
};

/// One chain's state between cycles (in the Workspace).
struct ChainTrackingState {
  TrackingCondition condition = TrackingCondition::kTracking;  ///< reported now
  TrackingCondition candidate = TrackingCondition::kTracking;  ///< seen in the last cycle
  int candidate_cycles = 0;    ///< consecutive cycles `candidate` (not kTracking) was seen
  int clear_cycles = 0;        ///< consecutive cycles without the reported condition
  std::uint32_t episodes = 0;  ///< conditions entered since construction
};

/// What one cycle tells the monitor about one chain.
struct ChainTrackingEvidence {
  double tool_error = 0.0;        ///< m, |p_target - p_tool| at the current state
  double asked_progress = 0.0;    ///< m/s, the tool speed towards the target CLIK asks for (after saturation)
  double command_progress = 0.0;  ///< m/s, the commanded joint velocities' tool speed towards the target
  double beyond_reach = 0.0;      ///< m, how far the target is outside the reach bound (0: inside)
  bool tool_contact = false;      ///< a contact of the tool's link has lambda > 0
  int holding_contact = -1;       ///< the non-tool contact (index in the cycle's contacts) with the largest lambda
};

/// Advances `state` by one cycle of `dt` seconds; returns the condition to report.
TrackingCondition updateTracking(const ChainTrackingEvidence& evidence, double dt, ChainTrackingState& state);

}  // namespace cdik::core
