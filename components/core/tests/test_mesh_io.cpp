// loadTriangleMesh and writeBinaryStl: binary and ASCII STL, OBJ quads, COLLADA unit and node transforms,
// vertex joining, scale, error messages, and a write -> read round trip. UR's STLs when ../shared is there.

#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "cdik/core/mesh_io.hpp"

namespace cdik::core {
namespace {

std::string urDescriptionDir() {
  const char* from_environment = std::getenv("CDIK_SHARED_DIR");
  const std::string shared = from_environment != nullptr ? from_environment : CDIK_SHARED_DIR;
  const std::string dir = shared + "/data/ur_description";
  return std::filesystem::is_directory(dir) ? dir : std::string();
}

// A scratch folder of this test binary, emptied first.
std::filesystem::path scratchDir() {
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / "cdik_test_mesh_io";
  static const bool created = [&] {
    std::filesystem::remove_all(dir);
    return std::filesystem::create_directories(dir);
  }();
  (void)created;
  return dir;
}

std::string writeTextFile(const std::string& name, const std::string& text) {
  const std::string path = (scratchDir() / name).string();
  std::ofstream(path) << text;
  return path;
}

TriangleMesh unitCube(const Eigen::Vector3d& lowest_corner) {
  TriangleMesh cube;
  for (int i = 0; i < 8; ++i)
    cube.vertices.push_back(lowest_corner + Eigen::Vector3d(i & 1, (i >> 1) & 1, (i >> 2) & 1));
  // Outward counter-clockwise triangles, two per face.
  cube.triangles = {{0, 2, 1}, {1, 2, 3}, {4, 5, 6}, {5, 7, 6}, {0, 1, 4}, {1, 5, 4},
                    {2, 6, 3}, {3, 6, 7}, {0, 4, 2}, {2, 4, 6}, {1, 3, 5}, {3, 7, 5}};
  return cube;
}

double signedVolume(const TriangleMesh& mesh) {
  double six_volume = 0.0;
  for (const auto& t : mesh.triangles) {
    six_volume += mesh.vertices[t[0]].dot(mesh.vertices[t[1]].cross(mesh.vertices[t[2]]));
  }
  return six_volume / 6.0;
}

// Every undirected edge on exactly two triangles, in opposite directions.
bool isClosedAndConsistent(const TriangleMesh& mesh) {
  std::map<std::pair<int, int>, int> directed;
  for (const auto& t : mesh.triangles) {
    for (int k = 0; k < 3; ++k) ++directed[{t[k], t[(k + 1) % 3]}];
  }
  for (const auto& [edge, count] : directed) {
    if (count != 1 || directed.count({edge.second, edge.first}) != 1) return false;
  }
  return true;
}

TEST(MeshIo, BinaryStlRoundTrip) {
  // Coordinates that float32 cannot hold exactly: they come back within float precision.
  const TriangleMesh cube = unitCube(Eigen::Vector3d(0.1, -0.3, 1.7));
  const std::string path = (scratchDir() / "cube.stl").string();
  writeBinaryStl(path, cube);
  EXPECT_EQ(std::filesystem::file_size(path), 84u + 50u * 12u);
  const TriangleMesh back = loadTriangleMesh(path);
  ASSERT_EQ(back.vertices.size(), 8u) << "the 36 STL corners are joined into 8 vertices";
  ASSERT_EQ(back.triangles.size(), 12u);
  EXPECT_TRUE(isClosedAndConsistent(back));
  EXPECT_NEAR(signedVolume(back), 1.0, 1e-6) << "orientation survives";
  for (const auto& v : back.vertices) {
    double nearest = 1.0;
    for (const auto& original : cube.vertices) nearest = std::min(nearest, (v - original).norm());
    EXPECT_LT(nearest, 1e-6);
  }
  // Triangles map to the same corner triples.
  std::set<std::array<long, 3>> written;
  std::set<std::array<long, 3>> read;
  auto key = [](const Eigen::Vector3d& p) {
    return std::lround(p.x() * 10) * 10000 + std::lround(p.y() * 10) * 100 + std::lround(p.z() * 10);
  };
  for (const auto& t : cube.triangles)
    written.insert({key(cube.vertices[t[0]]), key(cube.vertices[t[1]]), key(cube.vertices[t[2]])});
  for (const auto& t : back.triangles)
    read.insert({key(back.vertices[t[0]]), key(back.vertices[t[1]]), key(back.vertices[t[2]])});
  EXPECT_EQ(written, read);
}

TEST(MeshIo, AsciiStlIsJoinedAndScaled) {
  const std::string path = writeTextFile("tetra_ascii.stl",
                                         "solid tetra\n"
                                         " facet normal 0 0 -1\n  outer loop\n   vertex 0 0 0\n   vertex 0 1 0\n"
                                         "   vertex 1 0 0\n  endloop\n endfacet\n"
                                         " facet normal 0 -1 0\n  outer loop\n   vertex 0 0 0\n   vertex 1 0 0\n"
                                         "   vertex 0 0 1\n  endloop\n endfacet\n"
                                         " facet normal -1 0 0\n  outer loop\n   vertex 0 0 0\n   vertex 0 0 1\n"
                                         "   vertex 0 1 0\n  endloop\n endfacet\n"
                                         " facet normal 1 1 1\n  outer loop\n   vertex 1 0 0\n   vertex 0 1 0\n"
                                         "   vertex 0 0 1\n  endloop\n endfacet\n"
                                         "endsolid tetra\n");
  const TriangleMesh tetra = loadTriangleMesh(path, Eigen::Vector3d(2.0, 3.0, 4.0));
  EXPECT_EQ(tetra.vertices.size(), 4u);
  EXPECT_EQ(tetra.triangles.size(), 4u);
  EXPECT_TRUE(isClosedAndConsistent(tetra));
  EXPECT_NEAR(signedVolume(tetra), 2.0 * 3.0 * 4.0 / 6.0, 1e-9);
  std::set<std::array<double, 3>> positions;
  for (const auto& v : tetra.vertices) positions.insert({v.x(), v.y(), v.z()});
  EXPECT_EQ(positions, (std::set<std::array<double, 3>>{{0, 0, 0}, {2, 0, 0}, {0, 3, 0}, {0, 0, 4}}));
}

TEST(MeshIo, ObjQuadsAreTriangulated) {
  const std::string path = writeTextFile("cube.obj",
                                         "o cube\n"
                                         "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\nv 0 0 1\nv 1 0 1\nv 0 1 1\nv 1 1 1\n"
                                         "f 1 3 4 2\nf 5 6 8 7\nf 1 2 6 5\nf 3 7 8 4\nf 1 5 7 3\nf 2 4 8 6\n");
  const TriangleMesh cube = loadTriangleMesh(path);
  EXPECT_EQ(cube.vertices.size(), 8u);
  EXPECT_EQ(cube.triangles.size(), 12u);
  EXPECT_TRUE(isClosedAndConsistent(cube));
  EXPECT_NEAR(signedVolume(cube), 1.0, 1e-12);
}

TEST(MeshIo, ColladaUnitAndNodeTransformAreApplied) {
  // A tetrahedron in millimetres, Z_UP, placed by its node at (10, 20, 30) mm.
  const std::string path = writeTextFile("tetra.dae", R"(<?xml version="1.0" encoding="utf-8"?>
<COLLADA xmlns="http://www.collada.org/2005/11/COLLADASchema" version="1.4.1">
  <asset><unit name="millimeter" meter="0.001"/><up_axis>Z_UP</up_axis></asset>
  <library_geometries>
    <geometry id="tetra" name="tetra">
      <mesh>
        <source id="tetra-positions">
          <float_array id="tetra-positions-array" count="12">0 0 0 100 0 0 0 100 0 0 0 100</float_array>
          <technique_common>
            <accessor source="#tetra-positions-array" count="4" stride="3">
              <param name="X" type="float"/><param name="Y" type="float"/><param name="Z" type="float"/>
            </accessor>
          </technique_common>
        </source>
        <vertices id="tetra-vertices"><input semantic="POSITION" source="#tetra-positions"/></vertices>
        <triangles count="4">
          <input semantic="VERTEX" source="#tetra-vertices" offset="0"/>
          <p>0 2 1 0 1 3 0 3 2 1 2 3</p>
        </triangles>
      </mesh>
    </geometry>
  </library_geometries>
  <library_visual_scenes>
    <visual_scene id="scene" name="scene">
      <node id="tetra-node" name="tetra-node">
        <translate>10 20 30</translate>
        <instance_geometry url="#tetra"/>
      </node>
    </visual_scene>
  </library_visual_scenes>
  <scene><instance_visual_scene url="#scene"/></scene>
</COLLADA>
)");
  const TriangleMesh tetra = loadTriangleMesh(path);
  ASSERT_EQ(tetra.vertices.size(), 4u);
  EXPECT_EQ(tetra.triangles.size(), 4u);
  const Eigen::Vector3d offset(0.01, 0.02, 0.03);
  const std::vector<Eigen::Vector3d> expected = {offset, offset + Eigen::Vector3d(0.1, 0, 0),
                                                 offset + Eigen::Vector3d(0, 0.1, 0),
                                                 offset + Eigen::Vector3d(0, 0, 0.1)};
  for (const auto& e : expected) {
    double nearest = 1.0;
    for (const auto& v : tetra.vertices) nearest = std::min(nearest, (v - e).norm());
    EXPECT_LT(nearest, 1e-7) << "missing vertex " << e.transpose() << " (z must stay up, mm become m)";
  }
}

TEST(MeshIo, ErrorsNameTheFile) {
  const std::string missing = (scratchDir() / "no_such_mesh.stl").string();
  try {
    loadTriangleMesh(missing);
    ADD_FAILURE() << "no exception";
  } catch (const std::runtime_error& error) {
    EXPECT_NE(std::string(error.what()).find(missing), std::string::npos) << error.what();
  }
  const std::string garbage = writeTextFile("garbage.dae", "this is not a mesh\n");
  EXPECT_THROW(loadTriangleMesh(garbage), std::runtime_error);
  const std::string only_lines = writeTextFile("lines.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nl 1 2\nl 2 3\n");
  try {
    loadTriangleMesh(only_lines);
    ADD_FAILURE() << "no exception";
  } catch (const std::runtime_error& error) {
    EXPECT_NE(std::string(error.what()).find(only_lines), std::string::npos) << error.what();
  }
  EXPECT_THROW(writeBinaryStl((scratchDir() / "no_such_dir" / "x.stl").string(), unitCube(Eigen::Vector3d::Zero())),
               std::runtime_error);
  TriangleMesh broken = unitCube(Eigen::Vector3d::Zero());
  broken.triangles[3][1] = 8;
  EXPECT_THROW(writeBinaryStl((scratchDir() / "broken.stl").string(), broken), std::invalid_argument);
}

TEST(MeshIo, UrCollisionMeshesAreJoined) {
  const std::string dir = urDescriptionDir();
  if (dir.empty()) GTEST_SKIP() << "UR meshes not found: set CDIK_SHARED_DIR to the folder holding data/ur_description";
  for (const std::string robot : {"ur10e", "ur5"}) {
    for (const std::string mesh_name : {"base", "shoulder", "upperarm", "forearm", "wrist1", "wrist2", "wrist3"}) {
      SCOPED_TRACE(robot + "/" + mesh_name);
      const TriangleMesh mesh = loadTriangleMesh(dir + "/meshes/" + robot + "/collision/" + mesh_name + ".stl");
      ASSERT_FALSE(mesh.triangles.empty());
      // Unshared STL corners would give 3 vertices a triangle; a closed mesh has about one per two triangles.
      EXPECT_LT(mesh.vertices.size(), mesh.triangles.size());
      std::set<std::array<double, 3>> distinct;
      for (const auto& v : mesh.vertices) distinct.insert({v.x(), v.y(), v.z()});
      EXPECT_EQ(distinct.size(), mesh.vertices.size()) << "a position appears twice";
      // UR's e-Series collision meshes are single closed shells.
      if (robot == "ur10e") {
        EXPECT_TRUE(isClosedAndConsistent(mesh));
      }
    }
  }
}

}  // namespace
}  // namespace cdik::core
