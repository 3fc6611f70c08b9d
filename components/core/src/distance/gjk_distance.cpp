#include "cdik/core/distance/gjk_distance.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

namespace cdik::core::distance {
namespace {

using Vec = Eigen::Vector3d;

constexpr int kMaxIterations = 64;
constexpr double kRelativeGap = 1e-12;  // on |v|^2: the bounds 5e-13 |v| apart
constexpr double kTouching = 1e-18;     // |v|^2 below this (1e-9 m): touching

/// A GJK simplex: points w = a - b of the Minkowski difference with the points of a and b they come from.
struct Simplex {
  std::array<Vec, 4> w;
  std::array<Vec, 4> a;
  std::array<Vec, 4> b;
  int size = 0;
};

/// Keeps the simplex points listed in `keep` (in order) with their barycentric weights `lambda`; writes the
/// closest point v = sum lambda_i w_i.
void reduce(Simplex& s, const std::array<int, 4>& keep, const std::array<double, 4>& lambda, int count, Vec& v,
            std::array<double, 4>& weights) {
  Simplex reduced;
  v.setZero();
  for (int k = 0; k < count; ++k) {
    const auto i = static_cast<std::size_t>(keep[static_cast<std::size_t>(k)]);
    reduced.w[static_cast<std::size_t>(k)] = s.w[i];
    reduced.a[static_cast<std::size_t>(k)] = s.a[i];
    reduced.b[static_cast<std::size_t>(k)] = s.b[i];
    weights[static_cast<std::size_t>(k)] = lambda[static_cast<std::size_t>(k)];
    v += lambda[static_cast<std::size_t>(k)] * s.w[i];
  }
  reduced.size = count;
  s = reduced;
}

/// Closest point to the origin on triangle (A, B, C) = s.w[ia], s.w[ib], s.w[ic] (Ericson 5.1.5, the point
/// being the origin). Returns the kept vertex indices and weights.
int closestOnTriangle(const Simplex& s, int ia, int ib, int ic, std::array<int, 4>& keep,
                      std::array<double, 4>& lambda) {
  const Vec& A = s.w[static_cast<std::size_t>(ia)];
  const Vec& B = s.w[static_cast<std::size_t>(ib)];
  const Vec& C = s.w[static_cast<std::size_t>(ic)];
  const Vec ab = B - A;
  const Vec ac = C - A;
  const Vec ap = -A;
  const double d1 = ab.dot(ap);
  const double d2 = ac.dot(ap);
  if (d1 <= 0.0 && d2 <= 0.0) {
    keep[0] = ia;
    lambda[0] = 1.0;
    return 1;
  }
  const Vec bp = -B;
  const double d3 = ab.dot(bp);
  const double d4 = ac.dot(bp);
  if (d3 >= 0.0 && d4 <= d3) {
    keep[0] = ib;
    lambda[0] = 1.0;
    return 1;
  }
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0.0 && d1 >= 0.0 && d3 <= 0.0) {
    const double t = d1 / (d1 - d3);
    keep[0] = ia;
    keep[1] = ib;
    lambda[0] = 1.0 - t;
    lambda[1] = t;
    return 2;
  }
  const Vec cp = -C;
  const double d5 = ab.dot(cp);
  const double d6 = ac.dot(cp);
  if (d6 >= 0.0 && d5 <= d6) {
    keep[0] = ic;
    lambda[0] = 1.0;
    return 1;
  }
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0.0 && d2 >= 0.0 && d6 <= 0.0) {
    const double t = d2 / (d2 - d6);
    keep[0] = ia;
    keep[1] = ic;
    lambda[0] = 1.0 - t;
    lambda[1] = t;
    return 2;
  }
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0.0 && (d4 - d3) >= 0.0 && (d5 - d6) >= 0.0) {
    const double t = (d4 - d3) / ((d4 - d3) + (d5 - d6));
    keep[0] = ib;
    keep[1] = ic;
    lambda[0] = 1.0 - t;
    lambda[1] = t;
    return 2;
  }
  const double denominator = 1.0 / (va + vb + vc);
  keep[0] = ia;
  keep[1] = ib;
  keep[2] = ic;
  lambda[1] = vb * denominator;
  lambda[2] = vc * denominator;
  lambda[0] = 1.0 - lambda[1] - lambda[2];
  return 3;
}

/// Replaces the simplex by its smallest sub-simplex that holds the point closest to the origin, and writes that
/// point. Returns false when the origin is inside the tetrahedron (the shapes overlap).
bool closestPoint(Simplex& s, Vec& v, std::array<double, 4>& weights) {
  std::array<int, 4> keep{};
  std::array<double, 4> lambda{};
  int count = 0;
  switch (s.size) {
    case 1:
      keep[0] = 0;
      lambda[0] = 1.0;
      count = 1;
      break;
    case 2: {
      const Vec ab = s.w[1] - s.w[0];
      const double length_sq = ab.squaredNorm();
      const double t = length_sq > 0.0 ? std::clamp(-s.w[0].dot(ab) / length_sq, 0.0, 1.0) : 0.0;
      if (t <= 0.0) {
        keep[0] = 0;
        lambda[0] = 1.0;
        count = 1;
      } else if (t >= 1.0) {
        keep[0] = 1;
        lambda[0] = 1.0;
        count = 1;
      } else {
        keep = {0, 1, 0, 0};
        lambda = {1.0 - t, t, 0.0, 0.0};
        count = 2;
      }
      break;
    }
    case 3:
      count = closestOnTriangle(s, 0, 1, 2, keep, lambda);
      break;
    default: {
      // Tetrahedron (Ericson 5.1.6): the closest point over the faces the origin lies outside of.
      // A flat tetrahedron (w in the plane of the triangle, common against box faces) has no inside: every
      // face is a candidate.
      static constexpr int kFaces[4][4] = {{0, 1, 2, 3}, {0, 2, 3, 1}, {0, 3, 1, 2}, {1, 3, 2, 0}};
      const double scale =
          std::max({s.w[1].squaredNorm(), s.w[2].squaredNorm(), s.w[3].squaredNorm(), s.w[0].squaredNorm(), 1e-30});
      const double volume = (s.w[1] - s.w[0]).dot((s.w[2] - s.w[0]).cross(s.w[3] - s.w[0]));
      const bool flat = std::abs(volume) <= 1e-12 * scale * std::sqrt(scale);
      double best = std::numeric_limits<double>::infinity();
      bool outside_any = false;
      for (const auto& face : kFaces) {
        const Vec& A = s.w[static_cast<std::size_t>(face[0])];
        const Vec normal =
            (s.w[static_cast<std::size_t>(face[1])] - A).cross(s.w[static_cast<std::size_t>(face[2])] - A);
        const double origin_side = -A.dot(normal);
        const double other_side = (s.w[static_cast<std::size_t>(face[3])] - A).dot(normal);
        if (!flat && origin_side * other_side > 0.0) continue;  // the origin is on the fourth vertex's side
        outside_any = true;
        std::array<int, 4> face_keep{};
        std::array<double, 4> face_lambda{};
        const int face_count = closestOnTriangle(s, face[0], face[1], face[2], face_keep, face_lambda);
        Vec point = Vec::Zero();
        for (int k = 0; k < face_count; ++k) {
          point += face_lambda[static_cast<std::size_t>(k)] *
                   s.w[static_cast<std::size_t>(face_keep[static_cast<std::size_t>(k)])];
        }
        if (point.squaredNorm() < best) {
          best = point.squaredNorm();
          keep = face_keep;
          lambda = face_lambda;
          count = face_count;
        }
      }
      if (!outside_any) return false;
    }
  }
  reduce(s, keep, lambda, count, v, weights);
  return true;
}

}  // namespace

GjkResult gjkDistance(const SupportShape& a, const SupportShape& b) noexcept {
  GjkResult result;
  Simplex simplex;
  std::array<double, 4> weights{1.0, 0.0, 0.0, 0.0};
  Vec v = a.centre() - b.centre();
  if (!(v.squaredNorm() > 0.0)) v = Vec::UnitX();
  simplex.a[0] = a.support(-v);
  simplex.b[0] = b.support(v);
  simplex.w[0] = simplex.a[0] - simplex.b[0];
  simplex.size = 1;
  v = simplex.w[0];
  double lower = 0.0;  // of the cores' distance
  bool overlap = false;
  for (result.iterations = 1; result.iterations <= kMaxIterations; ++result.iterations) {
    const double vv = v.squaredNorm();
    if (!(vv > kTouching)) {  // also a NaN shape: reported as overlapping, never as far
      overlap = true;
      break;
    }
    const Vec pa = a.support(-v);
    const Vec pb = b.support(v);
    const Vec w = pa - pb;
    const double vw = v.dot(w);
    lower = std::max(lower, vw / std::sqrt(vv));  // every point x of a - b has v.x >= v.w
    if (vv - vw <= kRelativeGap * vv) {           // w brings no progress: v is the closest point
      result.converged = true;
      break;
    }
    bool repeated = false;
    for (int i = 0; i < simplex.size; ++i)
      repeated = repeated || (simplex.w[static_cast<std::size_t>(i)] - w).squaredNorm() == 0.0;
    if (repeated) break;
    simplex.w[static_cast<std::size_t>(simplex.size)] = w;
    simplex.a[static_cast<std::size_t>(simplex.size)] = pa;
    simplex.b[static_cast<std::size_t>(simplex.size)] = pb;
    ++simplex.size;
    Vec next;
    if (!closestPoint(simplex, next, weights)) {
      overlap = true;
      break;
    }
    v = next;
    if (next.squaredNorm() >= vv) break;  // no descent left (round-off)
  }
  const double margins = a.margin + b.margin;
  if (overlap) {
    result.overlapping = true;
    return result;
  }
  Vec core_a = Vec::Zero();
  Vec core_b = Vec::Zero();
  for (int i = 0; i < simplex.size; ++i) {
    core_a += weights[static_cast<std::size_t>(i)] * simplex.a[static_cast<std::size_t>(i)];
    core_b += weights[static_cast<std::size_t>(i)] * simplex.b[static_cast<std::size_t>(i)];
  }
  const Vec between = core_a - core_b;
  const double core_distance = between.norm();
  if (!(core_distance > margins) || !(core_distance * core_distance > kTouching)) {
    result.overlapping = true;
    return result;
  }
  const Vec n = between / core_distance;  // from b towards a
  result.p_A_S = core_a - a.margin * n;
  result.p_B_S = core_b + b.margin * n;
  result.upper_bound = core_distance - margins;
  result.lower_bound = std::max(0.0, std::min(lower, core_distance) - margins);
  result.converged = result.converged || result.upper_bound - result.lower_bound <= kGjkAcceptedGap;
  result.distance =
      result.upper_bound - result.lower_bound <= kGjkAcceptedGap ? result.upper_bound : result.lower_bound;
  return result;
}

}  // namespace cdik::core::distance
