#include "cdik/tools/bimanual_path.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "cdik/core/kinematics.hpp"

namespace cdik::tools {
namespace {

/// 0 -> 1 with zero velocity at both ends.
double cosineBlend(double s) {
  return 0.5 - 0.5 * std::cos(M_PI * std::clamp(s, 0.0, 1.0));
}

Eigen::Isometry3d blend(const Eigen::Isometry3d& X_from, const Eigen::Isometry3d& X_to, double s) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.translation() = (1.0 - s) * X_from.translation() + s * X_to.translation();
  X.linear() = Eigen::Quaterniond(X_from.linear()).slerp(s, Eigen::Quaterniond(X_to.linear())).toRotationMatrix();
  return X;
}

}  // namespace

std::vector<PoseSample> makeBimanualPath(const core::SceneModel& model, const BimanualPathOptions& options) {
  if (model.chains.size() != 2) throw std::invalid_argument("makeBimanualPath: the scene has no two chains");
  std::array<Eigen::Isometry3d, 2> X_ST_start;
  for (std::size_t c = 0; c < 2; ++c) {
    core::ChainKinematics kinematics;
    const core::ChainModel& chain = model.chains[c];
    core::forwardKinematics(chain, chain.default_posture.data(), kinematics);
    X_ST_start[c] = kinematics.X_ST;
  }
  // The hand-over: tool z down, the grippers' faces normal to y, `gap` apart, wiggled by `phase` in [-1, 1].
  const Eigen::Matrix3d R_down = Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitX()).toRotationMatrix();
  const auto handOver = [&](std::size_t c, double gap, double phase) {
    const double side = c == 0 ? 1.0 : -1.0;
    Eigen::Isometry3d X_ST = Eigen::Isometry3d::Identity();
    X_ST.linear() = Eigen::AngleAxisd(side * options.wiggle_angle * phase, Eigen::Vector3d::UnitX()) * R_down;
    X_ST.translation() = options.p_S_hand_over + Eigen::Vector3d(side * options.wiggle_offset * phase,
                                                                 side * (0.5 * gap + options.gripper_half_width), 0.0);
    return X_ST;
  };
  // Phases, s: rest, reach out and back, over to the hand-over, close, wiggle, apart, rest.
  const double rest = 1.0;
  const double reach_end = rest + options.reach_period;
  const double over_end = reach_end + 3.0;
  const double close_end = over_end + (options.hand_over_gap + options.push) / options.closing_speed;
  const double wiggle_end = close_end + options.wiggle;
  const double apart_end = wiggle_end + 2.0;
  const double end = apart_end + rest;
  std::vector<PoseSample> samples;
  const long count = static_cast<long>(std::floor(end * options.sample_rate)) + 1;
  for (long k = 0; k < count; ++k) {
    const double t = static_cast<double>(k) / options.sample_rate;
    for (std::size_t c = 0; c < 2; ++c) {
      PoseSample sample;
      sample.t = t;
      sample.chain = model.chains[c].name;
      if (t < reach_end) {
        const double phase = t < rest ? 0.0 : 0.5 - 0.5 * std::cos(2.0 * M_PI * (t - rest) / options.reach_period);
        sample.X_ST = X_ST_start[c];
        sample.X_ST.translation() += phase * (options.p_S_reach - X_ST_start[c].translation());
      } else if (t < over_end) {
        sample.X_ST = blend(X_ST_start[c], handOver(c, options.hand_over_gap, 0.0), cosineBlend((t - reach_end) / 3.0));
      } else if (t < close_end) {
        const double gap = std::max(-options.push, options.hand_over_gap - options.closing_speed * (t - over_end));
        sample.X_ST = handOver(c, gap, 0.0);
      } else if (t < wiggle_end) {
        sample.X_ST = handOver(c, -options.push, std::sin(M_PI * (t - close_end)));
      } else {
        const double s = cosineBlend((t - wiggle_end) / (apart_end - wiggle_end));
        sample.X_ST = handOver(c, -options.push + s * (options.hand_over_gap + options.push), 0.0);
      }
      samples.push_back(sample);
    }
  }
  return samples;
}

}  // namespace cdik::tools
