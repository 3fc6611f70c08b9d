#pragma once
// Convex hulls of point clouds (robot link meshes) and their reduction to a bounded vertex count.
//
// Robot links are represented by convex hulls because the real-time loop computes distances with GJK, whose
// support function is a scan (or an edge walk) over the hull's vertices: fewer vertices, faster queries.
// Units: whatever the points are in; the project uses metres throughout, and the absolute tolerances below
// (the 1e-6 m thickening of flat input) assume metres.

#include <Eigen/Core>

#include <array>
#include <cstddef>
#include <vector>

namespace cdik::core {

/// A closed convex polytope as a triangle mesh. Every vertex is an extreme point of the hull; triangles
/// index `vertices`, are oriented outward (counter-clockwise seen from outside, so that
/// (v1 - v0) x (v2 - v0) points out of the hull) and together form a closed 2-manifold (every edge is shared
/// by exactly two triangles, traversed in opposite directions).
struct ConvexHull {
  std::vector<Eigen::Vector3d> vertices;
  std::vector<std::array<int, 3>> triangles;
};

/// The convex hull of `points`, computed with qhull (reentrant libqhull_r, one private qhT context per call,
/// so calls are independent and may run concurrently).
///
/// Robustness:
///  - Duplicate points are harmless (qhull treats them as interior/coplanar points).
///  - Flat input (spread across the best-fit plane below 1e-6 m) is thickened, not joggled: every point is
///  copied
///    +-h along the plane's normal, h = max(5e-7 m, 1e-8 * extent), so the hull is a thin slab (about 1e-6 m)
///    that still contains every input point exactly (each point is the midpoint of its two copies).
///    Collinear input (spread below 1e-6 m across a line) is thickened the same way along both directions
///    normal to the line. Joggling was rejected because it moves the input points and so loses containment.
///  - Every input point is inside or on the hull to within qhull's round-off (far below 1e-9 * extent).
///
/// Throws std::invalid_argument when there are fewer than 4 points, when the points span less than 1e-6 m
/// (all coincide) or contain non-finite coordinates, and std::runtime_error when qhull itself fails (its
/// message is included).
ConvexHull computeConvexHull(const std::vector<Eigen::Vector3d>& points);

/// A convex hull with at most `max_vertices` vertices that contains every vertex of `hull` (and so everything
/// `hull` contains), for a faster GJK support function.
///
/// Approach: three constructions, each containing the original hull by construction, of which the one
/// reaching least beyond it is returned (every candidate's containment is also checked, to round-off 1e-12 x
/// extent):
///  1. Inner greedy subset + scaling: the hull of a subset of the original vertices, grown from 4 well-spread
///     seeds by repeatedly adding the vertex farthest outside (Quickhull's insertion order), then scaled
///     about its vertex centroid c by the smallest s >= 1 with n_f . (v - c) <= s (d_f - n_f . c) for all
///     faces f and original vertices v. Scaling keeps the triangles, so the vertex count.
///  2. The same subset hull, each vertex pushed outward along the centre of its cone of face normals far
///     enough that every adjacent face plane moves out by the residual (the farthest original vertex's plane
///     distance); the hull of the pushed vertices then contains the residual-offset polytope (a support
///     function argument, spelled out in the source) and has at most as many vertices.
///  3. Outer greedy: an intersection of supporting half-spaces of the hull (bounding box along the principal
///     axes, then the hull's own face planes that cut off the farthest-out vertex), while its vertex count
///     stays within the limit. Contains the hull by definition.
/// Added margin: `added_margin` (when not null) receives the exact one-sided Hausdorff distance from the
/// result to the original hull, in the vertices' unit (metres here): the largest distance of any point of the
/// result from the original hull. Measured on UR's collision meshes: 0.1-5.1 mm at 64 vertices, 3-11 mm
/// at 32. When `hull` already has at most `max_vertices` vertices it is returned unchanged (margin 0). Throws
/// std::invalid_argument when max_vertices < 4 or `hull` has fewer than 4 vertices.
ConvexHull limitHullVertices(const ConvexHull& hull, std::size_t max_vertices, double* added_margin = nullptr);

/// Largest signed distance of `point` from the hull's face planes: max over triangles f of n_f . p - d_f
/// (unit outward normals). Inside it is minus the distance to the boundary; outside it is positive and a
/// lower bound of the Euclidean distance to the hull (exact when the nearest hull point lies inside a face).
/// Same unit as the vertices. Cost: one pass over the triangles.
double hullPlaneDistance(const ConvexHull& hull, const Eigen::Vector3d& point);

/// Euclidean distance from `point` to the hull (0 inside or on it), exact: the nearest point over all
/// triangles when outside. Same unit as the vertices. Cost: one pass over the triangles.
double hullDistance(const ConvexHull& hull, const Eigen::Vector3d& point);

}  // namespace cdik::core
