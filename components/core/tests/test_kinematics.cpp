// Forward kinematics against the UR DH closed form, Jacobians against finite differences, and the
// joint-space inertia against the kinetic energy of the links.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "cdik/core/kinematics.hpp"
#include "support/test_scenes.hpp"

namespace cdik::core {
namespace {

struct DhParameters {
  double d[6];
  double a[6];
};

// The published DH parameters (Universal Robots), alpha = (pi/2, 0, 0, pi/2, -pi/2, 0).
const DhParameters kUr10eDh{{0.1807, 0, 0, 0.17415, 0.11985, 0.11655}, {0, -0.6127, -0.57155, 0, 0, 0}};
const DhParameters kUr5Dh{{0.089159, 0, 0, 0.10915, 0.09465, 0.0823}, {0, -0.425, -0.39225, 0, 0, 0}};

/// The flange in the DH base frame: prod_i Rz(q_i) Tz(d_i) Tx(a_i) Rx(alpha_i).
Eigen::Isometry3d dhForwardKinematics(const DhParameters& dh, const double* q) {
  const double alpha[6] = {M_PI / 2, 0, 0, M_PI / 2, -M_PI / 2, 0};
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  for (int i = 0; i < 6; ++i) {
    X = X * Eigen::AngleAxisd(q[i], Eigen::Vector3d::UnitZ()) * Eigen::Translation3d(dh.a[i], 0, dh.d[i]) *
        Eigen::AngleAxisd(alpha[i], Eigen::Vector3d::UnitX());
  }
  return X;
}

std::vector<double> randomConfiguration(std::mt19937& rng, int n) {
  std::uniform_real_distribution<double> angle(-M_PI, M_PI);
  std::vector<double> q(static_cast<std::size_t>(n));
  for (double& value : q) value = angle(rng);
  return q;
}

class UrKinematics : public ::testing::TestWithParam<std::string> {};

TEST_P(UrKinematics, ToolFrameMatchesDhClosedForm) {
  const SceneModel scene = testing::kinematicScene(GetParam());
  const ChainModel& chain = scene.chains.at(0);
  ASSERT_EQ(chain.dof(), 6);
  const DhParameters& dh = GetParam() == "ur10e" ? kUr10eDh : kUr5Dh;
  // ur_description's DH base frame `base` is base_link turned by pi about z; the DH flange is tool0.
  const Eigen::Isometry3d X_BaseLinkDhBase(Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitZ()));
  std::mt19937 rng(7);
  ChainKinematics kinematics;
  for (int trial = 0; trial < 200; ++trial) {
    const std::vector<double> q = randomConfiguration(rng, 6);
    forwardKinematics(chain, q.data(), kinematics);
    const Eigen::Isometry3d expected = X_BaseLinkDhBase * dhForwardKinematics(dh, q.data());
    EXPECT_LT((kinematics.X_ST.translation() - expected.translation()).norm(), 1e-6) << "trial " << trial;
    EXPECT_LT((kinematics.X_ST.linear() - expected.linear()).norm(), 1e-6) << "trial " << trial;
  }
}

TEST_P(UrKinematics, ToolJacobianMatchesFiniteDifferences) {
  const SceneModel scene = testing::kinematicScene(GetParam());
  const ChainModel& chain = scene.chains.at(0);
  std::mt19937 rng(11);
  ChainKinematics kinematics, perturbed;
  ChainJacobian J;
  const double h = 1e-7;
  for (int trial = 0; trial < 50; ++trial) {
    std::vector<double> q = randomConfiguration(rng, 6);
    forwardKinematics(chain, q.data(), kinematics);
    toolJacobian(chain, kinematics, J);
    for (int i = 0; i < 6; ++i) {
      std::vector<double> q_plus = q;
      q_plus[static_cast<std::size_t>(i)] += h;
      forwardKinematics(chain, q_plus.data(), perturbed);
      const Eigen::Vector3d v = (perturbed.X_ST.translation() - kinematics.X_ST.translation()) / h;
      const Eigen::Vector3d w = rotationLog(perturbed.X_ST.linear() * kinematics.X_ST.linear().transpose()) / h;
      EXPECT_LT((J.block<3, 1>(0, i) - v).norm(), 1e-5) << "joint " << i;
      EXPECT_LT((J.block<3, 1>(3, i) - w).norm(), 1e-5) << "joint " << i;
    }
  }
}

TEST_P(UrKinematics, PointJacobianMatchesFiniteDifferences) {
  const SceneModel scene = testing::kinematicScene(GetParam());
  const ChainModel& chain = scene.chains.at(0);
  std::mt19937 rng(13);
  ChainKinematics kinematics, perturbed;
  Eigen::Matrix<double, 3, Eigen::Dynamic, 0, 3, kMaxJointsPerChain> Jv;
  const double h = 1e-7;
  const Eigen::Vector3d p_LoP_L(0.03, -0.02, 0.05);
  for (int link = 1; link <= 6; ++link) {
    std::vector<double> q = randomConfiguration(rng, 6);
    forwardKinematics(chain, q.data(), kinematics);
    const Eigen::Vector3d p_S = kinematics.X_SL[static_cast<std::size_t>(link)] * p_LoP_L;
    pointJacobian(chain, kinematics, link, p_S, Jv);
    for (int i = 0; i < 6; ++i) {
      std::vector<double> q_plus = q;
      q_plus[static_cast<std::size_t>(i)] += h;
      forwardKinematics(chain, q_plus.data(), perturbed);
      const Eigen::Vector3d v = (perturbed.X_SL[static_cast<std::size_t>(link)] * p_LoP_L - p_S) / h;
      EXPECT_LT((Jv.col(i) - v).norm(), 1e-5) << "link " << link << " joint " << i;
    }
  }
}

TEST_P(UrKinematics, InertiaIsSymmetricPositiveDefiniteAndMatchesKineticEnergy) {
  const SceneModel scene = testing::kinematicScene(GetParam());
  const ChainModel& chain = scene.chains.at(0);
  std::mt19937 rng(17);
  std::normal_distribution<double> velocity(0.0, 1.0);
  ChainKinematics kinematics, later;
  ChainMatrix M;
  for (int trial = 0; trial < 20; ++trial) {
    std::vector<double> q = randomConfiguration(rng, 6);
    forwardKinematics(chain, q.data(), kinematics);
    massMatrix(chain, kinematics, M);
    EXPECT_LT((M - M.transpose()).norm(), 1e-12);
    Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eigen(Eigen::MatrixXd(M), Eigen::EigenvaluesOnly);
    EXPECT_GT(eigen.eigenvalues().minCoeff(), 0.0);
    // Kinetic energy from finite-differenced link motion must equal 1/2 qd^T M qd.
    Eigen::VectorXd qd(6);
    for (int i = 0; i < 6; ++i) qd[i] = velocity(rng);
    const double h = 1e-7;
    std::vector<double> q_later = q;
    for (int i = 0; i < 6; ++i) q_later[static_cast<std::size_t>(i)] += h * qd[i];
    forwardKinematics(chain, q_later.data(), later);
    double energy = 0.0;
    for (int link = 1; link <= 6; ++link) {
      const LinkInertial& inertial = chain.inertials[static_cast<std::size_t>(link)];
      const auto& X0 = kinematics.X_SL[static_cast<std::size_t>(link)];
      const auto& X1 = later.X_SL[static_cast<std::size_t>(link)];
      const Eigen::Vector3d v = (X1 * inertial.p_LoCm_L - X0 * inertial.p_LoCm_L) / h;
      const Eigen::Vector3d w = rotationLog(X1.linear() * X0.linear().transpose()) / h;
      const Eigen::Matrix3d I_S = X0.linear() * inertial.I_Cm_L * X0.linear().transpose();
      energy += 0.5 * inertial.mass * v.squaredNorm() + 0.5 * w.dot(I_S * w);
    }
    const double expected = 0.5 * qd.dot(Eigen::MatrixXd(M) * qd);
    EXPECT_NEAR(energy, expected, 1e-4 * std::max(1.0, expected));
  }
}

INSTANTIATE_TEST_SUITE_P(Robots, UrKinematics, ::testing::Values("ur10e", "ur5"));

TEST(RotationLog, InvertsAngleAxis) {
  std::mt19937 rng(19);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  for (int trial = 0; trial < 100; ++trial) {
    const Eigen::Vector3d axis = Eigen::Vector3d(unit(rng), unit(rng), unit(rng)).normalized();
    const double angle = 3.1 * std::abs(unit(rng));
    const Eigen::Vector3d log = rotationLog(Eigen::AngleAxisd(angle, axis).toRotationMatrix());
    EXPECT_LT((log - angle * axis).norm(), 1e-9);
  }
  EXPECT_LT(rotationLog(Eigen::Matrix3d::Identity()).norm(), 1e-15);
}

}  // namespace
}  // namespace cdik::core
