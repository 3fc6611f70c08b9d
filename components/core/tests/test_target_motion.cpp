// The operator's target in motion (target_motion.hpp): its velocity from two samples, the lead pose, and what
// the lead does to tracking a moving target in free space.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "cdik/core/motion_core.hpp"
#include "cdik/core/target_motion.hpp"
#include "support/test_scenes.hpp"

namespace cdik::core {
namespace {

using testing::defaultPosture;
using testing::LoadedScene;
using testing::loadScene;

Eigen::Isometry3d pose(const Eigen::Vector3d& p, const Eigen::AngleAxisd& R) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = R.toRotationMatrix();
  X.translation() = p;
  return X;
}

TEST(TargetMotion, VelocityOfTwoSamples) {
  const Eigen::AngleAxisd R0(0.3, Eigen::Vector3d(1, 2, 3).normalized());
  const Eigen::Vector3d w_S(0.2, -0.5, 0.4);  // rad/s, in S
  const double dt = 0.008;
  const Eigen::Isometry3d X0 = pose(Eigen::Vector3d(0.4, -0.2, 0.3), R0);
  Eigen::Isometry3d X1 = X0;
  X1.translation() += dt * Eigen::Vector3d(0.1, 0.02, -0.05);
  X1.linear() = Eigen::AngleAxisd(dt * w_S.norm(), w_S.normalized()).toRotationMatrix() * X0.linear();
  Eigen::Vector3d v, w;
  targetVelocityFromSamples(X0, X1, dt, 10.0, 10.0, v, w);
  EXPECT_LT((v - Eigen::Vector3d(0.1, 0.02, -0.05)).norm(), 1e-12);
  EXPECT_LT((w - w_S).norm(), 1e-9);
  // Moving on by one interval gives the later sample back.
  const Eigen::Isometry3d X1_lead = leadPose(X0, v, w, dt);
  EXPECT_LT((X1_lead.translation() - X1.translation()).norm(), 1e-12);
  EXPECT_LT((X1_lead.linear() - X1.linear()).norm(), 1e-9);
}

TEST(TargetMotion, SpeedsAreClampedWithTheirDirection) {
  const Eigen::Isometry3d X0 = Eigen::Isometry3d::Identity();
  Eigen::Isometry3d X1 = X0;
  X1.translation() = Eigen::Vector3d(0.03, 0.04, 0.0);                                // 5 cm in 10 ms: 5 m/s
  X1.linear() = Eigen::AngleAxisd(0.1, Eigen::Vector3d::UnitZ()).toRotationMatrix();  // 10 rad/s
  Eigen::Vector3d v, w;
  targetVelocityFromSamples(X0, X1, 0.01, 0.5, 2.0, v, w);
  EXPECT_NEAR(v.norm(), 0.5, 1e-12);
  EXPECT_LT((v.normalized() - Eigen::Vector3d(0.6, 0.8, 0.0)).norm(), 1e-12);
  EXPECT_NEAR(w.norm(), 2.0, 1e-12);
  EXPECT_GT(w.z(), 0.0);
}

TEST(TargetMotion, NoVelocityFromSamplesTooFarApartOrBroken) {
  const Eigen::Isometry3d X0 = Eigen::Isometry3d::Identity();
  Eigen::Isometry3d X1 = X0;
  X1.translation() = Eigen::Vector3d(0.001, 0.0, 0.0);
  Eigen::Vector3d v(1, 1, 1), w(1, 1, 1);
  for (const double interval : {0.0, -0.008, kMaxTargetSampleInterval * 1.01, std::nan("")}) {
    targetVelocityFromSamples(X0, X1, interval, 0.5, 2.0, v, w);
    EXPECT_EQ(v.norm(), 0.0) << interval;
    EXPECT_EQ(w.norm(), 0.0) << interval;
  }
  targetVelocityFromSamples(X0, X1, kMaxTargetSampleInterval, 0.5, 2.0, v, w);
  EXPECT_GT(v.norm(), 0.0);
  X1.translation().x() = std::nan("");
  targetVelocityFromSamples(X0, X1, 0.008, 0.5, 2.0, v, w);
  EXPECT_EQ(v.norm(), 0.0);
  EXPECT_EQ(w.norm(), 0.0);
}

/// The pose of a target moving at v_S from the origin, at t_ns.
Eigen::Isometry3d rampPose(const Eigen::Vector3d& v_S, std::int64_t t_ns) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.translation() = v_S * (static_cast<double>(t_ns) * 1e-9);
  return X;
}

TEST(TargetMotion, TheEstimatorTakesItsBaselineAndNotAPause) {
  const Eigen::Vector3d v_ramp(0.1, 0.0, 0.0);
  const std::int64_t period = 8'000'000;
  TargetVelocityEstimator estimator;
  Eigen::Vector3d v, w;
  estimator.add(rampPose(v_ramp, 0), 0);
  estimator.velocity(1.0, 1.0, v, w);
  EXPECT_EQ(v.norm(), 0.0) << "one sample has no velocity";
  // A stamp 1 ms off on the newest sample: over one interval it errs by 1/8 of the speed, over the
  // baseline (three intervals, 24 ms) by 1/24.
  std::int64_t t = 0;
  for (int k = 1; k <= 5; ++k) {
    t += period;
    estimator.add(rampPose(v_ramp, t), t);
  }
  t += period;
  estimator.add(rampPose(v_ramp, t), t + 1'000'000);
  estimator.velocity(1.0, 1.0, v, w);
  EXPECT_NEAR(v.x(), 0.1 * 24.0 / 25.0, 1e-12);
  // After a pause longer than kMaxTargetSampleInterval: no velocity, and then only from the new samples.
  t += 200'000'000;
  estimator.add(rampPose(v_ramp, t), t);
  estimator.velocity(1.0, 1.0, v, w);
  EXPECT_EQ(v.norm(), 0.0);
  t += period;
  estimator.add(rampPose(v_ramp, t), t);
  estimator.velocity(1.0, 1.0, v, w);
  EXPECT_NEAR(v.x(), 0.1, 1e-12);
  // A stamp back in time (a restarted publisher) starts again.
  estimator.add(rampPose(v_ramp, 0), 0);
  estimator.velocity(1.0, 1.0, v, w);
  EXPECT_EQ(v.norm(), 0.0);
}

/// Median distance between the commanded tool position and the target's, the target sampled every cycle
/// moving at 5 cm/s along x in free space above the start, its velocity given as the node gives it.
double medianLag(double target_lead) {
  const LoadedScene f = loadScene("ur10e_box");
  ControllerConfig config = f.scene.config;
  config.target_lead = target_lead;
  Workspace ws(f.model);
  StepInput input;
  StepOutput output;
  input.q = defaultPosture(f.model);
  input.qd = SceneVector::Zero(f.model.total_dof);
  sceneMinimumDistance(f.model, ws, input.q, 0.0);
  const Eigen::Isometry3d X_ST0 = ws.kinematics[0].X_ST;
  const double dt = config.loopPeriod();
  const Eigen::Vector3d v_S(0.05, 0.0, 0.0);
  std::vector<double> lag;
  for (int k = 0; k < 300; ++k) {
    const double t = k * dt;
    ChainTarget& target = input.targets[0];
    target.valid = true;
    target.X_ST = X_ST0;
    target.X_ST.translation() += Eigen::Vector3d(0.0, 0.0, 0.05) + std::min(t, 2.0) * v_S;
    target.v_S = t < 2.0 ? v_S : Eigen::Vector3d::Zero();
    EXPECT_EQ(step(f.model, config, ws, input, output), StepStatus::kOk);
    input.q = output.q_command;
    input.qd = output.qd_command;
    // The command is for the end of this cycle; the target it should match then is the one of the next.
    if (t > 1.0 && t < 1.9) {
      const Eigen::Vector3d p_next = X_ST0.translation() + Eigen::Vector3d(0.0, 0.0, 0.05) + (t + dt) * v_S;
      lag.push_back((output.X_ST_command[0].translation() - p_next).norm());
    }
  }
  std::sort(lag.begin(), lag.end());
  return lag[lag.size() / 2];
}

TEST(TargetMotion, TheLeadMovesTheCommandOnAlongARamp) {
  // On a ramp, CLIK without a velocity trails its aim by a steady error (speed / K, less what the optimal
  // controller's overshoot of the CLIK velocity takes back); the lead moves the aim, and so the command, on by
  // lead x speed: 0.4 mm at 5 cm/s and 8 ms.
  const double without = medianLag(0.0);
  const double with_lead = medianLag(0.008);
  EXPECT_GT(without, 5e-4);
  EXPECT_NEAR(without - with_lead, 0.008 * 0.05, 0.05e-3) << "without " << without << " m, with " << with_lead;
}

}  // namespace
}  // namespace cdik::core
