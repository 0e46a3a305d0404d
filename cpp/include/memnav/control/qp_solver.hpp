#pragma once
// The controller's quadratic program, solved with ProxQP (proxsuite, dense backend):
//
//   minimise 1/2 x^T H x + g^T x   subject to   C x >= l,   x_lower <= x <= x_upper.
//
// Every solve returns a status and the tight rows; an infeasible problem is reported as
// such and never silently replaced by some default answer.

#include <string>
#include <vector>

#include <Eigen/Core>

namespace memnav {

struct QpProblem {
  Eigen::MatrixXd hessian;    ///< n x n, symmetric positive definite
  Eigen::VectorXd linear;     ///< n
  Eigen::MatrixXd rows;       ///< m x n, one inequality C_i x >= l_i per row
  Eigen::VectorXd row_lower;  ///< m
  Eigen::VectorXd x_lower;    ///< n
  Eigen::VectorXd x_upper;    ///< n
};

enum class QpStatus { Solved, Infeasible, MaxIterations };

const char* to_string(QpStatus status);

struct QpSettings {
  double eps_abs = 1e-9;      ///< ProxQP absolute tolerance
  int max_iterations = 200;  // 2-3 variables converge in tens; infeasible ones should not spin
  double feasibility_tol = 1e-7;  ///< largest violation of a row or bound accepted as solved
  double active_tol = 1e-6;       ///< a row this close to its bound is reported as active
};

struct QpSolution {
  QpStatus status = QpStatus::Infeasible;
  Eigen::VectorXd x;
  std::vector<int> active_rows;  ///< rows with C_i x within active_tol of l_i
  double max_violation = 0.0;    ///< of rows and bounds at x
  int iterations = 0;
};

/// Solves `problem`. Throws std::invalid_argument for inconsistent dimensions or
/// non-finite data.
QpSolution solve_qp(const QpProblem& problem, const QpSettings& settings = QpSettings{});

}  // namespace memnav
