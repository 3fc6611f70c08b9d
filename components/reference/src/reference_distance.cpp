#include "cdik/reference/reference_distance.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

namespace cdik::reference {
namespace {

using Vec = Eigen::Vector3d;
constexpr double kCertificateGap = 1e-8;  // m: the widest gap between the bounds accepted

Vec onSegment(const Vec& p, const Vec& a, const Vec& b) {
  const Vec ab = b - a;
  const double length_sq = ab.squaredNorm();
  if (length_sq == 0.0) return a;
  return a + std::clamp((p - a).dot(ab) / length_sq, 0.0, 1.0) * ab;
}

/// The triangle's point nearest p: the plane's foot when it falls inside, else the nearest of the three sides.
Vec onTriangle(const Vec& p, const Vec& a, const Vec& b, const Vec& c) {
  const Vec n = (b - a).cross(c - a);
  const double area_sq = n.squaredNorm();
  if (area_sq > 1e-30) {
    const Vec foot = p - ((p - a).dot(n) / area_sq) * n;
    if ((b - a).cross(foot - a).dot(n) >= 0.0 && (c - b).cross(foot - b).dot(n) >= 0.0 &&
        (a - c).cross(foot - c).dot(n) >= 0.0) {
      return foot;
    }
  }
  Vec best = onSegment(p, a, b);
  for (const Vec& q : {onSegment(p, b, c), onSegment(p, c, a)}) {
    if ((q - p).squaredNorm() < (best - p).squaredNorm()) best = q;
  }
  return best;
}

/// Nearest points of segments [a0, a1], [b0, b1]: the interior stationary point when it lies inside both, else
/// the best of the four endpoint-to-segment answers (where any boundary minimum lies).
std::pair<Vec, Vec> segmentPair(const Vec& a0, const Vec& a1, const Vec& b0, const Vec& b1) {
  std::pair<Vec, Vec> best{a0, onSegment(a0, b0, b1)};
  auto consider = [&](const Vec& p, const Vec& q) {
    if ((p - q).squaredNorm() < (best.first - best.second).squaredNorm()) best = {p, q};
  };
  consider(a1, onSegment(a1, b0, b1));
  consider(onSegment(b0, a0, a1), b0);
  consider(onSegment(b1, a0, a1), b1);
  const Vec u = a1 - a0;
  const Vec v = b1 - b0;
  const Vec w = a0 - b0;
  const double uu = u.dot(u), uv = u.dot(v), vv = v.dot(v), uw = u.dot(w), vw = v.dot(w);
  const double det = uu * vv - uv * uv;
  if (det > 1e-24 * uu * vv) {
    const double s = (uv * vw - vv * uw) / det;
    const double t = (uu * vw - uv * uw) / det;
    if (s > 0.0 && s < 1.0 && t > 0.0 && t < 1.0) consider(a0 + s * u, b0 + t * v);
  }
  return best;
}

struct Features {
  std::vector<std::pair<int, int>> edges;
  std::vector<std::pair<Vec, double>> triangle_spheres;
  std::vector<std::pair<Vec, double>> edge_spheres;
};

Features features(const Polytope& P) {
  Features f;
  for (const auto& t : P.triangles) {
    for (int k = 0; k < 3; ++k) {
      int i = t[static_cast<std::size_t>(k)];
      int j = t[static_cast<std::size_t>((k + 1) % 3)];
      if (i > j) std::swap(i, j);
      f.edges.emplace_back(i, j);
    }
    const Vec c = (P.vertices[static_cast<std::size_t>(t[0])] + P.vertices[static_cast<std::size_t>(t[1])] +
                   P.vertices[static_cast<std::size_t>(t[2])]) /
                  3.0;
    double r = 0.0;
    for (int i : t) r = std::max(r, (P.vertices[static_cast<std::size_t>(i)] - c).norm());
    f.triangle_spheres.emplace_back(c, r);
  }
  std::sort(f.edges.begin(), f.edges.end());
  f.edges.erase(std::unique(f.edges.begin(), f.edges.end()), f.edges.end());
  for (const auto& [i, j] : f.edges) {
    const Vec& a = P.vertices[static_cast<std::size_t>(i)];
    const Vec& b = P.vertices[static_cast<std::size_t>(j)];
    f.edge_spheres.emplace_back(0.5 * (a + b), 0.5 * (b - a).norm());
  }
  return f;
}

double polytopeSupport(const Polytope& P, const Vec& n) {
  double best = -std::numeric_limits<double>::infinity();
  for (const Vec& v : P.vertices) best = std::max(best, n.dot(v));
  return best;
}

Vec cylinderSupport(const Cylinder& C, const Vec& d) {
  const Vec local = C.R.transpose() * d;
  Vec s(0.0, 0.0, local.z() >= 0.0 ? C.half_length : -C.half_length);
  const double radial = std::hypot(local.x(), local.y());
  if (radial > 0.0) {
    s.x() = C.radius * local.x() / radial;
    s.y() = C.radius * local.y() / radial;
  }
  return C.R * s + C.p;
}

/// The cylinder's point nearest x; `inside` when x is in the solid.
Vec onCylinder(const Cylinder& C, const Vec& x, bool& inside) {
  Vec local = C.R.transpose() * (x - C.p);
  const double radial = std::hypot(local.x(), local.y());
  inside = radial <= C.radius && std::abs(local.z()) <= C.half_length;
  if (radial > C.radius) {
    local.x() *= C.radius / radial;
    local.y() *= C.radius / radial;
  }
  local.z() = std::clamp(local.z(), -C.half_length, C.half_length);
  return C.R * local + C.p;
}

/// Keeps (p, q) in `best` when they are nearer than its points.
void keepNearer(Answer& best, const Vec& p, const Vec& q) {
  const double d = (p - q).norm();
  if (d < best.distance) {
    best.distance = d;
    best.p_A = p;
    best.p_B = q;
  }
}

/// `support_A` = max over A of n.x, `support_B` = min over B of n.y, n the unit vector from p_A to p_B: the slab
/// between them separates A from B, so its width bounds the distance from below.
Answer certify(Answer answer, double support_A, double support_B) {
  answer.distance = (answer.p_B - answer.p_A).norm();
  answer.lower_bound = support_B - support_A;
  answer.certified = answer.distance > 0.0 && answer.distance - answer.lower_bound <= kCertificateGap;
  return answer;
}

}  // namespace

Polytope placed(const fcl::Convexd& convex, const Eigen::Isometry3d& X_SG) {
  Polytope P;
  for (const Vec& v : convex.getVertices()) P.vertices.push_back(X_SG * v);
  const auto& faces = convex.getFaces();
  for (std::size_t k = 0; k < faces.size();) {
    const int count = faces[k];
    for (int i = 1; i + 1 < count; ++i) {  // a fan over each face polygon
      P.triangles.push_back(
          {faces[k + 1], faces[k + 1 + static_cast<std::size_t>(i)], faces[k + 2 + static_cast<std::size_t>(i)]});
    }
    k += static_cast<std::size_t>(count) + 1;
  }
  return P;
}

Polytope boxPolytope(const Eigen::Isometry3d& X_SB, const Vec& half) {
  Polytope P;
  for (int i = 0; i < 8; ++i) {
    P.vertices.push_back(
        X_SB * Vec((i & 1) ? half.x() : -half.x(), (i & 2) ? half.y() : -half.y(), (i & 4) ? half.z() : -half.z()));
  }
  // Two triangles a face; the orientation does not matter to the reference.
  P.triangles = {{0, 1, 3}, {0, 3, 2}, {4, 5, 7}, {4, 7, 6}, {0, 1, 5}, {0, 5, 4},
                 {2, 3, 7}, {2, 7, 6}, {0, 2, 6}, {0, 6, 4}, {1, 3, 7}, {1, 7, 5}};
  return P;
}

Polytope trianglePolytope(const Vec& a, const Vec& b, const Vec& c) {
  Polytope P;
  P.vertices = {a, b, c};
  P.triangles = {{0, 1, 2}};
  return P;
}

Answer distance(const Polytope& A, const Polytope& B) {
  const Features fa = features(A);
  const Features fb = features(B);
  Answer best;
  best.distance = std::numeric_limits<double>::infinity();
  auto consider = [&best](const Vec& p, const Vec& q) { keepNearer(best, p, q); };
  for (const Vec& a : A.vertices) {
    for (const Vec& b : B.vertices) consider(a, b);
  }
  auto vertexAgainstTriangles = [&](const Vec& p, const Polytope& P, const Features& f, bool p_is_A) {
    for (std::size_t t = 0; t < P.triangles.size(); ++t) {
      const auto& [c, r] = f.triangle_spheres[t];
      if ((p - c).norm() - r >= best.distance) continue;
      const auto& tri = P.triangles[t];
      const Vec q =
          onTriangle(p, P.vertices[static_cast<std::size_t>(tri[0])], P.vertices[static_cast<std::size_t>(tri[1])],
                     P.vertices[static_cast<std::size_t>(tri[2])]);
      if (p_is_A)
        consider(p, q);
      else
        consider(q, p);
    }
  };
  for (const Vec& a : A.vertices) vertexAgainstTriangles(a, B, fb, true);
  for (const Vec& b : B.vertices) vertexAgainstTriangles(b, A, fa, false);
  for (std::size_t i = 0; i < fa.edges.size(); ++i) {
    for (std::size_t j = 0; j < fb.edges.size(); ++j) {
      if ((fa.edge_spheres[i].first - fb.edge_spheres[j].first).norm() - fa.edge_spheres[i].second -
              fb.edge_spheres[j].second >=
          best.distance) {
        continue;
      }
      const auto [p, q] = segmentPair(A.vertices[static_cast<std::size_t>(fa.edges[i].first)],
                                      A.vertices[static_cast<std::size_t>(fa.edges[i].second)],
                                      B.vertices[static_cast<std::size_t>(fb.edges[j].first)],
                                      B.vertices[static_cast<std::size_t>(fb.edges[j].second)]);
      consider(p, q);
    }
  }
  const Vec n = (best.p_B - best.p_A).normalized();
  return certify(best, polytopeSupport(A, n), -polytopeSupport(B, -n));
}

Answer distance(const Polytope& A, const Sphere& B) {
  Answer best;
  double nearest = std::numeric_limits<double>::infinity();
  for (const auto& tri : A.triangles) {
    const Vec q =
        onTriangle(B.centre, A.vertices[static_cast<std::size_t>(tri[0])], A.vertices[static_cast<std::size_t>(tri[1])],
                   A.vertices[static_cast<std::size_t>(tri[2])]);
    if ((q - B.centre).norm() < nearest) {
      nearest = (q - B.centre).norm();
      best.p_A = q;
    }
  }
  if (!(nearest > B.radius)) return best;
  const Vec n = (B.centre - best.p_A) / nearest;
  best.p_B = B.centre - B.radius * n;
  return certify(best, polytopeSupport(A, n), n.dot(B.centre) - B.radius);
}

Answer distance(const Polytope& A, const Cylinder& B) {
  const Features fa = features(A);
  Answer best;
  best.distance = std::numeric_limits<double>::infinity();
  bool overlap = false;
  auto consider = [&best](const Vec& p, const Vec& q) { keepNearer(best, p, q); };
  for (const Vec& a : A.vertices) {
    bool inside = false;
    consider(a, onCylinder(B, a, inside));
    overlap = overlap || inside;
  }
  if (overlap) return Answer{};
  // Edges: the distance to a convex solid is convex along a segment; a golden-section search finds its minimum.
  const Vec axis = B.R.col(2);
  const Vec axis_a = B.p - B.half_length * axis;
  const Vec axis_b = B.p + B.half_length * axis;
  for (const auto& [i, j] : fa.edges) {
    const Vec& a = A.vertices[static_cast<std::size_t>(i)];
    const Vec& b = A.vertices[static_cast<std::size_t>(j)];
    const auto [on_edge, on_axis] = segmentPair(a, b, axis_a, axis_b);
    if ((on_edge - on_axis).norm() - B.radius >= best.distance) continue;  // the enclosing capsule's bound
    auto f = [&](double t) {
      bool inside = false;
      const Vec x = a + t * (b - a);
      return (onCylinder(B, x, inside) - x).norm();
    };
    constexpr double kGolden = 0.6180339887498949;
    double lo = 0.0, hi = 1.0;
    double x1 = hi - kGolden * (hi - lo), x2 = lo + kGolden * (hi - lo);
    double f1 = f(x1), f2 = f(x2);
    for (int k = 0; k < 200 && hi - lo > 1e-15; ++k) {
      if (f1 <= f2) {
        hi = x2, x2 = x1, f2 = f1, x1 = hi - kGolden * (hi - lo), f1 = f(x1);
      } else {
        lo = x1, x1 = x2, f1 = f2, x2 = lo + kGolden * (hi - lo), f2 = f(x2);
      }
    }
    // The search locates t only to about 1e-8 (the distance is flat at its minimum); alternating projections
    // between the edge and the solid sharpen the points so that the certificate's slab is tight.
    Vec x = a + 0.5 * (lo + hi) * (b - a);
    bool inside = false;
    Vec on = onCylinder(B, x, inside);
    for (int k = 0; k < 1000 && !inside; ++k) {  // linear convergence: stop when the points no longer move
      const Vec next = onSegment(on, a, b);
      const bool settled = (next - x).squaredNorm() < 1e-34;
      x = next;
      on = onCylinder(B, x, inside);
      if (settled) break;
    }
    if (inside) return Answer{};
    consider(x, on);
  }
  // Faces: the cylinder's support point towards a face, when it falls over the face's interior.
  for (const auto& tri : A.triangles) {
    const Vec& a = A.vertices[static_cast<std::size_t>(tri[0])];
    const Vec& b = A.vertices[static_cast<std::size_t>(tri[1])];
    const Vec& c = A.vertices[static_cast<std::size_t>(tri[2])];
    const Vec normal = (b - a).cross(c - a);
    if (!(normal.squaredNorm() > 1e-30)) continue;
    for (const double sign : {1.0, -1.0}) {
      const Vec m = sign * normal.normalized();
      const Vec s = cylinderSupport(B, -m);
      const double height = m.dot(s - a);
      if (!(height > 0.0)) continue;
      const Vec foot = s - height * m;
      if ((onTriangle(foot, a, b, c) - foot).norm() > 1e-12) continue;
      consider(foot, s);
    }
  }
  const Vec n = (best.p_B - best.p_A).normalized();
  return certify(best, polytopeSupport(A, n), n.dot(cylinderSupport(B, -n)));
}

Answer meshDistance(const Polytope& A, const Polytope& mesh_B) {
  Vec centre = Vec::Zero();
  for (const Vec& v : A.vertices) centre += v;
  centre /= static_cast<double>(A.vertices.size());
  double radius = 0.0;
  for (const Vec& v : A.vertices) radius = std::max(radius, (v - centre).norm());
  Answer best;
  best.distance = std::numeric_limits<double>::infinity();
  best.certified = true;
  for (const auto& tri : mesh_B.triangles) {
    const Vec& a = mesh_B.vertices[static_cast<std::size_t>(tri[0])];
    const Vec& b = mesh_B.vertices[static_cast<std::size_t>(tri[1])];
    const Vec& c = mesh_B.vertices[static_cast<std::size_t>(tri[2])];
    if ((onTriangle(centre, a, b, c) - centre).norm() - radius >= best.distance) continue;
    const Answer d = distance(A, trianglePolytope(a, b, c));
    if (!d.certified) return Answer{};
    if (d.distance < best.distance) best = d;
  }
  return best;
}

}  // namespace cdik::reference
