#include "cdik/obstacles/scene_frames.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace cdik::obstacles {
namespace {

void addFrame(FrameTable& table, const std::string& name, const Eigen::Isometry3d& X_SF) {
  const auto [it, inserted] = table.emplace(name, X_SF);
  if (!inserted && !it->second.isApprox(X_SF, 1e-12)) {
    throw std::invalid_argument("frame '" + name + "' is defined twice with different poses");
  }
}

}  // namespace

FrameTable sceneFrameTable(const core::SceneFile& scene, const core::SceneModel& model) {
  FrameTable table;
  addFrame(table, scene.scene_frame, Eigen::Isometry3d::Identity());
  for (const core::ChainModel& chain : model.chains) addFrame(table, chain.name + "/base", chain.X_SB);
  for (const core::ChainModel& chain : model.chains) {
    if (chain.link_names.empty()) continue;
    const std::string& base_link = chain.link_names.front();
    const auto same_name = [&](const core::ChainModel& other) {
      return !other.link_names.empty() && other.link_names.front() == base_link;
    };
    if (std::count_if(model.chains.begin(), model.chains.end(), same_name) == 1) {
      addFrame(table, base_link, chain.X_SB);
    }
  }
  for (const auto& [name, X_SF] : scene.fixed_frames) addFrame(table, name, X_SF);
  return table;
}

std::vector<CropSphere> robotReachSpheres(const core::SceneModel& model, double margin) {
  std::vector<CropSphere> spheres;
  for (std::size_t c = 0; c < model.chains.size(); ++c) {
    const core::ChainModel& chain = model.chains[c];
    // Distance from the base origin to link l's origin is at most the sum of the joint offsets before it
    // (rotations keep lengths; a prismatic joint adds its stroke).
    std::vector<double> link_reach(chain.link_names.size() + 1, 0.0);
    for (std::size_t j = 0; j < chain.joints.size(); ++j) {
      const core::JointModel& joint = chain.joints[j];
      double step = joint.X_PJ.translation().norm();
      if (joint.type == core::JointType::kPrismatic) {
        step += std::max(std::abs(joint.position_min), std::abs(joint.position_max));
      }
      link_reach[j + 1] = link_reach[j] + step;
    }
    double radius = 0.0;
    for (const core::CollisionBody& body : model.robot_bodies) {
      if (body.chain != static_cast<int>(c)) continue;
      const double body_reach = (body.X_LG * body.p_GoCenter_G).norm() + body.bounding_radius;
      radius = std::max(radius, link_reach[static_cast<std::size_t>(body.link)] + body_reach);
    }
    spheres.push_back({chain.X_SB.translation(), radius + margin});
  }
  return spheres;
}

}  // namespace cdik::obstacles
