#pragma once
// The operator's target in motion (issue 12, point 8). A command computed from the pose sampled at the start
// of a cycle reaches the robot one period later; aiming at the pose extrapolated by `target_lead` along the
// target's velocity takes that latency out of the tracking error (README "Gains": e_v ~ path acceleration x
// period without it). The velocity comes from two samples of the operator's stream and their stamps; it is
// bounded by the CLIK's own saturation, so a wrong stamp can move the aim by at most lead x max_tool_speed.
// Frames: S is the scene (robot base) frame, T the tool target; v_S is the velocity of T's origin in S (m/s),
// w_S the angular velocity of T in S (rad/s).

#include <Eigen/Geometry>

#include <array>
#include <cstdint>

namespace cdik::core {

/// s: two samples further apart than this give no velocity (a paused or reconnected operator, not motion).
constexpr double kMaxTargetSampleInterval = 0.05;

/// The target's velocity from its samples X_ST_earlier and X_ST_later taken interval_s apart, speeds clamped to
/// max_speed (m/s) and max_angular_speed (rad/s), direction kept. Zero when interval_s is not in
/// (0, kMaxTargetSampleInterval] or anything is not finite.
void targetVelocityFromSamples(const Eigen::Isometry3d& X_ST_earlier, const Eigen::Isometry3d& X_ST_later,
                               double interval_s, double max_speed, double max_angular_speed, Eigen::Vector3d& v_S,
                               Eigen::Vector3d& w_S) noexcept;

/// s: the velocity is taken over at least this much of the stream (when it has it): a stamp's jitter of sigma
/// then errs the velocity by about sqrt(2) sigma / baseline of itself (18 % for 1 ms over one 8 ms interval,
/// 6 % over 24 ms), while the estimate's own lag, half the baseline, only moves the aim by acceleration x
/// baseline / 2 x lead (micrometres).
constexpr double kTargetVelocityBaseline = 0.024;

/// The target's velocity from the newest of its samples and the newest one at least kTargetVelocityBaseline
/// older (the oldest kept while the stream is younger), by their stamps. Fixed capacity, allocation-free.
class TargetVelocityEstimator {
 public:
  /// Forgets every sample.
  void reset() noexcept { count_ = 0; }
  /// A new sample stamped stamp_ns (ns, any epoch). A stamp not after the newest one (a restarted publisher, a
  /// clock set back) starts the stream again from this sample.
  void add(const Eigen::Isometry3d& X_ST, std::int64_t stamp_ns) noexcept;
  /// As targetVelocityFromSamples; zero with fewer than two samples.
  void velocity(double max_speed, double max_angular_speed, Eigen::Vector3d& v_S, Eigen::Vector3d& w_S) const noexcept;

 private:
  static constexpr int kCapacity = 8;  // 8 samples: the baseline at up to 290 Hz; faster streams use less of it
  std::array<Eigen::Isometry3d, kCapacity> X_ST_{};
  std::array<std::int64_t, kCapacity> stamp_ns_{};
  int count_ = 0;
  int newest_ = 0;
};

/// X_ST moved on by lead_s (s) at the constant velocity (v_S, w_S): translation + lead v, rotation
/// exp(lead [w]) R (w in S, so it multiplies from the left).
Eigen::Isometry3d leadPose(const Eigen::Isometry3d& X_ST, const Eigen::Vector3d& v_S, const Eigen::Vector3d& w_S,
                           double lead_s) noexcept;

}  // namespace cdik::core
