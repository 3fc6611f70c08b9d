// cdik-bimanual-path: writes the operator's path on the bimanual scene that deploy/report.sh runs (bimanual_path.hpp).
#include <CLI/CLI.hpp>

#include <iostream>

#include "cdik/core/scene_builder.hpp"
#include "cdik/core/scene_file.hpp"
#include "cdik/tools/bimanual_path.hpp"

int main(int argc, char** argv) {
  CLI::App app{"cdik-bimanual-path: both hands reach for the central box, then hand over, as a trajectory CSV"};
  std::string scene_name = "bimanual_ur5", out_path;
  app.add_option("--scene", scene_name, "scene file or embedded scene name with two chains");
  app.add_option("--out", out_path, "output CSV")->required();
  CLI11_PARSE(app, argc, argv);
  try {
    const cdik::core::SceneFile scene = cdik::core::loadSceneFile(scene_name);
    const cdik::core::SceneModel model = cdik::core::buildScene(scene.spec);
    const auto samples = cdik::tools::makeBimanualPath(model);
    cdik::tools::writeTrajectoryCsv(out_path, samples);
    std::cout << "cdik-bimanual-path: " << samples.size() << " samples over " << samples.back().t << " s -> "
              << out_path << "\n";
  } catch (const std::exception& error) {
    std::cerr << "cdik-bimanual-path: error: " << error.what() << "\n";
    return 1;
  }
  return 0;
}
