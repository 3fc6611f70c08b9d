#pragma once
// The tracker's output CSV: one row per cycle per chain:
// t,chain,q_<joint>...,qd_<joint>...,x,y,z,qx,qy,qz,qw,min_distance,independent_min_distance,active,cycle_us,
// ik_us,cds_us,closest,independent_min_chain_distance (closest: "<body>~<body or obstacle>" of the minimum
// distance; "~map" for a dynamic obstacle). min_distance is the controller's own (its kernel, at the cycle's
// state); independent_min_distance (this chain to the obstacles) and independent_min_chain_distance (between
// links of different chains, the scene's: the same in each chain's row) are cdik_reference's at the commanded
// state (independent_distance.hpp), empty when not computed. Times in us (ik_us, cds_us: step()'s phases).

#include <limits>
#include <ostream>
#include <string>

#include "cdik/core/scene_model.hpp"
#include "cdik/tools/tracker.hpp"

namespace cdik::tools {

std::string closestPairName(const core::SceneModel& model, const core::ChainReport& report);
void writeTrackHeader(std::ostream& out, const core::SceneModel& model);
void writeTrackRow(std::ostream& out, const core::SceneModel& model, const TrackedRow& row,
                   double independent_min_distance,
                   double independent_min_chain_distance = std::numeric_limits<double>::quiet_NaN());

}  // namespace cdik::tools
