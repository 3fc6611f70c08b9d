#pragma once
// The project's own descriptions of the UR10e and UR5: URDF text and convex collision meshes, generated from
// Universal Robots' public parameters (joint origins, limits, masses, inertias, mesh offsets) compiled into
// the library, so that a checkout needs no external description package.
//
// Frames follow the UR description: base_link -> base_link_inertia (rpy 0 0 pi) -> shoulder_link ->
// upper_arm_link -> forearm_link -> wrist_1_link -> wrist_2_link -> wrist_3_link -> flange -> tool0, plus the
// fixed frames `base` and `ft_frame`. Each link's collision mesh is expressed in a mesh frame M whose pose in
// the link, X_LM, is the <collision><origin> of the URDF (the same as UR's), so UR's STL files and the
// embedded meshes are interchangeable under the same URDF. Units: m, rad, kg, kg m^2, s, N m.

#include <string>
#include <vector>

#include "cdik/core/mesh_io.hpp"

namespace cdik::core {

/// Names accepted by the functions below: "ur10e", "ur5".
std::vector<std::string> embeddedRobotNames();

/// Collision mesh names of every embedded robot, base to tip:
/// "base", "shoulder", "upperarm", "forearm", "wrist1", "wrist2", "wrist3".
std::vector<std::string> embeddedLinkMeshNames();

/// URDF XML of `name`: 6 revolute joints with UR's default kinematics, limits and inertials, each link's
/// collision geometry `<mesh filename="{mesh_uri_prefix}{mesh}.stl"/>` with UR's collision origins (the
/// visual geometry is the same mesh: there are no separate visual meshes). With mesh_uri_prefix
/// "package://ur_description/meshes/ur10e/collision/" it uses UR's own meshes; with
/// "package://cdik_description/meshes/ur10e/collision/" the embedded ones written by make_description. Throws
/// std::invalid_argument for an unknown robot name.
std::string embeddedRobotUrdf(const std::string& name, const std::string& mesh_uri_prefix);

/// The embedded convex collision mesh `mesh_name` of `robot`, in the same mesh frame M as UR's STL of that
/// name: the convex hull of the link's joint housings (cylinders about the joint axes with the real housings'
/// radius and length, as circumscribed 16-gons so the polygon contains the circle; the link's tube lies
/// inside their hull) plus, where UR's mesh has one, a box around a connector. Measured against UR's STLs:
/// every UR vertex is inside or at most 0.5 mm outside (the tests allow 5 mm), and the volume is 1.02-1.21
/// times that of UR's hull. wrist3's outer face lies in the flange plane (tool0 sits on it, as on the real
/// flange). Closed, outward-oriented, convex, 36-50 vertices. Throws std::invalid_argument for unknown names.
TriangleMesh embeddedLinkMesh(const std::string& robot, const std::string& mesh_name);

}  // namespace cdik::core
