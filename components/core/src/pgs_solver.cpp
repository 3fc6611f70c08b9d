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

/// w = G lambda - eta, column by column (G is column-major), skipping the zero multipliers.
void computeVelocityResidual(const DelassusMatrix& G, const ContactVector& eta, const ContactVector& lambda,
                             ContactVector& w) {
  w = -eta;
  for (Eigen::Index j = 0; j < eta.size(); ++j) {
    if (lambda[j] != 0.0) w += lambda[j] * G.col(j);
  }
}

/// max_i |min(lambda_i, w_i)| over the rows that carry a constraint.
double naturalResidual(const DelassusMatrix& G, const ContactVector& w, const ContactVector& lambda) {
  double residual = 0.0;
  for (Eigen::Index i = 0; i < w.size(); ++i) {
    if (!(G(i, i) > kMinDiagonal)) continue;
    residual = std::max(residual, std::abs(std::min(lambda[i], w[i])));
  }
  return residual;
}

/// Direct solve of the LCP from the active set of `lambda` (its positive entries), by block principal pivoting
/// (Judice and Pires): solve G_AA x = eta_A with the others at 0; multipliers that come out non-positive leave
/// the set, rows left out whose w is violated enter it; at most kMaxPivots solves. Replaces lambda, w and
/// residual and returns true when a solution meets the tolerance; otherwise changes nothing.
bool refineActiveSet(const DelassusMatrix& G, const ContactVector& eta, double tolerance, PgsScratch& scratch,
                     ContactVector& lambda, ContactVector& w, double& residual) {
  constexpr int kMaxPivots = 8;
  const Eigen::Index s = eta.size();
  for (Eigen::Index i = 0; i < s; ++i) scratch.in_set[static_cast<std::size_t>(i)] = lambda[i] > 0.0;
  for (int pivot = 0; pivot < kMaxPivots; ++pivot) {
    int m = 0;
    for (Eigen::Index i = 0; i < s; ++i) {
      if (!scratch.in_set[static_cast<std::size_t>(i)]) continue;
      if (m == kMaxRefinedActiveSet) return false;
      scratch.active[static_cast<std::size_t>(m++)] = static_cast<int>(i);
    }
    scratch.G_active.resize(m, m);
    scratch.x.resize(m);
    for (int c = 0; c < m; ++c) {
      const int j = scratch.active[static_cast<std::size_t>(c)];
      scratch.x[c] = eta[j];
      for (int r = 0; r < m; ++r) scratch.G_active(r, c) = G(scratch.active[static_cast<std::size_t>(r)], j);
    }
    if (m > 0) {
      scratch.factor.compute(scratch.G_active);
      if (scratch.factor.info() != Eigen::Success) return false;
      scratch.factor.solveInPlace(scratch.x);
    }
    bool left = false;
    for (int c = 0; c < m; ++c) {
      if (scratch.x[c] > 0.0) continue;
      scratch.in_set[static_cast<std::size_t>(scratch.active[static_cast<std::size_t>(c)])] = false;
      left = true;
    }
    if (left) continue;
    // The candidate: x on the set, 0 elsewhere; judged on its own w, computed from scratch.
    scratch.lambda.setZero(s);
    for (int c = 0; c < m; ++c) scratch.lambda[scratch.active[static_cast<std::size_t>(c)]] = scratch.x[c];
    computeVelocityResidual(G, eta, scratch.lambda, scratch.w);
    const double candidate_residual = naturalResidual(G, scratch.w, scratch.lambda);
    if (candidate_residual <= tolerance) {
      lambda = scratch.lambda;
      w = scratch.w;
      residual = candidate_residual;
      return true;
    }
    bool entered = false;
    for (Eigen::Index i = 0; i < s; ++i) {
      if (scratch.in_set[static_cast<std::size_t>(i)] || !(G(i, i) > kMinDiagonal) || !(scratch.w[i] < -tolerance))
        continue;
      scratch.in_set[static_cast<std::size_t>(i)] = true;
      entered = true;
    }
    if (!entered) return false;
  }
  return false;
}

}  // namespace

PgsResult solveLcpPgs(const DelassusMatrix& G, const ContactVector& eta, int max_iterations, double tolerance,
                      ContactVector& lambda, PgsScratch* scratch) noexcept {
  const Eigen::Index s = eta.size();
  PgsResult result;
  for (Eigen::Index i = 0; i < s; ++i) {
    if (!(lambda[i] > 0.0) || !(G(i, i) > kMinDiagonal)) lambda[i] = 0.0;
  }
  // w = G lambda - eta is kept current through the sweep: a row update changes w by delta times G's column,
  // which costs one contiguous axpy, and only for rows whose multiplier moved (most contacts of a cycle stay
  // separated at lambda = 0 and cost a comparison). This is the same Gauss-Seidel iteration as evaluating
  // G.row(i) lambda afresh for every row, at a fraction of the work. Fixed-capacity vector: on the stack.
  ContactVector w(s);
  computeVelocityResidual(G, eta, lambda, w);
  // Stop on the natural residual, not on the change of lambda: with redundant contacts (a manifold) lambda
  // can keep moving along G's null space, which changes nothing physical.
  result.residual = naturalResidual(G, w, lambda);
  bool refinement_failed_on_this_set = false;
  while (result.residual > tolerance && result.iterations < max_iterations) {
    bool active_set_changed = false;
    for (Eigen::Index i = 0; i < s; ++i) {
      const double diagonal = G(i, i);
      if (!(diagonal > kMinDiagonal)) continue;
      const double next = std::max(0.0, lambda[i] - kRelaxation * w[i] / diagonal);
      const double delta = next - lambda[i];
      if (delta == 0.0) continue;
      active_set_changed = active_set_changed || (next > 0.0) != (lambda[i] > 0.0);
      lambda[i] = next;
      w += delta * G.col(i);
    }
    ++result.iterations;
    result.residual = naturalResidual(G, w, lambda);
    if (result.residual <= tolerance) {
      // Convergence is judged on w recomputed from scratch, so round-off of the updates cannot fake it.
      computeVelocityResidual(G, eta, lambda, w);
      result.residual = naturalResidual(G, w, lambda);
    } else if (active_set_changed) {
      refinement_failed_on_this_set = false;
    } else if (scratch != nullptr && !refinement_failed_on_this_set) {
      refinement_failed_on_this_set = !refineActiveSet(G, eta, tolerance, *scratch, lambda, w, result.residual);
    }
  }
  result.converged = result.residual <= tolerance;
  return result;
}

}  // namespace cdik::core
