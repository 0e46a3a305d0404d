#pragma once
// The stage-adaptive modulated CBF-QP (paper Eqs. 5-6, Sec. III-E):
//
//   min (u - u_nom)^T W (u - u_nom)
//   s.t. one CBF row per field in range (class-K gain and margin of the stage),
//        phi^T p_a_dot >= nu_phi (the guidance row, unless use_modulation is off),
//        u inside the velocity limits and the acceleration box around the last command.
//
// The guidance row and the yield rows (yield.hpp) carry slacks of large penalty, so they
// give way only when the safety rows leave no room for them; the safety rows never do.
//
// Each step reports what the solver achieved on this QP (ControlOutput::solver_status, a
// QpStatus) apart from what the controller made of it (ControlOutput::outcome):
//  - Solved: the QP's answer is the command (Nominal or Constrained).
//  - SolvedInaccurate: the answer is the command only if it violates no row or bound by
//    more than qp.feasibility_tol (a safe command, if not quite the optimal one);
//    otherwise Braking.
//  - PrimalInfeasible: no admissible command satisfies the safety rows. The controller
//    decides this exactly on the command polygon (command_polygon.hpp) before ProxQP, or
//    ProxQP's answer proves it; it takes the admissible command that violates them least,
//    the static rows first (decelerating at the limit toward a wall, moving away from a
//    person closing in as far as the walls allow): LeastViolation, or Braking if that
//    second QP has no acceptable answer. Where a person's row is among those it violates,
//    memnav (preview.evasion) takes the evasive motion instead, as far as it keeps the
//    static rows: Evasive.
//  - MaxIterations: a safe command exists but ProxQP did not find the optimum, and its
//    iterate is no command to vouch for: Braking.

#include <optional>
#include <vector>

#include "memnav/control/barrier.hpp"
#include "memnav/control/guidance.hpp"
#include "memnav/control/nominal.hpp"
#include "memnav/control/people_preview.hpp"
#include "memnav/control/qp_solver.hpp"
#include "memnav/control/stage.hpp"
#include "memnav/control/yield.hpp"

namespace memnav {

/// What the controller made of a step's QP (its solver status is reported beside it).
enum class ControlOutcome {
  /// An accepted QP answer with no row of the QP tight (no CBF, guidance or yield row): the
  /// nominal command, held only to the admissible box (velocity and acceleration limits).
  Nominal,
  /// An accepted QP answer with at least one row tight: the rows bent the nominal command.
  Constrained,
  /// The safety rows are infeasible over the admissible box: the admissible command of
  /// least (static-first weighted) violation; `conflicting_rows` lists what it violates.
  LeastViolation,
  /// The safety rows are infeasible, a person's among those the least-violation command
  /// violates: the evasive motion's first command (people_preview.hpp, preview.evasion),
  /// which keeps the static rows as well as the least-violation command; `conflicting_rows`
  /// lists what it violates.
  Evasive,
  /// No acceptable command (the QP, or the least-violation QP after it, did not converge
  /// to an answer that meets its rows): the brake, the admissible command nearest to
  /// (0, 0), i.e. decelerating at the limits; `conflicting_rows` lists what it violates.
  Braking,
};

const char* to_string(ControlOutcome outcome);

struct ControllerConfig {
  UnicycleLimits limits;
  BarrierConfig barrier;
  NominalConfig nominal;
  GuidanceConfig guidance;
  StageConfig stages;
  YieldConfig yielding;
  PreviewConfig preview;
  QpSettings qp;
  bool use_modulation = true;
  bool use_stages = true;
  double dt = 0.05;
  double weight_v = 1.0;
  double weight_omega = 0.05;
  double slack_penalty = 1e4;
  /// This struct's own keys; the nested structs have theirs.
  static const Settings<ControllerConfig>& settings();
  void validate() const;
};

inline const Settings<ControllerConfig>& ControllerConfig::settings() {
  static const auto table = Settings<ControllerConfig>("control", "ControllerConfig")
      .real(MEMNAV_MEMBER(ControllerConfig, dt), "s", Range().ge(1e-3).le(1.0),
            "control period (1 kHz at most: one step takes 0.1-0.3 ms)")
      .flag(MEMNAV_MEMBER(ControllerConfig, use_modulation), "false: no guidance row (the paper's Adaptive CBF ablation)")
      .flag(MEMNAV_MEMBER(ControllerConfig, use_stages), "false: always the normal stage, no temporary targets")
      .real(MEMNAV_MEMBER(ControllerConfig, weight_v), "1/(m/s)^2", Range().gt(0.0).le(1e6),
            "QP weight on (v - v_nom)^2")
      .real(MEMNAV_MEMBER(ControllerConfig, weight_omega), "1/(rad/s)^2", Range().gt(0.0).le(1e6),
            "QP weight on (omega - omega_nom)^2")
      .real(MEMNAV_MEMBER(ControllerConfig, slack_penalty), "1/(m/s)^2", Range().gt(0.0).le(1e12),
            "QP cost of guidance- and yield-row slack");
  return table;
}

struct ControlOutput {
  Command command;
  Command nominal;                     ///< the nominal command the QP was given (the preview's, when it replaced the law's)
  PreviewDecision preview;             ///< what the people preview saw and chose
  ControlOutcome outcome = ControlOutcome::Nominal;
  /// The MCBF QP's status; PrimalInfeasible also when the command polygon found the safety
  /// rows infeasible and ProxQP was not run.
  QpStatus solver_status = QpStatus::Solved;
  Stage stage = Stage::Normal;
  bool guidance_relaxed = false;
  bool yield_relaxed = false;          ///< a yield row gave way to the safety rows
  GuidanceResult guidance;
  StageDecision decision;
  std::vector<CbfRow> rows;            ///< the CBF rows of this step
  std::vector<CbfRow> yield_rows;      ///< the soft rows of moving obstacles (yield.hpp)
  std::vector<int> active_rows;        ///< indices into `rows` tight at the command
  std::vector<int> conflicting_rows;   ///< LeastViolation, Evasive, Braking: indices into `rows` the command violates
  QpProblem qp;                        ///< the MCBF QP of this step (solved unless the polygon was empty)
  double solve_us = 0.0;               ///< QP time: feasibility test, presolve and ProxQP
  double total_us = 0.0;               ///< whole step
};

class McbfController {
 public:
  explicit McbfController(const ControllerConfig& config = ControllerConfig{});

  /// One control step at state `s`, with `last` the command applied during the previous
  /// period and `goal` the real goal [m, world].
  ControlOutput step(const UnicycleState& s, const Command& last, const Vec2& goal, const FieldSet& fields);

  const ControllerConfig& config() const { return config_; }
  void reset();

 private:
  QpProblem build_qp(const UnicycleState& s, const CommandBox& box, const ControlOutput& out, bool with_guidance) const;
  /// The command from the MCBF QP's solution, by its status (see the top of this file).
  void act_on(const UnicycleState& s, const Vec2& target, const QpSolution& sol, const CommandBox& box,
              const Command& last, const FieldSet& fields, bool with_guidance, ControlOutput& out);
  /// Whether a solution may be used as a command: Solved, or SolvedInaccurate within
  /// qp.feasibility_tol of every row and bound.
  bool acceptable(const QpSolution& sol) const;
  /// The fallback when no admissible command is safe: the admissible command of least
  /// violation, static rows weighted first (nearest the brake among equals); Braking when
  /// its QP has no acceptable answer.
  void least_violation(const UnicycleState& s, const Vec2& target, const CommandBox& box, const Command& last,
                       const FieldSet& fields, ControlOutput& out);
  /// After the least-violation command, when a person's row is among those it violates and
  /// preview.evasion is on: the evasive command (people_preview.hpp), held to the static
  /// rows (keeping_the_static_rows).
  void evade_a_closing_person(const UnicycleState& s, const Vec2& target, const CommandBox& box, const Command& last,
                              const FieldSet& fields, ControlOutput& out);
  /// `evasive` if it keeps every static row of `out` as well as the least-violation command
  /// in `out` does; otherwise the admissible command nearest to it (in (v, omega)) that
  /// does; nullopt if that QP has no acceptable answer.
  std::optional<Command> keeping_the_static_rows(const Eigen::Vector2d& evasive, const CommandBox& box,
                                                 const FieldSet& fields, const ControlOutput& out);
  /// `command` with `outcome` (LeastViolation or Braking) and the rows it violates.
  void fall_back(const Command& command, ControlOutcome outcome, ControlOutput& out) const;

  ControllerConfig config_;
  Guidance guidance_;
  StageSelector stages_;
  QpSolver solver_;
  std::optional<Vec2> last_phi_;  ///< orients the narrow-passage rectangle next cycle
  int preview_side_ = 0;          ///< the side the people preview last chose, while a person is in range
};

}  // namespace memnav
