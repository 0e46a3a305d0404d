#include "memnav/control/qp_solver.hpp"

#include <proxsuite/proxqp/dense/dense.hpp>
#include <stdexcept>

namespace memnav {

const char* to_string(QpStatus status) {
  switch (status) {
    case QpStatus::Solved: return "solved";
    case QpStatus::Infeasible: return "infeasible";
    case QpStatus::MaxIterations: return "max_iterations";
  }
  return "unknown";
}

QpSolution solve_qp(const QpProblem& p, const QpSettings& settings) {
  const Eigen::Index n = p.hessian.rows();
  const Eigen::Index m = p.rows.rows();
  if (p.hessian.cols() != n || p.linear.size() != n || p.rows.cols() != n || p.row_lower.size() != m ||
      p.x_lower.size() != n || p.x_upper.size() != n) {
    throw std::invalid_argument("solve_qp: inconsistent dimensions");
  }
  if (!p.hessian.allFinite() || !p.linear.allFinite() || !p.rows.allFinite() || !p.row_lower.allFinite()) {
    throw std::invalid_argument("solve_qp: non-finite problem data");
  }
  if ((p.x_lower.array() > p.x_upper.array()).any()) {
    QpSolution out;
    out.status = QpStatus::Infeasible;
    out.x = p.x_lower.cwiseMax(p.x_upper);
    return out;
  }

  proxsuite::proxqp::dense::QP<double> qp(n, 0, m, /*box_constraints=*/true);
  qp.settings.eps_abs = settings.eps_abs;
  qp.settings.eps_rel = 0.0;
  qp.settings.max_iter = settings.max_iterations;
  qp.settings.initial_guess = proxsuite::proxqp::InitialGuessStatus::NO_INITIAL_GUESS;
  const Eigen::VectorXd row_upper = Eigen::VectorXd::Constant(m, 1e20);
  qp.init(p.hessian, p.linear, proxsuite::nullopt, proxsuite::nullopt, p.rows, p.row_lower, row_upper, p.x_lower,
          p.x_upper);
  qp.solve();

  QpSolution out;
  out.x = qp.results.x;
  out.iterations = static_cast<int>(qp.results.info.iter);
  double violation = 0.0;
  if (out.x.allFinite()) {
    if (m > 0) violation = std::max(violation, (p.row_lower - p.rows * out.x).maxCoeff());
    violation = std::max(violation, (p.x_lower - out.x).maxCoeff());
    violation = std::max(violation, (out.x - p.x_upper).maxCoeff());
  } else {
    violation = std::numeric_limits<double>::infinity();
  }
  out.max_violation = std::max(0.0, violation);
  using proxsuite::proxqp::QPSolverOutput;
  const QPSolverOutput status = qp.results.info.status;
  if (status == QPSolverOutput::PROXQP_SOLVED && out.max_violation <= settings.feasibility_tol) {
    out.status = QpStatus::Solved;
  } else if (status == QPSolverOutput::PROXQP_MAX_ITER_REACHED && out.max_violation <= settings.feasibility_tol) {
    out.status = QpStatus::MaxIterations;
  } else {
    out.status = QpStatus::Infeasible;
  }
  for (Eigen::Index i = 0; i < m && out.x.allFinite(); ++i) {
    if (p.rows.row(i).dot(out.x) - p.row_lower[i] <= settings.active_tol) out.active_rows.push_back(static_cast<int>(i));
  }
  return out;
}

}  // namespace memnav
