#pragma once
// Stopping within the free run: a speed the robot can brake from before its disc reaches
// the environment straight ahead (or behind, reversing).
//
// A barrier row per field holds the field's nearest point. Along a cluster whose nearest
// point lies beside or behind the robot, a part of the same cluster straight ahead enters
// no row until it becomes the nearest, and then it can be nearer than the robot's braking
// distance (0.5 m at 1 m/s and 1 m/s^2): a first-order barrier knows nothing of braking.

#include "memnav/control/unicycle.hpp"
#include "memnav/field/field_set.hpp"

namespace memnav {

/// How far the centre of a disc of `radius` [m] can move from `p` along the unit vector
/// `direction` before any environment field's clearance there falls to `radius` [m], up
/// to `horizon` [m]: 0 if it already has. Sphere tracing on the clearance, a lower bound
/// on the distance, so it never steps past a boundary.
double free_run(const FieldSet& fields, const Vec2& p, const Vec2& direction, double radius, double horizon);

/// `box` with the speed held to sqrt(2 a_max (run - margin)) forward and backward, the
/// speed from which braking at `accel_max` [m/s^2] stops within the run less `margin` [m].
/// Where that is below what the acceleration bound allows this step, the box keeps its
/// slowest speed: the hardest braking the robot can do.
CommandBox held_to_stopping_distance(CommandBox box, double run_forward, double run_backward, double accel_max,
                                     double margin);

}  // namespace memnav
