#include "cdik/core/tracking_monitor.hpp"

#include <cmath>

namespace cdik::core {

const char* toString(TrackingCondition condition) {
  switch (condition) {
    case TrackingCondition::kTracking:
      return "tracking";
    case TrackingCondition::kBlocked:
      return "blocked";
    case TrackingCondition::kOutOfReach:
      return "out of reach";
  }
  return "unknown";
}

namespace {

/// The condition this cycle shows, before any hysteresis.
TrackingCondition candidateOf(const ChainTrackingEvidence& evidence) {
  if (evidence.beyond_reach > 0.0) return TrackingCondition::kOutOfReach;
  if (!(evidence.tool_error > TrackingThresholds::kStallError)) return TrackingCondition::kTracking;
  const bool stalled = !(evidence.command_progress >= TrackingThresholds::kProgressFraction * evidence.asked_progress);
  if (!stalled) return TrackingCondition::kTracking;
  if (evidence.holding_contact >= 0) return TrackingCondition::kBlocked;
  if (evidence.tool_contact) return TrackingCondition::kTracking;  // at the clearance of the tool's obstacle
  return TrackingCondition::kOutOfReach;
}

int cyclesFor(double seconds, double dt) {
  return dt > 0.0 ? static_cast<int>(std::ceil(seconds / dt - 1e-9)) : 1;
}

}  // namespace

TrackingCondition updateTracking(const ChainTrackingEvidence& evidence, double dt, ChainTrackingState& state) {
  const TrackingCondition seen = candidateOf(evidence);
  if (seen == TrackingCondition::kTracking || seen != state.candidate) state.candidate_cycles = 0;
  state.candidate = seen;
  if (seen != TrackingCondition::kTracking) ++state.candidate_cycles;

  if (seen == state.condition && seen != TrackingCondition::kTracking) {
    state.clear_cycles = 0;
    return state.condition;
  }
  // A target beyond the reach bound is certain at once; a stall must last.
  const bool certain = seen == TrackingCondition::kOutOfReach && evidence.beyond_reach > 0.0;
  if (seen != TrackingCondition::kTracking &&
      (certain || state.candidate_cycles >= cyclesFor(TrackingThresholds::kEnterTime, dt))) {
    state.condition = seen;
    state.clear_cycles = 0;
    ++state.episodes;
    return state.condition;
  }
  if (state.condition != TrackingCondition::kTracking) {
    if (++state.clear_cycles >= cyclesFor(TrackingThresholds::kLeaveTime, dt)) {
      state.condition = TrackingCondition::kTracking;
      state.clear_cycles = 0;
    }
  }
  return state.condition;
}

}  // namespace cdik::core
