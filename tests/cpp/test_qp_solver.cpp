// The reusable ProxQP wrapper: presolve, scaling and polish leave the optimum unchanged,
// a reused solver answers like a fresh one, and each status says what the solve achieved.
#include <gtest/gtest.h>

#include <Eigen/LU>
#include <limits>
#include <random>

#include "memnav/control/qp_solver.hpp"

namespace memnav {
namespace {

// Controller-shaped: (v, omega, slack) with weights 1, 0.05, 1e4, a box, random rows that
// a known interior point satisfies.
QpProblem random_controller_qp(std::mt19937& rng, int m) {
  std::normal_distribution<double> normal;
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  QpProblem p;
  p.hessian = Eigen::Vector3d(2.0, 0.1, 2e4).asDiagonal();
  p.linear = Eigen::Vector3d(-2.0 * unit(rng), 0.1 * normal(rng), 0.0);
  p.x_lower = Eigen::Vector3d(-0.2, -1.0, 0.0);
  p.x_upper = Eigen::Vector3d(0.8, 1.0, 1e3);
  const Eigen::Vector3d inside(0.3, 0.0, 0.0);
  p.rows = Eigen::MatrixXd(m, 3);
  p.row_lower = Eigen::VectorXd(m);
  for (int i = 0; i < m; ++i) {
    p.rows.row(i) << normal(rng), 0.1 * normal(rng), i == 0 ? 1.0 : 0.0;
    p.row_lower[i] = p.rows.row(i).dot(inside) - 0.3 * unit(rng);
  }
  return p;
}

// The optimum by brute force over the active sets (n = 3): every subset of at most three
// constraints held as equalities, keep the feasible KKT point of lowest cost.
double brute_force_cost(const QpProblem& p) {
  const Eigen::Index n = p.hessian.rows();
  std::vector<std::pair<Eigen::RowVectorXd, double>> all;
  for (Eigen::Index i = 0; i < p.rows.rows(); ++i) all.emplace_back(p.rows.row(i), p.row_lower[i]);
  for (Eigen::Index j = 0; j < n; ++j) {
    Eigen::RowVectorXd e = Eigen::RowVectorXd::Zero(n);
    e[j] = 1.0;
    all.emplace_back(e, p.x_lower[j]);
    all.emplace_back(-e, -p.x_upper[j]);
  }
  const auto cost = [&](const Eigen::VectorXd& x) { return 0.5 * x.dot(p.hessian * x) + p.linear.dot(x); };
  const auto feasible = [&](const Eigen::VectorXd& x) {
    for (const auto& [a, b] : all) {
      if (a.dot(x) < b - 1e-9) return false;
    }
    return true;
  };
  double best = std::numeric_limits<double>::infinity();
  const int c = static_cast<int>(all.size());
  for (int mask = 0; mask < (1 << c); ++mask) {
    if (__builtin_popcount(static_cast<unsigned>(mask)) > n) continue;
    std::vector<std::size_t> act;
    for (int k = 0; k < c; ++k) {
      if (mask & (1 << k)) act.push_back(static_cast<std::size_t>(k));
    }
    const auto a = static_cast<Eigen::Index>(act.size());
    Eigen::MatrixXd kkt = Eigen::MatrixXd::Zero(n + a, n + a);
    Eigen::VectorXd rhs(n + a);
    kkt.topLeftCorner(n, n) = p.hessian;
    rhs.head(n) = -p.linear;
    for (Eigen::Index i = 0; i < a; ++i) {
      const auto& [row, bound] = all[act[static_cast<std::size_t>(i)]];
      kkt.block(n + i, 0, 1, n) = row;
      kkt.block(0, n + i, n, 1) = -row.transpose();
      rhs[n + i] = bound;
    }
    const Eigen::FullPivLU<Eigen::MatrixXd> lu(kkt);
    if (lu.rank() < n + a) continue;
    const Eigen::VectorXd x = lu.solve(rhs).head(n);
    if (feasible(x)) best = std::min(best, cost(x));
  }
  return best;
}

TEST(QpSolver, ReusedSolverMatchesBruteForceOnControllerShapedProblems) {
  std::mt19937 rng(7);
  QpSolver solver;
  int polished = 0;
  for (int trial = 0; trial < 60; ++trial) {
    const QpProblem p = random_controller_qp(rng, 1 + trial % 4);
    const QpSolution s = solver.solve(p);
    ASSERT_EQ(s.status, QpStatus::Solved) << "trial " << trial;
    const double cost = 0.5 * s.x.dot(p.hessian * s.x) + p.linear.dot(s.x);
    EXPECT_NEAR(cost, brute_force_cost(p), 1e-9) << "trial " << trial;
    EXPECT_LE(s.max_violation, 1e-9);
    // A fresh solver on the same problem gives the same x: no state leaks between calls.
    EXPECT_LE((solve_qp(p).x - s.x).norm(), 1e-9) << "trial " << trial;
    polished += s.polished;
  }
  EXPECT_GT(polished, 50);
}

TEST(QpSolver, RowsThatHoldOverTheWholeBoxDoNotReachProxQp) {
  QpProblem p;
  p.hessian = Eigen::Matrix2d::Identity();
  p.linear = Eigen::Vector2d(-2.0, 0.0);  // unconstrained optimum (2, 0)
  p.x_lower = Eigen::Vector2d(-1.0, -1.0);
  p.x_upper = Eigen::Vector2d(1.0, 1.0);
  p.rows = Eigen::MatrixXd(2, 2);
  p.rows << 1.0, 1.0,   // v + omega >= -5: holds everywhere in the box
      -1.0, 0.0;        // v <= 0.5: binds
  p.row_lower = Eigen::Vector2d(-5.0, -0.5);
  const QpSolution s = solve_qp(p);
  ASSERT_EQ(s.status, QpStatus::Solved);
  EXPECT_EQ(s.rows_to_solver, 1);
  EXPECT_NEAR(s.x[0], 0.5, 1e-12);
  EXPECT_NEAR(s.x[1], 0.0, 1e-12);
  ASSERT_EQ(s.active_rows.size(), 1u);
  EXPECT_EQ(s.active_rows[0], 1);
}

TEST(QpSolver, AnEmptyBoxIsPrimalInfeasibleBeforeTheSolver) {
  QpProblem p;
  p.hessian = Eigen::Matrix2d::Identity();
  p.linear = Eigen::Vector2d::Zero();
  p.rows = Eigen::MatrixXd(0, 2);
  p.row_lower = Eigen::VectorXd(0);
  p.x_lower = Eigen::Vector2d(0.0, 1.0);
  p.x_upper = Eigen::Vector2d(1.0, 0.5);  // omega in [1, 0.5]
  const QpSolution s = solve_qp(p);
  EXPECT_EQ(s.status, QpStatus::PrimalInfeasible);
  EXPECT_EQ(s.iterations, 0);
  EXPECT_EQ(s.rows_to_solver, 0);
  EXPECT_NEAR(s.max_violation, 0.5, 1e-12);
}

TEST(QpSolver, RowsThatContradictEachOtherAreProvenInfeasible) {
  // v >= 0.5 and v <= -0.5: either row alone holds somewhere in the box, the two together
  // nowhere. ProxQP runs to its iteration limit without saying so; the certificate built
  // from its iterate proves it.
  QpProblem p;
  p.hessian = Eigen::Matrix2d::Identity();
  p.linear = Eigen::Vector2d(-0.2, 0.1);
  p.x_lower = Eigen::Vector2d(-1.0, -1.0);
  p.x_upper = Eigen::Vector2d(1.0, 1.0);
  p.rows = Eigen::MatrixXd(2, 2);
  p.rows << 1.0, 0.0, -1.0, 0.0;
  p.row_lower = Eigen::Vector2d(0.5, 0.5);
  const QpSolution s = solve_qp(p);
  EXPECT_EQ(s.status, QpStatus::PrimalInfeasible);
  EXPECT_EQ(s.rows_to_solver, 2);
  EXPECT_GT(s.iterations, 0);
  EXPECT_GT(s.max_violation, 0.4);
}

TEST(QpSolver, AnIterationLimitIsReportedAndNeverPassedOffAsSolved) {
  // One outer and one inner iteration of ProxQP: polishing still finds the optimum of the
  // easy problems. Of the others, those ProxQP left within eps_coarse are inaccurate but
  // near the optimum; the rest are reported as the iteration limit, and none is called
  // infeasible (every problem here is feasible).
  QpSettings settings;
  settings.max_iterations = 1;
  settings.max_inner_iterations = 1;
  std::mt19937 rng(11);
  int solved = 0, inaccurate = 0, max_iterations = 0;
  for (int trial = 0; trial < 60; ++trial) {
    const QpProblem p = random_controller_qp(rng, 4 + trial % 8);
    const QpSolution s = solve_qp(p, settings);
    const double excess = 0.5 * s.x.dot(p.hessian * s.x) + p.linear.dot(s.x) - brute_force_cost(p);
    switch (s.status) {
      case QpStatus::Solved:
        EXPECT_NEAR(excess, 0.0, 1e-9) << "trial " << trial;
        EXPECT_LE(s.max_violation, settings.feasibility_tol) << "trial " << trial;
        ++solved;
        break;
      case QpStatus::SolvedInaccurate:
        EXPECT_NEAR(excess, 0.0, 1e-3) << "trial " << trial;
        EXPECT_LE(s.max_violation, 1e-3) << "trial " << trial;
        ++inaccurate;
        break;
      case QpStatus::MaxIterations: ++max_iterations; break;
      case QpStatus::PrimalInfeasible: ADD_FAILURE() << "trial " << trial << ": a feasible problem called infeasible";
    }
  }
  EXPECT_GT(solved, 0);
  EXPECT_GT(inaccurate, 0);
  EXPECT_GT(max_iterations, 0);
}

TEST(QpSolver, RejectsBadProblemsAndSettings) {
  QpProblem p;
  p.hessian = Eigen::Matrix2d::Identity();
  p.linear = Eigen::Vector3d::Zero();
  EXPECT_THROW(solve_qp(p), std::invalid_argument);
  QpSettings bad;
  bad.eps_abs = 0.0;
  EXPECT_THROW(QpSolver{bad}, std::invalid_argument);
}

}  // namespace
}  // namespace memnav
