// The embedded UR10e and UR5 descriptions: the URDF parses (urdfdom) with the kinematic tree, limits and
// inertials of UR's parameters, its forward kinematics equals UR's DH model, every link mesh is convex and
// sits on its joint axes, wrist3's outer face is the flange plane, and (with ../shared) each embedded mesh
// contains UR's collision mesh within 5 mm without being grossly larger.

#include <gtest/gtest.h>

#include <urdf_parser/urdf_parser.h>
#include <Eigen/Geometry>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <map>
#include <memory>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include "cdik/core/convex_hull.hpp"
#include "cdik/core/embedded_description.hpp"
#include "cdik/core/fcl_shapes.hpp"
#include "cdik/core/mesh_io.hpp"

namespace cdik::core {
namespace {

constexpr double kPi = 3.14159265358979323846;
const char* const kUrPrefixFormat = "package://ur_description/meshes/";
const char* const kOwnPrefixFormat = "package://cdik_description/meshes/";

std::string urDescriptionDir() {
  const char* from_environment = std::getenv("CDIK_SHARED_DIR");
  const std::string shared = from_environment != nullptr ? from_environment : CDIK_SHARED_DIR;
  const std::string dir = shared + "/data/ur_description";
  return std::filesystem::is_directory(dir) ? dir : std::string();
}

std::string urMeshPrefix(const std::string& robot) {
  return std::string(kUrPrefixFormat) + robot + "/collision/";
}
std::string ownMeshPrefix(const std::string& robot) {
  return std::string(kOwnPrefixFormat) + robot + "/collision/";
}

Eigen::Isometry3d toIsometry(const urdf::Pose& pose) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() =
      Eigen::Quaterniond(pose.rotation.w, pose.rotation.x, pose.rotation.y, pose.rotation.z).toRotationMatrix();
  X.translation() = Eigen::Vector3d(pose.position.x, pose.position.y, pose.position.z);
  return X;
}

Eigen::Matrix3d rpy(double roll, double pitch, double yaw) {
  return (Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()) *
          Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX()))
      .toRotationMatrix();
}

urdf::ModelInterfaceSharedPtr parse(const std::string& robot, const std::string& prefix) {
  const urdf::ModelInterfaceSharedPtr model = urdf::parseURDF(embeddedRobotUrdf(robot, prefix));
  if (!model) ADD_FAILURE() << "urdf::parseURDF rejected the " << robot << " URDF";
  return model;
}

// Pose of `frame` in `root` with the revolute joints at `q` (by joint name), walking parent joints upward.
Eigen::Isometry3d framePose(const urdf::ModelInterface& model, const std::string& root, const std::string& frame,
                            const std::map<std::string, double>& q) {
  Eigen::Isometry3d X_RootF = Eigen::Isometry3d::Identity();
  std::string link = frame;
  while (link != root) {
    const urdf::LinkConstSharedPtr child = model.getLink(link);
    if (!child || !child->parent_joint) throw std::runtime_error(frame + " is not below " + root);
    const urdf::Joint& joint = *child->parent_joint;
    Eigen::Isometry3d X_PC = toIsometry(joint.parent_to_joint_origin_transform);
    if (joint.type == urdf::Joint::REVOLUTE) {
      const auto it = q.find(joint.name);
      const double angle = it == q.end() ? 0.0 : it->second;
      X_PC = X_PC * Eigen::AngleAxisd(angle, Eigen::Vector3d(joint.axis.x, joint.axis.y, joint.axis.z));
    }
    X_RootF = X_PC * X_RootF;
    link = joint.parent_link_name;
  }
  return X_RootF;
}

struct ExpectedJoint {
  const char* name;
  double limit;     // rad, symmetric
  double velocity;  // rad/s
  double effort;    // N m
};

std::vector<ExpectedJoint> expectedJoints(const std::string& robot) {
  const double degree = kPi / 180.0;
  if (robot == "ur10e") {
    return {{"shoulder_pan_joint", 2 * kPi, 120 * degree, 330},
            {"shoulder_lift_joint", 2 * kPi, 120 * degree, 330},
            {"elbow_joint", kPi, 180 * degree, 150},
            {"wrist_1_joint", 2 * kPi, 180 * degree, 54},
            {"wrist_2_joint", 2 * kPi, 180 * degree, 54},
            {"wrist_3_joint", 2 * kPi, 180 * degree, 54}};
  }
  return {{"shoulder_pan_joint", 2 * kPi, 180 * degree, 150},
          {"shoulder_lift_joint", 2 * kPi, 180 * degree, 150},
          {"elbow_joint", kPi, 180 * degree, 150},
          {"wrist_1_joint", 2 * kPi, 180 * degree, 28},
          {"wrist_2_joint", 2 * kPi, 180 * degree, 28},
          {"wrist_3_joint", 2 * kPi, 180 * degree, 28}};
}

// UR's DH parameters (FACTS.md): d1, a2, a3, d4, d5, d6.
std::array<double, 6> dhParameters(const std::string& robot) {
  if (robot == "ur10e") return {0.1807, -0.6127, -0.57155, 0.17415, 0.11985, 0.11655};
  return {0.089159, -0.425, -0.39225, 0.10915, 0.09465, 0.0823};
}

// Standard DH forward kinematics of a UR arm: the flange (tool0) in the controller's base frame (`base`).
Eigen::Isometry3d dhForwardKinematics(const std::string& robot, const std::array<double, 6>& q) {
  const auto [d1, a2, a3, d4, d5, d6] = dhParameters(robot);
  const std::array<double, 6> d = {d1, 0, 0, d4, d5, d6};
  const std::array<double, 6> a = {0, a2, a3, 0, 0, 0};
  const std::array<double, 6> alpha = {kPi / 2, 0, 0, kPi / 2, -kPi / 2, 0};
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  for (int i = 0; i < 6; ++i) {
    X = X * Eigen::AngleAxisd(q[i], Eigen::Vector3d::UnitZ()) * Eigen::Translation3d(a[i], 0, d[i]) *
        Eigen::AngleAxisd(alpha[i], Eigen::Vector3d::UnitX());
  }
  return X;
}

const std::map<std::string, std::string> kLinkOfMesh = {{"base", "base_link_inertia"},  {"shoulder", "shoulder_link"},
                                                        {"upperarm", "upper_arm_link"}, {"forearm", "forearm_link"},
                                                        {"wrist1", "wrist_1_link"},     {"wrist2", "wrist_2_link"},
                                                        {"wrist3", "wrist_3_link"}};

// X_LM of `mesh` as the URDF places it.
Eigen::Isometry3d collisionOrigin(const urdf::ModelInterface& model, const std::string& mesh) {
  const urdf::LinkConstSharedPtr link = model.getLink(kLinkOfMesh.at(mesh));
  if (!link || !link->collision) throw std::runtime_error("no collision for " + mesh);
  return toIsometry(link->collision->origin);
}

std::vector<Eigen::Vector3d> transformed(const Eigen::Isometry3d& X_AB, const std::vector<Eigen::Vector3d>& p_B) {
  std::vector<Eigen::Vector3d> p_A;
  p_A.reserve(p_B.size());
  for (const auto& p : p_B) p_A.push_back(X_AB * p);
  return p_A;
}

double volume(const ConvexHull& hull) {
  double six_volume = 0.0;
  for (const auto& t : hull.triangles) {
    six_volume += hull.vertices[t[0]].dot(hull.vertices[t[1]].cross(hull.vertices[t[2]]));
  }
  return six_volume / 6.0;
}

// Does the line through p_LoAo_L along axis_L cross the hull? (Its deepest sample point is inside.)
bool axisCrossesHull(const ConvexHull& hull_L, const Eigen::Vector3d& p_LoAo_L, const Eigen::Vector3d& axis_L) {
  double deepest = 1.0;
  for (int i = -400; i <= 400; ++i)
    deepest = std::min(deepest, hullPlaneDistance(hull_L, p_LoAo_L + 1e-3 * i * axis_L));
  return deepest < -0.01;  // at least 1 cm deep inside
}

TEST(EmbeddedDescription, Names) {
  EXPECT_EQ(embeddedRobotNames(), (std::vector<std::string>{"ur10e", "ur5"}));
  EXPECT_EQ(embeddedLinkMeshNames().size(), 7u);
  EXPECT_THROW(embeddedRobotUrdf("ur3", ""), std::invalid_argument);
  EXPECT_THROW(embeddedLinkMesh("ur10e", "gripper"), std::invalid_argument);
  EXPECT_THROW(embeddedLinkMesh("ur7", "base"), std::invalid_argument);
}

TEST(EmbeddedDescription, UrdfHasSixRevoluteJointsWithUrLimits) {
  for (const auto& robot : embeddedRobotNames()) {
    SCOPED_TRACE(robot);
    const auto model = parse(robot, ownMeshPrefix(robot));
    ASSERT_TRUE(model);
    EXPECT_EQ(model->getName(), robot);
    EXPECT_EQ(model->getRoot()->name, "base_link");
    int revolute = 0;
    for (const auto& [name, joint] : model->joints_) {
      if (joint->type == urdf::Joint::REVOLUTE) {
        ++revolute;
      } else {
        EXPECT_EQ(joint->type, urdf::Joint::FIXED) << name;
      }
    }
    EXPECT_EQ(revolute, 6);
    for (const auto& expected : expectedJoints(robot)) {
      const urdf::JointConstSharedPtr joint = model->getJoint(expected.name);
      ASSERT_TRUE(joint) << expected.name;
      EXPECT_EQ(joint->type, urdf::Joint::REVOLUTE);
      ASSERT_TRUE(joint->limits);
      EXPECT_NEAR(joint->limits->lower, -expected.limit, 1e-12) << expected.name;
      EXPECT_NEAR(joint->limits->upper, expected.limit, 1e-12) << expected.name;
      EXPECT_NEAR(joint->limits->velocity, expected.velocity, 1e-12) << expected.name;
      EXPECT_NEAR(joint->limits->effort, expected.effort, 1e-12) << expected.name;
      EXPECT_EQ(Eigen::Vector3d(joint->axis.x, joint->axis.y, joint->axis.z), Eigen::Vector3d::UnitZ());
    }
    for (const char* frame : {"flange", "tool0", "base", "ft_frame"}) EXPECT_TRUE(model->getLink(frame)) << frame;
    EXPECT_EQ(model->getLink("tool0")->parent_joint->parent_link_name, "flange");
    EXPECT_EQ(model->getLink("flange")->parent_joint->parent_link_name, "wrist_3_link");
  }
}

TEST(EmbeddedDescription, UrdfMeshesAndCollisionOriginsAreUrs) {
  for (const auto& robot : embeddedRobotNames()) {
    SCOPED_TRACE(robot);
    const auto model = parse(robot, urMeshPrefix(robot));
    ASSERT_TRUE(model);
    const bool ur10e = robot == "ur10e";
    // FACTS.md's table: shoulder_offset, elbow_offset, visual offsets of the wrists.
    const double shoulder_offset = ur10e ? 0.1762 : 0.13585;
    const double elbow_offset = ur10e ? 0.0393 : 0.0165;
    const std::map<std::string, std::pair<Eigen::Vector3d, Eigen::Matrix3d>> expected = {
        {"base", {Eigen::Vector3d::Zero(), rpy(0, 0, kPi)}},
        {"shoulder", {Eigen::Vector3d::Zero(), rpy(0, 0, kPi)}},
        {"upperarm", {Eigen::Vector3d(0, 0, shoulder_offset), rpy(kPi / 2, 0, -kPi / 2)}},
        {"forearm", {Eigen::Vector3d(0, 0, elbow_offset), rpy(kPi / 2, 0, -kPi / 2)}},
        {"wrist1", {Eigen::Vector3d(0, 0, ur10e ? -0.135 : -0.093), rpy(kPi / 2, 0, 0)}},
        {"wrist2", {Eigen::Vector3d(0, 0, ur10e ? -0.12 : -0.095), rpy(0, 0, 0)}},
        {"wrist3", {Eigen::Vector3d(0, 0, ur10e ? -0.1168 : -0.0818), rpy(kPi / 2, 0, 0)}}};
    for (const auto& [mesh, origin] : expected) {
      const urdf::LinkConstSharedPtr link = model->getLink(kLinkOfMesh.at(mesh));
      ASSERT_TRUE(link && link->collision && link->collision->geometry) << mesh;
      ASSERT_EQ(link->collision->geometry->type, urdf::Geometry::MESH);
      const auto& geometry = static_cast<const urdf::Mesh&>(*link->collision->geometry);
      EXPECT_EQ(geometry.filename, urMeshPrefix(robot) + mesh + ".stl");
      const Eigen::Isometry3d X_LM = collisionOrigin(*model, mesh);
      EXPECT_LT((X_LM.translation() - origin.first).norm(), 1e-12) << mesh;
      EXPECT_LT((X_LM.linear() - origin.second).norm(), 1e-9) << mesh;
    }
    const urdf::LinkConstSharedPtr shoulder = model->getLink("shoulder_link");
    ASSERT_TRUE(shoulder->inertial);
    EXPECT_DOUBLE_EQ(shoulder->inertial->mass, ur10e ? 7.369 : 3.7);
    double total_mass = 0.0;
    for (const auto& [name, link] : model->links_) {
      if (link->inertial) total_mass += link->inertial->mass;
    }
    EXPECT_NEAR(
        total_mass,
        ur10e ? 4.0 + 7.369 + 13.051 + 3.989 + 2.1 + 1.98 + 0.615 : 4.0 + 3.7 + 8.393 + 2.33 + 1.219 + 1.219 + 0.1879,
        1e-9);
    // The UR10e's shoulder inertia frame is turned by roll pi/2 (physical_parameters rotation.shoulder).
    if (ur10e) {
      EXPECT_LT((toIsometry(shoulder->inertial->origin).linear() - rpy(1.570796326794897, 0, 0)).norm(), 1e-12);
      EXPECT_DOUBLE_EQ(shoulder->inertial->ixz, -0.00425);
    }
  }
}

TEST(EmbeddedDescription, ForwardKinematicsEqualsUrDh) {
  std::mt19937 random(5);
  std::uniform_real_distribution<double> angle(-kPi, kPi);
  const std::vector<std::string> joints = {"shoulder_pan_joint", "shoulder_lift_joint", "elbow_joint",
                                           "wrist_1_joint",      "wrist_2_joint",       "wrist_3_joint"};
  for (const auto& robot : embeddedRobotNames()) {
    SCOPED_TRACE(robot);
    const auto model = parse(robot, ownMeshPrefix(robot));
    ASSERT_TRUE(model);
    for (int trial = 0; trial < 20; ++trial) {
      std::array<double, 6> q{};
      std::map<std::string, double> q_by_name;
      for (int i = 0; i < 6; ++i) {
        q[i] = trial == 0 ? 0.0 : angle(random);
        q_by_name[joints[i]] = q[i];
      }
      const Eigen::Isometry3d X_base_tool0 =
          framePose(*model, "base_link", "base", {}).inverse() * framePose(*model, "base_link", "tool0", q_by_name);
      const Eigen::Isometry3d X_dh = dhForwardKinematics(robot, q);
      EXPECT_LT((X_base_tool0.translation() - X_dh.translation()).norm(), 1e-6) << "trial " << trial;
      EXPECT_LT((X_base_tool0.linear() - X_dh.linear()).norm(), 1e-6) << "trial " << trial;
    }
  }
}

TEST(EmbeddedDescription, LinkMeshesAreConvexAndSitOnTheirJointAxes) {
  for (const auto& robot : embeddedRobotNames()) {
    const auto model = parse(robot, ownMeshPrefix(robot));
    ASSERT_TRUE(model);
    for (const auto& mesh_name : embeddedLinkMeshNames()) {
      SCOPED_TRACE(robot + "/" + mesh_name);
      const TriangleMesh mesh = embeddedLinkMesh(robot, mesh_name);
      const ConvexHull hull_M{mesh.vertices, mesh.triangles};
      EXPECT_NO_THROW(makeFclConvex(hull_M));  // closed, outward, convex
      EXPECT_EQ(computeConvexHull(mesh.vertices).vertices.size(), mesh.vertices.size()) << "all vertices extreme";
      EXPECT_LE(mesh.vertices.size(), 64u);
      std::cout << "[ embedded ] " << robot << "/" << mesh_name << ": " << mesh.vertices.size() << " vertices, "
                << mesh.triangles.size() << " triangles\n";

      // In the link frame L, the link's own joint axis (its z axis) and its child joint's axis cross the
      // mesh.
      const std::string link_name = kLinkOfMesh.at(mesh_name);
      const ConvexHull hull_L{transformed(collisionOrigin(*model, mesh_name), mesh.vertices), mesh.triangles};
      if (mesh_name != "base") {
        EXPECT_TRUE(axisCrossesHull(hull_L, Eigen::Vector3d::Zero(), Eigen::Vector3d::UnitZ())) << "own axis";
      }
      for (const auto& [name, joint] : model->joints_) {
        if (joint->type != urdf::Joint::REVOLUTE || joint->parent_link_name != link_name) continue;
        const Eigen::Isometry3d X_LJ = toIsometry(joint->parent_to_joint_origin_transform);
        EXPECT_TRUE(axisCrossesHull(hull_L, X_LJ.translation(), X_LJ.linear().col(2))) << "axis of " << name;
      }
    }
  }
}

TEST(EmbeddedDescription, Wrist3OuterFaceIsTheFlangePlane) {
  for (const auto& robot : embeddedRobotNames()) {
    SCOPED_TRACE(robot);
    const auto model = parse(robot, ownMeshPrefix(robot));
    ASSERT_TRUE(model);
    const TriangleMesh mesh = embeddedLinkMesh(robot, "wrist3");
    const ConvexHull hull_L{transformed(collisionOrigin(*model, "wrist3"), mesh.vertices), mesh.triangles};
    // tool0 is the wrist_3_link frame turned about its z axis: same origin, same z (the flange normal).
    const Eigen::Isometry3d X_LT = framePose(*model, "wrist_3_link", "tool0", {});
    EXPECT_LT(X_LT.translation().norm(), 1e-12);
    EXPECT_LT((X_LT.linear().col(2) - Eigen::Vector3d::UnitZ()).norm(), 1e-12);
    double top = -1.0;
    for (const auto& v : hull_L.vertices) top = std::max(top, v.z());
    EXPECT_NEAR(top, 0.0, 1e-12) << "the mesh's outermost face must be the flange plane z_L = 0";
    int on_face = 0;
    for (const auto& v : hull_L.vertices) on_face += std::abs(v.z()) < 1e-12 ? 1 : 0;
    EXPECT_GE(on_face, 16) << "a whole face, not an edge or a corner, lies in the plane";
    EXPECT_NEAR(hullPlaneDistance(hull_L, X_LT.translation()), 0.0, 1e-12) << "tool0 sits on the surface";

    const std::string dir = urDescriptionDir();
    if (!dir.empty()) {
      const TriangleMesh real = loadTriangleMesh(dir + "/meshes/" + robot + "/collision/wrist3.stl");
      double real_top = -1.0;
      for (const auto& v : transformed(collisionOrigin(*model, "wrist3"), real.vertices))
        real_top = std::max(real_top, v.z());
      EXPECT_NEAR(real_top, 0.0, 2e-4) << "UR's own wrist3 ends at the flange plane too";
    }
  }
}

TEST(EmbeddedDescription, LinkMeshesContainUrMeshes) {
  const std::string dir = urDescriptionDir();
  if (dir.empty()) GTEST_SKIP() << "UR meshes not found: set CDIK_SHARED_DIR to the folder holding data/ur_description";
  for (const auto& robot : embeddedRobotNames()) {
    for (const auto& mesh_name : embeddedLinkMeshNames()) {
      SCOPED_TRACE(robot + "/" + mesh_name);
      const TriangleMesh real = loadTriangleMesh(dir + "/meshes/" + robot + "/collision/" + mesh_name + ".stl");
      const TriangleMesh own = embeddedLinkMesh(robot, mesh_name);
      const ConvexHull own_hull{own.vertices, own.triangles};
      double worst = -1.0;
      for (const auto& v : real.vertices) worst = std::max(worst, hullPlaneDistance(own_hull, v));
      EXPECT_LE(worst, 0.005) << "a vertex of UR's mesh lies " << worst * 1e3 << " mm outside";
      const double ratio = volume(own_hull) / volume(computeConvexHull(real.vertices));
      EXPECT_GE(ratio, 1.0);
      EXPECT_LE(ratio, 1.3) << "grossly larger than UR's mesh";
      std::cout << "[ embedded ] " << robot << "/" << mesh_name << ": UR vertices at most "
                << std::max(worst, 0.0) * 1e3 << " mm outside, volume " << ratio << " x UR's hull\n";
    }
  }
}

TEST(EmbeddedDescription, UrMeshesPlacedByTheUrdfSitOnTheirJointAxes) {
  // With the ur_description prefix the URDF uses UR's STLs unchanged; resolve package:// to ../shared.
  const std::string dir = urDescriptionDir();
  if (dir.empty()) GTEST_SKIP() << "UR meshes not found: set CDIK_SHARED_DIR to the folder holding data/ur_description";
  const std::string package = "package://ur_description/";
  for (const auto& robot : embeddedRobotNames()) {
    const auto model = parse(robot, urMeshPrefix(robot));
    ASSERT_TRUE(model);
    for (const auto& mesh_name : embeddedLinkMeshNames()) {
      SCOPED_TRACE(robot + "/" + mesh_name);
      const std::string link_name = kLinkOfMesh.at(mesh_name);
      const auto& geometry = static_cast<const urdf::Mesh&>(*model->getLink(link_name)->collision->geometry);
      ASSERT_EQ(geometry.filename.rfind(package, 0), 0u);
      const std::string path = dir + "/" + geometry.filename.substr(package.size());
      const TriangleMesh real = loadTriangleMesh(path);
      const ConvexHull hull_L = computeConvexHull(transformed(collisionOrigin(*model, mesh_name), real.vertices));
      if (mesh_name != "base") {
        EXPECT_TRUE(axisCrossesHull(hull_L, Eigen::Vector3d::Zero(), Eigen::Vector3d::UnitZ())) << "own axis";
      }
      for (const auto& [name, joint] : model->joints_) {
        if (joint->type != urdf::Joint::REVOLUTE || joint->parent_link_name != link_name) continue;
        const Eigen::Isometry3d X_LJ = toIsometry(joint->parent_to_joint_origin_transform);
        EXPECT_TRUE(axisCrossesHull(hull_L, X_LJ.translation(), X_LJ.linear().col(2))) << "axis of " << name;
      }
    }
  }
}

TEST(EmbeddedDescription, StlRoundTripKeepsTheMeshes) {
  // What make_description writes: float32 STL, read back, is the same convex mesh to float precision.
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / "cdik_test_embedded_description";
  std::filesystem::create_directories(dir);
  for (const auto& robot : embeddedRobotNames()) {
    for (const auto& mesh_name : embeddedLinkMeshNames()) {
      SCOPED_TRACE(robot + "/" + mesh_name);
      const TriangleMesh mesh = embeddedLinkMesh(robot, mesh_name);
      const std::string path = (dir / (robot + "_" + mesh_name + ".stl")).string();
      writeBinaryStl(path, mesh);
      const TriangleMesh back = loadTriangleMesh(path);
      EXPECT_EQ(back.vertices.size(), mesh.vertices.size());
      EXPECT_EQ(back.triangles.size(), mesh.triangles.size());
      const ConvexHull hull{mesh.vertices, mesh.triangles};
      for (const auto& v : back.vertices) EXPECT_NEAR(hullPlaneDistance(hull, v), 0.0, 1e-7);
    }
  }
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace cdik::core
