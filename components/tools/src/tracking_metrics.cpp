#include "cdik/tools/tracking_metrics.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace cdik::tools {
namespace {

double percentile(const std::vector<double>& sorted, double fraction) {
  if (sorted.empty()) return 0.0;
  const double position = fraction * static_cast<double>(sorted.size() - 1);
  const std::size_t below = static_cast<std::size_t>(std::floor(position));
  const std::size_t above = std::min(below + 1, sorted.size() - 1);
  const double weight = position - static_cast<double>(below);
  return sorted[below] * (1.0 - weight) + sorted[above] * weight;
}

}  // namespace

Spread spreadOf(std::vector<double> values) {
  Spread spread;
  if (values.empty()) return spread;
  std::sort(values.begin(), values.end());
  spread.median = percentile(values, 0.5);
  spread.iqr = percentile(values, 0.75) - percentile(values, 0.25);
  spread.max = values.back();
  return spread;
}

TrackingMetrics computeTrackingMetrics(const std::vector<TrackingPoint>& points) {
  TrackingMetrics metrics;
  metrics.points = points.size();
  std::vector<double> position, velocity, angle;
  double min_distance = std::numeric_limits<double>::infinity();
  double independent_min_distance = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < points.size(); ++i) {
    const TrackingPoint& p = points[i];
    position.push_back(1e3 * (p.X_ST_reference.translation() - p.X_ST_achieved.translation()).norm());
    const Eigen::AngleAxisd error(p.X_ST_reference.linear() * p.X_ST_achieved.linear().transpose());
    angle.push_back(std::abs(error.angle()) * 180.0 / M_PI);
    min_distance = std::min(min_distance, p.min_distance);
    independent_min_distance = std::min(independent_min_distance, p.independent_min_distance);
    if (i > 0 && i + 1 < points.size()) {
      const double span = points[i + 1].t - points[i - 1].t;
      const Eigen::Vector3d v_reference =
          (points[i + 1].X_ST_reference.translation() - points[i - 1].X_ST_reference.translation()) / span;
      const Eigen::Vector3d v_achieved =
          (points[i + 1].X_ST_achieved.translation() - points[i - 1].X_ST_achieved.translation()) / span;
      velocity.push_back(1e3 * (v_reference - v_achieved).norm());
    }
  }
  metrics.position_error_mm = spreadOf(position);
  metrics.velocity_error_mm_s = spreadOf(velocity);
  metrics.angular_error_deg = spreadOf(angle);
  metrics.min_distance_mm = 1e3 * min_distance;
  metrics.independent_min_distance_mm = 1e3 * independent_min_distance;
  return metrics;
}

}  // namespace cdik::tools
