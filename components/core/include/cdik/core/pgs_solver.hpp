#pragma once
// Projected Gauss-Seidel for the contact LCP of eq. (5):  w = G lambda - eta,  0 <= lambda  perp  w >= 0.

#include "cdik/core/limits.hpp"

namespace cdik::core {

struct PgsResult {
  int iterations = 0;      ///< sweeps done
  double residual = 0.0;   ///< max_i |min(lambda_i, w_i)|: 0 at an exact solution (units of eta)
  bool converged = false;  ///< the residual reached the tolerance
};

/// Solves the LCP in place: `lambda` holds the warm start on entry (negative entries are projected) and the
/// solution on exit. G must be symmetric positive semi-definite (a Delassus matrix); rows whose diagonal is
/// not positive carry no constraint and get lambda = 0. Sweeps until the natural residual
/// max_i |min(lambda_i, w_i)| is at most `tolerance` (0 sweeps if the warm start already is) or the cap is
/// reached. Never allocates.
PgsResult solveLcpPgs(const DelassusMatrix& G, const ContactVector& eta, int max_iterations, double tolerance,
                      ContactVector& lambda) noexcept;

}  // namespace cdik::core
