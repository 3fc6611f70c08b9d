#include "cdik/core/target_motion.hpp"

#include <cmath>

namespace cdik::core {

void targetVelocityFromSamples(const Eigen::Isometry3d& X_ST_earlier, const Eigen::Isometry3d& X_ST_later,
                               double interval_s, double max_speed, double max_angular_speed, Eigen::Vector3d& v_S,
                               Eigen::Vector3d& w_S) noexcept {
  v_S.setZero();
  w_S.setZero();
  if (!(interval_s > 0.0 && interval_s <= kMaxTargetSampleInterval)) return;
  const Eigen::Vector3d v = (X_ST_later.translation() - X_ST_earlier.translation()) / interval_s;
  // R_later = exp([w] dt) R_earlier: the relative rotation in S is R_later R_earlier^T.
  const Eigen::AngleAxisd relative(Eigen::Matrix3d(X_ST_later.linear() * X_ST_earlier.linear().transpose()));
  const Eigen::Vector3d w = relative.axis() * (relative.angle() / interval_s);
  if (!v.allFinite() || !w.allFinite()) return;
  const double speed = v.norm();
  const double angular_speed = w.norm();
  v_S = speed > max_speed ? Eigen::Vector3d(v * (max_speed / speed)) : v;
  w_S = angular_speed > max_angular_speed ? Eigen::Vector3d(w * (max_angular_speed / angular_speed)) : w;
}

void TargetVelocityEstimator::add(const Eigen::Isometry3d& X_ST, std::int64_t stamp_ns) noexcept {
  if (count_ > 0 && stamp_ns <= stamp_ns_[static_cast<std::size_t>(newest_)]) count_ = 0;
  newest_ = count_ == 0 ? 0 : (newest_ + 1) % kCapacity;
  X_ST_[static_cast<std::size_t>(newest_)] = X_ST;
  stamp_ns_[static_cast<std::size_t>(newest_)] = stamp_ns;
  if (count_ < kCapacity) ++count_;
}

void TargetVelocityEstimator::velocity(double max_speed, double max_angular_speed, Eigen::Vector3d& v_S,
                                       Eigen::Vector3d& w_S) const noexcept {
  v_S.setZero();
  w_S.setZero();
  if (count_ < 2) return;
  const auto at = [&](int back) { return static_cast<std::size_t>((newest_ - back + kCapacity) % kCapacity); };
  const std::int64_t newest_stamp = stamp_ns_[at(0)];
  const auto baseline_ns = static_cast<std::int64_t>(kTargetVelocityBaseline * 1e9);
  int back = 1;
  const auto max_interval_ns = static_cast<std::int64_t>(kMaxTargetSampleInterval * 1e9);
  // Back to the baseline, but not across a pause of the stream.
  while (back + 1 < count_ && newest_stamp - stamp_ns_[at(back)] < baseline_ns &&
         newest_stamp - stamp_ns_[at(back + 1)] <= max_interval_ns) {
    ++back;
  }
  targetVelocityFromSamples(X_ST_[at(back)], X_ST_[at(0)],
                            static_cast<double>(newest_stamp - stamp_ns_[at(back)]) * 1e-9, max_speed,
                            max_angular_speed, v_S, w_S);
}

Eigen::Isometry3d leadPose(const Eigen::Isometry3d& X_ST, const Eigen::Vector3d& v_S, const Eigen::Vector3d& w_S,
                           double lead_s) noexcept {
  Eigen::Isometry3d X_ST_lead = X_ST;
  X_ST_lead.translation() += lead_s * v_S;
  const double angle = lead_s * w_S.norm();
  if (angle > 0.0) {
    X_ST_lead.linear() = Eigen::AngleAxisd(angle, w_S.normalized()).toRotationMatrix() * X_ST.linear();
  }
  return X_ST_lead;
}

}  // namespace cdik::core
