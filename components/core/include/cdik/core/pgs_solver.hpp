#pragma once
// Projected Gauss-Seidel for the contact LCP of eq. (5):  w = G lambda - eta,  0 <= lambda  perp  w >= 0.

#include <Eigen/Cholesky>

#include <array>

#include "cdik/core/limits.hpp"

namespace cdik::core {

struct PgsResult {
  int iterations = 0;      ///< sweeps done
  double residual = 0.0;   ///< max_i |min(lambda_i, w_i)|: 0 at an exact solution (units of eta)
  bool converged = false;  ///< the residual reached the tolerance
};

/// Active sets up to this size are refined by a direct solve (see solveLcpPgs); larger ones are left to PGS.
/// Below 32 Eigen's Cholesky runs unblocked, which keeps the refinement free of heap and of large temporaries.
inline constexpr int kMaxRefinedActiveSet = 31;

/// Preallocated scratch of the active-set refinement (part of the motion core's Workspace).
struct PgsScratch {
  using ActiveMatrix =
      Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, kMaxRefinedActiveSet, kMaxRefinedActiveSet>;
  using ActiveVector = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kMaxRefinedActiveSet, 1>;
  ActiveMatrix G_active;
  Eigen::LLT<ActiveMatrix> factor;
  ActiveVector x;        ///< the active multipliers
  ContactVector lambda;  ///< the candidate solution
  ContactVector w;       ///< its velocity residual
  std::array<int, kMaxConstraintRows> active{};
  std::array<bool, kMaxConstraintRows> in_set{};
};

/// Solves the LCP in place: `lambda` holds the warm start on entry (negative entries are projected) and the
/// solution on exit. G must be symmetric positive semi-definite (a Delassus matrix); rows whose diagonal is
/// not positive carry no constraint and get lambda = 0. Sweeps until the natural residual
/// max_i |min(lambda_i, w_i)| is at most `tolerance` (0 sweeps if the warm start already is) or the cap is
/// reached.
///
/// With `scratch`, a sweep that leaves the set of positive multipliers unchanged is followed (once per set) by
/// a direct solve from that active set (G_AA lambda_A = eta_A, the others 0, with a few block pivots when
/// multipliers leave or violated rows enter); it is accepted only when it meets the same residual test, else
/// the sweeps go on from where they were. PGS on an ill-conditioned G (contacts of neighbouring links,
/// manifolds) finds the active set in a few sweeps but then needs hundreds to converge on it; the direct
/// solve ends that at once and gives the LCP's solution to round-off. Never allocates.
PgsResult solveLcpPgs(const DelassusMatrix& G, const ContactVector& eta, int max_iterations, double tolerance,
                      ContactVector& lambda, PgsScratch* scratch = nullptr) noexcept;

}  // namespace cdik::core
