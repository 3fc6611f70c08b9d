#pragma once
// The immutable description of a scene: serial chains (robots), their collision bodies, the obstacles and
// the collision pairs. Built once at start-up (scene_builder.hpp); the loop only reads it.
//
// Notation (Drake's monograms): X_AB is the pose of frame B in frame A; p_AoBo_A the position of B's origin
// from A's origin expressed in A. Frames: S scene (world), B a chain's base, L a link, J a joint frame,
// G a collision geometry, T a chain's tool frame. Units: m, rad, kg, s.

#include <fcl/geometry/collision_geometry.h>
#include <Eigen/Geometry>

#include <memory>
#include <string>
#include <vector>

#include "cdik/core/bounding_capsule.hpp"
#include "cdik/core/limits.hpp"

namespace cdik::core {

enum class JointType { kRevolute, kPrismatic };

/// An actuated joint. Its child link's frame is X_PJ * motion(axis_J, q) in the parent link's frame.
struct JointModel {
  std::string name;
  JointType type = JointType::kRevolute;
  Eigen::Isometry3d X_PJ = Eigen::Isometry3d::Identity();  ///< joint frame in the parent link at q = 0
  Eigen::Vector3d axis_J = Eigen::Vector3d::UnitZ();       ///< unit motion axis in the joint frame
  double position_min = 0.0;                               ///< rad (m for prismatic)
  double position_max = 0.0;                               ///< rad (m for prismatic)
  double velocity_max = 0.0;                               ///< rad/s (m/s)
  double acceleration_max = 0.0;                           ///< rad/s^2 (m/s^2)
};

/// Mass properties of a link, in the link frame.
struct LinkInertial {
  double mass = 0.0;                                   ///< kg
  Eigen::Vector3d p_LoCm_L = Eigen::Vector3d::Zero();  ///< centre of mass, m
  Eigen::Matrix3d I_Cm_L = Eigen::Matrix3d::Zero();    ///< rotational inertia about the centre of mass, kg m^2
};

/// One convex (robot) or possibly non-convex (obstacle) shape rigidly fixed to a link or to the scene.
struct CollisionBody {
  std::string name;                                        ///< "<chain>/<link>[/<n>]" or the obstacle's name
  int chain = -1;                                          ///< owning chain, -1 for a scene obstacle
  int link = 0;                                            ///< link index in the chain (0 is the base link)
  Eigen::Isometry3d X_LG = Eigen::Isometry3d::Identity();  ///< geometry in its link (in S for obstacles)
  std::shared_ptr<const fcl::CollisionGeometryd> geometry;
  Eigen::Vector3d p_GoCenter_G = Eigen::Vector3d::Zero();  ///< centre of a sphere enclosing the geometry
  double bounding_radius = 0.0;                            ///< radius of that sphere, m
  Capsule capsule;                                         ///< a tighter enclosing capsule (broadphase)
  bool attached = false;  ///< an attached shape or slot (gripper, grasped part): flat faces, manifold contacts
};

/// A serial chain from its base link to its tool frame. Link i+1 is the child of joint i; link 0 is the base.
struct ChainModel {
  std::string name;
  Eigen::Isometry3d X_SB = Eigen::Isometry3d::Identity();  ///< the base link in the scene
  std::vector<JointModel> joints;
  std::vector<std::string> link_names;                     ///< joints.size() + 1 entries
  std::vector<LinkInertial> inertials;                     ///< joints.size() + 1 entries (index 0 unused)
  Eigen::Isometry3d X_LT = Eigen::Isometry3d::Identity();  ///< the tool in the last link
  std::string tool_frame_name;
  ChainVector default_posture;  ///< q~ of eq. (7)
  int dof_offset = 0;           ///< first index of this chain in a SceneVector

  int dof() const { return static_cast<int>(joints.size()); }
};

enum class PairKind { kObstacle, kSelf };

/// A pair whose distance the loop watches. `a` is always a robot body; `b` a robot body or an obstacle.
struct CollisionPair {
  int body_a = -1;  ///< index into SceneModel::robot_bodies
  int body_b = -1;  ///< index into robot_bodies (kSelf) or obstacles (kObstacle)
  PairKind kind = PairKind::kObstacle;
};

/// The whole scene. Immutable once built; share it by const reference.
struct SceneModel {
  std::vector<ChainModel> chains;
  std::vector<CollisionBody> robot_bodies;  ///< every link body of every chain
  std::vector<CollisionBody> obstacles;     ///< static scene obstacles (X_LG is X_SG)
  std::vector<CollisionPair> pairs;         ///< robot-obstacle pairs first, then robot-robot pairs
  int total_dof = 0;

  const ChainModel* findChain(const std::string& name) const {
    for (const ChainModel& chain : chains) {
      if (chain.name == name) return &chain;
    }
    return nullptr;
  }
};

}  // namespace cdik::core
