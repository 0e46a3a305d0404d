#include "memnav/control/qp_solver.hpp"

#include <proxsuite/proxqp/dense/dense.hpp>

#include <Eigen/LU>
#include <algorithm>
#include <limits>
#include <stdexcept>


namespace memnav {

namespace {

constexpr double kNoUpperBound = 1e20;  // ProxQP's "infinite" row bound
constexpr double kActiveDual = 1e-9;    // a multiplier above this marks its constraint active
constexpr double kActiveSlack = 1e-6;   // a constraint this close to its bound may be active

void check_problem(const QpProblem& p) {
  const Eigen::Index n = p.hessian.rows();
  const Eigen::Index m = p.rows.rows();
  if (n == 0 || p.hessian.cols() != n || p.linear.size() != n || p.rows.cols() != n || p.row_lower.size() != m ||
      p.x_lower.size() != n || p.x_upper.size() != n) {
    throw std::invalid_argument("solve_qp: inconsistent dimensions");
  }
  if (!p.hessian.allFinite() || !p.linear.allFinite() || !p.rows.allFinite() || !p.row_lower.allFinite() ||
      !p.x_lower.allFinite() || !p.x_upper.allFinite()) {
    throw std::invalid_argument("solve_qp: non-finite problem data");
  }
}

// Smallest value of C_i x - l_i over the box: each coordinate at whichever bound lowers it.
double worst_case_over_box(const QpProblem& p, Eigen::Index i) {
  double worst = -p.row_lower[i];
  for (Eigen::Index j = 0; j < p.rows.cols(); ++j) {
    const double c = p.rows(i, j);
    worst += std::min(c * p.x_lower[j], c * p.x_upper[j]);
  }
  return worst;
}

double max_violation(const QpProblem& p, const Eigen::VectorXd& x) {
  if (!x.allFinite()) return std::numeric_limits<double>::infinity();
  double v = std::max((p.x_lower - x).maxCoeff(), (x - p.x_upper).maxCoeff());
  if (p.rows.rows() > 0) v = std::max(v, (p.row_lower - p.rows * x).maxCoeff());
  return std::max(0.0, v);
}

// One constraint a x >= b of the original problem: a row (index >= 0) or a bound (-1 - j,
// with `upper` for x_j <= x_upper_j).
struct Constraint {
  Eigen::Index row = 0;
  bool upper = false;
};

// The exact minimiser of the QP with `active` held as equalities, if its multipliers are
// all >= 0 and it satisfies the rest: then, by the KKT conditions of a convex QP, it is the
// optimum.
std::optional<Eigen::VectorXd> solve_on_active_set(const QpProblem& p, const std::vector<Constraint>& active,
                                                   double feasibility_tol) {
  const Eigen::Index n = p.hessian.rows();
  const auto a = static_cast<Eigen::Index>(active.size());
  if (a > n) return std::nullopt;  // degenerate vertex
  // [H  -A^T] [x     ]   [-g]
  // [A   0  ] [lambda] = [ b]
  Eigen::MatrixXd kkt = Eigen::MatrixXd::Zero(n + a, n + a);
  Eigen::VectorXd rhs(n + a);
  kkt.topLeftCorner(n, n) = p.hessian;
  rhs.head(n) = -p.linear;
  for (Eigen::Index i = 0; i < a; ++i) {
    const Constraint& c = active[static_cast<std::size_t>(i)];
    Eigen::RowVectorXd row = Eigen::RowVectorXd::Zero(n);
    double b = 0.0;
    if (c.row >= 0) {
      row = p.rows.row(c.row);
      b = p.row_lower[c.row];
    } else {
      const Eigen::Index j = -1 - c.row;
      row[j] = c.upper ? -1.0 : 1.0;
      b = c.upper ? -p.x_upper[j] : p.x_lower[j];
    }
    kkt.block(n + i, 0, 1, n) = row;
    kkt.block(0, n + i, n, 1) = -row.transpose();
    rhs[n + i] = b;
  }
  const Eigen::FullPivLU<Eigen::MatrixXd> lu(kkt);
  if (lu.rank() < n + a) return std::nullopt;
  const Eigen::VectorXd sol = lu.solve(rhs);
  if (a > 0 && sol.tail(a).minCoeff() < -kActiveDual) return std::nullopt;
  Eigen::VectorXd x = sol.head(n);
  if (max_violation(p, x) > feasibility_tol) return std::nullopt;
  return x;
}

// Polishing, as OSQP does it: ProxQP's proximal iterates reach an active bound only as fast
// as its penalty shrinks (x sits about mu times the multiplier inside it). Guess the
// active set from ProxQP's multipliers, then from the constraints x nearly touches, and
// solve exactly on the first guess that passes the KKT test.
std::optional<Eigen::VectorXd> polish(const QpProblem& p, const std::vector<Eigen::Index>& binding,
                                      const Eigen::VectorXd& x, const Eigen::VectorXd& z, double feasibility_tol) {
  const Eigen::Index n = p.hessian.rows();
  const auto k = static_cast<Eigen::Index>(binding.size());
  std::vector<Constraint> by_dual, by_slack;
  for (Eigen::Index r = 0; r < k; ++r) {
    const Eigen::Index i = binding[static_cast<std::size_t>(r)];
    if (z[r] < -kActiveDual) by_dual.push_back({i, false});
    if (p.rows.row(i).dot(x) - p.row_lower[i] < kActiveSlack) by_slack.push_back({i, false});
  }
  for (Eigen::Index j = 0; j < n; ++j) {
    const double zj = z[k + j];
    if (std::abs(zj) > kActiveDual) by_dual.push_back({-1 - j, zj > 0.0});
    if (x[j] - p.x_lower[j] < kActiveSlack) by_slack.push_back({-1 - j, false});
    if (p.x_upper[j] - x[j] < kActiveSlack) by_slack.push_back({-1 - j, true});
  }
  for (const auto* guess : {&by_dual, &by_slack}) {
    if (auto polished = solve_on_active_set(p, *guess, feasibility_tol)) return polished;
  }
  return std::nullopt;
}

// Rows whose smallest value over the box falls below l_i: the only ones that can bind.
std::vector<Eigen::Index> rows_that_can_bind(const QpProblem& p) {
  std::vector<Eigen::Index> binding;
  binding.reserve(static_cast<std::size_t>(p.rows.rows()));
  for (Eigen::Index i = 0; i < p.rows.rows(); ++i) {
    if (worst_case_over_box(p, i) < 0.0) binding.push_back(i);
  }
  return binding;
}

std::vector<int> active_rows(const QpProblem& p, const Eigen::VectorXd& x, double active_tol) {
  std::vector<int> active;
  if (!x.allFinite()) return active;
  for (Eigen::Index i = 0; i < p.rows.rows(); ++i) {
    if (p.rows.row(i).dot(x) - p.row_lower[i] <= active_tol) active.push_back(static_cast<int>(i));
  }
  return active;
}

// An empty box is infeasible whatever the rows say; ProxQP is not asked.
QpSolution empty_box(const QpProblem& p) {
  QpSolution out;
  out.status = QpStatus::PrimalInfeasible;
  out.x = p.x_lower.cwiseMax(p.x_upper);
  out.max_violation = max_violation(p, out.x);
  return out;
}

}  // namespace

const char* to_string(QpStatus status) {
  switch (status) {
    case QpStatus::Solved: return "solved";
    case QpStatus::SolvedInaccurate: return "solved_inaccurate";
    case QpStatus::PrimalInfeasible: return "primal_infeasible";
    case QpStatus::MaxIterations: return "max_iterations";
  }
  return "unknown";
}

void QpSettings::validate() const {
  settings().check(*this);
  if (!(eps_coarse >= eps_abs)) settings().fail(&QpSettings::eps_coarse, *this);
}

// One ProxQP problem of a fixed size and the scaled copy of the data it was given.
struct QpSolver::Workspace {
  Workspace(Eigen::Index n, Eigen::Index m)
      : qp(n, 0, m, /*box_constraints=*/true),
        d(n),
        hessian(n, n),
        linear(n),
        rows(m, n),
        lower(m),
        row_norm(m),
        x_lower(n),
        x_upper(n) {
    upper = Eigen::VectorXd::Constant(m, kNoUpperBound);
  }

  void load(const QpProblem& p, const std::vector<Eigen::Index>& binding, const QpSettings& s);
  void solve(const QpProblem& p, const std::vector<Eigen::Index>& binding, const QpSettings& s, QpSolution& out);
  QpStatus status(const QpSettings& s, const QpSolution& out) const;

  proxsuite::proxqp::dense::QP<double> qp;
  bool initialised = false;
  Eigen::VectorXd d;  // the variables' scaling, x = D y
  // The scaled problem that goes to ProxQP; row_norm holds each row's norm before unit scaling.
  Eigen::MatrixXd hessian;
  Eigen::VectorXd linear;
  Eigen::MatrixXd rows;
  Eigen::VectorXd lower, upper, row_norm, x_lower, x_upper;

 private:
  void scale(const QpProblem& p, const std::vector<Eigen::Index>& binding);
  int run(double eps, bool warm_start);
  bool polish_into(const QpProblem& p, const std::vector<Eigen::Index>& binding, double feasibility_tol,
                   QpSolution& out) const;
  bool farkas_certificate(double feasibility_tol) const;
};

void QpSolver::Workspace::scale(const QpProblem& p, const std::vector<Eigen::Index>& binding) {
  // Jacobi scaling x = D y with D_jj = 1 / sqrt(H_jj), then unit-norm rows: the slack's
  // penalty (1e4) against the turn rate's weight (0.05) spans five orders, which ProxQP
  // without equilibration resolves poorly, and its Ruiz equilibration costs more than a
  // whole solve of 2-4 variables.
  d = p.hessian.diagonal().unaryExpr([](double h) { return h > 0.0 ? 1.0 / std::sqrt(h) : 1.0; });
  hessian = d.asDiagonal() * p.hessian * d.asDiagonal();
  linear = d.cwiseProduct(p.linear);
  x_lower = p.x_lower.cwiseQuotient(d);
  x_upper = p.x_upper.cwiseQuotient(d);
  for (Eigen::Index r = 0; r < rows.rows(); ++r) {
    const Eigen::Index i = binding[static_cast<std::size_t>(r)];
    rows.row(r) = p.rows.row(i).cwiseProduct(d.transpose());
    row_norm[r] = std::max(rows.row(r).norm(), 1e-12);
    rows.row(r) /= row_norm[r];
    lower[r] = p.row_lower[i] / row_norm[r];
  }
}

void QpSolver::Workspace::load(const QpProblem& p, const std::vector<Eigen::Index>& binding, const QpSettings& s) {
  scale(p, binding);
  if (initialised) {
    qp.update(hessian, linear, proxsuite::nullopt, proxsuite::nullopt, rows, lower, upper, x_lower, x_upper,
              /*update_preconditioner=*/false);
    return;
  }
  qp.settings.eps_rel = 0.0;
  qp.settings.max_iter = s.max_iterations;
  qp.settings.max_iter_in = s.max_inner_iterations;
  qp.settings.default_mu_in = s.initial_mu_in;
  qp.init(hessian, linear, proxsuite::nullopt, proxsuite::nullopt, rows, lower, upper, x_lower, x_upper,
          /*compute_preconditioner=*/false);
  initialised = true;
}

// ProxQP to tolerance `eps`, from scratch or from its last result; its inner iterations.
int QpSolver::Workspace::run(double eps, bool warm_start) {
  using proxsuite::proxqp::InitialGuessStatus;
  qp.settings.eps_abs = eps;
  qp.settings.initial_guess =
      warm_start ? InitialGuessStatus::WARM_START_WITH_PREVIOUS_RESULT : InitialGuessStatus::NO_INITIAL_GUESS;
  qp.solve();
  return static_cast<int>(qp.results.info.iter);
}

// out.x from ProxQP's iterate, replaced by the exact KKT solution when polishing finds one.
bool QpSolver::Workspace::polish_into(const QpProblem& p, const std::vector<Eigen::Index>& binding,
                                      double feasibility_tol, QpSolution& out) const {
  using proxsuite::proxqp::QPSolverOutput;
  out.x = d.cwiseProduct(qp.results.x);
  const QPSolverOutput status = qp.results.info.status;
  if (status != QPSolverOutput::PROXQP_SOLVED && status != QPSolverOutput::PROXQP_MAX_ITER_REACHED) return false;
  // Multipliers keep their signs under the positive scaling, which is all polish reads.
  if (auto polished = polish(p, binding, out.x, qp.results.z, feasibility_tol)) {
    out.x = *polished;
    out.polished = true;
  }
  return out.polished;
}

void QpSolver::Workspace::solve(const QpProblem& p, const std::vector<Eigen::Index>& binding, const QpSettings& s,
                                QpSolution& out) {
  // A coarse solve usually finds the active set, and polishing then makes x exact; only
  // when it does not is the solve continued to the fine tolerance from where it stopped.
  out.iterations = run(s.eps_coarse, /*warm_start=*/false);
  if (polish_into(p, binding, s.feasibility_tol, out)) return;
  out.iterations += run(s.eps_abs, /*warm_start=*/true);
  polish_into(p, binding, s.feasibility_tol, out);
}

// Whether the rows' shortfalls at ProxQP's iterate prove that no x in the box meets every
// row within `feasibility_tol`. With y = (L - R x)_+ >= 0 on the scaled rows, every x in the
// box has sum_i y_i (L_i - R_i x) >= y^T L - max over the box of y^T R x; if that exceeds
// sum_i y_i tol / n_i, some scaled row falls short by more than tol / n_i, i.e. its original
// row by more than tol. Exact: a wrong y only fails the test.
bool QpSolver::Workspace::farkas_certificate(double feasibility_tol) const {
  if (rows.rows() == 0) return false;
  const Eigen::VectorXd y = (lower - rows * qp.results.x).cwiseMax(0.0);
  const Eigen::VectorXd c = rows.transpose() * y;
  const double best_over_box = c.cwiseProduct(x_lower).cwiseMax(c.cwiseProduct(x_upper)).sum();
  return y.dot(lower) - best_over_box > feasibility_tol * y.cwiseQuotient(row_norm).sum();
}

QpStatus QpSolver::Workspace::status(const QpSettings& s, const QpSolution& out) const {
  using proxsuite::proxqp::QPSolverOutput;
  const QPSolverOutput proxqp = qp.results.info.status;
  const bool feasible = out.max_violation <= s.feasibility_tol;
  if (out.polished || (proxqp == QPSolverOutput::PROXQP_SOLVED && feasible)) return QpStatus::Solved;
  if (proxqp == QPSolverOutput::PROXQP_PRIMAL_INFEASIBLE || (!feasible && farkas_certificate(s.feasibility_tol))) {
    return QpStatus::PrimalInfeasible;
  }
  // ProxQP's other outputs cannot occur here: the box is finite (no dual infeasibility),
  // its infeasibility solving is off, and solve() ran. They fall to MaxIterations.
  const double residual = std::max(qp.results.info.pri_res, qp.results.info.dua_res);
  if (proxqp == QPSolverOutput::PROXQP_SOLVED ||
      (proxqp == QPSolverOutput::PROXQP_MAX_ITER_REACHED && residual <= s.eps_coarse)) {
    return QpStatus::SolvedInaccurate;
  }
  return QpStatus::MaxIterations;
}

QpSolver::QpSolver(const QpSettings& settings) : settings_(settings) { settings_.validate(); }
QpSolver::~QpSolver() = default;
QpSolver::QpSolver(QpSolver&&) noexcept = default;
QpSolver& QpSolver::operator=(QpSolver&&) noexcept = default;

QpSolution QpSolver::solve(const QpProblem& p) {
  check_problem(p);
  if ((p.x_lower.array() > p.x_upper.array()).any()) return empty_box(p);
  const std::vector<Eigen::Index> binding = rows_that_can_bind(p);
  const Eigen::Index n = p.hessian.rows();
  const auto k = static_cast<Eigen::Index>(binding.size());
  std::unique_ptr<Workspace>& slot = workspaces_[{n, k}];
  if (!slot) slot = std::make_unique<Workspace>(n, k);
  slot->load(p, binding, settings_);
  QpSolution out;
  out.rows_to_solver = static_cast<int>(k);
  slot->solve(p, binding, settings_, out);
  out.max_violation = max_violation(p, out.x);
  out.status = slot->status(settings_, out);
  out.active_rows = active_rows(p, out.x, settings_.active_tol);
  return out;
}

QpSolution solve_qp(const QpProblem& problem, const QpSettings& settings) { return QpSolver(settings).solve(problem); }

}  // namespace memnav
