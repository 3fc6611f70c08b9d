// libFuzzer target of the scene builder's URDF reading (buildScene, components/core/src/scene_builder.cpp: urdfdom's
// parse, then cdik's chain extraction, limits, inertials and collision shapes). Input: the URDF text of a scene's one
// robot (base: the root link, tool: tool0) beside one box obstacle. Asserts: no crash or undefined behaviour; the only
// errors are std::runtime_error and std::invalid_argument (what scene_builder.hpp documents; any other exception type
// is a finding); an accepted chain is one the loop can use: 1..kMaxJointsPerChain joints with finite rigid origins,
// unit axes, finite ordered position limits and a finite positive velocity limit, finite inertials, a finite tool
// frame, a default posture within the limits, and collision bodies with a geometry and a finite placement and bound.
#include <console_bridge/console.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <stdexcept>
#include <string>

#include "cdik/core/scene_builder.hpp"

namespace {

using namespace cdik::core;

[[noreturn]] void finding(const std::string& what) {
  std::fprintf(stderr, "urdf finding: %s\n", what.c_str());
  std::abort();
}

bool finiteRigid(const Eigen::Isometry3d& X) {
  const Eigen::Matrix3d R = X.linear();
  return X.matrix().allFinite() && (R.transpose() * R).isApprox(Eigen::Matrix3d::Identity(), 1e-6) &&
         std::abs(R.determinant() - 1.0) < 1e-6;
}

void checkChain(const SceneModel& model) {
  if (model.chains.size() != 1) finding("not one chain");
  const ChainModel& chain = model.chains.front();
  if (chain.dof() < 1 || chain.dof() > kMaxJointsPerChain) finding("joint count");
  if (chain.link_names.size() != chain.joints.size() + 1 || chain.inertials.size() != chain.joints.size() + 1) {
    finding("link count");
  }
  for (std::size_t i = 0; i < chain.joints.size(); ++i) {
    const JointModel& joint = chain.joints[i];
    const std::string what = "joint '" + joint.name + "': ";
    if (!finiteRigid(joint.X_PJ)) finding(what + "origin is not a finite rigid transform");
    if (!joint.axis_J.allFinite() || std::abs(joint.axis_J.norm() - 1.0) > 1e-9) finding(what + "axis");
    if (!std::isfinite(joint.position_min) || !std::isfinite(joint.position_max) ||
        !(joint.position_min <= joint.position_max)) {
      finding(what + "position limits");
    }
    if (!std::isfinite(joint.velocity_max) || !(joint.velocity_max > 0.0)) finding(what + "velocity limit");
    const double posture = chain.default_posture[static_cast<Eigen::Index>(i)];
    if (!(posture >= joint.position_min && posture <= joint.position_max)) finding(what + "default posture");
  }
  for (const LinkInertial& inertial : chain.inertials) {
    if (!std::isfinite(inertial.mass) || inertial.mass < 0.0 || !inertial.p_LoCm_L.allFinite() ||
        !inertial.I_Cm_L.allFinite()) {
      finding("an inertial is not finite");
    }
  }
  if (!finiteRigid(chain.X_LT)) finding("the tool frame is not a finite rigid transform");
  for (const CollisionBody& body : model.robot_bodies) {
    if (body.attached && !body.geometry) continue;  // an empty attachment slot (attachShape() fills it at run time)
    if (!body.geometry || !finiteRigid(body.X_LG) || !body.p_GoCenter_G.allFinite() ||
        !std::isfinite(body.bounding_radius) || body.bounding_radius < 0.0) {
      finding("collision body '" + body.name + "'");
    }
  }
}

}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  // urdfdom says why a URDF does not parse on stderr, for every input: the log would be nothing else.
  console_bridge::setLogLevel(console_bridge::CONSOLE_BRIDGE_LOG_NONE);
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  SceneSpec spec;
  ChainSpec chain;
  chain.name = "arm";
  chain.urdf_xml.assign(reinterpret_cast<const char*>(data), size);
  chain.tool_link = "tool0";
  spec.chains.push_back(chain);
  ObstacleSpec box;
  box.name = "box";
  box.shape.box_size = Eigen::Vector3d(0.3, 0.2, 0.3);
  box.X_SG.translation() = Eigen::Vector3d(0.0, -0.8, 0.0);
  spec.obstacles.push_back(box);
  SceneModel model;
  try {
    model = buildScene(spec);
  } catch (const std::runtime_error&) {
    return 0;
  } catch (const std::invalid_argument&) {
    return 0;
  } catch (const std::exception& error) {
    finding(std::string("an exception other than std::runtime_error or std::invalid_argument: ") + error.what());
  }
  checkChain(model);
  return 0;
}
