#pragma once
// FCL collision geometries from the project's own geometry types: convex hulls for robot links (GJK on
// fcl::Convex) and BVH triangle meshes for non-convex obstacles. Units: those of the input (metres).

#include <fcl/geometry/bvh/BVH_model.h>
#include <fcl/geometry/shape/convex.h>
#include <fcl/math/bv/OBBRSS.h>

#include <memory>

#include "cdik/core/convex_hull.hpp"
#include "cdik/core/mesh_io.hpp"

namespace cdik::core {

/// An fcl::Convexd with the hull's vertices and triangles (FCL faces [3, i0, i1, i2, 3, ...],
/// counter-clockwise seen from outside), its local AABB computed.
///
/// FCL 0.7 validates only the topology (watertight, every vertex on a face) and trusts the geometry; with
/// more than 32 vertices its support function (used by the libccd solver) hill-climbs over vertex neighbours,
/// which is right only on a true convex polytope. So this checks, and throws std::invalid_argument when it
/// fails: at least 4 vertices, indices in range, every vertex on or behind every face plane (within 1e-9 of
/// the hull's extent), and FCL's own topology check (constructed with throw_if_invalid = true). The input
/// should come from computeConvexHull / limitHullVertices, which meet all of this.
std::shared_ptr<fcl::Convexd> makeFclConvex(const ConvexHull& hull);

/// A BVH (OBBRSS) triangle model of a possibly non-convex mesh, finished (endModel) and with its local AABB
/// computed. Throws std::invalid_argument for an empty mesh or indices out of range, std::runtime_error when
/// FCL reports an error while building the model.
std::shared_ptr<fcl::BVHModel<fcl::OBBRSSd>> makeFclMesh(const TriangleMesh& mesh);

}  // namespace cdik::core
