// cdik-measure: the independent minimum distance of recorded joint commands, after a run. Every row of a CSV
// (t, then joint positions by name) is placed by the core's forward kinematics and measured by cdik_reference
// (brute force, certified; no code shared with the controller's distance kernel) against the scene's obstacles
// and the occupied voxels of OctoMap files, read by the octomap library itself (not by cdik's decoder). For the
// Python and rclpy scenarios, whose listeners record what the node commanded.
#include <octomap/OcTree.h>
#include <CLI/CLI.hpp>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <iostream>
#include <limits>
#include <sstream>

#include "cdik/core/scene_builder.hpp"
#include "cdik/core/scene_file.hpp"
#include "cdik/reference/independent_distance.hpp"

namespace {

std::vector<std::string> splitCsv(const std::string& line) {
  std::vector<std::string> fields;
  std::stringstream stream(line);
  std::string field;
  while (std::getline(stream, field, ',')) fields.push_back(field);
  return fields;
}

/// The occupied leaves of an OctoMap file as box obstacles (pruned leaves are larger boxes).
int addVoxels(const std::string& path, cdik::core::SceneSpec& spec) {
  octomap::OcTree tree(0.1);
  if (!tree.readBinary(path)) throw std::runtime_error("cannot read the OctoMap " + path);
  int count = 0;
  for (auto leaf = tree.begin_leafs(); leaf != tree.end_leafs(); ++leaf) {
    if (!tree.isNodeOccupied(*leaf)) continue;
    cdik::core::ObstacleSpec voxel;
    voxel.name = "voxel" + std::to_string(count++);
    voxel.shape.type = cdik::core::ShapeSpec::Type::kBox;
    voxel.shape.box_size = Eigen::Vector3d::Constant(leaf.getSize());
    voxel.X_SG.translation() = Eigen::Vector3d(leaf.getX(), leaf.getY(), leaf.getZ());
    spec.obstacles.push_back(voxel);
  }
  return count;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"cdik-measure: the independent minimum distance of recorded joint commands"};
  std::string scene_name, commands_path, out_path;
  std::vector<std::string> octomaps;
  app.add_option("--scene", scene_name, "the node's scene (file or embedded name)")->required();
  app.add_option("--octomap", octomaps, "an OctoMap .bt file in the scene frame whose occupied voxels count too");
  app.add_option("--commands", commands_path, "CSV: t, then one column per joint, named as the scene's joints")
      ->required();
  app.add_option("--out", out_path, "CSV: t, independent_min_distance_m (to obstacles), min_self_distance_m")
      ->required();
  int every = 1;
  app.add_option("--every", every, "measure every n-th row only (the reference takes ~20 ms a row near a map)")
      ->check(CLI::PositiveNumber);
  CLI11_PARSE(app, argc, argv);
  try {
    cdik::core::SceneFile scene = cdik::core::loadSceneFile(scene_name);
    int voxels = 0;
    for (const std::string& octomap : octomaps) voxels += addVoxels(octomap, scene.spec);
    const cdik::core::SceneModel model = cdik::core::buildScene(scene.spec);
    std::ifstream commands(commands_path);
    if (!commands) throw std::runtime_error("cannot read " + commands_path);
    std::string line;
    std::getline(commands, line);
    const std::vector<std::string> header = splitCsv(line);
    // Column of each scene joint: its name, or "<chain>/<name>" (the node's names with a chain prefix).
    std::vector<std::size_t> column;
    for (const cdik::core::ChainModel& chain : model.chains) {
      for (const cdik::core::JointModel& joint : chain.joints) {
        const auto found = std::find_if(header.begin() + 1, header.end(), [&](const std::string& name) {
          return name == joint.name || name == chain.name + "/" + joint.name;
        });
        if (found == header.end()) throw std::runtime_error(commands_path + ": no column for joint " + joint.name);
        column.push_back(static_cast<std::size_t>(found - header.begin()));
      }
    }
    cdik::reference::IndependentDistance independent(model);
    std::ofstream out(out_path);
    if (!out) throw std::runtime_error("cannot write " + out_path);
    out << "t,independent_min_distance_m,min_self_distance_m\n";
    out.precision(9);
    long rows = 0, read = 0, uncovered = 0, overlapping = 0;
    double minimum = std::numeric_limits<double>::infinity();
    while (std::getline(commands, line)) {
      const std::vector<std::string> fields = splitCsv(line);
      if (fields.size() != header.size()) throw std::runtime_error(commands_path + ": a row of another width");
      if (read++ % every != 0) continue;
      cdik::core::SceneVector q(model.total_dof);
      for (std::size_t j = 0; j < column.size(); ++j) q[static_cast<Eigen::Index>(j)] = std::stod(fields[column[j]]);
      const cdik::reference::SceneDistance measured = independent.at(q);
      const double obstacle = *std::min_element(measured.min_distance.begin(),
                                                measured.min_distance.begin() + static_cast<long>(model.chains.size()));
      const double self =
          *std::min_element(measured.min_self_distance.begin(),
                            measured.min_self_distance.begin() + static_cast<long>(model.chains.size()));
      out << fields[0] << ',' << obstacle << ',' << self << '\n';
      minimum = std::min(minimum, obstacle);
      uncovered += measured.uncovered_pairs;
      overlapping += measured.overlapping_pairs;
      ++rows;
    }
    std::cout << "{\"rows\": " << rows << ", \"voxels\": " << voxels << ", \"independent_min_distance_m\": " << minimum
              << ", \"uncovered_pairs\": " << uncovered << ", \"overlapping_pairs\": " << overlapping << "}\n";
  } catch (const std::exception& error) {
    std::cerr << "cdik-measure: error: " << error.what() << "\n";
    return 1;
  }
  return 0;
}
