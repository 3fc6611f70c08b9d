#include "cdik/core/pgs_solver.hpp"

#include <algorithm>
#include <cmath>

namespace cdik::core {

PgsResult solveLcpPgs(const DelassusMatrix& G, const ContactVector& eta, int max_iterations, double tolerance,
                      ContactVector& lambda) noexcept {
  const Eigen::Index s = eta.size();
  PgsResult result;
  // Below this a diagonal is numerically zero: the constraint row has no effect on the joints.
  constexpr double kMinDiagonal = 1e-12;
  for (Eigen::Index i = 0; i < s; ++i) {
    if (!(lambda[i] > 0.0) || !(G(i, i) > kMinDiagonal)) lambda[i] = 0.0;
  }
  for (int sweep = 0; sweep < max_iterations; ++sweep) {
    double largest_change = 0.0;
    for (Eigen::Index i = 0; i < s; ++i) {
      const double diagonal = G(i, i);
      if (!(diagonal > kMinDiagonal)) continue;
      const double w_i = G.row(i).dot(lambda) - eta[i];
      const double updated = std::max(0.0, lambda[i] - w_i / diagonal);
      largest_change = std::max(largest_change, std::abs(updated - lambda[i]) * diagonal);
      lambda[i] = updated;
    }
    result.iterations = sweep + 1;
    if (largest_change <= tolerance) {
      result.converged = true;
      break;
    }
  }
  for (Eigen::Index i = 0; i < s; ++i) {
    if (!(G(i, i) > kMinDiagonal)) continue;
    const double w_i = G.row(i).dot(lambda) - eta[i];
    result.residual = std::max(result.residual, std::abs(std::min(lambda[i], w_i)));
  }
  return result;
}

}  // namespace cdik::core
