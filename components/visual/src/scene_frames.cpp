#include "cdik/visual/scene_frames.hpp"

#include <urdf_parser/urdf_parser.h>

#include <algorithm>
#include <stdexcept>

namespace cdik::visual {

namespace {

Eigen::Isometry3d toIsometry(const urdf::Pose& pose) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.translation() = Eigen::Vector3d(pose.position.x, pose.position.y, pose.position.z);
  X.linear() = Eigen::Quaterniond(pose.rotation.w, pose.rotation.x, pose.rotation.y, pose.rotation.z)
                   .normalized()
                   .toRotationMatrix();
  return X;
}

const core::ChainSpec& specOf(const core::SceneFile& scene, const std::string& chain) {
  for (const core::ChainSpec& spec : scene.spec.chains) {
    if (spec.name == chain) return spec;
  }
  throw std::runtime_error("scene frames: the scene has no chain '" + chain + "'");
}

int jointIndex(const core::ChainModel& chain, const std::string& joint) {
  for (std::size_t j = 0; j < chain.joints.size(); ++j) {
    if (chain.joints[j].name == joint) return static_cast<int>(j);
  }
  return -1;
}

}  // namespace

std::string chainFrameName(const std::string& chain, const std::string& link) {
  return chain + "/" + link;
}

SceneFrames::SceneFrames(const core::SceneFile& scene, const core::SceneModel& model)
    : scene_frame_(scene.scene_frame) {
  for (const auto& [name, X_SF] : scene.fixed_frames) static_.push_back({scene_frame_, name, X_SF});
  for (const core::ChainModel& chain : model.chains) {
    const core::ChainSpec& spec = specOf(scene, chain.name);
    const urdf::ModelInterfaceSharedPtr urdf = urdf::parseURDF(spec.urdf_xml);
    if (!urdf) throw std::runtime_error("scene frames: chain '" + chain.name + "': the URDF does not parse");
    const std::string& base = chain.link_names.front();
    const urdf::LinkConstSharedPtr base_link = urdf->getLink(base);
    if (!base_link) throw std::runtime_error("scene frames: chain '" + chain.name + "': no link '" + base + "'");
    chain_names_.push_back(chain.name);
    link_names_.push_back(chain.link_names);
    static_.push_back({scene_frame_, chainFrameName(chain.name, base), chain.X_SB});
    // Depth first from the base: fixed joints and the chain's own actuated joints; a subtree behind an
    // actuated joint the core does not move (a gripper finger) is left out, as the core leaves it out.
    std::vector<urdf::LinkConstSharedPtr> pending{base_link};
    while (!pending.empty()) {
      const urdf::LinkConstSharedPtr link = pending.back();
      pending.pop_back();
      for (const urdf::JointSharedPtr& joint : link->child_joints) {
        const std::string parent = chainFrameName(chain.name, joint->parent_link_name);
        const std::string child = chainFrameName(chain.name, joint->child_link_name);
        const Eigen::Isometry3d X_PJ = toIsometry(joint->parent_to_joint_origin_transform);
        if (joint->type == urdf::Joint::FIXED) {
          static_.push_back({parent, child, X_PJ});
        } else {
          const int index = jointIndex(chain, joint->name);
          if (index < 0) continue;
          MovingJoint moving;
          moving.parent = parent;
          moving.child = child;
          moving.X_PJ = X_PJ;
          moving.axis_J = Eigen::Vector3d(joint->axis.x, joint->axis.y, joint->axis.z).normalized();
          moving.prismatic = joint->type == urdf::Joint::PRISMATIC;
          moving.dof_index = chain.dof_offset + index;
          moving_.push_back(moving);
        }
        const urdf::LinkConstSharedPtr child_link = urdf->getLink(joint->child_link_name);
        if (child_link) pending.push_back(child_link);
      }
    }
    // The tool frame: its URDF link, or a frame of its own when the scene offsets it (tool_offset).
    const Eigen::Isometry3d X_LT_offset = spec.X_LT_offset;
    if (X_LT_offset.isApprox(Eigen::Isometry3d::Identity(), 0.0)) {
      tool_frames_.push_back(chainFrameName(chain.name, spec.tool_link));
    } else {
      tool_frames_.push_back(chainFrameName(chain.name, spec.tool_link + "_tool"));
      static_.push_back({chainFrameName(chain.name, spec.tool_link), tool_frames_.back(), X_LT_offset});
    }
  }
  // Scene joint order: what a SceneVector indexes.
  std::sort(moving_.begin(), moving_.end(),
            [](const MovingJoint& a, const MovingJoint& b) { return a.dof_index < b.dof_index; });
  if (static_cast<int>(moving_.size()) != model.total_dof) {
    throw std::runtime_error("scene frames: " + std::to_string(moving_.size()) + " actuated URDF joints found for " +
                             std::to_string(model.total_dof) + " joints of the model");
  }
}

std::vector<FrameTransform> SceneFrames::initialDynamicTransforms() const {
  std::vector<FrameTransform> transforms;
  transforms.reserve(moving_.size());
  for (const MovingJoint& joint : moving_) transforms.push_back({joint.parent, joint.child, joint.X_PJ});
  return transforms;
}

void SceneFrames::dynamicTransforms(const core::SceneVector& q, std::vector<FrameTransform>& out) const {
  for (std::size_t i = 0; i < moving_.size() && i < out.size(); ++i) {
    const MovingJoint& joint = moving_[i];
    const double value = q[joint.dof_index];
    Eigen::Isometry3d motion = Eigen::Isometry3d::Identity();
    if (joint.prismatic) {
      motion.translation() = value * joint.axis_J;
    } else {
      motion.linear() = Eigen::AngleAxisd(value, joint.axis_J).toRotationMatrix();
    }
    out[i].X_PC = joint.X_PJ * motion;
  }
}

std::string SceneFrames::linkFrame(int chain, int link) const {
  const auto c = static_cast<std::size_t>(chain);
  return chainFrameName(chain_names_.at(c), link_names_.at(c).at(static_cast<std::size_t>(link)));
}

std::string SceneFrames::toolFrame(int chain) const {
  return tool_frames_.at(static_cast<std::size_t>(chain));
}

}  // namespace cdik::visual
