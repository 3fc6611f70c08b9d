#include "cdik/node/joint_naming.hpp"

#include <set>
#include <stdexcept>

namespace cdik::node {

std::vector<std::string> sceneJointNames(const core::SceneModel& model, JointNamePrefix prefix) {
  const bool prefixed =
      prefix == JointNamePrefix::kChain || (prefix == JointNamePrefix::kAuto && model.chains.size() > 1);
  std::vector<std::string> names;
  std::set<std::string> seen;
  for (const core::ChainModel& chain : model.chains) {
    for (const core::JointModel& joint : chain.joints) {
      std::string name = prefixed ? chain.name + "_" + joint.name : joint.name;
      if (!seen.insert(name).second) {
        throw std::invalid_argument("command.joint_name_prefix: " + std::string(toString(prefix)) +
                                    " gives the joint name '" + name +
                                    "' twice; use 'chain' (or 'auto') so that every name is unique");
      }
      names.push_back(std::move(name));
    }
  }
  return names;
}

}  // namespace cdik::node
