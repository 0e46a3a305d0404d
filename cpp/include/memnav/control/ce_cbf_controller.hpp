#pragma once
// The circulation-embedded CBF-QP (Keyumarsi et al., "Circulation-embedded Control Barrier
// Function for safe navigation", Robot. Auton. Syst. 2025; the paper's CE-CBF baseline),
// facts from the authors' public code, on memnav's robot:
//
//  - Perception: the current scan alone (no memory). Its returns closer than
//    sensing_range to the sensor train a SafetyGp (safety_gp.hpp), refitted at every scan.
//  - Single integrator at the look-ahead point p_a = p + l (cos theta, sin theta):
//    u = p_a_dot, mapped to the unicycle by v = <e, u>, omega = <e_perp, u> / l.
//  - Nominal: u_nom = k_p (goal - p_a), its norm clipped to u_m = robot.v_max.
//  - Safety: h = s(p_a) - r (s the GP's safety value, r = robot.radius), and the CBF row
//    grad h^T u >= -(h - h_margin), a class-K gain of 1/s with the margin the authors call
//    the bound on dh/dt of a changing scene.
//  - Circulation: the row u_cir^T u >= k_sts of circulation.hpp.
//  - QP: min |u - u_nom|^2 over |u_x|, |u_y| <= u_m / sqrt(2) (the square inside the
//    speed disc), solved with ProxQP (qp_solver.hpp).
//
// With no return in range there is no QP: the command is u_nom (Nominal). Otherwise an
// accepted QP answer (Solved, or SolvedInaccurate within qp.feasibility_tol) is the command:
// Nominal when neither row is tight, Constrained when one is. When the QP has no accepted
// answer the method applies its last accepted single-integrator command (LeastViolation,
// `held_previous`), or stops before it has one (Braking). The single-integrator command's
// (v, omega) is then held to memnav's admissible box (velocity and acceleration limits
// around the last command), as the robot's drive would: the method itself knows only u_m.

#include <optional>

#include "memnav/control/circulation.hpp"
#include "memnav/control/mcbf_controller.hpp"
#include "memnav/control/qp_solver.hpp"
#include "memnav/control/unicycle.hpp"
#include "memnav/field/safety_gp.hpp"

namespace memnav {

struct CeCbfConfig {
  UnicycleLimits limits;
  SafetyGpConfig gp;
  CirculationConfig circulation;
  QpSettings qp;
  double robot_radius = 0.25;  ///< r [m]; memnav.config sets it from robot.radius
  double dt = 0.05;            ///< control period [s]; memnav.config sets it from control.dt
  double sensing_range = 0.5;
  double lookahead = 0.06;
  double gain = 1.0;
  double h_margin = 0.3;
  /// This struct's own keys; the nested structs have theirs.
  static const Settings<CeCbfConfig>& settings();
  void validate() const;
};

inline const Settings<CeCbfConfig>& CeCbfConfig::settings() {
  static const auto table = Settings<CeCbfConfig>("ce_cbf", "CeCbfConfig")
      .real(MEMNAV_MEMBER(CeCbfConfig, sensing_range), "m", Range().gt(0.0).le(100.0),
            "returns farther than this from the sensor are not used: the range of the authors' simulated LiDAR "
            "(CE-CBF code: 0.5), far inside memnav's LiDAR range")
      .real(MEMNAV_MEMBER(CeCbfConfig, lookahead), "m", Range().gt(0.0).le(2.0),
            "l: look-ahead distance of the single-integrator point (CE-CBF code, TurtleBot: 0.06)")
      .real(MEMNAV_MEMBER(CeCbfConfig, gain), "1/s", Range().gt(0.0).le(100.0),
            "k_p of the nominal command k_p (goal - p_a) (CE-CBF code: 1)")
      .real(MEMNAV_MEMBER(CeCbfConfig, h_margin), "", Range().ge(0.0).le(100.0),
            "dh/dt bound subtracted in the CBF row grad h u >= -(h - this) (CE-CBF code: 0.3)");
  return table;
}

/// One step of the CE-CBF and what it decided.
struct CeCbfOutput {
  Command command;                      ///< applied (v, omega), within the admissible box
  Vec2 u_nominal = Vec2::Zero();        ///< single-integrator nominal command [m/s]
  Vec2 u = Vec2::Zero();                ///< the single-integrator command before the unicycle map [m/s]
  ControlOutcome outcome = ControlOutcome::Nominal;
  std::optional<QpStatus> solver_status;  ///< none without returns in range (no QP)
  double h = 0.0;                       ///< h at the look-ahead point (s - r)
  Vec2 grad_h = Vec2::Zero();           ///< [1/m]
  std::optional<CirculationTerm> circulation;  ///< none without a QP or with circulation off
  bool cbf_active = false;              ///< the CBF row is tight at u
  bool circulation_active = false;      ///< the circulation row is tight at u
  bool held_previous = false;           ///< u is the last accepted command (the QP had no answer)
  bool limited = false;                 ///< the admissible box changed the mapped (v, omega)
  std::size_t points = 0;               ///< GP training points
  QpProblem qp;                         ///< the step's QP (empty without returns)
  double step_us = 0.0;
};

/// What one scan gave the GP.
struct CeCbfScan {
  std::size_t returns = 0;   ///< returns given
  std::size_t dropped = 0;   ///< non-finite returns
  std::size_t in_range = 0;  ///< within sensing_range
  std::size_t points = 0;    ///< kept after thinning: the GP's training set
  double fit_us = 0.0;
};

class CeCbfController {
 public:
  explicit CeCbfController(const CeCbfConfig& config = CeCbfConfig{});

  /// Replaces the GP with one fitted to this scan's returns `returns` [m, world], taken by
  /// a sensor at `sensor_xy` [m, world].
  CeCbfScan observe(const Eigen::Ref<const PointsXY>& returns, const Vec2& sensor_xy);

  /// One control step at state `s`, `last` the command applied during the previous period,
  /// toward `goal` [m, world].
  CeCbfOutput step(const UnicycleState& s, const Command& last, const Vec2& goal);

  void reset();
  const CeCbfConfig& config() const { return config_; }
  const SafetyGp& gp() const { return gp_; }

 private:
  Vec2 nominal(const Vec2& lookahead_point, const Vec2& goal) const;
  QpProblem build_qp(const Vec2& u_nom, const CeCbfOutput& out) const;
  /// The single-integrator command from the QP's solution, by its status.
  void act_on(const QpSolution& sol, CeCbfOutput& out);
  /// (v, omega) of `u` at heading `theta`, held to the admissible box around `last`.
  void to_unicycle(double theta, const Command& last, CeCbfOutput& out) const;

  CeCbfConfig config_;
  SafetyGp gp_;
  CirculationGain circulation_;
  QpSolver solver_;
  std::optional<Vec2> last_u_;  ///< the last accepted QP answer [m/s]
};

}  // namespace memnav
