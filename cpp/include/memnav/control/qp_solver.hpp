#pragma once
// The controller's quadratic program, solved with ProxQP (proxsuite, dense backend):
//
//   minimise 1/2 x^T H x + g^T x   subject to   C x >= l,   x_lower <= x <= x_upper.
//
// Every solve returns a status that says what the solver achieved (QpStatus), the largest
// violation and the tight rows. The status never hides a failure behind some default
// answer: what to do with an unconverged or infeasible solve is the caller's decision (the
// controller's is in mcbf_controller.hpp).
//
// QpSolver keeps one ProxQP workspace per problem size and reuses it across calls (the
// controller solves a problem of the same shape every cycle), and hands ProxQP only the
// rows that can bind: a row whose smallest value over the box is already >= l_i is
// satisfied by every admissible x, so dropping it leaves the optimum unchanged. A solve to
// a coarse tolerance is polished: the KKT system on the active set it found is solved
// exactly; if that set fails the KKT test, ProxQP continues to the fine tolerance.

#include <map>
#include <optional>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "memnav/core/settings.hpp"

namespace memnav {

struct QpProblem {
  Eigen::MatrixXd hessian;    ///< n x n, symmetric positive definite
  Eigen::VectorXd linear;     ///< n
  Eigen::MatrixXd rows;       ///< m x n, one inequality C_i x >= l_i per row
  Eigen::VectorXd row_lower;  ///< m
  Eigen::VectorXd x_lower;    ///< n
  Eigen::VectorXd x_upper;    ///< n
};

/// What the solve achieved.
enum class QpStatus {
  /// x is the optimum: the exact KKT solution on ProxQP's active set (`polished`), or
  /// ProxQP's answer at eps_abs; it violates no row or bound by more than feasibility_tol.
  Solved,
  /// ProxQP stopped short of eps_abs but x is optimal to the coarse tolerance eps_coarse:
  /// at the iteration limit with primal and dual residuals (of the scaled problem) within
  /// eps_coarse, or converged by its own measure while x misses a row or bound by more
  /// than feasibility_tol. `max_violation` says whether x is feasible within that tolerance.
  SolvedInaccurate,
  /// Proven: no x in the box satisfies every row within feasibility_tol. Either the box is
  /// empty (x_lower_j > x_upper_j, found before the solver: `iterations` 0, x the larger
  /// bound), or ProxQP certified it, or the shortfalls y = (l - C x)_+ of its last iterate
  /// (on the unit-scaled rows) are a Farkas certificate: y^T l exceeds the largest y^T C x
  /// over the box by more than shortfalls of feasibility_tol could make up. ProxQP's
  /// proximal iterates settle near the least-violation point of an infeasible problem,
  /// whose shortfalls are such a certificate, while its own detection rarely fires within
  /// the iteration limits used here.
  PrimalInfeasible,
  /// ProxQP reached max_iterations with x neither accurate to eps_coarse nor proven
  /// infeasible: x is its last iterate and means nothing.
  MaxIterations,
};

const char* to_string(QpStatus status);

struct QpSettings {
  double eps_coarse = 1e-4;
  double eps_abs = 1e-9;
  int max_iterations = 50;        // 2-3 variables converge in a few
  int max_inner_iterations = 30;  // bounds the cost of a hard problem
  // ProxQP's default 0.1 is tuned for large, badly scaled problems; ours are small.
  double initial_mu_in = 1e-4;
  double feasibility_tol = 1e-7;
  double active_tol = 1e-6;
  static const Settings<QpSettings>& settings();
  void validate() const;
};

inline const Settings<QpSettings>& QpSettings::settings() {
  static const auto table = Settings<QpSettings>("qp", "QpSettings")
      .real(MEMNAV_MEMBER(QpSettings, eps_coarse), "", Range().gt(0.0).le(0.1),
            "ProxQP tolerance of the first solve; its active set is then solved exactly (polished)", ">= qp.eps_abs")
      .real(MEMNAV_MEMBER(QpSettings, eps_abs), "", Range().gt(0.0).le(0.01),
            "ProxQP tolerance of the second solve, when polishing the first fails")
      .integer(MEMNAV_MEMBER(QpSettings, max_iterations), "", Range().ge(1).le(100000), "ProxQP outer iterations")
      .integer(MEMNAV_MEMBER(QpSettings, max_inner_iterations), "", Range().ge(1).le(100000),
               "ProxQP inner iterations per outer one")
      .real(MEMNAV_MEMBER(QpSettings, initial_mu_in), "", Range().gt(0.0).le(1.0), "ProxQP's initial inequality penalty")
      .real(MEMNAV_MEMBER(QpSettings, feasibility_tol), "m/s", Range().gt(0.0).le(0.01),
            "largest row or bound violation accepted as solved")
      .real(MEMNAV_MEMBER(QpSettings, active_tol), "m/s", Range().gt(0.0).le(0.01),
            "a row this close to its bound is reported active");
  return table;
}

struct QpSolution {
  QpStatus status = QpStatus::MaxIterations;
  Eigen::VectorXd x;
  std::vector<int> active_rows;  ///< rows with C_i x within active_tol of l_i
  double max_violation = 0.0;    ///< of rows and bounds at x
  int iterations = 0;            ///< ProxQP inner iterations (0: settled before the solver)
  int rows_to_solver = 0;        ///< rows that could bind over the box and went to ProxQP
  bool polished = false;         ///< x is the exact KKT solution on ProxQP's active set
};

class QpSolver {
 public:
  explicit QpSolver(const QpSettings& settings = QpSettings{});
  ~QpSolver();
  QpSolver(QpSolver&&) noexcept;
  QpSolver& operator=(QpSolver&&) noexcept;

  /// Solves `problem`. Throws std::invalid_argument for inconsistent dimensions or
  /// non-finite data.
  QpSolution solve(const QpProblem& problem);

  const QpSettings& settings() const { return settings_; }

 private:
  struct Workspace;
  QpSettings settings_;
  std::map<std::pair<Eigen::Index, Eigen::Index>, std::unique_ptr<Workspace>> workspaces_;
};

/// One-off solve with a fresh solver.
QpSolution solve_qp(const QpProblem& problem, const QpSettings& settings = QpSettings{});

}  // namespace memnav
