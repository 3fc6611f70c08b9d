// cdik-frames: the core's forward kinematics of recorded joint positions, named as the tf frames are named
// (scene_frames.hpp), for checking what /tf says against the core: each row of --commands (a CSV "t,<joint>..."
// in scene joint order, e.g. what the interop listener writes) gives one row per chain link and tool:
//   t,frame,x,y,z,qx,qy,qz,qw     (the frame's pose in the scene frame, m and a unit quaternion)
#include <CLI/CLI.hpp>

#include <fstream>
#include <iomanip>
#include <iostream>
#include <sstream>

#include "cdik/core/kinematics.hpp"
#include "cdik/core/scene_builder.hpp"
#include "cdik/visual/scene_frames.hpp"

namespace {

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> fields;
  std::stringstream stream(line);
  std::string field;
  while (std::getline(stream, field, ',')) fields.push_back(field);
  return fields;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"cdik-frames: the core's forward kinematics of joint positions, by tf frame name"};
  std::string scene_name = "ur10e_box";
  std::string commands_path;
  std::string out_path;
  app.add_option("--scene", scene_name, "embedded scene name or scene YAML");
  app.add_option("--commands", commands_path, "CSV: t,<joint>... in scene joint order")->required();
  app.add_option("--out", out_path, "CSV written: t,frame,x,y,z,qx,qy,qz,qw")->required();
  CLI11_PARSE(app, argc, argv);
  try {
    const cdik::core::SceneFile scene = cdik::core::loadSceneFile(scene_name);
    const cdik::core::SceneModel model = cdik::core::buildScene(scene.spec);
    const cdik::visual::SceneFrames frames(scene, model);
    std::ifstream in(commands_path);
    std::string line;
    if (!std::getline(in, line)) throw std::runtime_error(commands_path + ": empty");
    const std::size_t columns = split(line).size();
    if (columns != static_cast<std::size_t>(model.total_dof) + 1) {
      throw std::runtime_error(commands_path + ": " + std::to_string(columns - 1) + " joints, the scene has " +
                               std::to_string(model.total_dof));
    }
    std::ofstream out(out_path);
    out << "t,frame,x,y,z,qx,qy,qz,qw\n" << std::setprecision(17);
    std::size_t rows = 0;
    while (std::getline(in, line)) {
      const std::vector<std::string> fields = split(line);
      if (fields.size() != columns) continue;
      cdik::core::SceneVector q(model.total_dof);
      for (int j = 0; j < model.total_dof; ++j) q[j] = std::stod(fields[static_cast<std::size_t>(j) + 1]);
      for (std::size_t c = 0; c < model.chains.size(); ++c) {
        const cdik::core::ChainModel& chain = model.chains[c];
        cdik::core::ChainKinematics kinematics;
        cdik::core::forwardKinematics(chain, q.data() + chain.dof_offset, kinematics);
        auto write = [&](const std::string& frame, const Eigen::Isometry3d& X_SF) {
          const Eigen::Quaterniond rotation(X_SF.linear());
          const Eigen::Vector3d p = X_SF.translation();
          out << fields[0] << ',' << frame << ',' << p.x() << ',' << p.y() << ',' << p.z() << ',' << rotation.x() << ','
              << rotation.y() << ',' << rotation.z() << ',' << rotation.w() << '\n';
        };
        for (int link = 0; link <= chain.dof(); ++link) {
          write(frames.linkFrame(static_cast<int>(c), link), kinematics.X_SL[static_cast<std::size_t>(link)]);
        }
        write(frames.toolFrame(static_cast<int>(c)), kinematics.X_ST);
      }
      ++rows;
    }
    std::cout << "cdik-frames: " << rows << " configurations -> " << out_path << "\n";
    return 0;
  } catch (const std::exception& error) {
    std::cerr << "cdik-frames: " << error.what() << "\n";
    return 2;
  }
}
