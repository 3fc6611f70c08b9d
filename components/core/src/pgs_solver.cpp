#include "cdik/core/pgs_solver.hpp"

#include <algorithm>
#include <cmath>

namespace cdik::core {
namespace {

// Below this a diagonal is numerically zero: the constraint row has no effect on the joints.
constexpr double kMinDiagonal = 1e-12;
// Successive over-relaxation of the Gauss-Seidel sweep: contacts of neighbouring links push along nearly the
// same direction, so G is ill-conditioned and plain PGS (1.0) converges slowly. Must stay in (0, 2).
constexpr double kRelaxation = 1.5;

/// max_i |min(lambda_i, w_i)| over the rows that carry a constraint.
double naturalResidual(const DelassusMatrix& G, const ContactVector& eta, const ContactVector& lambda) {
  double residual = 0.0;
  for (Eigen::Index i = 0; i < eta.size(); ++i) {
    if (!(G(i, i) > kMinDiagonal)) continue;
    const double w_i = G.row(i).dot(lambda) - eta[i];
    residual = std::max(residual, std::abs(std::min(lambda[i], w_i)));
  }
  return residual;
}

}  // namespace

PgsResult solveLcpPgs(const DelassusMatrix& G, const ContactVector& eta, int max_iterations, double tolerance,
                      ContactVector& lambda) noexcept {
  const Eigen::Index s = eta.size();
  PgsResult result;
  for (Eigen::Index i = 0; i < s; ++i) {
    if (!(lambda[i] > 0.0) || !(G(i, i) > kMinDiagonal)) lambda[i] = 0.0;
  }
  // Stop on the natural residual, not on the change of lambda: with redundant contacts (a manifold) lambda
  // can keep moving along G's null space, which changes nothing physical.
  result.residual = naturalResidual(G, eta, lambda);
  while (result.residual > tolerance && result.iterations < max_iterations) {
    for (Eigen::Index i = 0; i < s; ++i) {
      const double diagonal = G(i, i);
      if (!(diagonal > kMinDiagonal)) continue;
      const double w_i = G.row(i).dot(lambda) - eta[i];
      lambda[i] = std::max(0.0, lambda[i] - kRelaxation * w_i / diagonal);
    }
    ++result.iterations;
    result.residual = naturalResidual(G, eta, lambda);
  }
  result.converged = result.residual <= tolerance;
  return result;
}

}  // namespace cdik::core
