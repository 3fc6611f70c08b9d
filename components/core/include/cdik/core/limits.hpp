#pragma once
// Compile-time capacities of the real-time loop. Every buffer the loop touches is sized from these,
// so that nothing is allocated after construction. Raising them costs memory, not time.

#include <Eigen/Core>

namespace cdik::core {

inline constexpr int kMaxChains = 4;           ///< serial chains in one scene (a bimanual platform is 2)
inline constexpr int kMaxJointsPerChain = 12;  ///< actuated joints of one chain
inline constexpr int kMaxDof = 24;             ///< actuated joints of the whole scene
inline constexpr int kMaxContacts = 96;        ///< contacts (pairs within clearance + margin) in one cycle
/// Rows of the constrained dynamics: the contacts.
/// Rows of one LCP: the contacts, and in the command's projection also the rows of the joints whose velocity box
/// binds (at most one per side of a joint).
inline constexpr int kMaxConstraintRows = kMaxContacts + kMaxDof;  // a DelassusMatrix within Eigen's stack limit

/// Joint-space vector of the whole scene (all chains stacked in chain order): rad or m per joint.
using SceneVector = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kMaxDof, 1>;
/// Joint-space vector of one chain.
using ChainVector = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kMaxJointsPerChain, 1>;
/// 6 x n Jacobian of one chain (rows: linear then angular, in the scene frame).
using ChainJacobian = Eigen::Matrix<double, 6, Eigen::Dynamic, 0, 6, kMaxJointsPerChain>;
/// n x n matrix of one chain (inertia, metric).
using ChainMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, kMaxJointsPerChain, kMaxJointsPerChain>;
/// s x N constraint Jacobian (contact rows over the scene's joints).
using ContactJacobian =
    Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor, kMaxConstraintRows, kMaxDof>;
/// N x s matrix (W^-1 J_N^T).
using SceneByContact = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, kMaxDof, kMaxConstraintRows>;
/// s x s Delassus matrix.
using DelassusMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, kMaxConstraintRows, kMaxConstraintRows>;
/// s-vector over the constraint rows.
using ContactVector = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kMaxConstraintRows, 1>;

}  // namespace cdik::core
