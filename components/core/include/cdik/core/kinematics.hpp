#pragma once
// Forward kinematics, Jacobians and the joint-space inertia of one serial chain. Allocation-free:
// every output is a preallocated buffer of the caller's.

#include <Eigen/Geometry>

#include <array>

#include "cdik/core/limits.hpp"
#include "cdik/core/scene_model.hpp"

namespace cdik::core {

/// Frames of one chain at one configuration, all in the scene frame S.
struct ChainKinematics {
  std::array<Eigen::Isometry3d, kMaxJointsPerChain + 1> X_SL;  ///< link i in S (0: base link)
  std::array<Eigen::Vector3d, kMaxJointsPerChain> axis_S;      ///< joint i's unit axis in S
  std::array<Eigen::Vector3d, kMaxJointsPerChain> p_SoJo_S;    ///< joint i's origin in S
  Eigen::Isometry3d X_ST = Eigen::Isometry3d::Identity();      ///< the tool in S
};

/// Fills `kinematics` for the chain at joint positions q (chain.dof() entries).
void forwardKinematics(const ChainModel& chain, const double* q, ChainKinematics& kinematics);

/// 3 x n Jacobian of the velocity of point p (in S, fixed to link `link`): columns of joints after the link are 0.
void pointJacobian(const ChainModel& chain, const ChainKinematics& kinematics, int link, const Eigen::Vector3d& p_SoP_S,
                   Eigen::Matrix<double, 3, Eigen::Dynamic, 0, 3, kMaxJointsPerChain>& Jv);

/// 6 x n geometric Jacobian of the tool frame (rows: linear velocity of its origin, angular velocity; in S).
void toolJacobian(const ChainModel& chain, const ChainKinematics& kinematics, ChainJacobian& J);

/// n x n joint-space inertia M(q) = sum over links of m Jv^T Jv + Jw^T I Jw (symmetric positive semi-definite).
void massMatrix(const ChainModel& chain, const ChainKinematics& kinematics, ChainMatrix& M);

/// How far the tool origin can be from the chain's first joint origin (fixed in S: its parent is the base), at
/// any joint positions within the limits: the sum of the distances between consecutive joint origins and from
/// the last one to the tool (constant for revolute joints; a prismatic joint adds its longest stroke). An upper
/// bound, m: a target farther than this from p_SoJ0_S cannot be reached.
/// `safe` is where CLIK stops a target beyond it (motion_core.cpp): kSafeReachFraction of the largest distance
/// found over `samples` random joint positions within the limits (deterministic), so that an unreachable target
/// never drives the chain into the stretched, singular posture where damped least squares lets joints whip.
struct ChainReach {
  static constexpr double kSafeReachFraction = 0.97;
  Eigen::Vector3d p_SoJ0_S = Eigen::Vector3d::Zero();
  double bound = 0.0;  ///< m
  double safe = 0.0;   ///< m
};
ChainReach chainReach(const ChainModel& chain, int samples = 4000);

/// Rotation vector (axis * angle, |angle| <= pi) of R: the quaternion log used for orientation errors.
Eigen::Vector3d rotationLog(const Eigen::Matrix3d& R);

}  // namespace cdik::core
