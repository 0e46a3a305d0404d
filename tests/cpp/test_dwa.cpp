// The DWA baseline (Nav2's DWB with its default critics): the inflation costs, each
// critic's score on a rollout worked out by hand, and its closed-loop behaviour at a wall,
// at a gap and with the goal behind it.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "memnav/baselines/dwa/dwa_planner.hpp"

namespace memnav {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

/// A grid whose cells (cx, y) for y in [y_lo, y_hi] are occupied, but for the cells in [gap_lo, gap_hi].
void add_wall(OccupancyGrid& grid, int cx, int y_lo, int y_hi, int gap_lo = 1, int gap_hi = 0) {
  for (int cy = y_lo; cy <= y_hi; ++cy) {
    if (cy < gap_lo || cy > gap_hi) grid.set_logodds(cx, cy, 3.0f);
  }
}

struct Episode {
  UnicycleState state;
  Command applied;
  bool reached = false;
  bool entered_inscribed = false;
  double max_x = -kInf;
  int braking_steps = 0;
};

/// Runs the planner closed loop on the unicycle, the costmap rebuilt every other period (a
/// 10 Hz scan at 20 Hz control), until `steps` periods pass or the goal is within 0.3 m.
Episode run(DwaPlanner& planner, const OccupancyGrid& grid, UnicycleState s, Command v0, const Vec2& goal,
            int steps) {
  const PointsXY no_scan(0, 2);
  Episode e{s, v0};
  for (int k = 0; k < steps; ++k) {
    if (k % 2 == 0) planner.update_costmap(grid, no_scan, e.state.position());
    const DwaOutput out = planner.step(e.state, e.applied, goal, k * planner.config().dt);
    e.braking_steps += out.outcome == ControlOutcome::Braking;
    e.applied = out.command;
    e.state = unicycle_step(e.state, e.applied, planner.config().dt);
    e.entered_inscribed |= planner.costmap().cost_at(e.state.position()) >= LocalCostmap::kInscribed;
    e.max_x = std::max(e.max_x, e.state.x);
    if ((e.state.position() - goal).norm() < 0.3) {
      e.reached = true;
      break;
    }
  }
  return e;
}

TEST(DwaCostmap, InflationFollowsCostmap2d) {
  const CostmapParams p;  // radius 0.25, inflation 0.55, scaling 3
  EXPECT_EQ(LocalCostmap::inflation_cost(0.0, p), 254);
  EXPECT_EQ(LocalCostmap::inflation_cost(0.25, p), 253);
  EXPECT_EQ(LocalCostmap::inflation_cost(0.35, p), static_cast<int>(252 * std::exp(-3.0 * 0.1)));
  EXPECT_EQ(LocalCostmap::inflation_cost(0.56, p), 0);

  // One occupied cell: every window cell's cost is that of its centre's distance to it.
  OccupancyGrid grid;
  grid.set_logodds(3, -2, 3.0f);
  LocalCostmap costmap;
  costmap.update(grid, PointsXY(0, 2), Vec2(0.0, 0.0), p);
  const Vec2 obstacle = grid.cell_center(3, -2);
  for (int j = 0; j < costmap.width(); j += 3) {
    for (int i = 0; i < costmap.width(); i += 3) {
      const double d = (costmap.cell_center(i, j) - obstacle).norm();
      ASSERT_EQ(costmap.cost(i, j), LocalCostmap::inflation_cost(d < 1e-9 ? 0.0 : d, p)) << i << " " << j;
    }
  }
  EXPECT_EQ(costmap.cost_at(obstacle), 254);
  EXPECT_EQ(costmap.cost_at(Vec2(10.0, 0.0)), 254);  // off the window: lethal

  // The scan's returns are obstacles even where the memory is free.
  PointsXY scan(1, 2);
  scan << -0.6, 0.4;
  costmap.update(grid, scan, Vec2(0.0, 0.0), p);
  EXPECT_EQ(costmap.cost_at(Vec2(-0.6, 0.4)), 254);
}

TEST(DwaTrajectory, WindowAndRolloutFollowDwb) {
  DwaConfig cfg;
  const std::vector<Command> at_rest = window_samples(cfg, Command{0.0, 0.0});
  ASSERT_EQ(at_rest.size(), 400u);  // 20 x 20, none exactly (0, 0)
  EXPECT_NEAR(at_rest.front().v, -cfg.limits.accel_max * cfg.dt, 1e-12);
  EXPECT_NEAR(at_rest.back().omega, cfg.limits.alpha_max * cfg.dt, 1e-12);
  // A window with the standstill among its samples drops it.
  DwaConfig odd = cfg;
  odd.limits.v_min = 0.0;
  odd.omega_samples = 21;
  EXPECT_EQ(window_samples(odd, Command{0.0, 0.0}).size(), 20u * 21u - 1u);

  // 0.5 m/s for 1.7 s in 0.05 m steps: 17 steps; 1 rad/s in 0.025 rad steps: 68.
  EXPECT_EQ(rollout_steps(cfg, Command{0.5, 0.0}), 17);
  EXPECT_EQ(rollout_steps(cfg, Command{0.5, 1.0}), 68);
  Trajectory t;
  roll_out(cfg, UnicycleState{1.0, 2.0, 0.3}, Command{0.5, 0.0}, Command{0.5, 0.0}, t);
  ASSERT_EQ(t.poses.size(), 18u);
  EXPECT_NEAR(t.poses.back().x, 1.0 + 0.85 * std::cos(0.3), 1e-9);
  EXPECT_NEAR(t.poses.back().y, 2.0 + 0.85 * std::sin(0.3), 1e-9);
  // From rest the speed ramps up at accel_max, step by step: 4 steps of 0.425 s at
  // 0.1 m/s^2 run at 0.0425, 0.085, 0.1 and 0.1 m/s.
  DwaConfig slow = cfg;
  slow.limits.accel_max = 0.1;
  roll_out(slow, UnicycleState{}, Command{0.0, 0.0}, Command{0.1, 0.0}, t);
  ASSERT_EQ(t.poses.size(), 5u);
  EXPECT_NEAR(t.poses.back().x, 0.425 * (0.0425 + 0.085 + 0.1 + 0.1), 1e-12);
}

TEST(DwaPlan, TheCriticsSeeThePlanNearTheRobotAndPassedPosesArePruned) {
  GlobalPlan plan(Vec2(0.0, 0.0), Vec2(5.0, 0.0), 0.05);
  EXPECT_EQ(plan.size(), 101u);
  EXPECT_DOUBLE_EQ(plan.heading(), 0.0);
  // Robot beside the start: poses from the start up to 2 m from it (x <= 1 + sqrt(3.75)).
  std::vector<Vec2> near = plan.near(Vec2(1.0, 0.5), 2.0);
  ASSERT_EQ(near.size(), 59u);
  EXPECT_NEAR(near.back().x(), 2.9, 1e-9);
  // Further on: the poses more than 2 m behind are dropped for good, the rest runs to the target.
  near = plan.near(Vec2(3.52, 0.0), 2.0);
  EXPECT_NEAR(near.front().x(), 1.55, 1e-9);
  EXPECT_EQ(near.back(), Vec2(5.0, 0.0));
  EXPECT_EQ(plan.size(), 70u);
  EXPECT_NEAR(plan.near(Vec2(0.0, 0.0), 2.0).front().x(), 1.55, 1e-9);
  // Far from every pose still held: nothing to follow.
  EXPECT_TRUE(plan.near(Vec2(3.0, 5.0), 2.0).empty());
}

// The robot at the centre of grid cell (0, 0) heads for (1.025, 0.025): the plan runs along
// +x over window cells (50, 50) .. (70, 50); GoalAlign's cell is (72, 50). One obstacle
// cell (10, 10), window cell (60, 60).
class DwaCritics : public ::testing::Test {
 protected:
  void SetUp() override {
    grid.set_logodds(10, 10, 3.0f);
    costmap.update(grid, PointsXY(0, 2), robot.position(), params);
  }
  Trajectory hand_made(const Command& command, const UnicycleState& end) const {
    return Trajectory{command, {robot, end}};
  }
  /// Prepares `critics` for the robot at `at` with a fresh straight plan to the target.
  bool prepare(DwbCritics& critics, const UnicycleState& at, const Command& velocity) const {
    GlobalPlan plan(at.position(), target, costmap.resolution());
    return critics.prepare(costmap, at, velocity, plan.near(at.position(), cfg.forward_prune_distance), target,
                           plan.heading());
  }
  DwaConfig cfg;
  CostmapParams params{cfg.costmap_size, cfg.robot_radius, cfg.inflation_radius, cfg.cost_scaling_factor};
  OccupancyGrid grid;
  LocalCostmap costmap;
  UnicycleState robot{0.025, 0.025, 0.0};
  Vec2 target{1.025, 0.025};
};

TEST_F(DwaCritics, EachCriticScoresTheHandMadeRollout) {
  DwbCritics critics(cfg);
  ASSERT_TRUE(prepare(critics, robot, Command{0.3, 0.0}));
  EXPECT_EQ(critics.plan().cells.size(), 21u);
  EXPECT_EQ(critics.plan().goal_cell, Eigen::Vector2i(70, 50));
  EXPECT_EQ(critics.plan().align_cell, Eigen::Vector2i(72, 50));

  // Ends at (0.525, 0.125) facing +y: window cell (60, 52); its forward point (0.525, 0.225)
  // is cell (60, 54).
  const CriticScores s = critics.score(hand_made({0.3, 0.5}, UnicycleState{0.525, 0.125, M_PI / 2}), kInf);
  ASSERT_TRUE(s.legal) << s.rejected_by;
  EXPECT_DOUBLE_EQ(s.rotate_to_goal, 0.0);  // far from the target
  // 8 cells (0.4 m) from the obstacle: floor(252 exp(-3 (0.4 - 0.25))) = 160.
  EXPECT_DOUBLE_EQ(s.base_obstacle, 0.02 * 160);
  EXPECT_DOUBLE_EQ(s.goal_align, 24.0 * (12 + 4));       // (60, 54) to (72, 50)
  EXPECT_DOUBLE_EQ(s.path_align, 0.5 * 0.05 * 32.0 * 4);  // (60, 54) to (60, 50)
  EXPECT_DOUBLE_EQ(s.path_dist, 32.0 * 2);               // (60, 52) to (60, 50)
  EXPECT_DOUBLE_EQ(s.goal_dist, 24.0 * (10 + 2));        // (60, 52) to (70, 50)
  EXPECT_DOUBLE_EQ(s.total, 3.2 + 384.0 + 3.2 + 64.0 + 288.0);

  // The short circuit stops once the total passes the bound.
  const CriticScores cut = critics.score(hand_made({0.3, 0.5}, UnicycleState{0.525, 0.125, M_PI / 2}), 100.0);
  EXPECT_DOUBLE_EQ(cut.total, 3.2 + 384.0);

  // A pose within the robot radius of the obstacle, or off the costmap, rules it out.
  const CriticScores hit = critics.score(hand_made({0.3, 0.0}, UnicycleState{0.525, 0.425, 0.0}), kInf);
  EXPECT_FALSE(hit.legal);
  EXPECT_EQ(hit.rejected_by, "BaseObstacle");
  EXPECT_FALSE(critics.score(hand_made({0.3, 0.0}, UnicycleState{3.0, 0.0, 0.0}), kInf).legal);
}

TEST_F(DwaCritics, PathAlignIsOffNearTheTarget) {
  DwbCritics critics(cfg);
  const UnicycleState near{0.975, 0.025, 0.0};  // 0.05 m from the target
  costmap.update(grid, PointsXY(0, 2), near.position(), params);
  ASSERT_TRUE(prepare(critics, near, Command{0.0, 0.0}));
  EXPECT_FALSE(critics.plan().path_align_active);
  const CriticScores s = critics.score(Trajectory{{0.0, 0.5}, {near, UnicycleState{0.975, 0.025, 1.0}}}, kInf);
  EXPECT_DOUBLE_EQ(s.path_align, 0.0);
}

TEST_F(DwaCritics, RotateToGoalSlowsThenTurnsInPlace) {
  DwbCritics critics(cfg);
  const UnicycleState near{0.825, 0.025, 0.0};  // 0.2 m short of the target, within xy_goal_tolerance
  ASSERT_TRUE(prepare(critics, near, Command{0.5, 0.0}));  // the plan heads along +x
  // Moving at 0.5 m/s: as fast or faster is ruled out; slower costs 5 v^2 + the heading error.
  const UnicycleState end{0.9, 0.025, 0.3};
  EXPECT_EQ(critics.score(Trajectory{{0.5, 0.0}, {near, end}}, kInf).rejected_by, "RotateToGoal");
  const CriticScores slower = critics.score(Trajectory{{0.4, 0.0}, {near, end}}, kInf);
  ASSERT_TRUE(slower.legal);
  EXPECT_NEAR(slower.rotate_to_goal, 32.0 * (5.0 * 0.16 + 0.3), 1e-12);
  // Below trans_stopped_velocity only a turn in place is legal, scored by its heading error.
  ASSERT_TRUE(prepare(critics, near, Command{0.1, 0.0}));
  EXPECT_EQ(critics.score(Trajectory{{0.05, 0.0}, {near, end}}, kInf).rejected_by, "RotateToGoal");
  const CriticScores turn = critics.score(Trajectory{{0.0, -0.5}, {near, UnicycleState{0.825, 0.025, -0.2}}}, kInf);
  ASSERT_TRUE(turn.legal);
  EXPECT_NEAR(turn.rotate_to_goal, 32.0 * 0.2, 1e-12);
}

TEST_F(DwaCritics, OscillationForbidsTurningBackUntilTheRobotMoves) {
  DwbCritics critics(cfg);
  ASSERT_TRUE(prepare(critics, robot, Command{0.0, 0.0}));
  critics.debrief(Command{0.3, 0.0});
  critics.debrief(Command{-0.1, 0.0});  // forward, then back: forward is now ruled out
  const UnicycleState end{0.1, 0.025, 0.0};
  EXPECT_EQ(critics.score(Trajectory{{0.2, 0.0}, {robot, end}}, kInf).rejected_by, "Oscillation");
  EXPECT_TRUE(critics.score(Trajectory{{-0.2, 0.0}, {robot, UnicycleState{-0.05, 0.025, 0.0}}}, kInf).legal);
  // 0.1 m on, the flags reset.
  const UnicycleState moved{-0.075, 0.025, 0.0};
  ASSERT_TRUE(prepare(critics, moved, Command{-0.1, 0.0}));
  critics.debrief(Command{-0.1, 0.0});
  EXPECT_TRUE(critics.score(Trajectory{{0.2, 0.0}, {moved, end}}, kInf).legal);
}

TEST(DwaPlanner, NoLegalRolloutBrakes) {
  OccupancyGrid grid;
  add_wall(grid, 20, -40, 40);  // x = 1.0 m
  DwaPlanner planner;
  planner.update_costmap(grid, PointsXY(0, 2), Vec2(0.2, 0.0));
  // 0.55 m from the wall's face at full speed: every rollout of the window runs into it.
  const DwaOutput out = planner.step(UnicycleState{0.2, 0.0, 0.0}, Command{1.0, 0.0}, Vec2(3.0, 0.0), 0.0);
  EXPECT_EQ(out.legal, 0);
  EXPECT_EQ(out.outcome, ControlOutcome::Braking);
  EXPECT_NEAR(out.command.v, 1.0 - planner.config().limits.accel_max * planner.config().dt, 1e-12);
  EXPECT_DOUBLE_EQ(out.command.omega, 0.0);
  EXPECT_TRUE(out.trajectory.poses.empty());
}

TEST(DwaPlanner, StopsBeforeAWall) {
  OccupancyGrid grid;
  add_wall(grid, 40, -100, 100);  // x = 2.0 m, 10 m long
  DwaPlanner planner;
  const Episode e = run(planner, grid, UnicycleState{}, Command{0.5, 0.0}, Vec2(4.0, 0.0), 300);
  EXPECT_FALSE(e.reached);
  EXPECT_FALSE(e.entered_inscribed);
  EXPECT_LT(e.max_x, 2.0 - planner.config().robot_radius);
}

TEST(DwaPlanner, TurnsTowardAGoalBehindIt) {
  OccupancyGrid grid;
  const Vec2 behind(-3.0, -1.0);  // 162 degrees off the heading
  // Without reverse (Nav2's min_vel_x: 0) it turns around and drives there.
  DwaConfig forward_only;
  forward_only.limits.v_min = 0.0;
  DwaPlanner planner(forward_only);
  const Episode turned = run(planner, grid, UnicycleState{}, Command{}, behind, 400);
  EXPECT_TRUE(turned.reached);
  EXPECT_GT(std::abs(turned.state.theta), M_PI / 2);
  // With memnav's reverse speeds the critics prefer backing there: they score where the
  // rollout ends and where its nose points, 0.1 m ahead, not which way it drives.
  DwaPlanner reversing;
  const Episode backed = run(reversing, grid, UnicycleState{}, Command{}, behind, 400);
  EXPECT_TRUE(backed.reached);
  EXPECT_LT(std::abs(backed.state.theta), M_PI / 2);
}

TEST(DwaPlanner, PassesAGapWiderThanTheRobot) {
  OccupancyGrid grid;
  add_wall(grid, 40, -100, 100, -8, 7);  // a 0.8 m gap in a wall at x = 2 m, robot 0.5 m wide
  DwaPlanner planner;
  const Episode e = run(planner, grid, UnicycleState{}, Command{}, Vec2(4.0, 0.0), 400);
  EXPECT_TRUE(e.reached);
  EXPECT_FALSE(e.entered_inscribed);
}

TEST(DwaPlanner, RejectsBadConfigAndStepBeforeCostmap) {
  DwaConfig bad;
  bad.sim_time = -1.0;
  EXPECT_THROW(DwaPlanner{bad}, std::invalid_argument);
  DwaPlanner planner;
  EXPECT_THROW(planner.step(UnicycleState{}, Command{}, Vec2(1.0, 0.0), 0.0), std::logic_error);
}


TEST(DwaPlan, APolylineKeepsEveryCornerAndHeadsAlongItsLastSegment) {
  GlobalPlan plan({Vec2(0.0, 0.0), Vec2(1.0, 0.0), Vec2(1.0, 0.52)}, 0.1);
  // 10 steps along x to the corner, then 0.1 .. 0.5 up and the end itself.
  EXPECT_EQ(plan.size(), 1u + 10u + 6u);
  EXPECT_EQ(plan.target(), Vec2(1.0, 0.52));
  EXPECT_NEAR(plan.heading(), M_PI / 2, 1e-12);
  // Walking the corner: the poses within 0.25 m of (0.95, 0.05) run from x = 0.8 to y = 0.2.
  for (double x = 0.0; x < 0.95; x += 0.05) plan.near(Vec2(x, 0.0), 0.25);
  const std::vector<Vec2> near = plan.near(Vec2(0.95, 0.05), 0.25);
  EXPECT_NEAR(near.front().x(), 0.8, 1e-12);
  EXPECT_NEAR(near.back().y(), 0.2, 1e-12);
  EXPECT_THROW(GlobalPlan({}, 0.1), std::invalid_argument);
}

}  // namespace
}  // namespace memnav
