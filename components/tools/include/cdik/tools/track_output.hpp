#pragma once
// The tracker's output CSV: one row per cycle per chain:
// t,chain,q_<joint>...,qd_<joint>...,x,y,z,qx,qy,qz,qw,min_distance,active,cycle_us,ik_us,cds_us,closest
// (closest: "<body>~<body or obstacle>" of the minimum distance; "~map" for a dynamic obstacle).

#include <ostream>
#include <string>

#include "cdik/core/scene_model.hpp"
#include "cdik/tools/tracker.hpp"

namespace cdik::tools {

std::string closestPairName(const core::SceneModel& model, const core::ChainReport& report);
void writeTrackHeader(std::ostream& out, const core::SceneModel& model);
void writeTrackRow(std::ostream& out, const core::SceneModel& model, const TrackedRow& row);

}  // namespace cdik::tools
