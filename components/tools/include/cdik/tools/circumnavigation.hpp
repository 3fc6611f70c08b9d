#pragma once
// The reference of the paper's obstacle circumnavigation (Section III-A): waypoints exactly on the box
// surface, the flange always tangent to it (tool z axis into the face), translations interleaved with
// rotations about the edges, starting and ending at a lower corner of the box.

#include <Eigen/Geometry>

#include <string>
#include <vector>

#include "cdik/tools/trajectory_csv.hpp"

namespace cdik::tools {

/// How each segment goes from rest to rest: 0.5 - 0.5 cos(pi s) (the Table I reference), or the
/// minimum-jerk polynomial 10 s^3 - 15 s^4 + 6 s^5 (zero velocity and acceleration at both ends).
enum class SegmentTiming { kCosine, kMinimumJerk };

struct CircumnavigationOptions {
  Eigen::Vector3d box_center_S{0.0, -0.8, 0.0};  ///< m, the paper's box
  Eigen::Vector3d box_size{0.36, 0.24, 0.36};    ///< m
  double linear_speed = 0.05;                    ///< m/s along the faces
  double angular_speed = 0.785;                  ///< rad/s about the edges
  double dwell = 1.0;                            ///< s at rest at the start and at the end
  double sample_rate = 125.0;                    ///< Hz, the operator's sampling
  SegmentTiming timing = SegmentTiming::kCosine;
  std::string chain = "arm";
};

/// Samples of the reference, from t = 0. Path (box faces named by their outward normal; the robot at the
/// origin reaches along -y to the +y face): from the lower +x corner of the +y face diagonally up that face to
/// its top edge; rotate over the edge onto the +z face; across the top towards the back, over to the other
/// side, and forward to the edge again; rotate back over the edge onto the +y face; diagonally down to the
/// lower -x corner.
std::vector<PoseSample> makeCircumnavigation(const CircumnavigationOptions& options);

}  // namespace cdik::tools
