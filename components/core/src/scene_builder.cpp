#include "cdik/core/scene_builder.hpp"

#include <fcl/geometry/shape/box.h>
#include <fcl/geometry/shape/cylinder.h>
#include <fcl/geometry/shape/sphere.h>
#include <urdf_parser/urdf_parser.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <set>
#include <stdexcept>

#include "cdik/core/convex_hull.hpp"
#include "cdik/core/fcl_shapes.hpp"
#include "cdik/core/mesh_io.hpp"
#include "cdik/core/resource_path.hpp"

namespace cdik::core {
namespace {

Eigen::Isometry3d toIsometry(const urdf::Pose& pose) {
  double x = 0, y = 0, z = 0, w = 1;
  pose.rotation.getQuaternion(x, y, z, w);
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = Eigen::Quaterniond(w, x, y, z).normalized().toRotationMatrix();
  X.translation() = Eigen::Vector3d(pose.position.x, pose.position.y, pose.position.z);
  return X;
}

void boundingSphere(const std::vector<Eigen::Vector3d>& points, Eigen::Vector3d& center, double& radius) {
  Eigen::Vector3d lower = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity());
  Eigen::Vector3d upper = -lower;
  for (const Eigen::Vector3d& p : points) {
    lower = lower.cwiseMin(p);
    upper = upper.cwiseMax(p);
  }
  center = 0.5 * (lower + upper);
  radius = 0.0;
  for (const Eigen::Vector3d& p : points) radius = std::max(radius, (p - center).norm());
}

ShapeSpec shapeFromUrdf(const urdf::Geometry& geometry, const std::string& where) {
  ShapeSpec shape;
  switch (geometry.type) {
    case urdf::Geometry::BOX: {
      const auto& box = static_cast<const urdf::Box&>(geometry);
      shape.type = ShapeSpec::Type::kBox;
      shape.box_size = Eigen::Vector3d(box.dim.x, box.dim.y, box.dim.z);
      break;
    }
    case urdf::Geometry::SPHERE:
      shape.type = ShapeSpec::Type::kSphere;
      shape.radius = static_cast<const urdf::Sphere&>(geometry).radius;
      break;
    case urdf::Geometry::CYLINDER: {
      const auto& cylinder = static_cast<const urdf::Cylinder&>(geometry);
      shape.type = ShapeSpec::Type::kCylinder;
      shape.radius = cylinder.radius;
      shape.length = cylinder.length;
      break;
    }
    case urdf::Geometry::MESH: {
      const auto& mesh = static_cast<const urdf::Mesh&>(geometry);
      shape.type = ShapeSpec::Type::kMesh;
      shape.mesh_uri = mesh.filename;
      shape.mesh_scale = Eigen::Vector3d(mesh.scale.x, mesh.scale.y, mesh.scale.z);
      break;
    }
    default:
      throw std::runtime_error(where + ": unsupported URDF geometry type");
  }
  return shape;
}

struct ChainLinks {
  // URDF link name -> (chain link index, pose of the URDF link in that chain link's frame).
  std::map<std::string, std::pair<int, Eigen::Isometry3d>> placement;
};

/// urdfdom models a loop of joints (which it accepts away from the root) as a cycle of shared_ptrs that is never
/// freed: the links' references to each other are cut when the chain's model goes.
struct UnlinkOnExit {
  urdf::ModelInterfaceSharedPtr model;
  ~UnlinkOnExit() {
    if (!model) return;
    for (auto& entry : model->links_) {
      entry.second->child_joints.clear();
      entry.second->child_links.clear();
      entry.second->parent_joint.reset();
    }
  }
};

/// Builds one chain from its URDF: the path base_link -> tool_link becomes the actuated joints (fixed joints
/// folded into the next joint's origin); every other link fixed to the path is attached to its path ancestor.
ChainModel buildChain(const ChainSpec& spec, ChainLinks& links, std::vector<std::pair<std::string, ShapeSpec>>& shapes,
                      std::vector<std::pair<int, Eigen::Isometry3d>>& shape_places) {
  const std::string where = "chain '" + spec.name + "'";
  if (spec.name.empty() || spec.name.find('/') != std::string::npos) {
    throw std::invalid_argument("chain name '" + spec.name + "' must be non-empty and contain no '/'");
  }
  const urdf::ModelInterfaceSharedPtr urdf = urdf::parseURDF(spec.urdf_xml);
  if (!urdf) throw std::runtime_error(where + ": the URDF does not parse (urdfdom's reason is on stderr)");
  const UnlinkOnExit unlink_on_exit{urdf};
  const std::string base_name = spec.base_link.empty() ? urdf->getRoot()->name : spec.base_link;
  if (!urdf->getLink(base_name)) throw std::runtime_error(where + ": base link '" + base_name + "' is not in the URDF");
  urdf::LinkConstSharedPtr tool = urdf->getLink(spec.tool_link);
  if (!tool) throw std::runtime_error(where + ": tool link '" + spec.tool_link + "' is not in the URDF");

  // The path from the tool up to the base.
  std::vector<urdf::LinkConstSharedPtr> path;
  for (urdf::LinkConstSharedPtr link = tool; link; link = link->getParent()) {
    // urdfdom accepts a loop of joints away from the root (a joint from a link to itself): the walk would not end.
    if (std::find(path.begin(), path.end(), link) != path.end()) {
      throw std::runtime_error(where + ": link '" + link->name + "' is its own ancestor (a loop of joints)");
    }
    path.push_back(link);
    if (link->name == base_name) break;
  }
  if (path.back()->name != base_name) {
    throw std::runtime_error(where + ": tool link '" + spec.tool_link + "' does not descend from base link '" +
                             base_name + "'");
  }
  std::reverse(path.begin(), path.end());

  ChainModel chain;
  chain.name = spec.name;
  chain.X_SB = spec.X_SB;
  chain.tool_frame_name = spec.tool_link;
  chain.link_names.push_back(base_name);
  chain.inertials.emplace_back();
  links.placement[base_name] = {0, Eigen::Isometry3d::Identity()};
  Eigen::Isometry3d X_LcurrentLpath = Eigen::Isometry3d::Identity();  // fixed offset since the last actuated link
  for (std::size_t i = 1; i < path.size(); ++i) {
    const urdf::JointConstSharedPtr joint = path[i]->parent_joint;
    const Eigen::Isometry3d X_PJ = X_LcurrentLpath * toIsometry(joint->parent_to_joint_origin_transform);
    if (joint->type == urdf::Joint::FIXED) {
      X_LcurrentLpath = X_PJ;
      links.placement[path[i]->name] = {chain.dof(), X_LcurrentLpath};
      continue;
    }
    if (joint->type != urdf::Joint::REVOLUTE && joint->type != urdf::Joint::CONTINUOUS &&
        joint->type != urdf::Joint::PRISMATIC) {
      throw std::runtime_error(where + ": joint '" + joint->name +
                               "' is neither revolute, continuous, prismatic nor fixed");
    }
    JointModel model_joint;
    model_joint.name = joint->name;
    model_joint.type = joint->type == urdf::Joint::PRISMATIC ? JointType::kPrismatic : JointType::kRevolute;
    model_joint.X_PJ = X_PJ;
    Eigen::Vector3d axis(joint->axis.x, joint->axis.y, joint->axis.z);
    if (!(axis.norm() > 1e-9)) throw std::runtime_error(where + ": joint '" + joint->name + "' has a zero axis");
    model_joint.axis_J = axis.normalized();
    constexpr double kUnbounded = 1e6;  // continuous joints: no position limit
    model_joint.position_min = -kUnbounded;
    model_joint.position_max = kUnbounded;
    model_joint.velocity_max = kUnbounded;
    if (joint->limits) {
      if (joint->type != urdf::Joint::CONTINUOUS) {
        model_joint.position_min = joint->limits->lower;
        model_joint.position_max = joint->limits->upper;
      }
      if (joint->limits->velocity > 0.0) model_joint.velocity_max = joint->limits->velocity;
    }
    if (!(model_joint.position_min <= model_joint.position_max)) {
      throw std::runtime_error(where + ": joint '" + joint->name + "' has lower limit above upper limit");
    }
    model_joint.acceleration_max = spec.acceleration_limit;
    chain.joints.push_back(model_joint);
    chain.link_names.push_back(path[i]->name);
    chain.inertials.emplace_back();
    X_LcurrentLpath = Eigen::Isometry3d::Identity();
    links.placement[path[i]->name] = {chain.dof(), Eigen::Isometry3d::Identity()};
  }
  if (chain.dof() == 0) throw std::runtime_error(where + ": no actuated joint between base and tool");
  if (chain.dof() > kMaxJointsPerChain) {
    throw std::runtime_error(where + ": " + std::to_string(chain.dof()) + " joints exceed the maximum of " +
                             std::to_string(kMaxJointsPerChain));
  }
  chain.X_LT = links.placement[spec.tool_link].second * spec.X_LT_offset;

  // Links off the path that hang on it through fixed joints move with their path ancestor.
  std::vector<urdf::LinkSharedPtr> all_links;
  urdf->getLinks(all_links);
  for (const urdf::LinkSharedPtr& link : all_links) {
    if (links.placement.count(link->name)) continue;
    Eigen::Isometry3d X_AL = Eigen::Isometry3d::Identity();
    urdf::LinkConstSharedPtr current = link;
    bool attached = true;
    for (std::size_t steps = 0; current && !links.placement.count(current->name); ++steps) {
      const urdf::JointConstSharedPtr joint = current->parent_joint;
      // More steps than links: a loop of fixed joints, not a way to the chain.
      if (!joint || joint->type != urdf::Joint::FIXED || steps > all_links.size()) {
        attached = false;
        break;
      }
      X_AL = toIsometry(joint->parent_to_joint_origin_transform) * X_AL;
      current = current->getParent();
    }
    if (!attached || !current) continue;  // not rigidly fixed to the chain: not part of it
    const auto& anchor = links.placement[current->name];
    links.placement[link->name] = {anchor.first, anchor.second * X_AL};
  }

  // Inertials and collision shapes, expressed in the chain link that carries them.
  for (const auto& [link_name, place] : links.placement) {
    const urdf::LinkConstSharedPtr link = urdf->getLink(link_name);
    if (link->inertial && link->inertial->mass > 0.0 && place.first > 0) {
      const urdf::Inertial& in = *link->inertial;
      const Eigen::Isometry3d X_LI = place.second * toIsometry(in.origin);
      Eigen::Matrix3d I_I;
      I_I << in.ixx, in.ixy, in.ixz, in.ixy, in.iyy, in.iyz, in.ixz, in.iyz, in.izz;
      LinkInertial& total = chain.inertials[static_cast<std::size_t>(place.first)];
      // Merge with what the chain link already carries (parallel-axis theorem about the joint centre of mass).
      const double mass = total.mass + in.mass;
      const Eigen::Vector3d com = (total.mass * total.p_LoCm_L + in.mass * X_LI.translation()) / mass;
      auto shifted = [](double m, const Eigen::Matrix3d& I, const Eigen::Vector3d& d) {
        return Eigen::Matrix3d(I + m * (d.squaredNorm() * Eigen::Matrix3d::Identity() - d * d.transpose()));
      };
      total.I_Cm_L = shifted(total.mass, total.I_Cm_L, total.p_LoCm_L - com) +
                     shifted(in.mass, X_LI.linear() * I_I * X_LI.linear().transpose(), X_LI.translation() - com);
      total.mass = mass;
      total.p_LoCm_L = com;
    }
    int index = 0;
    for (const urdf::CollisionSharedPtr& collision : link->collision_array) {
      if (!collision || !collision->geometry) continue;
      const std::string body_name =
          spec.name + "/" + link_name + (link->collision_array.size() > 1 ? "/" + std::to_string(index) : "");
      shapes.emplace_back(body_name, shapeFromUrdf(*collision->geometry, where + " link '" + link_name + "'"));
      shape_places.emplace_back(place.first, place.second * toIsometry(collision->origin));
      ++index;
    }
  }

  chain.default_posture.resize(chain.dof());
  if (!spec.default_posture.empty() && static_cast<int>(spec.default_posture.size()) != chain.dof()) {
    throw std::invalid_argument(where + ": default_posture has " + std::to_string(spec.default_posture.size()) +
                                " values, the chain has " + std::to_string(chain.dof()) + " joints");
  }
  for (int i = 0; i < chain.dof(); ++i) {
    const JointModel& joint = chain.joints[static_cast<std::size_t>(i)];
    const double value = spec.default_posture.empty() ? std::clamp(0.0, joint.position_min, joint.position_max)
                                                      : spec.default_posture[static_cast<std::size_t>(i)];
    if (!std::isfinite(value) || value < joint.position_min || value > joint.position_max) {
      throw std::invalid_argument(where + ": default_posture of joint '" + joint.name + "' = " + std::to_string(value) +
                                  " rad is outside its limits [" + std::to_string(joint.position_min) + ", " +
                                  std::to_string(joint.position_max) + "]");
    }
    chain.default_posture[i] = value;
  }
  return chain;
}

bool allowed(const SceneSpec& spec, const std::string& a, const std::string& b) {
  auto matches = [](const std::string& name, const std::string& prefix) {
    return name == prefix || name.rfind(prefix + "/", 0) == 0;
  };
  for (const auto& [x, y] : spec.allowed_collisions) {
    if ((matches(a, x) && matches(b, y)) || (matches(a, y) && matches(b, x))) return true;
  }
  return false;
}

}  // namespace

std::shared_ptr<const fcl::CollisionGeometryd> makeShapeGeometry(const ShapeSpec& shape, const std::string& base_dir,
                                                                 bool use_hull, int max_hull_vertices,
                                                                 Eigen::Vector3d& p_GoCenter_G, double& radius) {
  p_GoCenter_G.setZero();
  switch (shape.type) {
    case ShapeSpec::Type::kBox:
      if (!(shape.box_size.minCoeff() > 0.0)) throw std::invalid_argument("box size must be positive");
      radius = 0.5 * shape.box_size.norm();
      return std::make_shared<fcl::Boxd>(shape.box_size);
    case ShapeSpec::Type::kSphere:
      if (!(shape.radius > 0.0)) throw std::invalid_argument("sphere radius must be positive");
      radius = shape.radius;
      return std::make_shared<fcl::Sphered>(shape.radius);
    case ShapeSpec::Type::kCylinder:
      if (!(shape.radius > 0.0) || !(shape.length > 0.0)) {
        throw std::invalid_argument("cylinder radius and length must be positive");
      }
      radius = std::hypot(shape.radius, 0.5 * shape.length);
      return std::make_shared<fcl::Cylinderd>(shape.radius, shape.length);
    case ShapeSpec::Type::kMesh: {
      const std::string path = resolveResourceUri(shape.mesh_uri, base_dir);
      const TriangleMesh mesh = loadTriangleMesh(path, shape.mesh_scale);
      if (use_hull || shape.convex_hull) {
        ConvexHull hull = computeConvexHull(mesh.vertices);
        hull = limitHullVertices(hull, static_cast<std::size_t>(max_hull_vertices));
        boundingSphere(hull.vertices, p_GoCenter_G, radius);
        return makeFclConvex(hull);
      }
      boundingSphere(mesh.vertices, p_GoCenter_G, radius);
      return makeFclMesh(mesh);
    }
  }
  throw std::invalid_argument("unknown shape type");
}

SceneModel buildScene(const SceneSpec& spec) {
  SceneModel model;
  if (spec.chains.empty()) throw std::invalid_argument("the scene has no robot chain");
  if (static_cast<int>(spec.chains.size()) > kMaxChains) {
    throw std::invalid_argument("the scene has " + std::to_string(spec.chains.size()) + " chains; at most " +
                                std::to_string(kMaxChains) + " are supported");
  }
  std::set<std::string> names;
  std::vector<ChainLinks> chain_links(spec.chains.size());
  for (std::size_t c = 0; c < spec.chains.size(); ++c) {
    const ChainSpec& chain_spec = spec.chains[c];
    if (!names.insert(chain_spec.name).second)
      throw std::invalid_argument("chain name '" + chain_spec.name + "' repeats");
    std::vector<std::pair<std::string, ShapeSpec>> shapes;
    std::vector<std::pair<int, Eigen::Isometry3d>> places;
    ChainModel chain = buildChain(chain_spec, chain_links[c], shapes, places);
    chain.dof_offset = model.total_dof;
    model.total_dof += chain.dof();
    if (model.total_dof > kMaxDof) {
      throw std::invalid_argument("the scene has more than " + std::to_string(kMaxDof) + " joints");
    }
    for (std::size_t k = 0; k < shapes.size(); ++k) {
      CollisionBody body;
      body.name = shapes[k].first;
      body.chain = static_cast<int>(c);
      body.link = places[k].first;
      body.X_LG = places[k].second;
      try {
        body.geometry = makeShapeGeometry(shapes[k].second, chain_spec.urdf_base_dir, true,
                                          chain_spec.max_hull_vertices, body.p_GoCenter_G, body.bounding_radius);
      } catch (const std::exception& error) {
        throw std::runtime_error("collision shape of '" + body.name + "': " + error.what());
      }
      body.capsule = enclosingCapsule(*body.geometry);
      model.robot_bodies.push_back(body);
    }
    model.chains.push_back(std::move(chain));
  }
  for (const AttachedShapeSpec& attached : spec.attached) {
    const auto chain_it = std::find_if(spec.chains.begin(), spec.chains.end(),
                                       [&](const ChainSpec& c) { return c.name == attached.chain; });
    if (chain_it == spec.chains.end()) {
      throw std::invalid_argument("attached shape '" + attached.name + "': no chain named '" + attached.chain + "'");
    }
    const std::size_t c = static_cast<std::size_t>(chain_it - spec.chains.begin());
    const auto place = chain_links[c].placement.find(attached.link);
    if (place == chain_links[c].placement.end()) {
      throw std::invalid_argument("attached shape '" + attached.name + "': chain '" + attached.chain +
                                  "' has no link '" + attached.link + "'");
    }
    CollisionBody body;
    body.name = attached.chain + "/" + attached.link + "/" + attached.name;
    body.chain = static_cast<int>(c);
    body.link = place->second.first;
    body.X_LG = place->second.second * attached.X_LG;
    body.attached = true;
    try {
      body.geometry = makeShapeGeometry(attached.shape, "", true, chain_it->max_hull_vertices, body.p_GoCenter_G,
                                        body.bounding_radius);
    } catch (const std::exception& error) {
      throw std::runtime_error("attached shape '" + attached.name + "': " + error.what());
    }
    body.capsule = enclosingCapsule(*body.geometry);
    model.robot_bodies.push_back(body);
  }
  // Empty attachment slots: their pairs exist from the start, so attaching at run time adds no allocation.
  if (spec.attachment_slots < 0 || spec.attachment_slots > 8) {
    throw std::invalid_argument("attachment_slots = " + std::to_string(spec.attachment_slots) + " is outside [0, 8]");
  }
  for (std::size_t c = 0; c < model.chains.size(); ++c) {
    for (int slot = 0; slot < spec.attachment_slots; ++slot) {
      CollisionBody body;
      body.name = model.chains[c].name + "/slot" + std::to_string(slot);
      body.chain = static_cast<int>(c);
      body.link = model.chains[c].dof();
      body.attached = true;
      model.robot_bodies.push_back(body);
    }
  }
  for (const ObstacleSpec& obstacle : spec.obstacles) {
    if (!names.insert(obstacle.name).second || obstacle.name.empty()) {
      throw std::invalid_argument("obstacle name '" + obstacle.name + "' is empty or repeats a name");
    }
    CollisionBody body;
    body.name = obstacle.name;
    body.X_LG = obstacle.X_SG;
    try {
      body.geometry = makeShapeGeometry(obstacle.shape, "", false, 64, body.p_GoCenter_G, body.bounding_radius);
    } catch (const std::exception& error) {
      throw std::runtime_error("obstacle '" + obstacle.name + "': " + error.what());
    }
    body.capsule = enclosingCapsule(*body.geometry);
    model.obstacles.push_back(body);
  }
  // Pairs: every robot body against every obstacle; then link-link pairs.
  for (std::size_t a = 0; a < model.robot_bodies.size(); ++a) {
    for (std::size_t o = 0; o < model.obstacles.size(); ++o) {
      if (allowed(spec, model.robot_bodies[a].name, model.obstacles[o].name)) continue;
      model.pairs.push_back({static_cast<int>(a), static_cast<int>(o), PairKind::kObstacle});
    }
  }
  for (std::size_t a = 0; a < model.robot_bodies.size(); ++a) {
    for (std::size_t b = a + 1; b < model.robot_bodies.size(); ++b) {
      const CollisionBody& A = model.robot_bodies[a];
      const CollisionBody& B = model.robot_bodies[b];
      const bool slot = !A.geometry || !B.geometry;  // an attachment slot may move to any link: pair it always
      if (A.chain == B.chain) {
        if (!spec.self_collision || (!slot && std::abs(A.link - B.link) <= 1)) continue;  // adjacent links touch
      } else if (!spec.chain_collision) {
        continue;
      }
      if (allowed(spec, A.name, B.name)) continue;
      model.pairs.push_back({static_cast<int>(a), static_cast<int>(b), PairKind::kSelf});
    }
  }
  return model;
}

}  // namespace cdik::core
