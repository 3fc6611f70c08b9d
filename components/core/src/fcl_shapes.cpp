#include "cdik/core/fcl_shapes.hpp"

#include <Eigen/Geometry>

#include <algorithm>
#include <stdexcept>
#include <string>
#include <vector>

namespace cdik::core {
namespace {

// Relative tolerance of the convexity check: qhull's merged facets are planar only to round-off, so a vertex
// may sit a few ulps in front of a neighbouring triangle's plane.
constexpr double kConvexityTolerance = 1e-9;

void checkIndices(const std::vector<std::array<int, 3>>& triangles, std::size_t vertex_count, const char* what) {
  for (const auto& triangle : triangles) {
    for (const int index : triangle) {
      if (index < 0 || static_cast<std::size_t>(index) >= vertex_count) {
        throw std::invalid_argument(std::string(what) + ": triangle index " + std::to_string(index) + " outside the " +
                                    std::to_string(vertex_count) + " vertices");
      }
    }
  }
}

}  // namespace

std::shared_ptr<fcl::Convexd> makeFclConvex(const ConvexHull& hull) {
  if (hull.vertices.size() < 4 || hull.triangles.size() < 4) {
    throw std::invalid_argument("makeFclConvex: a convex polytope needs at least 4 vertices and 4 faces, got " +
                                std::to_string(hull.vertices.size()) + " and " + std::to_string(hull.triangles.size()));
  }
  checkIndices(hull.triangles, hull.vertices.size(), "makeFclConvex");

  Eigen::Vector3d lowest = hull.vertices.front();
  Eigen::Vector3d highest = hull.vertices.front();
  for (const auto& v : hull.vertices) {
    lowest = lowest.cwiseMin(v);
    highest = highest.cwiseMax(v);
  }
  const double tolerance = kConvexityTolerance * (highest - lowest).norm();
  for (std::size_t f = 0; f < hull.triangles.size(); ++f) {
    const auto& triangle = hull.triangles[f];
    const Eigen::Vector3d& a = hull.vertices[triangle[0]];
    const Eigen::Vector3d cross = (hull.vertices[triangle[1]] - a).cross(hull.vertices[triangle[2]] - a);
    if (!(cross.norm() > 0.0)) continue;  // a zero-area sliver has no plane to test against
    const Eigen::Vector3d normal = cross.normalized();
    for (const auto& v : hull.vertices) {
      const double height = normal.dot(v - a);
      if (height > tolerance) {
        throw std::invalid_argument("makeFclConvex: not convex: a vertex lies " + std::to_string(height) +
                                    " in front of face " + std::to_string(f) + " (or the faces are oriented inward)");
      }
    }
  }

  auto vertices = std::make_shared<const std::vector<Eigen::Vector3d>>(hull.vertices);
  auto faces = std::make_shared<std::vector<int>>();
  faces->reserve(4 * hull.triangles.size());
  for (const auto& triangle : hull.triangles) faces->insert(faces->end(), {3, triangle[0], triangle[1], triangle[2]});
  std::shared_ptr<fcl::Convexd> convex;
  try {
    convex = std::make_shared<fcl::Convexd>(vertices, static_cast<int>(hull.triangles.size()),
                                            std::shared_ptr<const std::vector<int>>(std::move(faces)),
                                            /*throw_if_invalid=*/true);
  } catch (const std::runtime_error& error) {
    throw std::invalid_argument(std::string("makeFclConvex: FCL rejected the hull: ") + error.what());
  }
  convex->computeLocalAABB();
  return convex;
}

std::shared_ptr<fcl::BVHModel<fcl::OBBRSSd>> makeFclMesh(const TriangleMesh& mesh) {
  if (mesh.vertices.empty() || mesh.triangles.empty()) {
    throw std::invalid_argument("makeFclMesh: the mesh is empty");
  }
  checkIndices(mesh.triangles, mesh.vertices.size(), "makeFclMesh");
  std::vector<fcl::Triangle> triangles;
  triangles.reserve(mesh.triangles.size());
  for (const auto& t : mesh.triangles) {
    triangles.emplace_back(static_cast<std::size_t>(t[0]), static_cast<std::size_t>(t[1]),
                           static_cast<std::size_t>(t[2]));
  }
  auto model = std::make_shared<fcl::BVHModel<fcl::OBBRSSd>>();
  int status = model->beginModel(static_cast<int>(triangles.size()), static_cast<int>(mesh.vertices.size()));
  if (status == fcl::BVH_OK) status = model->addSubModel(mesh.vertices, triangles);
  if (status == fcl::BVH_OK) status = model->endModel();
  if (status != fcl::BVH_OK) {
    throw std::runtime_error("makeFclMesh: FCL failed to build the BVH (BVHReturnCode " + std::to_string(status) + ")");
  }
  model->computeLocalAABB();
  return model;
}

}  // namespace cdik::core
