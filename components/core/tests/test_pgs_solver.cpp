// Projected Gauss-Seidel against exact solutions of small LCPs (enumeration of every active set).
#include <gtest/gtest.h>

#include <Eigen/Cholesky>

#include <random>

#include "cdik/core/pgs_solver.hpp"

namespace cdik::core {
namespace {

/// The unique solution of the LCP with symmetric positive definite G, by trying every active set.
Eigen::VectorXd exactLcpSolution(const Eigen::MatrixXd& G, const Eigen::VectorXd& eta) {
  const int s = static_cast<int>(eta.size());
  for (int mask = 0; mask < (1 << s); ++mask) {
    std::vector<int> active;
    for (int i = 0; i < s; ++i) {
      if (mask & (1 << i)) active.push_back(i);
    }
    Eigen::VectorXd lambda = Eigen::VectorXd::Zero(s);
    if (!active.empty()) {
      Eigen::MatrixXd G_aa(active.size(), active.size());
      Eigen::VectorXd eta_a(active.size());
      for (std::size_t r = 0; r < active.size(); ++r) {
        eta_a[static_cast<Eigen::Index>(r)] = eta[active[r]];
        for (std::size_t c = 0; c < active.size(); ++c) {
          G_aa(static_cast<Eigen::Index>(r), static_cast<Eigen::Index>(c)) = G(active[r], active[c]);
        }
      }
      const Eigen::VectorXd lambda_a = G_aa.ldlt().solve(eta_a);
      for (std::size_t r = 0; r < active.size(); ++r) lambda[active[r]] = lambda_a[static_cast<Eigen::Index>(r)];
    }
    const Eigen::VectorXd w = G * lambda - eta;
    if ((lambda.array() >= -1e-12).all() && (w.array() >= -1e-10).all() && std::abs(lambda.dot(w)) < 1e-10) {
      return lambda;
    }
  }
  ADD_FAILURE() << "no active set solves the LCP";
  return Eigen::VectorXd::Zero(s);
}

TEST(PgsSolver, MatchesExactSolutionsOfRandomLcps) {
  std::mt19937 rng(3);
  std::normal_distribution<double> normal(0.0, 1.0);
  for (int trial = 0; trial < 300; ++trial) {
    const int s = 1 + trial % 6;
    const int dof = 6 + trial % 7;
    Eigen::MatrixXd A(s, dof);
    for (int r = 0; r < s; ++r) {
      for (int c = 0; c < dof; ++c) A(r, c) = normal(rng);
    }
    const Eigen::MatrixXd G_dense = A * A.transpose() + 0.05 * Eigen::MatrixXd::Identity(s, s);
    Eigen::VectorXd eta_dense(s);
    for (int i = 0; i < s; ++i) eta_dense[i] = normal(rng);
    DelassusMatrix G = G_dense;
    ContactVector eta = eta_dense;
    ContactVector lambda = ContactVector::Zero(s);
    const PgsResult result = solveLcpPgs(G, eta, 20000, 1e-14, lambda);
    const Eigen::VectorXd expected = exactLcpSolution(G_dense, eta_dense);
    EXPECT_TRUE(result.converged) << "trial " << trial;
    EXPECT_LT(result.residual, 1e-8) << "trial " << trial;
    EXPECT_LT((Eigen::VectorXd(lambda) - expected).norm(), 1e-6 * std::max(1.0, expected.norm())) << "trial " << trial;
  }
}

TEST(PgsSolver, WarmStartAtTheSolutionConvergesInOneSweep) {
  DelassusMatrix G(2, 2);
  G << 2.0, 0.5, 0.5, 1.0;
  ContactVector eta(2);
  eta << 1.0, -1.0;  // second constraint inactive: lambda = (0.5, 0)
  ContactVector lambda = ContactVector::Zero(2);
  solveLcpPgs(G, eta, 1000, 1e-15, lambda);
  EXPECT_NEAR(lambda[0], 0.5, 1e-12);
  EXPECT_EQ(lambda[1], 0.0);
  const PgsResult again = solveLcpPgs(G, eta, 1000, 1e-12, lambda);
  EXPECT_EQ(again.iterations, 0);
  EXPECT_TRUE(again.converged);
}

TEST(PgsSolver, RowsWithoutEffectGetZeroAndNegativeWarmStartsAreProjected) {
  DelassusMatrix G = DelassusMatrix::Zero(2, 2);
  G(1, 1) = 4.0;
  ContactVector eta(2);
  eta << 3.0, 2.0;
  ContactVector lambda(2);
  lambda << 7.0, -3.0;
  const PgsResult result = solveLcpPgs(G, eta, 100, 1e-14, lambda);
  EXPECT_EQ(lambda[0], 0.0);
  EXPECT_NEAR(lambda[1], 0.5, 1e-14);
  EXPECT_TRUE(result.converged);
}

TEST(PgsSolver, ReportsIterationCapWhenNotConverged) {
  DelassusMatrix G(2, 2);
  G << 1.0, 0.999, 0.999, 1.0;  // nearly singular: PGS converges slowly
  ContactVector eta(2);
  eta << 1.0, 1.2;
  ContactVector lambda = ContactVector::Zero(2);
  const PgsResult result = solveLcpPgs(G, eta, 3, 1e-15, lambda);
  EXPECT_EQ(result.iterations, 3);
  EXPECT_FALSE(result.converged);
  EXPECT_GT(result.residual, 0.0);
}

TEST(PgsSolver, ActiveSetRefinementGivesTheExactSolutionInFewSweeps) {
  // Redundant, nearly parallel contact rows (a manifold, neighbouring links): plain PGS crawls here.
  std::mt19937 rng(11);
  std::normal_distribution<double> normal(0.0, 1.0);
  PgsScratch scratch;
  int plain_sweeps = 0, refined_sweeps = 0;
  for (int trial = 0; trial < 200; ++trial) {
    const int s = 2 + trial % 9;
    Eigen::MatrixXd A(s, 6);
    const Eigen::VectorXd shared = Eigen::VectorXd::NullaryExpr(6, [&] { return normal(rng); });
    for (int r = 0; r < s; ++r) {
      for (int c = 0; c < 6; ++c) A(r, c) = shared[c] + 0.05 * normal(rng);
    }
    Eigen::MatrixXd G_dense = A * A.transpose();
    G_dense.diagonal() *= 1.001;
    Eigen::VectorXd eta_dense(s);
    for (int i = 0; i < s; ++i) eta_dense[i] = normal(rng);
    const DelassusMatrix G = G_dense;
    const ContactVector eta = eta_dense;
    ContactVector plain = ContactVector::Zero(s), refined = ContactVector::Zero(s);
    const PgsResult plain_result = solveLcpPgs(G, eta, 100000, 1e-9, plain);
    const PgsResult refined_result = solveLcpPgs(G, eta, 100000, 1e-9, refined, &scratch);
    const Eigen::VectorXd expected = exactLcpSolution(G_dense, eta_dense);
    ASSERT_TRUE(refined_result.converged) << "trial " << trial;
    EXPECT_LE(refined_result.residual, 1e-9) << "trial " << trial;
    EXPECT_LT((Eigen::VectorXd(refined) - expected).norm(), 1e-6 * std::max(1.0, expected.norm())) << "trial " << trial;
    plain_sweeps += plain_result.iterations;
    refined_sweeps += refined_result.iterations;
  }
  // The same solutions, in a small fraction of the sweeps.
  EXPECT_LT(refined_sweeps * 10, plain_sweeps) << refined_sweeps << " vs " << plain_sweeps;
}

TEST(PgsSolver, ActiveSetRefinementStillReportsTheIterationCap) {
  DelassusMatrix G(2, 2);
  G << 1.0, 0.999, 0.999, 1.0;
  ContactVector eta(2);
  eta << 1.0, 1.2;
  ContactVector lambda = ContactVector::Zero(2);
  PgsScratch scratch;
  // The cap is honoured with or without refinement; one sweep is not enough to settle the active set.
  const PgsResult capped = solveLcpPgs(G, eta, 1, 1e-15, lambda, &scratch);
  EXPECT_EQ(capped.iterations, 1);
  EXPECT_FALSE(capped.converged);
  lambda.setZero();
  const PgsResult result = solveLcpPgs(G, eta, 500, 1e-12, lambda, &scratch);
  EXPECT_TRUE(result.converged);
  EXPECT_NEAR(lambda[0], 0.0, 1e-12);
  EXPECT_NEAR(lambda[1], 1.2, 1e-12);
}

}  // namespace
}  // namespace cdik::core
