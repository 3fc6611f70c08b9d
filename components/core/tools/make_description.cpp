// make_description <out_share_dir>: writes the embedded robot descriptions as a ROS-style package tree,
//   <out>/cdik_description/urdf/<robot>.urdf
//   <out>/cdik_description/meshes/<robot>/collision/<mesh>.stl
// with the URDFs' meshes referenced as package://cdik_description/meshes/<robot>/collision/<mesh>.stl.

#include <exception>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <stdexcept>
#include <string>

#include "cdik/core/embedded_description.hpp"
#include "cdik/core/mesh_io.hpp"

namespace {

void writeText(const std::filesystem::path& path, const std::string& text) {
  std::ofstream out(path, std::ios::trunc);
  out << text;
  out.flush();
  if (!out) throw std::runtime_error("cannot write '" + path.string() + "'");
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::cerr << "usage: " << argv[0] << " <out_share_dir>\n"
              << "writes <out_share_dir>/cdik_description/{urdf,meshes} for the embedded robots\n";
    return 2;
  }
  try {
    const std::filesystem::path package = std::filesystem::path(argv[1]) / "cdik_description";
    for (const std::string& robot : cdik::core::embeddedRobotNames()) {
      const std::filesystem::path mesh_dir = package / "meshes" / robot / "collision";
      std::filesystem::create_directories(mesh_dir);
      std::filesystem::create_directories(package / "urdf");
      for (const std::string& mesh : cdik::core::embeddedLinkMeshNames()) {
        cdik::core::writeBinaryStl((mesh_dir / (mesh + ".stl")).string(), cdik::core::embeddedLinkMesh(robot, mesh));
      }
      const std::string prefix = "package://cdik_description/meshes/" + robot + "/collision/";
      writeText(package / "urdf" / (robot + ".urdf"), cdik::core::embeddedRobotUrdf(robot, prefix));
    }
  } catch (const std::exception& error) {
    std::cerr << "make_description: " << error.what() << "\n";
    return 1;
  }
  return 0;
}
