// Scene files: the embedded scenes load, every field is validated with the field, value and range named,
// and the real UR meshes from ../shared load through the same code path as the embedded ones.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>

#include "cdik/core/embedded_description.hpp"
#include "cdik/core/scene_builder.hpp"
#include "cdik/core/scene_file.hpp"

namespace cdik::core {
namespace {

std::string errorOf(const std::string& yaml) {
  try {
    const SceneFile scene = parseSceneYaml(yaml, "test.yaml", "");
    buildScene(scene.spec);
  } catch (const std::exception& error) {
    return error.what();
  }
  return "";
}

const char* const kMinimal = R"(
robots:
  - name: arm
    urdf: embedded:ur5
    tool_link: tool0
)";

TEST(SceneFile, EmbeddedScenesLoadAndBuild) {
  for (const std::string& name : embeddedSceneNames()) {
    const SceneFile scene = loadSceneFile(name);
    const SceneModel model = buildScene(scene.spec);
    EXPECT_GT(model.total_dof, 5) << name;
    EXPECT_FALSE(model.pairs.empty()) << name;
    EXPECT_NO_THROW(scene.config.validate()) << name;
  }
  const SceneModel box = buildScene(loadSceneFile("ur10e_box").spec);
  ASSERT_EQ(box.chains.size(), 1u);
  EXPECT_EQ(box.chains[0].name, "arm");
  const SceneModel bimanual = buildScene(loadSceneFile("bimanual_ur5").spec);
  ASSERT_EQ(bimanual.chains.size(), 2u);
  EXPECT_EQ(bimanual.chains[1].name, "right");
}

TEST(SceneFile, ExtendsAddsToAnotherScene) {
  // An embedded scene plus one obstacle and one parameter: robots, obstacles, allowed pairs and parameters of
  // the base come first.
  const SceneFile base = loadSceneFile("ur10e_box");
  const SceneFile scene = parseSceneYaml(R"(
extends: ur10e_box
obstacles:
  - name: wall
    box: [0.5, 0.1, 0.4]
    pose: {xyz: [0.0, 0.25, 0.8]}
parameters: {horizon: 0.3}
)",
                                         "wall.yaml", "");
  ASSERT_EQ(scene.spec.chains.size(), base.spec.chains.size());
  ASSERT_EQ(scene.spec.obstacles.size(), base.spec.obstacles.size() + 1);
  EXPECT_EQ(scene.spec.obstacles.front().name, "box");
  EXPECT_EQ(scene.spec.obstacles.back().name, "wall");
  EXPECT_EQ(scene.spec.allowed_collisions, base.spec.allowed_collisions);
  EXPECT_DOUBLE_EQ(scene.config.horizon, 0.3);
  EXPECT_DOUBLE_EQ(scene.config.clearance, base.config.clearance);
  EXPECT_EQ(scene.source, "wall.yaml");
  EXPECT_NO_THROW(buildScene(scene.spec));
  // A file that extends itself is refused, not followed forever.
  const std::filesystem::path loop = std::filesystem::path(::testing::TempDir()) / "cdik_extends_itself.yaml";
  std::ofstream(loop) << "extends: cdik_extends_itself.yaml\n";
  try {
    loadSceneFile(loop.string());
    ADD_FAILURE() << "a cycle of extends was followed";
  } catch (const std::exception& error) {
    EXPECT_NE(std::string(error.what()).find("more than 8 levels of extends"), std::string::npos) << error.what();
  }
  EXPECT_NE(errorOf("extends: no_such_scene.yaml\n").find("no_such_scene.yaml"), std::string::npos);
}

TEST(SceneFile, MinimalSceneUsesDefaults) {
  const SceneFile scene = parseSceneYaml(kMinimal, "test.yaml", "");
  EXPECT_DOUBLE_EQ(scene.config.clearance, ControllerConfig{}.clearance);
  EXPECT_EQ(scene.spec.chains.at(0).tool_link, "tool0");
}

// Found by the scene reader's fuzz target (tests/fuzz): yaml-cpp's conversion errors escaped as YAML::Exception.
TEST(SceneFile, ValuesOfTheWrongKindAreInvalidArgumentsToo) {
  for (const std::string tail : {"? [a]\n: 1\n", "fixed_frames:\n  ? {a: 1}\n  : {xyz: [0, 0, 0]}\n",
                                 "allowed_collisions:\n  - [{a: 1}, box]\n", "self_collision: [true]\n"}) {
    EXPECT_THROW(parseSceneYaml(std::string(kMinimal) + tail, "test.yaml", ""), std::invalid_argument) << tail;
  }
}

// Found by the URDF fuzz target (tests/fuzz): urdfdom accepts a joint from a link to itself, and the walk from the
// tool to the base never ended (cdik_node hung at start-up).
TEST(SceneFile, ALoopOfJointsIsRefused) {
  SceneFile scene = parseSceneYaml(kMinimal, "test.yaml", "");
  std::string& urdf = scene.spec.chains.at(0).urdf_xml;
  const std::size_t at = urdf.find("<parent link=\"wrist_2_link\"/>");
  ASSERT_NE(at, std::string::npos);
  urdf.replace(at, std::string("<parent link=\"wrist_2_link\"/>").size(), "<parent link=\"wrist_3_link\"/>");
  try {
    buildScene(scene.spec);
    FAIL() << "a URDF with a loop of joints was accepted";
  } catch (const std::runtime_error& error) {
    EXPECT_NE(std::string(error.what()).find("is its own ancestor"), std::string::npos) << error.what();
  }
}

TEST(SceneFile, ParameterErrorsNameFieldValueAndRange) {
  const std::string error = errorOf(std::string(kMinimal) + "parameters:\n  clearance: -0.01\n");
  EXPECT_NE(error.find("parameters.clearance"), std::string::npos) << error;
  EXPECT_NE(error.find("-0.01"), std::string::npos) << error;
  EXPECT_NE(error.find("[0, 0.5]"), std::string::npos) << error;
  EXPECT_NE(errorOf(std::string(kMinimal) + "parameters:\n  horizon: 0\n").find("(0, 2]"), std::string::npos);
  EXPECT_NE(errorOf(std::string(kMinimal) + "parameters:\n  pgs_max_iterations: 2.5\n").find("integer"),
            std::string::npos);
  EXPECT_NE(errorOf(std::string(kMinimal) + "parameters:\n  clearence: 0.01\n").find("unknown field"),
            std::string::npos);
  EXPECT_NE(errorOf(std::string(kMinimal) + "parameters:\n  clearance: .nan\n").find("finite"), std::string::npos);
}

TEST(SceneFile, UnstableOrUnsafeCombinationsAreRefusedWithTheRule) {
  // Each field within its own range, the combination not: the Baumgarte law overshoots (T < beta dt = 8 ms) ...
  const std::string overshoot = errorOf(std::string(kMinimal) + "parameters:\n  horizon: 0.006\n");
  EXPECT_NE(overshoot.find("horizon = 0.006 s with baumgarte_beta = 1 at loop_rate = 125 Hz"), std::string::npos)
      << overshoot;
  EXPECT_NE(overshoot.find("horizon >= baumgarte_beta / loop_rate = 0.008 s"), std::string::npos) << overshoot;
  // ... or the tool crosses the detection margin in one cycle (0.5 m/s * 8 ms = 4 mm).
  const std::string unseen = errorOf(std::string(kMinimal) + "parameters:\n  detection_margin: 0.003\n");
  EXPECT_NE(unseen.find("detection_margin = 0.003 m with max_tool_speed = 0.5 m/s"), std::string::npos) << unseen;
  EXPECT_NE(unseen.find(
                "detection_margin >= max_tool_speed / loop_rate + 1e-9 m (the distance kernel's tolerance) = 0.004 m"),
            std::string::npos)
      << unseen;
  // At the limits both are allowed (the margin's limit includes the kernel's 1e-9 m).
  EXPECT_NO_THROW(parseSceneYaml(
      std::string(kMinimal) + "parameters:\n  horizon: 0.008\n  detection_margin: 0.004000001\n", "test.yaml", ""));
  EXPECT_NE(errorOf(std::string(kMinimal) + "parameters:\n  detection_margin: 0.004\n").find("detection_margin"),
            std::string::npos);
}

TEST(ControllerConfigRules, BoundariesOfTheCombinationRules) {
  ControllerConfig config;
  EXPECT_EQ(combinationProblem(config), "");
  config.baumgarte_beta = 2.0;
  config.horizon = 2.0 / 125.0;
  EXPECT_EQ(combinationProblem(config), "");  // beta dt / T = 1: the violation is removed in one cycle
  config.horizon *= 0.99;
  EXPECT_NE(combinationProblem(config).find("overshoots"), std::string::npos);
  EXPECT_THROW(config.validate(), std::invalid_argument);
  config = ControllerConfig{};
  config.loop_rate = 500.0;                // a faster loop allows a smaller margin for the same tool speed
  config.detection_margin = 0.001 + 1e-9;  // one cycle's travel + the kernel's tolerance
  EXPECT_EQ(combinationProblem(config), "");
  config.max_tool_speed = 0.6;
  EXPECT_NE(combinationProblem(config).find(
                "detection_margin >= max_tool_speed / loop_rate + 1e-9 m (the distance kernel's tolerance) = 0.0012 m"),
            std::string::npos)
      << combinationProblem(config);
}

TEST(SceneFile, StructuralErrorsArePrecise) {
  EXPECT_NE(errorOf("robots: []\n").find("robots: expected a non-empty list"), std::string::npos);
  EXPECT_NE(
      errorOf("robots:\n  - name: arm\n    urdf: embedded:ur7\n    tool_link: tool0\n").find("no embedded robot 'ur7'"),
      std::string::npos);
  EXPECT_NE(errorOf("robots:\n  - name: arm\n    urdf: embedded:ur5\n").find("robots[0].tool_link: is required"),
            std::string::npos);
  EXPECT_NE(errorOf("robots:\n  - name: arm\n    urdf: embedded:ur5\n    tool_link: hand\n").find("tool link 'hand'"),
            std::string::npos);
  EXPECT_NE(errorOf(std::string(kMinimal) + "    base: {xyz: [0, 0]}\n").find("robots[0].base.xyz: expected 3 numbers"),
            std::string::npos);
  EXPECT_NE(errorOf(std::string(kMinimal) + "    default_posture: [0, 0, 0, 0, 0, 9]\n").find("outside its limits"),
            std::string::npos);
  EXPECT_NE(
      errorOf(std::string(kMinimal) + "obstacles:\n  - name: b\n    box: [0.1, 0, 0.1]\n").find("obstacles[0].box"),
      std::string::npos);
  EXPECT_NE(errorOf(std::string(kMinimal) + "obstacles:\n  - name: b\n    mesh: /nonexistent/m.stl\n")
                .find("/nonexistent/m.stl"),
            std::string::npos);
  EXPECT_NE(errorOf("robots: {\n").find("not valid YAML"), std::string::npos);
}

TEST(SceneFile, MissingMeshIsAStartUpErrorNamingIt) {
  SceneFile scene = parseSceneYaml(kMinimal, "test.yaml", "");
  scene.spec.chains[0].urdf_xml = embeddedRobotUrdf("ur5", "package://no_such_package/meshes/");
  try {
    buildScene(scene.spec);
    FAIL() << "expected an error";
  } catch (const std::exception& error) {
    EXPECT_NE(std::string(error.what()).find("package://no_such_package/meshes/"), std::string::npos) << error.what();
  }
}

TEST(SceneFile, RealUrMeshesLoadThroughTheSamePath) {
  const std::string shared = std::getenv("CDIK_SHARED_DIR") ? std::getenv("CDIK_SHARED_DIR") : CDIK_SHARED_DIR;
  const std::string data = shared + "/data";
  if (!std::filesystem::exists(data + "/ur_description/meshes/ur10e/collision/base.stl")) {
    GTEST_SKIP() << "../shared/data/ur_description is absent: real-mesh check skipped";
  }
  setenv("CDIK_PACKAGE_PATH", data.c_str(), 1);
  for (const std::string robot : {"ur10e", "ur5"}) {
    SceneFile scene = parseSceneYaml(kMinimal, "test.yaml", "");
    scene.spec.chains[0].urdf_xml =
        embeddedRobotUrdf(robot, "package://ur_description/meshes/" + robot + "/collision/");
    const SceneModel model = buildScene(scene.spec);
    EXPECT_EQ(model.robot_bodies.size(), 7u + 2u) << robot;  // 7 links + 2 attachment slots
  }
  unsetenv("CDIK_PACKAGE_PATH");
}

}  // namespace
}  // namespace cdik::core
