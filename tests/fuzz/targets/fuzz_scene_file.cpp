// libFuzzer target of the scene reader (parseSceneYaml, components/core/src/scene_file.cpp, which loadSceneFile
// runs on a file's or an embedded scene's text). Input: the scene YAML text; relative paths resolve against the
// source tree's deploy/ folder. Asserts: no crash or undefined behaviour; the only error is std::invalid_argument
// (what the reader documents; any other exception type is a finding); an accepted scene re-validates: its
// controller config passes validate(), every value it read is within the range the reader allows (robots with a
// name, a URDF and a tool link, finite rigid poses, positive shape sizes, initial_q finite).
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <stdexcept>
#include <string>

#include "cdik/core/scene_file.hpp"

namespace {

using namespace cdik::core;

constexpr const char* kSource = "fuzz.yaml";
const std::string kBaseDir = std::string(CDIK_SOURCE_DIR) + "/deploy";

[[noreturn]] void finding(const std::string& what) {
  std::fprintf(stderr, "scene finding: %s\n", what.c_str());
  std::abort();
}

void checkRigid(const Eigen::Isometry3d& X, const std::string& what) {
  const Eigen::Matrix3d R = X.linear();
  if (!X.matrix().allFinite() || !(R.transpose() * R).isApprox(Eigen::Matrix3d::Identity(), 1e-9) ||
      !(std::abs(R.determinant() - 1.0) < 1e-9)) {
    finding(what + " is not a finite rigid transform");
  }
}

void checkShape(const ShapeSpec& shape, const std::string& what) {
  switch (shape.type) {
    case ShapeSpec::Type::kBox:
      if (!(shape.box_size.minCoeff() > 0.0) || !shape.box_size.allFinite()) finding(what + ": box size");
      break;
    case ShapeSpec::Type::kSphere:
      if (!(shape.radius > 0.0) || !std::isfinite(shape.radius)) finding(what + ": sphere radius");
      break;
    case ShapeSpec::Type::kCylinder:
      if (!(shape.radius > 0.0 && shape.length > 0.0) || !std::isfinite(shape.radius + shape.length)) {
        finding(what + ": cylinder size");
      }
      break;
    case ShapeSpec::Type::kMesh:
      if (shape.mesh_uri.empty() || !shape.mesh_scale.allFinite()) finding(what + ": mesh");
      break;
  }
}

void checkScene(const SceneFile& scene) {
  try {
    scene.config.validate();
  } catch (const std::invalid_argument& error) {
    finding(std::string("an accepted scene's controller config does not validate: ") + error.what());
  }
  if (scene.spec.chains.empty()) finding("an accepted scene has no robot");
  for (const ChainSpec& chain : scene.spec.chains) {
    if (chain.name.empty() || chain.urdf_xml.empty() || chain.tool_link.empty()) finding("robot " + chain.name);
    checkRigid(chain.X_SB, "robot " + chain.name + " base");
    checkRigid(chain.X_LT_offset, "robot " + chain.name + " tool_offset");
    if (!(chain.acceleration_limit >= 1e-3 && chain.acceleration_limit <= 1e4)) finding("acceleration_limit");
    if (chain.max_hull_vertices < 8 || chain.max_hull_vertices > 4096) finding("max_hull_vertices");
    for (double value : chain.default_posture) {
      if (!std::isfinite(value)) finding("default_posture of " + chain.name);
    }
  }
  for (const auto& [name, X_SF] : scene.fixed_frames) checkRigid(X_SF, "fixed frame " + name);
  for (const ObstacleSpec& obstacle : scene.spec.obstacles) {
    checkRigid(obstacle.X_SG, "obstacle " + obstacle.name);
    checkShape(obstacle.shape, "obstacle " + obstacle.name);
  }
  for (const AttachedShapeSpec& attached : scene.spec.attached) {
    checkRigid(attached.X_LG, "attached " + attached.name);
    checkShape(attached.shape, "attached " + attached.name);
  }
  for (const auto& [chain, q] : scene.initial_q) {
    for (double value : q) {
      if (!std::isfinite(value)) finding("initial_q of " + chain);
    }
  }
  if (scene.spec.attachment_slots < 0 || scene.spec.attachment_slots > 8) finding("attachment_slots");
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  SceneFile scene;
  try {
    scene = parseSceneYaml(text, kSource, kBaseDir);
  } catch (const std::invalid_argument&) {
    return 0;
  } catch (const std::exception& error) {
    finding(std::string("an exception other than std::invalid_argument: ") + error.what());
  }
  checkScene(scene);
  return 0;
}
