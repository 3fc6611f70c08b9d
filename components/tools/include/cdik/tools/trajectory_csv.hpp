#pragma once
// Sampled operator trajectories as CSV: header `t,chain,x,y,z,qx,qy,qz,qw` (s; m; unit quaternion), the
// target pose of the chain's tool frame in the scene frame, rows in time order.

#include <Eigen/Geometry>

#include <string>
#include <vector>

namespace cdik::tools {

struct PoseSample {
  double t = 0.0;  ///< s
  std::string chain;
  Eigen::Isometry3d X_ST = Eigen::Isometry3d::Identity();
};

/// Reads and validates a trajectory file. Throws std::runtime_error naming the file, line and problem:
/// missing column, non-numeric or non-finite value, non-unit quaternion (|q| off 1 by more than 1e-3),
/// time going backwards, or a chain not in `known_chains` (when it is not empty).
std::vector<PoseSample> readTrajectoryCsv(const std::string& path, const std::vector<std::string>& known_chains);

void writeTrajectoryCsv(const std::string& path, const std::vector<PoseSample>& samples);

}  // namespace cdik::tools
