// Static maps listed in the scene file: the `octomaps:` section, .bt / .ot files, loading through the same
// checks as messages.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "cdik/obstacles/static_octomaps.hpp"
#include "support/octomap_fixtures.hpp"

namespace cdik::obstacles {
namespace {

std::filesystem::path tempDir() {
  const auto dir = std::filesystem::temp_directory_path() / ("cdik_static_octomaps_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  return dir;
}

TEST(StaticOctomaps, ParsesTheSection) {
  const std::string yaml = R"yaml(
scene_frame: world
robots: []
octomaps:
  - file: maps/cell.bt
  - file: /abs/shelf.ot
    frame: arm/base
    pose: {xyz: [1.0, 0.0, 0.5], rpy: [0.0, 0.0, 1.5707963267948966]}
    occupancy_threshold: 0.7
)yaml";
  const auto specs = parseSceneOctomaps(yaml, "scene.yaml", "/scenes");
  ASSERT_EQ(specs.size(), 2u);
  EXPECT_EQ(specs[0].file, "/scenes/maps/cell.bt");
  EXPECT_EQ(specs[0].frame, "");
  EXPECT_DOUBLE_EQ(specs[0].occupancy_threshold, 0.5);
  EXPECT_EQ(specs[1].file, "/abs/shelf.ot");
  EXPECT_EQ(specs[1].frame, "arm/base");
  EXPECT_TRUE(specs[1].X_FM.translation().isApprox(Eigen::Vector3d(1.0, 0.0, 0.5)));
  EXPECT_TRUE((specs[1].X_FM.linear() * Eigen::Vector3d::UnitX()).isApprox(Eigen::Vector3d::UnitY(), 1e-12));
  EXPECT_DOUBLE_EQ(specs[1].occupancy_threshold, 0.7);
  EXPECT_TRUE(parseSceneOctomaps("robots: []\n", "scene.yaml", "").empty());
}

TEST(StaticOctomaps, RejectsBadEntriesNamingTheField) {
  auto error = [](const std::string& yaml) {
    try {
      parseSceneOctomaps(yaml, "s.yaml", "");
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_NE(error("octomaps: {file: a.bt}").find("s.yaml: octomaps: expected a list"), std::string::npos);
  EXPECT_NE(error("octomaps: [{frame: world}]").find("octomaps[0].file: is required"), std::string::npos);
  EXPECT_NE(error("octomaps: [{file: a.bt, colour: red}]").find("octomaps[0].colour: unknown field"),
            std::string::npos);
  EXPECT_NE(error("octomaps: [{file: a.pcd}]").find("expected a .bt or .ot file"), std::string::npos);
  EXPECT_NE(error("octomaps: [{file: a.bt, occupancy_threshold: 1.5}]").find("occupancy_threshold"), std::string::npos);
  EXPECT_NE(error("octomaps: [{file: a.bt, pose: {xyz: [1, 2]}}]").find("octomaps[0].pose.xyz"), std::string::npos);
  EXPECT_NE(error("octomaps: [{file: a.bt, pose: {xyz: [1, x, 2]}}]").find("pose.xyz[1]"), std::string::npos);
}

TEST(StaticOctomaps, ReadsBtAndOtFilesAndLoadsThem) {
  const auto dir = tempDir();
  octomap::OcTree tree(0.05);
  testing::fillBox(tree, {0.5, 0.0, 0.0}, {0.7, 0.1, 0.1});
  ASSERT_TRUE(tree.writeBinaryConst((dir / "block.bt").string()));
  ASSERT_TRUE(tree.write((dir / "block.ot").string()));
  const OctomapMessage bt = readOctomapFile((dir / "block.bt").string());
  EXPECT_TRUE(bt.binary);
  EXPECT_EQ(bt.id, "OcTree");
  EXPECT_DOUBLE_EQ(bt.resolution, 0.05);
  EXPECT_EQ(bt.data, testing::binaryMessage(tree).data);
  const OctomapMessage ot = readOctomapFile((dir / "block.ot").string());
  EXPECT_FALSE(ot.binary);
  EXPECT_EQ(ot.data, testing::fullMessage(tree).data);

  MapContext context;
  context.frames["world"] = Eigen::Isometry3d::Identity();
  Eigen::Isometry3d X_SF = Eigen::Isometry3d::Identity();
  X_SF.translation().z() = 1.0;
  context.frames["shelf"] = X_SF;
  StaticOctomapSpec bt_spec;
  bt_spec.file = (dir / "block.bt").string();
  StaticOctomapSpec ot_spec;
  ot_spec.file = (dir / "block.ot").string();
  ot_spec.frame = "shelf";
  const auto layers = loadStaticOctomaps({bt_spec, ot_spec}, "world", {}, context);
  ASSERT_EQ(layers.size(), 2u);
  EXPECT_TRUE(layers[0].is_static);
  EXPECT_EQ(layers[0].field->boxes().size(), 1u);
  EXPECT_NEAR((layers[1].field->X_SM() * layers[1].field->boxes()[0].center_M).z(), 1.05, 1e-12);

  StaticOctomapSpec unknown_frame = bt_spec;
  unknown_frame.frame = "nowhere";
  EXPECT_THROW(loadStaticOctomaps({unknown_frame}, "world", {}, context), std::runtime_error);
  {
    std::ofstream broken(dir / "broken.bt", std::ios::binary);
    broken << "# Octomap OcTree binary file\nid OcTree\nres 0.05\ndata\n" << '\x03';
  }
  StaticOctomapSpec broken_spec;
  broken_spec.file = (dir / "broken.bt").string();
  try {
    loadStaticOctomaps({broken_spec}, "world", {}, context);
    ADD_FAILURE() << "a truncated file loaded";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("ends before the tree is complete"), std::string::npos);
  }
  EXPECT_THROW(readOctomapFile((dir / "missing.bt").string()), std::runtime_error);
  std::filesystem::remove_all(dir);
}

TEST(StaticOctomaps, Geb079FileLoads) {
  const auto path = testing::geb079Path();
  if (!path) GTEST_SKIP() << "../shared/data/octomap/geb079.bt not found (set CDIK_SHARED_DIR)";
  const OctomapMessage message = readOctomapFile(path->string());
  EXPECT_TRUE(message.binary);
  EXPECT_DOUBLE_EQ(message.resolution, 0.08);
  EXPECT_EQ(message.data.size(), 208844u);
}

}  // namespace
}  // namespace cdik::obstacles
