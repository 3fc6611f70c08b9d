#pragma once
// Tracking accuracy as the paper reports it (Table I): median and interquartile range of the position error
// e_p (mm) and of the linear-velocity error e_v (mm/s), plus the angular error and the minimum distance.

#include <Eigen/Geometry>

#include <string>
#include <vector>

namespace cdik::tools {

/// One cycle of one chain: reference and achieved tool poses (scene frame) and the reported minimum distance.
struct TrackingPoint {
  double t = 0.0;  ///< s
  Eigen::Isometry3d X_ST_reference;
  Eigen::Isometry3d X_ST_achieved;
  double min_distance = 0.0;              ///< m, the controller's own figure (its kernel)
  double independent_min_distance = 0.0;  ///< m, by cdik_reference at the commanded state
};

struct Spread {
  double median = 0.0;
  double iqr = 0.0;  ///< 75th - 25th percentile
  double max = 0.0;
};

struct TrackingMetrics {
  Spread position_error_mm;
  Spread velocity_error_mm_s;
  Spread angular_error_deg;
  double min_distance_mm = 0.0;              ///< the controller's own figure
  double independent_min_distance_mm = 0.0;  ///< cdik_reference's
  std::size_t points = 0;
};

Spread spreadOf(std::vector<double> values);

/// Velocities by central differences of consecutive points (they must be at a constant period).
TrackingMetrics computeTrackingMetrics(const std::vector<TrackingPoint>& points);

}  // namespace cdik::tools
