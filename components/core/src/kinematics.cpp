#include "cdik/core/kinematics.hpp"

#include <algorithm>
#include <cmath>
#include <random>

namespace cdik::core {

void forwardKinematics(const ChainModel& chain, const double* q, ChainKinematics& kinematics) {
  const int n = chain.dof();
  kinematics.X_SL[0] = chain.X_SB;
  for (int i = 0; i < n; ++i) {
    const JointModel& joint = chain.joints[static_cast<std::size_t>(i)];
    const Eigen::Isometry3d X_SJ = kinematics.X_SL[static_cast<std::size_t>(i)] * joint.X_PJ;
    kinematics.axis_S[static_cast<std::size_t>(i)] = X_SJ.linear() * joint.axis_J;
    kinematics.p_SoJo_S[static_cast<std::size_t>(i)] = X_SJ.translation();
    Eigen::Isometry3d X_JL = Eigen::Isometry3d::Identity();
    if (joint.type == JointType::kRevolute) {
      X_JL.linear() = Eigen::AngleAxisd(q[i], joint.axis_J).toRotationMatrix();
    } else {
      X_JL.translation() = q[i] * joint.axis_J;
    }
    kinematics.X_SL[static_cast<std::size_t>(i) + 1] = X_SJ * X_JL;
  }
  kinematics.X_ST = kinematics.X_SL[static_cast<std::size_t>(n)] * chain.X_LT;
}

ChainReach chainReach(const ChainModel& chain, int samples) {
  ChainReach reach;
  const int n = chain.dof();
  if (n == 0) return reach;
  reach.p_SoJ0_S = chain.X_SB * chain.joints[0].X_PJ.translation();
  // Link i+1's origin is joint i's origin moved along its axis (prismatic) or not at all (revolute).
  for (int i = 0; i < n; ++i) {
    const JointModel& joint = chain.joints[static_cast<std::size_t>(i)];
    if (joint.type == JointType::kPrismatic) {
      reach.bound += std::max(std::abs(joint.position_min), std::abs(joint.position_max)) * joint.axis_J.norm();
    }
    if (i + 1 < n) reach.bound += chain.joints[static_cast<std::size_t>(i) + 1].X_PJ.translation().norm();
  }
  reach.bound += chain.X_LT.translation().norm();
  // The largest distance actually reached, from random postures (a fixed generator: the same model always gives
  // the same figure). Joints with infinite limits are sampled over one turn.
  std::mt19937 generator(7);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  ChainKinematics kinematics;
  std::array<double, kMaxJointsPerChain> q{};
  double farthest = 0.0;
  for (int sample = 0; sample < samples; ++sample) {
    for (int i = 0; i < n; ++i) {
      const JointModel& joint = chain.joints[static_cast<std::size_t>(i)];
      const double low = std::isfinite(joint.position_min) ? joint.position_min : -M_PI;
      const double high = std::isfinite(joint.position_max) ? joint.position_max : M_PI;
      q[static_cast<std::size_t>(i)] = low + (high - low) * unit(generator);
    }
    forwardKinematics(chain, q.data(), kinematics);
    farthest = std::max(farthest, (kinematics.X_ST.translation() - reach.p_SoJ0_S).norm());
  }
  reach.safe = samples > 0 ? ChainReach::kSafeReachFraction * farthest : reach.bound;
  return reach;
}

void pointJacobian(const ChainModel& chain, const ChainKinematics& kinematics, int link, const Eigen::Vector3d& p_SoP_S,
                   Eigen::Matrix<double, 3, Eigen::Dynamic, 0, 3, kMaxJointsPerChain>& Jv) {
  const int n = chain.dof();
  Jv.setZero(3, n);
  // Joint i moves link i+1 and everything after it, so link `link` is moved by joints 0 .. link-1.
  for (int i = 0; i < link && i < n; ++i) {
    const std::size_t k = static_cast<std::size_t>(i);
    if (chain.joints[k].type == JointType::kRevolute) {
      Jv.col(i) = kinematics.axis_S[k].cross(p_SoP_S - kinematics.p_SoJo_S[k]);
    } else {
      Jv.col(i) = kinematics.axis_S[k];
    }
  }
}

void toolJacobian(const ChainModel& chain, const ChainKinematics& kinematics, ChainJacobian& J) {
  const int n = chain.dof();
  J.setZero(6, n);
  const Eigen::Vector3d p_SoTo_S = kinematics.X_ST.translation();
  for (int i = 0; i < n; ++i) {
    const std::size_t k = static_cast<std::size_t>(i);
    if (chain.joints[k].type == JointType::kRevolute) {
      J.block<3, 1>(0, i) = kinematics.axis_S[k].cross(p_SoTo_S - kinematics.p_SoJo_S[k]);
      J.block<3, 1>(3, i) = kinematics.axis_S[k];
    } else {
      J.block<3, 1>(0, i) = kinematics.axis_S[k];
    }
  }
}

void massMatrix(const ChainModel& chain, const ChainKinematics& kinematics, ChainMatrix& M) {
  const int n = chain.dof();
  M.setZero(n, n);
  Eigen::Matrix<double, 3, Eigen::Dynamic, 0, 3, kMaxJointsPerChain> Jv(3, n);
  Eigen::Matrix<double, 3, Eigen::Dynamic, 0, 3, kMaxJointsPerChain> Jw(3, n);
  for (int link = 1; link <= n; ++link) {
    const LinkInertial& inertial = chain.inertials[static_cast<std::size_t>(link)];
    if (inertial.mass <= 0.0) continue;
    const Eigen::Isometry3d& X_SL = kinematics.X_SL[static_cast<std::size_t>(link)];
    const Eigen::Vector3d p_SoCm_S = X_SL * inertial.p_LoCm_L;
    pointJacobian(chain, kinematics, link, p_SoCm_S, Jv);
    Jw.setZero(3, n);
    for (int i = 0; i < link; ++i) {
      if (chain.joints[static_cast<std::size_t>(i)].type == JointType::kRevolute) {
        Jw.col(i) = kinematics.axis_S[static_cast<std::size_t>(i)];
      }
    }
    const Eigen::Matrix3d I_Cm_S = X_SL.linear() * inertial.I_Cm_L * X_SL.linear().transpose();
    M.noalias() += inertial.mass * Jv.transpose() * Jv;
    M.noalias() += Jw.transpose() * I_Cm_S * Jw;
  }
}

Eigen::Vector3d rotationLog(const Eigen::Matrix3d& R) {
  Eigen::Quaterniond quaternion(R);
  if (quaternion.w() < 0.0) quaternion.coeffs() = -quaternion.coeffs();  // shortest rotation
  const Eigen::Vector3d v = quaternion.vec();
  const double sin_half = v.norm();
  if (sin_half < 1e-12) return 2.0 * v;  // first order: angle ~ 2 sin(angle/2)
  const double angle = 2.0 * std::atan2(sin_half, quaternion.w());
  return v * (angle / sin_half);
}

}  // namespace cdik::core
