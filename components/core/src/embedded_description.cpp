#include "cdik/core/embedded_description.hpp"

#include <Eigen/Geometry>

#include <array>
#include <charconv>
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>
#include <system_error>
#include <vector>

#include "cdik/core/convex_hull.hpp"

namespace cdik::core {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kDegree = kPi / 180.0;

// ---------------------------------------------------------------------------------------------------------
// Public parameters of Universal Robots' ROS 2 description (ur_description 2.4.5, config/<model>/*.yaml),
// copied as numbers. Units: m, rad, kg, kg m^2, rad/s, N m.
// ---------------------------------------------------------------------------------------------------------

struct Pose {  // URDF <origin>: translation, then roll-pitch-yaw (extrinsic x-y-z)
  double x = 0, y = 0, z = 0, roll = 0, pitch = 0, yaw = 0;
};

struct RevoluteJoint {
  const char* name;
  const char* parent;
  const char* child;
  Pose X_PC;              // child link frame in the parent link frame at q = 0 (default_kinematics.yaml)
  double position_limit;  // symmetric: [-limit, +limit] (joint_limits.yaml)
  double velocity_limit;
  double effort_limit;
};

struct Inertial {  // physical_parameters.yaml: centre_of_mass, rotation and tensor of each link
  double mass;
  Pose X_LCm;  // pose of the inertia frame (centre of mass, principal-ish axes) in the link
  double ixx, ixy, ixz, iyy, iyz, izz;
};

struct CollisionLink {
  const char* link;
  const char* mesh;
  Pose X_LM;  // pose of the mesh frame M in the link L (UR's <collision><origin>)
  Inertial inertial;
};

struct RobotParameters {
  const char* name;
  std::array<RevoluteJoint, 6> joints;
  std::array<CollisionLink, 7> links;  // base_link_inertia, shoulder_link, ..., wrist_3_link
};

// Solid cylinder about its z axis, the way UR's description models the base's inertia.
Inertial cylinderInertial(double mass, double radius, double length) {
  const double across = mass * (3.0 * radius * radius + length * length) / 12.0;
  return {mass, Pose{}, across, 0.0, 0.0, across, 0.0, 0.5 * mass * radius * radius};
}

// joint_limits.yaml gives degrees: positions +-limit_degrees, velocities in degrees per second.
RevoluteJoint revolute(const char* name, const char* parent, const char* child, const Pose& X_PC, double limit_degrees,
                       double velocity_degrees, double effort) {
  return {name, parent, child, X_PC, limit_degrees * kDegree, velocity_degrees * kDegree, effort};
}

Inertial inertial(double mass, const Pose& X_LCm, double ixx, double ixy, double ixz, double iyy, double iyz,
                  double izz) {
  return {mass, X_LCm, ixx, ixy, ixz, iyy, iyz, izz};
}

RobotParameters ur10eParameters() {
  // Mesh offsets along the links (physical_parameters.yaml offsets; visual_parameters.yaml visual_offset).
  const double shoulder_offset = 0.1762, elbow_offset = 0.0393;
  const double wrist_1_offset = -0.135, wrist_2_offset = -0.12, wrist_3_offset = -0.1168;
  const double quarter = 1.570796326794897;  // physical_parameters.yaml's rotations
  RobotParameters robot{"ur10e", {}, {}};
  robot.joints = {
      revolute("shoulder_pan_joint", "base_link_inertia", "shoulder_link", {0, 0, 0.1807, 0, 0, 0}, 360, 120, 330),
      revolute("shoulder_lift_joint", "shoulder_link", "upper_arm_link", {0, 0, 0, 1.570796327, 0, 0}, 360, 120, 330),
      revolute("elbow_joint", "upper_arm_link", "forearm_link", {-0.6127, 0, 0, 0, 0, 0}, 180, 180, 150),
      revolute("wrist_1_joint", "forearm_link", "wrist_1_link", {-0.57155, 0, 0.17415, 0, 0, 0}, 360, 180, 54),
      revolute("wrist_2_joint", "wrist_1_link", "wrist_2_link",
               {0, -0.11985, -2.458164590756244e-11, 1.570796327, 0, 0}, 360, 180, 54),
      revolute("wrist_3_joint", "wrist_2_link", "wrist_3_link",
               {0, 0.11655, -2.390480459346185e-11, 1.570796326589793, 3.141592653589793, 3.141592653589793}, 360, 180,
               54)};
  robot.links = {
      CollisionLink{"base_link_inertia", "base", {0, 0, 0, 0, 0, kPi}, cylinderInertial(4.0, 0.075, 0.038)},
      CollisionLink{
          "shoulder_link",
          "shoulder",
          {0, 0, 0, 0, 0, kPi},
          inertial(7.369, {0.021, -0.027, 0.0, quarter, 0, 0}, 0.03408, 0.00002, -0.00425, 0.03529, 0.00008, 0.02156)},
      CollisionLink{
          "upper_arm_link",
          "upperarm",
          {0, 0, shoulder_offset, kPi / 2, 0, -kPi / 2},
          inertial(13.051, {-0.2327, 0.0, 0.158, 0, 0, 0}, 0.02814, 0.00005, -0.01561, 0.77068, 0.00002, 0.76943)},
      CollisionLink{"forearm_link",
                    "forearm",
                    {0, 0, elbow_offset, kPi / 2, 0, -kPi / 2},
                    inertial(3.989, {-0.33155, 0.0, 0.068, 0, 0, 0}, 0.01014, 0.00008, 0.00916, 0.30928, 0.0, 0.30646)},
      CollisionLink{
          "wrist_1_link",
          "wrist1",
          {0, 0, wrist_1_offset, kPi / 2, 0, 0},
          inertial(2.1, {0.0, -0.018, 0.007, quarter, 0, 0}, 0.00296, -0.00001, 0.0, 0.00222, -0.00024, 0.00258)},
      CollisionLink{
          "wrist_2_link",
          "wrist2",
          {0, 0, wrist_2_offset, 0, 0, 0},
          inertial(1.98, {0.0, 0.018, -0.007, -quarter, 0, 0}, 0.00296, -0.00001, 0.0, 0.00222, -0.00024, 0.00258)},
      CollisionLink{"wrist_3_link",
                    "wrist3",
                    {0, 0, wrist_3_offset, kPi / 2, 0, 0},
                    inertial(0.615, {0.0, 0.0, -0.026, 0, 0, 0}, 0.00040, 0.0, 0.0, 0.00041, 0.0, 0.00034)}};
  return robot;
}

RobotParameters ur5Parameters() {
  const double shoulder_offset = 0.13585, elbow_offset = 0.0165;
  const double wrist_1_offset = -0.093, wrist_2_offset = -0.095, wrist_3_offset = -0.0818;
  const double quarter = 1.570796326794897;
  RobotParameters robot{"ur5", {}, {}};
  robot.joints = {
      revolute("shoulder_pan_joint", "base_link_inertia", "shoulder_link", {0, 0, 0.089159, 0, 0, 0}, 360, 180, 150),
      revolute("shoulder_lift_joint", "shoulder_link", "upper_arm_link", {0, 0, 0, 1.570796327, 0, 0}, 360, 180, 150),
      revolute("elbow_joint", "upper_arm_link", "forearm_link", {-0.425, 0, 0, 0, 0, 0}, 180, 180, 150),
      revolute("wrist_1_joint", "forearm_link", "wrist_1_link", {-0.39225, 0, 0.10915, 0, 0, 0}, 360, 180, 28),
      revolute("wrist_2_joint", "wrist_1_link", "wrist_2_link",
               {0, -0.09465, -1.941303950897609e-11, 1.570796327, 0, 0}, 360, 180, 28),
      revolute("wrist_3_joint", "wrist_2_link", "wrist_3_link",
               {0, 0.0823, -1.688001216681175e-11, 1.570796326589793, 3.141592653589793, 3.141592653589793}, 360, 180,
               28)};
  // The UR5's tensors are UR's cylinder approximations (physical_parameters.yaml).
  robot.links = {CollisionLink{"base_link_inertia", "base", {0, 0, 0, 0, 0, kPi}, cylinderInertial(4.0, 0.06, 0.05)},
                 CollisionLink{"shoulder_link",
                               "shoulder",
                               {0, 0, 0, 0, 0, kPi},
                               inertial(3.7, {0.0, -0.00193, -0.02561, 0, 0, 0}, 0.014972358333333331, 0, 0,
                                        0.014972358333333331, 0, 0.01040625)},
                 CollisionLink{"upper_arm_link",
                               "upperarm",
                               {0, 0, shoulder_offset, kPi / 2, 0, -kPi / 2},
                               inertial(8.393, {-0.2125, 0.0, 0.11336, 0, quarter, 0}, 0.13388583541666665, 0, 0,
                                        0.13388583541666665, 0, 0.0151074)},
                 CollisionLink{"forearm_link",
                               "forearm",
                               {0, 0, elbow_offset, kPi / 2, 0, -kPi / 2},
                               inertial(2.33, {-0.24225, 0.0, 0.0265, 0, quarter, 0}, 0.031216803515624995, 0, 0,
                                        0.031216803515624995, 0, 0.004095)},
                 CollisionLink{"wrist_1_link",
                               "wrist1",
                               {0, 0, wrist_1_offset, kPi / 2, 0, 0},
                               inertial(1.219, {0.0, -0.01634, -0.0018, 0, 0, 0}, 0.002013889583333333, 0, 0,
                                        0.002013889583333333, 0, 0.0021942)},
                 CollisionLink{"wrist_2_link",
                               "wrist2",
                               {0, 0, wrist_2_offset, 0, 0, 0},
                               inertial(1.219, {0.0, 0.01634, -0.0018, 0, 0, 0}, 0.0018310395833333333, 0, 0,
                                        0.0018310395833333333, 0, 0.0021942)},
                 CollisionLink{"wrist_3_link",
                               "wrist3",
                               {0, 0, wrist_3_offset, kPi / 2, 0, 0},
                               inertial(0.1879, {0.0, 0.0, -0.001159, 0, 0, 0}, 8.062475833333332e-05, 0, 0,
                                        8.062475833333332e-05, 0, 0.0001321171875)}};
  return robot;
}

RobotParameters robotParameters(const std::string& name) {
  if (name == "ur10e") return ur10eParameters();
  if (name == "ur5") return ur5Parameters();
  throw std::invalid_argument("unknown embedded robot '" + name + "' (known: ur10e, ur5)");
}

// ---------------------------------------------------------------------------------------------------------
// Convex collision shapes, in each link's mesh frame M (the frame of UR's STL of the same name).
//
// Dimensions were measured on UR's collision STLs (loaded with loadTriangleMesh, extents printed per joint
// housing: radial distance from each joint axis against the position along it). Joint axes in M follow from
// the kinematics and X_LM: e.g. for upperarm the shoulder-lift axis is M's y axis through M's origin and the
// elbow axis is parallel to it at z = |a2| (0.6127 m on the UR10e); wrist1's wrist-2 axis lies at
// y = -visual_offset(wrist_1), wrist2's wrist-3 axis at z = -visual_offset(wrist_2). A housing is a cylinder
// about its joint axis; the link's tube between two housings lies within their convex hull.
// ---------------------------------------------------------------------------------------------------------

struct Cylinder {
  Eigen::Vector3d p_MoAo_M;  // a point on the axis
  Eigen::Vector3d axis_M;    // unit axis direction
  double radius;             // m
  double axial_min;          // m, along axis_M from p_MoAo_M
  double axial_max;
};

struct Box {  // axis-aligned in M (connectors sticking out of a housing)
  Eigen::Vector3d min_M;
  Eigen::Vector3d max_M;
};

struct LinkShape {
  std::vector<Cylinder> cylinders;
  std::vector<Box> boxes;
};

// Polygon sides per housing circle. The polygon is circumscribed (its edges touch the circle), so it
// contains the circle; with 16 sides its corners stand out by 1/cos(pi/16) - 1 = 2 % of the radius
// (1.5 mm on the UR10e's shoulder), a fair trade against hulls of 36-50 vertices per link.
constexpr int kCircleSides = 16;

const Eigen::Vector3d kX = Eigen::Vector3d::UnitX();
const Eigen::Vector3d kY = Eigen::Vector3d::UnitY();
const Eigen::Vector3d kZ = Eigen::Vector3d::UnitZ();
const Eigen::Vector3d kOrigin = Eigen::Vector3d::Zero();

LinkShape ur10eShape(const std::string& mesh) {
  if (mesh == "base") {
    // A step-less frustum: radius 95.1 mm up to 20 mm, 75 mm at the top face (the shoulder's flange).
    return {{{kOrigin, kZ, 0.0951, 0.0, 0.0200}, {kOrigin, kZ, 0.0750, 0.0993, 0.0993}}, {}};
  }
  if (mesh == "shoulder") {
    return {{{kOrigin, kZ, 0.0764, -0.0817, 0.0939}, {kOrigin, kY, 0.0764, 0.0, 0.0946}}, {}};
  }
  if (mesh == "upperarm") {
    return {{{kOrigin, kY, 0.0767, -0.0814, 0.0932}, {Eigen::Vector3d(0, 0, 0.6127), kY, 0.0601, -0.0776, 0.0720}}, {}};
  }
  if (mesh == "forearm") {
    return {{{kOrigin, kY, 0.0588, -0.0581, 0.0594}, {Eigen::Vector3d(0, 0, 0.57155), kY, 0.0470, -0.0573, 0.0667}},
            {}};
  }
  if (mesh == "wrist1") {
    return {{{kOrigin, kY, 0.0462, 0.0667, 0.135}, {Eigen::Vector3d(0, 0.135, 0), kZ, 0.0471, -0.0575, 0.0666}}, {}};
  }
  if (mesh == "wrist2") {
    return {{{kOrigin, kZ, 0.0456, 0.0666, 0.12}, {Eigen::Vector3d(0, 0, 0.12), kY, 0.0471, -0.0570, 0.0679}}, {}};
  }
  if (mesh == "wrist3") {
    // The flange face (y = 0.1168, the plane of tool0) ends the cylinder; the box covers the ridge on the
    // housing's +z side.
    return {{{kOrigin, kY, 0.0465, 0.0679, 0.1168}},
            {{Eigen::Vector3d(-0.0060, 0.0760, 0.0400), Eigen::Vector3d(0.0060, 0.0840, 0.0517)}}};
  }
  throw std::invalid_argument("unknown link mesh '" + mesh + "'");
}

LinkShape ur5Shape(const std::string& mesh) {
  if (mesh == "base") {
    // The box is the cable outlet on the -y side.
    return {{{kOrigin, kZ, 0.0738, 0.0, 0.024}},
            {{Eigen::Vector3d(-0.0052, -0.1101, 0.0036), Eigen::Vector3d(0.0052, -0.0700, 0.0138)}}};
  }
  if (mesh == "shoulder") {
    return {{{kOrigin, kZ, 0.0598, -0.0652, 0.0685}, {kOrigin, kY, 0.0594, 0.0, 0.0705}}, {}};
  }
  if (mesh == "upperarm") {
    return {{{kOrigin, kY, 0.0600, -0.0652, 0.0686}, {Eigen::Vector3d(0, 0, 0.425), kY, 0.0600, -0.0652, 0.0685}}, {}};
  }
  if (mesh == "forearm") {
    return {{{kOrigin, kY, 0.0585, -0.0397, 0.0545}, {Eigen::Vector3d(0, 0, 0.39225), kY, 0.0390, -0.0572, 0.0475}},
            {}};
  }
  if (mesh == "wrist1") {
    return {{{kOrigin, kY, 0.0387, 0.0475, 0.093}, {Eigen::Vector3d(0, 0.093, 0), kZ, 0.0390, -0.0572, 0.0475}}, {}};
  }
  if (mesh == "wrist2") {
    return {{{kOrigin, kZ, 0.0384, 0.0491, 0.095}, {Eigen::Vector3d(0, 0, 0.095), kY, 0.0392, -0.0572, 0.0475}}, {}};
  }
  if (mesh == "wrist3") {
    // The flange face (y = 0.0818, the plane of tool0) ends the cylinder; the box covers the pin on +z.
    return {{{kOrigin, kY, 0.0377, 0.0473, 0.0818}},
            {{Eigen::Vector3d(-0.0037, 0.0586, 0.0350), Eigen::Vector3d(0.0037, 0.0656, 0.0431)}}};
  }
  throw std::invalid_argument("unknown link mesh '" + mesh + "'");
}

std::vector<Eigen::Vector3d> shapePoints(const LinkShape& shape) {
  std::vector<Eigen::Vector3d> points;
  const double corner_radius_factor = 1.0 / std::cos(kPi / kCircleSides);
  for (const auto& cylinder : shape.cylinders) {
    // In-plane basis (u, v) of the circle; for axes along M's coordinate axes u is another coordinate axis,
    // so polygon faces line up with M's axes (tight axis-aligned extents).
    const Eigen::Vector3d u = std::abs(cylinder.axis_M.x()) < 0.5
                                  ? Eigen::Vector3d(cylinder.axis_M.cross(kX).cross(cylinder.axis_M).normalized())
                                  : Eigen::Vector3d(cylinder.axis_M.unitOrthogonal());
    const Eigen::Vector3d v = cylinder.axis_M.cross(u);
    for (const double axial : {cylinder.axial_min, cylinder.axial_max}) {
      const Eigen::Vector3d centre = cylinder.p_MoAo_M + axial * cylinder.axis_M;
      for (int k = 0; k < kCircleSides; ++k) {
        // Corners half a side away from u: the edge midpoints (touching the circle) then sit on +-u, +-v.
        const double angle = (k + 0.5) * 2.0 * kPi / kCircleSides;
        points.push_back(centre + corner_radius_factor * cylinder.radius * (std::cos(angle) * u + std::sin(angle) * v));
      }
    }
  }
  for (const auto& box : shape.boxes) {
    for (int corner = 0; corner < 8; ++corner) {
      points.emplace_back((corner & 1) ? box.max_M.x() : box.min_M.x(), (corner & 2) ? box.max_M.y() : box.min_M.y(),
                          (corner & 4) ? box.max_M.z() : box.min_M.z());
    }
  }
  return points;
}

// ---------------------------------------------------------------------------------------------------------
// URDF text.
// ---------------------------------------------------------------------------------------------------------

// Shortest text that reads back to the same double, so the URDF carries the parameters unchanged.
std::string number(double value) {
  std::array<char, 32> buffer{};
  const auto result = std::to_chars(buffer.data(), buffer.data() + buffer.size(), value);
  return result.ec == std::errc() ? std::string(buffer.data(), result.ptr) : std::to_string(value);
}

std::string originXml(const Pose& pose) {
  return "<origin xyz=\"" + number(pose.x) + " " + number(pose.y) + " " + number(pose.z) + "\" rpy=\"" +
         number(pose.roll) + " " + number(pose.pitch) + " " + number(pose.yaw) + "\"/>";
}

void fixedJoint(std::ostringstream& xml, const std::string& name, const std::string& parent, const std::string& child,
                const Pose& pose) {
  xml << "  <joint name=\"" << name << "\" type=\"fixed\">\n"
      << "    <parent link=\"" << parent << "\"/>\n    <child link=\"" << child << "\"/>\n"
      << "    " << originXml(pose) << "\n  </joint>\n";
}

}  // namespace

std::vector<std::string> embeddedRobotNames() {
  return {"ur10e", "ur5"};
}

std::vector<std::string> embeddedLinkMeshNames() {
  return {"base", "shoulder", "upperarm", "forearm", "wrist1", "wrist2", "wrist3"};
}

std::string embeddedRobotUrdf(const std::string& name, const std::string& mesh_uri_prefix) {
  const RobotParameters robot = robotParameters(name);
  std::ostringstream xml;
  xml << "<?xml version=\"1.0\"?>\n"
      << "<!-- " << robot.name
      << ": generated by cdik from Universal Robots' public parameters (ur_description 2.4.5) -->\n"
      << "<robot name=\"" << robot.name << "\">\n"
      << "  <link name=\"base_link\"/>\n";
  for (const auto& link : robot.links) {
    const Inertial& inertial = link.inertial;
    const std::string mesh = "<geometry><mesh filename=\"" + mesh_uri_prefix + link.mesh + ".stl\"/></geometry>";
    xml << "  <link name=\"" << link.link << "\">\n"
        << "    <visual>\n      " << originXml(link.X_LM) << "\n      " << mesh << "\n    </visual>\n"
        << "    <collision>\n      " << originXml(link.X_LM) << "\n      " << mesh << "\n    </collision>\n"
        << "    <inertial>\n      " << originXml(inertial.X_LCm) << "\n"
        << "      <mass value=\"" << number(inertial.mass) << "\"/>\n"
        << "      <inertia ixx=\"" << number(inertial.ixx) << "\" ixy=\"" << number(inertial.ixy) << "\" ixz=\""
        << number(inertial.ixz) << "\" iyy=\"" << number(inertial.iyy) << "\" iyz=\"" << number(inertial.iyz)
        << "\" izz=\"" << number(inertial.izz) << "\"/>\n"
        << "    </inertial>\n  </link>\n";
  }
  for (const char* frame : {"flange", "tool0", "base", "ft_frame"}) xml << "  <link name=\"" << frame << "\"/>\n";

  fixedJoint(xml, "base_link-base_link_inertia", "base_link", "base_link_inertia", {0, 0, 0, 0, 0, kPi});
  for (const auto& joint : robot.joints) {
    xml << "  <joint name=\"" << joint.name << "\" type=\"revolute\">\n"
        << "    <parent link=\"" << joint.parent << "\"/>\n    <child link=\"" << joint.child << "\"/>\n"
        << "    " << originXml(joint.X_PC) << "\n    <axis xyz=\"0 0 1\"/>\n"
        << "    <limit lower=\"" << number(-joint.position_limit) << "\" upper=\"" << number(joint.position_limit)
        << "\" velocity=\"" << number(joint.velocity_limit) << "\" effort=\"" << number(joint.effort_limit)
        << "\"/>\n  </joint>\n";
  }
  fixedJoint(xml, "wrist_3-flange", "wrist_3_link", "flange", {0, 0, 0, 0, -kPi / 2, -kPi / 2});
  fixedJoint(xml, "flange-tool0", "flange", "tool0", {0, 0, 0, kPi / 2, 0, kPi / 2});
  fixedJoint(xml, "base_link-base_fixed_joint", "base_link", "base", {0, 0, 0, 0, 0, kPi});
  fixedJoint(xml, "wrist_3_link-ft_frame", "wrist_3_link", "ft_frame", {0, 0, 0, kPi, 0, 0});
  xml << "</robot>\n";
  return xml.str();
}

TriangleMesh embeddedLinkMesh(const std::string& robot, const std::string& mesh_name) {
  const RobotParameters parameters = robotParameters(robot);  // validates the robot name
  const LinkShape shape = parameters.name == std::string("ur10e") ? ur10eShape(mesh_name) : ur5Shape(mesh_name);
  const ConvexHull hull = computeConvexHull(shapePoints(shape));
  return TriangleMesh{hull.vertices, hull.triangles};
}

}  // namespace cdik::core
