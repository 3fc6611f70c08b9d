#pragma once
// Triangle meshes from files (collision meshes of links, non-convex obstacles) and binary STL output.
// Units: vertex coordinates are in metres after COLLADA's <unit> conversion, times `scale`; STL and OBJ
// carry no unit and are taken as metres.

#include <Eigen/Core>

#include <array>
#include <string>
#include <vector>

namespace cdik::core {

/// An indexed triangle mesh with shared vertices (no duplicated positions); triangles index `vertices`.
struct TriangleMesh {
  std::vector<Eigen::Vector3d> vertices;
  std::vector<std::array<int, 3>> triangles;
};

/// Loads every triangle of a mesh file (STL binary or ASCII, COLLADA .dae, Wavefront .obj, or anything else
/// assimp reads) in the file's root frame M: polygons are triangulated, each mesh of the scene is moved by
/// its node's accumulated transform, COLLADA's <unit> is applied (a millimetre DAE comes out in metres), then
/// `scale` is applied per axis in frame M (as a URDF <mesh scale> is). COLLADA's <up_axis> is deliberately
/// not applied: assimp would rotate a Z_UP file into its own Y-up convention, whereas URDF and RViz take mesh
/// coordinates as written (UR's Z_UP visual meshes need exactly that). Positions that are
/// bit-identical after this are merged into one vertex (STL stores three private copies per triangle), and
/// triangles that collapse to fewer than three distinct vertices are dropped.
/// Throws std::runtime_error naming `path` and assimp's reason when the file cannot be read, and when it
/// holds no triangles (e.g. only points or lines).
TriangleMesh loadTriangleMesh(const std::string& path, const Eigen::Vector3d& scale = Eigen::Vector3d::Ones());

/// Writes `mesh` as a binary STL (little-endian, float32 coordinates: about 7 significant digits survive,
/// i.e. well under a micrometre for link-sized meshes in metres). Facet normals are computed from the
/// triangles. Throws std::runtime_error naming `path` when the file cannot be written, and
/// std::invalid_argument when a triangle indexes outside `vertices`.
void writeBinaryStl(const std::string& path, const TriangleMesh& mesh);

}  // namespace cdik::core
