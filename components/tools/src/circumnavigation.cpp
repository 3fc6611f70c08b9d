#include "cdik/tools/circumnavigation.hpp"

#include <cmath>

namespace cdik::tools {
namespace {

struct Keyframe {
  Eigen::Vector3d p_S;
  Eigen::Quaterniond R_S;
};

}  // namespace

std::vector<PoseSample> makeCircumnavigation(const CircumnavigationOptions& options) {
  const Eigen::Vector3d c = options.box_center_S;
  const Eigen::Vector3d h = 0.5 * options.box_size;
  // Tool on the +y face: z_T = -y (into the face), x_T = +x, y_T = z_T x x_T = +z.
  Eigen::Matrix3d R_front;
  R_front.col(0) = Eigen::Vector3d::UnitX();
  R_front.col(1) = Eigen::Vector3d::UnitZ();
  R_front.col(2) = -Eigen::Vector3d::UnitY();
  const Eigen::Quaterniond q_front(R_front);
  // Over the top front edge (along x): +y face -> +z face is +90 deg about x.
  const Eigen::Quaterniond q_top = Eigen::Quaterniond(Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitX())) * q_front;

  const double x_inner = 0.25 * h.x();  // where the path crosses the front top edge, either side of the middle
  const Eigen::Vector3d start = c + Eigen::Vector3d(h.x(), h.y(), -h.z());
  const Eigen::Vector3d edge_up = c + Eigen::Vector3d(x_inner, h.y(), h.z());
  const Eigen::Vector3d top_far_right = c + Eigen::Vector3d(x_inner, 0.0, h.z());
  const Eigen::Vector3d top_far_left = c + Eigen::Vector3d(-x_inner, 0.0, h.z());
  const Eigen::Vector3d edge_down = c + Eigen::Vector3d(-x_inner, h.y(), h.z());
  const Eigen::Vector3d finish = c + Eigen::Vector3d(-h.x(), h.y(), -h.z());
  const std::vector<Keyframe> keys = {
      {start, q_front},      {edge_up, q_front}, {edge_up, q_top},     {top_far_right, q_top},
      {top_far_left, q_top}, {edge_down, q_top}, {edge_down, q_front}, {finish, q_front},
  };
  // Durations: translations at linear_speed, rotations at angular_speed.
  std::vector<double> times = {options.dwell};
  for (std::size_t k = 1; k < keys.size(); ++k) {
    const double distance = (keys[k].p_S - keys[k - 1].p_S).norm();
    const double angle = keys[k].R_S.angularDistance(keys[k - 1].R_S);
    times.push_back(times.back() + std::max(distance / options.linear_speed, angle / options.angular_speed));
  }
  const double end = times.back() + options.dwell;
  std::vector<PoseSample> samples;
  const double dt = 1.0 / options.sample_rate;
  const long count = static_cast<long>(std::floor(end / dt)) + 1;
  for (long i = 0; i < count; ++i) {
    const double t = static_cast<double>(i) * dt;
    PoseSample sample;
    sample.t = t;
    sample.chain = options.chain;
    std::size_t k = 1;
    while (k < times.size() && t > times[k]) ++k;
    if (t <= times.front()) {
      sample.X_ST.translation() = keys.front().p_S;
      sample.X_ST.linear() = keys.front().R_S.toRotationMatrix();
    } else if (k >= times.size()) {
      sample.X_ST.translation() = keys.back().p_S;
      sample.X_ST.linear() = keys.back().R_S.toRotationMatrix();
    } else {
      // Rest-to-rest inside each segment, as a careful operator moves.
      const double s = (t - times[k - 1]) / (times[k] - times[k - 1]);
      const double blend = options.timing == SegmentTiming::kCosine ? 0.5 - 0.5 * std::cos(M_PI * s)
                                                                    : s * s * s * (10.0 - 15.0 * s + 6.0 * s * s);
      sample.X_ST.translation() = keys[k - 1].p_S + blend * (keys[k].p_S - keys[k - 1].p_S);
      sample.X_ST.linear() = keys[k - 1].R_S.slerp(blend, keys[k].R_S).toRotationMatrix();
    }
    samples.push_back(sample);
  }
  return samples;
}

}  // namespace cdik::tools
