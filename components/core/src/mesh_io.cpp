#include "cdik/core/mesh_io.hpp"

#include <assimp/config.h>
#include <assimp/postprocess.h>
#include <assimp/scene.h>
#include <assimp/Importer.hpp>

#include <Eigen/Geometry>

#include <cstdint>
#include <cstring>
#include <fstream>
#include <functional>
#include <stdexcept>
#include <string>
#include <unordered_map>

namespace cdik::core {
namespace {

// Hash of a position by its exact bit pattern: the merge is exact, never by tolerance, so that it cannot
// change the geometry (two genuinely different vertices a micrometre apart stay two vertices).
struct PositionHash {
  std::size_t operator()(const std::array<double, 3>& p) const {
    std::size_t seed = 0;
    for (const double coordinate : p) {
      std::uint64_t bits = 0;
      std::memcpy(&bits, &coordinate, sizeof bits);
      seed ^= std::hash<std::uint64_t>{}(bits) + 0x9e3779b97f4a7c15ULL + (seed << 6) + (seed >> 2);
    }
    return seed;
  }
};

class MeshBuilder {
 public:
  int vertexIndex(const Eigen::Vector3d& p) {
    // Adding 0.0 turns -0.0 into +0.0, which compares equal but has another bit pattern.
    const std::array<double, 3> key = {p.x() + 0.0, p.y() + 0.0, p.z() + 0.0};
    const auto [it, inserted] = index_of_position_.emplace(key, static_cast<int>(mesh_.vertices.size()));
    if (inserted) mesh_.vertices.push_back(p);
    return it->second;
  }
  void addTriangle(int a, int b, int c) {
    if (a == b || b == c || a == c) return;  // collapsed by the merge: no area, no orientation
    mesh_.triangles.push_back({a, b, c});
  }
  TriangleMesh take() { return std::move(mesh_); }

 private:
  TriangleMesh mesh_;
  std::unordered_map<std::array<double, 3>, int, PositionHash> index_of_position_;
};

// Appends the triangles of `node` and its descendants; X_MN is the node's pose in the file's root frame M.
void collectNode(const aiScene& scene, const aiNode& node, const aiMatrix4x4& X_MParent, const Eigen::Vector3d& scale,
                 MeshBuilder& builder) {
  const aiMatrix4x4 X_MN = X_MParent * node.mTransformation;
  for (unsigned int m = 0; m < node.mNumMeshes; ++m) {
    const aiMesh& mesh = *scene.mMeshes[node.mMeshes[m]];
    std::vector<int> index_of_local(mesh.mNumVertices);
    for (unsigned int v = 0; v < mesh.mNumVertices; ++v) {
      const aiVector3D p_M = X_MN * mesh.mVertices[v];
      index_of_local[v] = builder.vertexIndex(Eigen::Vector3d(p_M.x, p_M.y, p_M.z).cwiseProduct(scale));
    }
    for (unsigned int f = 0; f < mesh.mNumFaces; ++f) {
      const aiFace& face = mesh.mFaces[f];
      if (face.mNumIndices != 3) continue;  // points and lines left by the triangulation
      builder.addTriangle(index_of_local[face.mIndices[0]], index_of_local[face.mIndices[1]],
                          index_of_local[face.mIndices[2]]);
    }
  }
  for (unsigned int c = 0; c < node.mNumChildren; ++c) {
    collectNode(scene, *node.mChildren[c], X_MN, scale, builder);
  }
}

void putUint32(std::ofstream& out, std::uint32_t value) {
  const unsigned char bytes[4] = {static_cast<unsigned char>(value), static_cast<unsigned char>(value >> 8),
                                  static_cast<unsigned char>(value >> 16), static_cast<unsigned char>(value >> 24)};
  out.write(reinterpret_cast<const char*>(bytes), 4);
}

void putFloat(std::ofstream& out, double value) {
  const float narrow = static_cast<float>(value);
  std::uint32_t bits = 0;
  std::memcpy(&bits, &narrow, sizeof bits);
  putUint32(out, bits);  // STL is little-endian whatever the host is
}

}  // namespace

TriangleMesh loadTriangleMesh(const std::string& path, const Eigen::Vector3d& scale) {
  Assimp::Importer importer;
  // Normals, colours and texture coordinates would keep vertices with equal positions apart during the join.
  importer.SetPropertyInteger(AI_CONFIG_PP_RVC_FLAGS, aiComponent_NORMALS | aiComponent_TANGENTS_AND_BITANGENTS |
                                                          aiComponent_COLORS | aiComponent_TEXCOORDS);
  importer.SetPropertyInteger(AI_CONFIG_PP_SBP_REMOVE, aiPrimitiveType_POINT | aiPrimitiveType_LINE);
  // URDF (and RViz) read mesh coordinates as written, with z up; assimp would otherwise rotate a Z_UP
  // COLLADA file into its own Y-up convention. The COLLADA <unit> is still applied.
  importer.SetPropertyBool(AI_CONFIG_IMPORT_COLLADA_IGNORE_UP_DIRECTION, true);
  const unsigned int steps =
      aiProcess_RemoveComponent | aiProcess_Triangulate | aiProcess_JoinIdenticalVertices | aiProcess_SortByPType;
  const aiScene* scene = importer.ReadFile(path, steps);
  if (scene == nullptr || scene->mRootNode == nullptr || (scene->mFlags & AI_SCENE_FLAGS_INCOMPLETE) != 0) {
    throw std::runtime_error("loadTriangleMesh: cannot read '" + path + "': " + importer.GetErrorString());
  }
  MeshBuilder builder;
  collectNode(*scene, *scene->mRootNode, aiMatrix4x4(), scale, builder);
  TriangleMesh mesh = builder.take();
  if (mesh.triangles.empty()) {
    throw std::runtime_error("loadTriangleMesh: '" + path + "' holds no triangles");
  }
  return mesh;
}

void writeBinaryStl(const std::string& path, const TriangleMesh& mesh) {
  const auto vertex_count = static_cast<int>(mesh.vertices.size());
  for (const auto& triangle : mesh.triangles) {
    for (const int index : triangle) {
      if (index < 0 || index >= vertex_count) {
        throw std::invalid_argument("writeBinaryStl: triangle index " + std::to_string(index) + " outside the " +
                                    std::to_string(vertex_count) + " vertices");
      }
    }
  }
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  if (!out) throw std::runtime_error("writeBinaryStl: cannot open '" + path + "' for writing");

  // The 80-byte header must not begin with "solid", or readers take the file for ASCII STL.
  char header[80] = {};
  std::strncpy(header, "binary STL written by cdik", sizeof header - 1);
  out.write(header, sizeof header);
  putUint32(out, static_cast<std::uint32_t>(mesh.triangles.size()));
  for (const auto& triangle : mesh.triangles) {
    const Eigen::Vector3d& a = mesh.vertices[triangle[0]];
    const Eigen::Vector3d& b = mesh.vertices[triangle[1]];
    const Eigen::Vector3d& c = mesh.vertices[triangle[2]];
    const Eigen::Vector3d normal = (b - a).cross(c - a).normalized();
    for (const Eigen::Vector3d* p : {&normal, &a, &b, &c}) {
      for (int k = 0; k < 3; ++k) putFloat(out, (*p)[k]);
    }
    const char attribute_byte_count[2] = {0, 0};
    out.write(attribute_byte_count, 2);
  }
  out.flush();
  if (!out) throw std::runtime_error("writeBinaryStl: writing '" + path + "' failed");
}

}  // namespace cdik::core
