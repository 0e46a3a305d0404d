"""Closed-loop checks of the MCBF-QP on GPDFs fitted to known outlines: a kinematic
unicycle at 20 Hz, robot radius 0.25 m, no perception."""

import numpy as np
import pytest

from memnav import _core
from memnav.control import BarrierDistance, BarrierForm, ControlOutcome, QpStatus, Stage
from memnav.eval.control_scenarios import (CORRIDOR, PERSON_RADIUS, STATIC_SCENARIOS, TRAP_SCENARIOS, min_clearance,
                                           polyline_fields, run_head_on, run_static)


def config(form=BarrierForm.HEADING_AUGMENTED, modulation=True, stages=True, yielding=True,
           distance=BarrierDistance.FIELD, preview=False):
    """The paper's MCBF-QP, its barriers on the GPDF distance (as ``--method mcbf`` runs
    it), unless ``distance`` says otherwise; with the yield rows, and without the people
    preview unless asked."""
    cfg = _core.ControllerConfig()
    cfg.preview.enabled = preview
    cfg.barrier.form = form
    cfg.barrier.distance = distance
    cfg.use_modulation = modulation
    cfg.use_stages = stages
    cfg.yielding.enabled = yielding
    return cfg


def test_u_trap_mcbf_escapes_and_plain_cbf_does_not():
    ours, _ = run_static("u_trap", config())
    assert ours.reached, f"stopped at {ours.states[-1]}"
    assert min_clearance(ours, STATIC_SCENARIOS["u_trap"].polylines) >= -0.02
    ablated, _ = run_static("u_trap", config(modulation=False))
    assert not ablated.reached


@pytest.mark.parametrize("form", [BarrierForm.HEADING_AUGMENTED, BarrierForm.LOOK_AHEAD])
def test_door_narrow_stage_and_pass(form):
    ep, _ = run_static("door", config(form))
    assert ep.reached, f"{form}: stopped at {ep.states[-1].round(2)}"
    assert Stage.NARROW in ep.stages
    assert min_clearance(ep, STATIC_SCENARIOS["door"].polylines) >= -0.02


def test_confinement_temporary_target_exit_and_goal():
    ep, _ = run_static("confined", config())
    assert ep.temporary_goal.any(), "no temporary target"
    assert ep.reached, f"stopped at {ep.states[-1].round(2)}"
    assert min_clearance(ep, STATIC_SCENARIOS["confined"].polylines) >= -0.02


def test_the_way_to_a_temporary_target_is_blocked_by_a_wall_but_not_through_the_door():
    # A temporary target is kept only while this way is clear: an "opening" seen through a
    # part of a wall not yet observed closes as soon as that part is seen.
    fields = polyline_fields(STATIC_SCENARIOS["confined"].polylines)  # door on the east side, y in [-0.5, 0.5]
    inside = np.array([-0.5, 0.0])
    assert not _core.way_blocked(fields, inside, np.array([2.8, 0.0]), 0.25)   # out through the door
    assert _core.way_blocked(fields, inside, np.array([-2.8, 0.0]), 0.25)      # through the west wall
    assert _core.way_blocked(fields, inside, np.array([2.8, 0.9]), 0.25)       # grazing the door jamb


def test_a_dead_end_aisle_is_left_on_the_clearance_and_not_on_the_gpdf_distance():
    # 0.91 m wide, walls of one outline: the GPDF reads its middle as 0.17 m from the walls,
    # below the robot's radius, so no command there is safe; the clearance reads 0.455 m.
    polylines = STATIC_SCENARIOS["aisle"].polylines
    ours, _ = run_static("aisle", config(distance=BarrierDistance.CLEARANCE))
    assert ours.reached, f"stopped at {ours.states[-1].round(2)}"
    assert min_clearance(ours, polylines) > 0.0
    paper, _ = run_static("aisle", config())
    assert not paper.reached


def test_goal_inside_a_room():
    ep, _ = run_static("goal_in_room", config())
    assert ep.reached, f"stopped at {ep.states[-1].round(2)}"
    # The goal shares the robot's room once it is in: no temporary target sends it out.
    assert not ep.temporary_goal[-20:].any()
    assert min_clearance(ep, STATIC_SCENARIOS["goal_in_room"].polylines) >= -0.02


# A walker at 1.2 m/s 0.1 m off the robot's line, the exact tie, both sides, a slow and a
# fast walker.
# With the people preview too, as memnav runs: it must not undo what the yield rows do.
@pytest.mark.parametrize("preview", [False, True])
@pytest.mark.parametrize("offset,speed", [(0.1, 1.2), (0.0, 1.2), (-0.3, 1.2), (0.1, 0.8), (-0.1, 1.5)])
def test_person_head_on_in_a_corridor(offset, speed, preview):
    ep, centre, _ = run_head_on(offset, speed, config(preview=preview))
    assert ep.reached
    assert Stage.DYNAMIC in ep.stages
    assert centre > 0.25 + PERSON_RADIUS, f"closest centre distance {centre:.3f} m"
    assert min_clearance(ep, CORRIDOR) >= -0.02


def test_without_yield_rows_the_head_on_person_is_only_braked_against():
    # The paper's CBF row alone holds the closing rate to alpha h: the robot backs off
    # slower than the person walks and is caught.
    _, centre, _ = run_head_on(0.0, 1.2, config(yielding=False))
    assert centre < 0.25 + PERSON_RADIUS


def least_violation_osqp(rows, box, brake, weights):
    """min sum w_i s_i^2 + 1e-4 |u - brake|^2 s.t. a_i u + s_i >= b_i, s >= 0, u in box, by OSQP."""
    from test_qp_osqp import solve_osqp

    m = len(rows)
    h = np.diag(np.concatenate([[2e-4, 2e-4], 2.0 * np.asarray(weights)]))
    g = np.concatenate([-2e-4 * brake, np.zeros(m)])
    a = np.hstack([np.array([r.a for r in rows]), np.eye(m)])
    lo = np.concatenate([[box.v_lo, box.omega_lo], np.zeros(m)])
    hi = np.concatenate([[box.v_hi, box.omega_hi], np.full(m, np.inf)])
    ref = solve_osqp(h, g, a, np.array([r.b for r in rows]), lo, hi)
    assert ref.info.status == "solved"
    return ref.x[:2]


def test_squeezed_between_a_wall_and_a_person_the_fallback_keeps_off_the_wall():
    # A wall 0.4 m to the robot's left, a person closing fast from the right: no admissible
    # command satisfies both rows. Trading shortfalls one for one (OSQP, equal weights),
    # the robot would swerve into the wall's row to gain on the person's; the fallback
    # gives way to the person only as far as the wall allows: no more wall shortfall than
    # braking, and the static rows' weight reproduced by OSQP.
    walls = polyline_fields([[(-5.0, 0.4), (5.0, 0.4)]])
    fields = _core.FieldSet(walls)
    fields.add_circle(_core.Track(1, np.array([0.2, -0.75]), np.array([0.0, 1.2]), PERSON_RADIUS))
    ctrl = _core.McbfController(config())
    last = _core.Command(0.3, 0.0)
    out = ctrl.step(_core.UnicycleState(0.0, 0.0, 0.0), last, np.array([5.0, 0.0]), fields)
    assert out.outcome == ControlOutcome.LEAST_VIOLATION
    u = np.array([out.command.v, out.command.omega])
    box = _core.admissible_commands(_core.UnicycleLimits(), last, 0.05)
    brake = np.array([0.3 - 1.0 * 0.05, 0.0])
    static = [fields.entries[r.field_index].kind == _core.FieldKind.ENVIRONMENT for r in out.rows]

    def wall_shortfall(command):
        return sum(max(0.0, r.b - r.a @ command) for r, k in zip(out.rows, static) if k)

    assert wall_shortfall(u) <= wall_shortfall(brake) + 1e-6
    np.testing.assert_allclose(u, least_violation_osqp(out.rows, box, brake, [1e4 if k else 1.0 for k in static]),
                               atol=1e-4)
    one_for_one = least_violation_osqp(out.rows, box, brake, [1.0] * len(static))
    assert wall_shortfall(one_for_one) > wall_shortfall(u) + 0.01


def test_a_violated_heading_barrier_is_left_by_turning_not_held_by_braking():
    # Parallel to a wall, slightly inside the margin (as after a refit of the wall's field):
    # only turning away raises the heading-augmented barrier. From rest the first steps are
    # infeasible within the acceleration box; the brake must turn, and the QP recover.
    fields = polyline_fields([[(-5.0, 0.0), (5.0, 0.0)]])
    ctrl = _core.McbfController(config())
    state, last = _core.UnicycleState(0.0, 0.31, 0.0), _core.Command(0.0, 0.0)
    outputs = []
    for _ in range(40):
        out = ctrl.step(state, last, np.array([4.0, 0.31]), fields)
        outputs.append(out)
        last = out.command
        state = _core.unicycle_step(state, last, 0.05)
    assert ControlOutcome.LEAST_VIOLATION in [o.outcome for o in outputs[:5]]
    assert all(o.solver_status == QpStatus.SOLVED and o.outcome in (ControlOutcome.NOMINAL, ControlOutcome.CONSTRAINED)
               for o in outputs[-10:])


def test_recorded_controller_qps_match_osqp():
    # The QPs of a whole U-trap run, solved again by OSQP from their recorded data.
    from test_qp_osqp import solve_osqp

    ep, _ = run_static("u_trap", config(), keep_outputs=True)
    checked = 0
    for out in ep.outputs[::5]:
        if out.solver_status != QpStatus.SOLVED:
            continue
        q = out.qp
        ref = solve_osqp(q.hessian, q.linear, q.rows, q.row_lower, q.x_lower, q.x_upper)
        assert ref.info.status == "solved"
        np.testing.assert_allclose([out.command.v, out.command.omega], ref.x[:2], atol=1e-4)
        checked += 1
    assert checked > 30


@pytest.mark.parametrize("name", [*STATIC_SCENARIOS, "head_on"])
def test_static_barriers_stay_non_negative_along_trajectories(name):
    # The aisle has no safe point on the GPDF distance; it is run on the clearance.
    cfg = config(distance=BarrierDistance.CLEARANCE) if name == "aisle" else config()
    if name == "head_on":
        ep, _, fields = run_head_on(0.1, 1.2, cfg)
    else:
        ep, fields = run_static(name, cfg)
    assert ep.reached
    worst = min(_core.evaluate_barrier(e.field, np.zeros(2), _core.UnicycleState(*s), cfg.barrier, 0.0).h
                for s in ep.states for e in fields.entries)
    # With margin 0 (the narrow stage's) every static barrier stays non-negative; 5 mm allow
    # for the 20 Hz sampling between QP solves.
    assert worst >= -0.005, f"worst barrier value {worst:.4f} m"


def test_rollouts_follow_their_isoline_round_a_large_cluster():
    # East of the L-shaped office (contour 50 m) with the goal west of it: the rollouts keep
    # to the robot's isoline in steps of at most max_step; steps of a 40th of the boundary
    # would cut across the office.
    office = TRAP_SCENARIOS["office"].polylines
    cfg = config()
    fields = polyline_fields(office)
    out = _core.McbfController(cfg).step(_core.UnicycleState(1.0, -3.5, np.pi), _core.Command(0.0, 0.0),
                                         np.array([-6.0, -3.5]), fields)
    g = out.guidance
    assert g.defined and g.field_index == 0
    path = np.array(g.rollout)
    field = fields.entries[0].field
    level = field.distance(np.array([1.0, -3.5]))
    assert len(path) > 100
    assert np.all(np.linalg.norm(np.diff(path, axis=0), axis=1) <= 1.05 * cfg.guidance.max_step)  # corrections lengthen a step a little
    assert np.max(np.abs([field.distance(x) - level for x in path])) < 0.05


# The local traps of the hospital runs, on known outlines: an L-shaped office whose door the
# start cannot see, a room across the way with its door on the near side, a long wall with
# its door at the far end, a C open toward the robot.
@pytest.mark.parametrize("name", TRAP_SCENARIOS)
def test_local_traps_are_left_and_the_goal_reached(name):
    ep, _ = run_static(name, config())
    assert ep.reached, f"{name}: stopped at {ep.states[-1].round(2)}"
    assert min_clearance(ep, TRAP_SCENARIOS[name].polylines) >= -0.02
    if name == "office":
        assert ep.temporary_goal.any()


def test_polyline_boundary_length_is_that_of_the_contour_round_it():
    # As the scene extractor measures a cluster: both sides of an open outline.
    fields = polyline_fields([[(0.0, 0.0), (4.0, 0.0)], [(0.0, 1.0), (1.0, 1.0), (1.0, 2.0), (0.0, 2.0), (0.0, 1.0)]])
    assert [e.boundary_length for e in fields.entries] == pytest.approx([8.0, 4.0])
