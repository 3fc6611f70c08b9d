// cdik_interop_box_octomap: writes an OctoMap binary file (.bt) of one box of occupied voxels, for the Python
// obstacle node of the interop suite (it publishes the file as octomap_server would). The tree is built exactly
// as the obstacle component's tests and cdik-octomap-table build theirs (voxels whose centres are inside the
// box, set occupied, inner nodes updated, pruned), so the interop scenario's map is the ur10e_box box.
#include <CLI/CLI.hpp>

#include <iostream>

#include "support/octomap_fixtures.hpp"

int main(int argc, char** argv) {
  CLI::App app{"cdik_interop_box_octomap: a box of occupied voxels as an OctoMap .bt file"};
  std::string out;
  double resolution = 0.02;                    // m, voxel edge
  std::vector<double> center{0.0, -0.8, 0.0};  // m, box centre in the map frame
  std::vector<double> size{0.36, 0.24, 0.36};  // m, full edge lengths
  app.add_option("--out", out, "the .bt file to write")->required();
  app.add_option("--resolution", resolution, "voxel edge, m")->check(CLI::PositiveNumber);
  app.add_option("--center", center, "box centre x,y,z, m")->delimiter(',')->expected(3);
  app.add_option("--size", size, "box edges x,y,z, m")->delimiter(',')->expected(3);
  CLI11_PARSE(app, argc, argv);
  octomap::OcTree tree = cdik::obstacles::testing::boxTree(resolution, Eigen::Vector3d(center[0], center[1], center[2]),
                                                           Eigen::Vector3d(size[0], size[1], size[2]));
  if (!tree.writeBinary(out)) {
    std::cerr << "cdik_interop_box_octomap: cannot write " << out << "\n";
    return 1;
  }
  std::cout << "cdik_interop_box_octomap: " << tree.getNumLeafNodes() << " leaves at " << resolution << " m -> " << out
            << "\n";
  return 0;
}
