#include "cdik/core/convex_hull.hpp"

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>

extern "C" {
#include <libqhull_r/qhull_ra.h>
}

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <optional>
#include <stdexcept>
#include <string>
#include <unordered_map>
#include <utility>

namespace cdik::core {
namespace {

// Below this spread (m) along a direction the cloud counts as flat in that direction and is thickened, so
// that qhull never sees a degenerate (zero-volume) input: it would stop with "initial simplex is flat".
constexpr double kMinimumThickness = 1e-6;
// Relative floor of the thickening for clouds far larger than metres (keeps the slab above round-off).
constexpr double kRelativeThickness = 2e-8;

// One face plane n . x = offset with a unit outward normal n.
struct FacePlane {
  Eigen::Vector3d normal;
  double offset = 0.0;
};

std::vector<FacePlane> facePlanes(const ConvexHull& hull) {
  std::vector<FacePlane> planes;
  planes.reserve(hull.triangles.size());
  for (const auto& triangle : hull.triangles) {
    const Eigen::Vector3d& a = hull.vertices[triangle[0]];
    const Eigen::Vector3d& b = hull.vertices[triangle[1]];
    const Eigen::Vector3d& c = hull.vertices[triangle[2]];
    const Eigen::Vector3d cross = (b - a).cross(c - a);
    const double twice_area = cross.norm();
    // A zero-area sliver has no plane of its own; its edges are covered by its neighbours' planes.
    if (!(twice_area > 0.0)) continue;
    const Eigen::Vector3d normal = cross / twice_area;
    planes.push_back({normal, normal.dot(a)});
  }
  return planes;
}

double extentOf(const std::vector<Eigen::Vector3d>& points) {
  Eigen::Vector3d lowest = points.front();
  Eigen::Vector3d highest = points.front();
  for (const auto& p : points) {
    lowest = lowest.cwiseMin(p);
    highest = highest.cwiseMax(p);
  }
  return (highest - lowest).norm();
}

double maxPlaneDistance(const std::vector<FacePlane>& planes, const Eigen::Vector3d& point) {
  double worst = -std::numeric_limits<double>::infinity();
  for (const auto& plane : planes) worst = std::max(worst, plane.normal.dot(point) - plane.offset);
  return worst;
}

// Owns one qhull run: its context, the captured error text, and the cleanup, whatever way we leave.
class QhullRun {
 public:
  QhullRun() {
    error_stream_ = open_memstream(&error_text_, &error_size_);
    qh_zero(&qh_, error_stream_);
  }
  ~QhullRun() {
    qh_freeqhull(&qh_, !qh_ALL);
    int long_bytes_left = 0;
    int long_blocks_left = 0;
    qh_memfreeshort(&qh_, &long_bytes_left, &long_blocks_left);
    if (error_stream_ != nullptr) std::fclose(error_stream_);
    std::free(error_text_);
  }
  QhullRun(const QhullRun&) = delete;
  QhullRun& operator=(const QhullRun&) = delete;

  // Returns qhull's exit code (0 on success). `coordinates` holds 3 doubles per point and must outlive *this.
  int run(std::vector<double>& coordinates) {
    // Default options only: in 3-d qhull then merges coplanar facets (pre-merge 'C-0'), so that each facet is
    // a convex polygon with extreme vertices; we triangulate those ourselves with consistent orientation.
    char options[] = "qhull";
    const int point_count = static_cast<int>(coordinates.size() / 3);
    return qh_new_qhull(&qh_, 3, point_count, coordinates.data(), False, options, nullptr, error_stream_);
  }

  std::string errorText() {
    if (error_stream_ == nullptr) return "(qhull's message could not be captured)";
    std::fflush(error_stream_);
    return error_text_ != nullptr ? std::string(error_text_, error_size_) : std::string();
  }

  qhT* context() { return &qh_; }

 private:
  qhT qh_{};
  FILE* error_stream_ = nullptr;
  char* error_text_ = nullptr;
  std::size_t error_size_ = 0;
};

// Reads the hull out of a finished qhull run. Each (possibly merged, non-triangular) facet is a planar convex
// polygon: its vertices are sorted by angle about the facet's outward normal and fanned into triangles, which
// makes every triangle counter-clockwise seen from outside.
ConvexHull extractHull(qhT* qh, const std::vector<double>& coordinates) {
  ConvexHull hull;
  std::unordered_map<int, int> hull_index_of_point;
  auto hullIndex = [&](vertexT* vertex) {
    const int point_id = qh_pointid(qh, vertex->point);
    const auto [it, inserted] = hull_index_of_point.emplace(point_id, static_cast<int>(hull.vertices.size()));
    if (inserted) {
      const double* p = &coordinates[3 * static_cast<std::size_t>(point_id)];
      hull.vertices.emplace_back(p[0], p[1], p[2]);
    }
    return it->second;
  };

  facetT* facet = nullptr;
  vertexT* vertex = nullptr;
  vertexT** vertexp = nullptr;
  std::vector<std::pair<double, int>> polygon;  // (angle about the normal, hull vertex index)
  FORALLfacets {
    const Eigen::Vector3d normal(facet->normal[0], facet->normal[1], facet->normal[2]);
    polygon.clear();
    Eigen::Vector3d centre = Eigen::Vector3d::Zero();
    FOREACHvertex_(facet->vertices) {
      const int index = hullIndex(vertex);
      polygon.emplace_back(0.0, index);
      centre += hull.vertices[index];
    }
    if (polygon.size() < 3) continue;
    centre /= static_cast<double>(polygon.size());
    // An orthonormal basis (u, w) of the facet plane with u x w = normal: increasing angle is then
    // counter-clockwise seen from outside.
    const Eigen::Vector3d u = normal.unitOrthogonal();
    const Eigen::Vector3d w = normal.cross(u);
    for (auto& [angle, index] : polygon) {
      const Eigen::Vector3d offset = hull.vertices[index] - centre;
      angle = std::atan2(offset.dot(w), offset.dot(u));
    }
    std::sort(polygon.begin(), polygon.end());
    for (std::size_t i = 1; i + 1 < polygon.size(); ++i) {
      hull.triangles.push_back({polygon[0].second, polygon[i].second, polygon[i + 1].second});
    }
  }
  return hull;
}

// ---------------------------------------------------------------------------------------------------------
// Vertex reduction. Each method below yields a hull with at most N vertices that contains the original
// points (by construction; limitHullVertices verifies it again); they differ in how much they add.
// ---------------------------------------------------------------------------------------------------------

// Euclidean distance from p to triangle abc (closest point by Voronoi regions of the vertices and edges).
double pointTriangleDistance(const Eigen::Vector3d& p, const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                             const Eigen::Vector3d& c) {
  const Eigen::Vector3d ab = b - a, ac = c - a, ap = p - a;
  const double d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0.0 && d2 <= 0.0) return ap.norm();
  const Eigen::Vector3d bp = p - b;
  const double d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0.0 && d4 <= d3) return bp.norm();
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0.0 && d1 >= 0.0 && d3 <= 0.0) return (p - (a + d1 / (d1 - d3) * ab)).norm();
  const Eigen::Vector3d cp = p - c;
  const double d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0.0 && d5 <= d6) return cp.norm();
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0.0 && d2 >= 0.0 && d6 <= 0.0) return (p - (a + d2 / (d2 - d6) * ac)).norm();
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0.0 && d4 - d3 >= 0.0 && d5 - d6 >= 0.0) {
    return (p - (b + (d4 - d3) / ((d4 - d3) + (d5 - d6)) * (c - b))).norm();
  }
  const double denominator = 1.0 / (va + vb + vc);
  return (p - (a + vb * denominator * ab + vc * denominator * ac)).norm();
}

double distanceOutside(const ConvexHull& hull, const std::vector<FacePlane>& planes, const Eigen::Vector3d& p) {
  if (maxPlaneDistance(planes, p) <= 0.0) return 0.0;  // inside or on the boundary
  double distance = std::numeric_limits<double>::infinity();
  for (const auto& t : hull.triangles) {
    distance =
        std::min(distance, pointTriangleDistance(p, hull.vertices[t[0]], hull.vertices[t[1]], hull.vertices[t[2]]));
  }
  return distance;
}

// How far the grown hull reaches beyond the original one: max over its vertices of the Euclidean distance to
// the original hull. Distance to a convex set is a convex function, so this maximum over the vertices is the
// maximum over the whole grown hull (the one-sided Hausdorff distance).
double reachBeyond(const ConvexHull& original, const std::vector<FacePlane>& original_planes, const ConvexHull& grown) {
  double reach = 0.0;
  for (const auto& w : grown.vertices) reach = std::max(reach, distanceOutside(original, original_planes, w));
  return reach;
}

// Inner greedy: the hull of a subset of the original vertices, grown one vertex at a time by the vertex lying
// farthest outside (the insertion order of Quickhull). Adding a point outside a hull adds exactly one vertex
// (it may swallow others), so the count cannot overshoot max_vertices. Each vertex is offered at most once,
// so that the loop ends even if qhull judges one a coplanar point (outside by round-off only).
ConvexHull innerSubsetHull(const std::vector<Eigen::Vector3d>& original, std::size_t max_vertices, double negligible) {
  // Four well-spread seeds: farthest from the centroid, farthest from that, farthest from their line,
  // farthest from their plane.
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
  for (const auto& v : original) centroid += v;
  centroid /= static_cast<double>(original.size());
  auto argmax = [&](auto&& score) {
    std::size_t best = 0;
    for (std::size_t i = 1; i < original.size(); ++i) {
      if (score(original[i]) > score(original[best])) best = i;
    }
    return best;
  };
  const std::size_t seed0 = argmax([&](const Eigen::Vector3d& v) { return (v - centroid).squaredNorm(); });
  const Eigen::Vector3d a = original[seed0];
  const std::size_t seed1 = argmax([&](const Eigen::Vector3d& v) { return (v - a).squaredNorm(); });
  const Eigen::Vector3d line = (original[seed1] - a).normalized();
  const std::size_t seed2 = argmax([&](const Eigen::Vector3d& v) { return (v - a).cross(line).squaredNorm(); });
  const Eigen::Vector3d plane_normal = line.cross(original[seed2] - a).normalized();
  const std::size_t seed3 = argmax([&](const Eigen::Vector3d& v) { return std::abs(plane_normal.dot(v - a)); });

  std::vector<bool> offered(original.size(), false);
  for (const std::size_t seed : {seed0, seed1, seed2, seed3}) offered[seed] = true;
  ConvexHull reduced = computeConvexHull({original[seed0], original[seed1], original[seed2], original[seed3]});
  while (reduced.vertices.size() < max_vertices) {
    const std::vector<FacePlane> planes = facePlanes(reduced);
    double farthest_distance = negligible;
    std::size_t farthest = original.size();
    for (std::size_t i = 0; i < original.size(); ++i) {
      if (offered[i]) continue;
      const double distance = maxPlaneDistance(planes, original[i]);
      if (distance > farthest_distance) {
        farthest_distance = distance;
        farthest = i;
      }
    }
    if (farthest == original.size()) break;
    offered[farthest] = true;
    std::vector<Eigen::Vector3d> subset = reduced.vertices;
    subset.push_back(original[farthest]);
    reduced = computeConvexHull(subset);
  }
  return reduced;
}

// Grows an inner hull by uniform scaling about its vertex centroid c (strictly inside): v is inside
// c + s (H - c) iff n . (v - c) <= s (d - n . c) for every face. Keeps the triangles; good on compact shapes,
// poor on long links (the far ends move by (s - 1) times their distance from c).
ConvexHull scaledToContain(const ConvexHull& inner, const std::vector<Eigen::Vector3d>& points) {
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();
  for (const auto& v : inner.vertices) centre += v;
  centre /= static_cast<double>(inner.vertices.size());
  double scale = 1.0;
  for (const auto& plane : facePlanes(inner)) {
    const double face_offset = plane.offset - plane.normal.dot(centre);  // > 0: the centre is inside
    for (const auto& v : points) scale = std::max(scale, plane.normal.dot(v - centre) / face_offset);
  }
  scale *= 1.0 + 1e-12;  // round-off allowance, so that containment survives the scaling itself
  ConvexHull grown = inner;
  for (auto& v : grown.vertices) v = centre + scale * (v - centre);
  return grown;
}

// Grows an inner hull by pushing every vertex v out by u_v with n_f . u_v >= delta for each face f at v,
// where delta exceeds the residual (the largest plane distance of a point outside), and taking the hull Q of
// the pushed vertices. Q contains every point: each lies in P = {x : n_f . x <= d_f + delta for all f}, and
// for a direction n = sum mu_f n_f (mu >= 0) in the normal cone of a vertex v, the support functions satisfy
// h_Q(n) >= n . (v + u_v) >= sum mu_f (d_f + delta) >= h_P(n) (h_P is sublinear); the normal cones cover all
// directions, so P lies in Q. u_v points along the centre of the cone of face normals at v (smallest
// enclosing cap, Badoiu-Clarkson iterations). nullopt when a cone is too wide to push.
std::optional<ConvexHull> pushedToContain(const ConvexHull& inner, double residual, double extent) {
  const std::size_t vertex_count = inner.vertices.size();
  std::vector<std::vector<Eigen::Vector3d>> face_normals_at(vertex_count);
  for (const auto& triangle : inner.triangles) {
    const Eigen::Vector3d& a = inner.vertices[triangle[0]];
    const Eigen::Vector3d cross = (inner.vertices[triangle[1]] - a).cross(inner.vertices[triangle[2]] - a);
    if (!(cross.norm() > 1e-12 * extent * extent)) continue;  // a sliver's normal is round-off
    for (const int index : triangle) face_normals_at[index].push_back(cross.normalized());
  }
  std::vector<Eigen::Vector3d> push_per_delta(vertex_count);
  for (std::size_t i = 0; i < vertex_count; ++i) {
    const std::vector<Eigen::Vector3d>& normals = face_normals_at[i];
    if (normals.empty()) return std::nullopt;
    Eigen::Vector3d centre = normals.front();
    for (int step = 1; step <= 200; ++step) {
      const Eigen::Vector3d* farthest = &normals.front();
      for (const auto& n : normals) {
        if ((n - centre).squaredNorm() > (*farthest - centre).squaredNorm()) farthest = &n;
      }
      centre += (*farthest - centre) / (step + 1.0);
    }
    if (!(centre.norm() > 0.0)) return std::nullopt;
    const Eigen::Vector3d direction = centre.normalized();
    double worst_cosine = 1.0;
    for (const auto& n : normals) worst_cosine = std::min(worst_cosine, n.dot(direction));
    constexpr double kWidestCone = 0.1;  // cosine: a wider cone would need a push of more than 10 delta
    if (worst_cosine < kWidestCone) return std::nullopt;
    push_per_delta[i] = direction / worst_cosine;
  }
  const double delta = residual * (1.0 + 1e-9) + 1e-12 * extent;
  std::vector<Eigen::Vector3d> pushed(vertex_count);
  for (std::size_t i = 0; i < vertex_count; ++i) pushed[i] = inner.vertices[i] + delta * push_per_delta[i];
  return computeConvexHull(pushed);
}

// The vertices of the bounded polytope {x : n_i . x <= d_i}, with `centre` strictly inside, by polar duality:
// plane i maps to the point n_i / (d_i - n_i . centre); each face a . y = b of the dual hull maps back to the
// vertex centre + a / b. Triangles of one merged dual face give the same vertex; they are merged.
std::vector<Eigen::Vector3d> halfspaceIntersectionVertices(const std::vector<FacePlane>& planes,
                                                           const Eigen::Vector3d& centre, double extent) {
  std::vector<Eigen::Vector3d> dual;
  dual.reserve(planes.size());
  for (const auto& plane : planes) dual.push_back(plane.normal / (plane.offset - plane.normal.dot(centre)));
  const ConvexHull dual_hull = computeConvexHull(dual);
  std::vector<Eigen::Vector3d> vertices;
  for (const auto& plane : facePlanes(dual_hull)) {
    const Eigen::Vector3d vertex = centre + plane.normal / plane.offset;
    bool seen = false;
    for (const auto& v : vertices) seen = seen || (v - vertex).norm() < 1e-9 * extent;
    if (!seen) vertices.push_back(vertex);
  }
  return vertices;
}

// Outer greedy: an intersection of supporting half-spaces of the original hull, which contains it by
// construction. Starts from the bounding box along the principal axes and repeatedly adds the original face
// plane most violated by the polytope's farthest-out vertex, while the polytope has at most max_vertices
// vertices. Good on long links, where scaling is poor. nullopt when not even the box fits (max_vertices < 8).
std::optional<ConvexHull> outerPlaneHull(const ConvexHull& original, const std::vector<FacePlane>& original_planes,
                                         std::size_t max_vertices, double extent) {
  if (max_vertices < 8) return std::nullopt;
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();
  for (const auto& v : original.vertices) centre += v;
  centre /= static_cast<double>(original.vertices.size());
  Eigen::Matrix3d scatter = Eigen::Matrix3d::Zero();
  for (const auto& v : original.vertices) scatter += (v - centre) * (v - centre).transpose();
  const Eigen::Matrix3d axes = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(scatter).eigenvectors();
  std::vector<FacePlane> planes;
  for (int axis = 0; axis < 3; ++axis) {
    for (const double sign : {-1.0, 1.0}) {
      const Eigen::Vector3d normal = sign * axes.col(axis);
      double offset = -std::numeric_limits<double>::infinity();
      for (const auto& v : original.vertices) offset = std::max(offset, normal.dot(v));
      planes.push_back({normal, offset});
    }
  }
  ConvexHull polytope = computeConvexHull(halfspaceIntersectionVertices(planes, centre, extent));
  const double negligible = 1e-12 * extent;
  for (std::size_t step = 0; step < original_planes.size(); ++step) {
    double worst = negligible;
    const FacePlane* cut = nullptr;
    for (const auto& w : polytope.vertices) {
      for (const auto& plane : original_planes) {
        const double excess = plane.normal.dot(w) - plane.offset;
        if (excess > worst) {
          worst = excess;
          cut = &plane;
        }
      }
    }
    if (cut == nullptr) break;
    planes.push_back(*cut);
    ConvexHull next = computeConvexHull(halfspaceIntersectionVertices(planes, centre, extent));
    if (next.vertices.size() > max_vertices) break;
    polytope = std::move(next);
  }
  // Round-off allowance: the vertices come from plane intersections.
  for (auto& v : polytope.vertices) v = centre + (1.0 + 1e-12) * (v - centre);
  return polytope;
}

}  // namespace

ConvexHull computeConvexHull(const std::vector<Eigen::Vector3d>& points) {
  if (points.size() < 4) {
    throw std::invalid_argument("computeConvexHull: a 3-d hull needs at least 4 points, got " +
                                std::to_string(points.size()));
  }
  for (const auto& p : points) {
    if (!p.allFinite()) throw std::invalid_argument("computeConvexHull: a point has a non-finite coordinate");
  }

  // Principal axes of the cloud tell whether it is flat (or a line) and along which directions.
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
  for (const auto& p : points) centroid += p;
  centroid /= static_cast<double>(points.size());
  Eigen::Matrix3d scatter = Eigen::Matrix3d::Zero();
  for (const auto& p : points) scatter += (p - centroid) * (p - centroid).transpose();
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> principal(scatter);
  const Eigen::Matrix3d axes = principal.eigenvectors();  // columns, by increasing spread
  Eigen::Vector3d lowest = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity());
  Eigen::Vector3d highest = -lowest;
  for (const auto& p : points) {
    const Eigen::Vector3d q = axes.transpose() * (p - centroid);
    lowest = lowest.cwiseMin(q);
    highest = highest.cwiseMax(q);
  }
  const Eigen::Vector3d spread = highest - lowest;
  const double extent = spread.maxCoeff();
  if (!(extent >= kMinimumThickness)) {
    throw std::invalid_argument("computeConvexHull: the " + std::to_string(points.size()) +
                                " points coincide (they span " + std::to_string(extent) +
                                " m, less than 1e-6 m); a hull needs a volume");
  }
  const double thickness = std::max(kMinimumThickness, kRelativeThickness * extent);
  std::vector<Eigen::Vector3d> thicken_directions;
  for (int axis = 0; axis < 2; ++axis) {
    if (spread[axis] < thickness) thicken_directions.push_back(axes.col(axis));
  }

  // Each flat direction doubles the cloud: copies at +-thickness/2, whose midpoint is the original point.
  std::vector<Eigen::Vector3d> cloud = points;
  for (const auto& direction : thicken_directions) {
    std::vector<Eigen::Vector3d> thickened;
    thickened.reserve(2 * cloud.size());
    for (const auto& p : cloud) {
      thickened.push_back(p + 0.5 * thickness * direction);
      thickened.push_back(p - 0.5 * thickness * direction);
    }
    cloud = std::move(thickened);
  }

  std::vector<double> coordinates;
  coordinates.reserve(3 * cloud.size());
  for (const auto& p : cloud) coordinates.insert(coordinates.end(), {p.x(), p.y(), p.z()});

  QhullRun qhull;
  const int exit_code = qhull.run(coordinates);
  if (exit_code != 0) {
    throw std::runtime_error("computeConvexHull: qhull failed (exit code " + std::to_string(exit_code) + ") on " +
                             std::to_string(points.size()) + " points: " + qhull.errorText());
  }
  ConvexHull hull = extractHull(qhull.context(), coordinates);
  if (hull.vertices.size() < 4 || hull.triangles.size() < 4) {
    throw std::runtime_error("computeConvexHull: qhull returned a degenerate hull (" +
                             std::to_string(hull.vertices.size()) + " vertices)");
  }
  return hull;
}

double hullPlaneDistance(const ConvexHull& hull, const Eigen::Vector3d& point) {
  return maxPlaneDistance(facePlanes(hull), point);
}

double hullDistance(const ConvexHull& hull, const Eigen::Vector3d& point) {
  return distanceOutside(hull, facePlanes(hull), point);
}

ConvexHull limitHullVertices(const ConvexHull& hull, std::size_t max_vertices, double* added_margin) {
  if (max_vertices < 4) {
    throw std::invalid_argument("limitHullVertices: max_vertices must be at least 4, got " +
                                std::to_string(max_vertices));
  }
  const std::vector<Eigen::Vector3d>& original = hull.vertices;
  if (original.size() < 4) {
    throw std::invalid_argument("limitHullVertices: the hull has only " + std::to_string(original.size()) +
                                " vertices");
  }
  if (added_margin != nullptr) *added_margin = 0.0;
  if (original.size() <= max_vertices) return hull;

  const double extent = extentOf(original);
  const std::vector<FacePlane> original_planes = facePlanes(hull);
  const ConvexHull inner = innerSubsetHull(original, max_vertices, 1e-12 * extent);
  double residual = 0.0;  // how far the farthest original vertex lies outside the inner hull's planes
  {
    const std::vector<FacePlane> inner_planes = facePlanes(inner);
    for (const auto& v : original) residual = std::max(residual, maxPlaneDistance(inner_planes, v));
  }

  std::vector<ConvexHull> candidates = {scaledToContain(inner, original)};
  if (auto pushed = pushedToContain(inner, residual, extent)) candidates.push_back(std::move(*pushed));
  if (auto outer = outerPlaneHull(hull, original_planes, max_vertices, extent)) {
    candidates.push_back(std::move(*outer));
  }

  // Keep the candidate that reaches least beyond the original hull, among those that pass the check.
  const double round_off = 1e-12 * extent;
  std::size_t best = candidates.size();
  double best_reach = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < candidates.size(); ++i) {
    if (candidates[i].vertices.size() > max_vertices) continue;
    const std::vector<FacePlane> planes = facePlanes(candidates[i]);
    bool contains_all = true;
    for (const auto& v : original) contains_all = contains_all && maxPlaneDistance(planes, v) <= round_off;
    if (!contains_all) continue;
    const double reach = reachBeyond(hull, original_planes, candidates[i]);
    if (reach < best_reach) {
      best_reach = reach;
      best = i;
    }
  }
  // The scaled hull contains the points by construction, so only a broken invariant gets here.
  if (best == candidates.size()) throw std::logic_error("limitHullVertices: no candidate contains the hull");
  if (added_margin != nullptr) *added_margin = best_reach;
  return std::move(candidates[best]);
}

}  // namespace cdik::core
