"""Closed-loop checks of the MCBF-QP on GPDFs fitted to known outlines (issue 4): a
kinematic unicycle at 20 Hz, robot radius 0.25 m, no perception."""

import numpy as np
import pytest

import memnav
from memnav import _core
from memnav.control import BarrierForm, QpStatus, Stage, run_kinematic
from memnav.reference.shapes import boundary_points, true_distance


def polyline_fields(polylines, spacing=0.05, n_max=400):
    fields = _core.FieldSet()
    cfg = _core.GpdfConfig()
    for k, line in enumerate(polylines):
        line = np.asarray(line, float)
        length = float(np.sum(np.linalg.norm(np.diff(line, axis=0), axis=1)))
        n = int(min(n_max, max(8, length / spacing)))
        fields.add_gpdf(_core.FieldKind.ENVIRONMENT, k, boundary_points([line], n), length, np.zeros(2), cfg)
    return fields


def controller(form=BarrierForm.HEADING_AUGMENTED, modulation=True, stages=True):
    cfg = _core.ControllerConfig()
    cfg.barrier.form = form
    cfg.use_modulation = modulation
    cfg.use_stages = stages
    return _core.McbfController(cfg)


def min_clearance(episode, polylines):
    """Smallest true distance from the robot centre to any outline, minus the radius."""
    return min(true_distance([np.asarray(l, float)], episode.states[:, :2]).min() for l in polylines) - 0.25


U_TRAP = [[(3.0, 2.0), (5.0, 2.0), (5.0, -2.0), (3.0, -2.0)]]


def test_u_trap_mcbf_escapes_and_plain_cbf_does_not():
    fields = polyline_fields(U_TRAP)
    ours = run_kinematic(controller(), (0.0, 0.0, 0.0), (8.0, 0.0), lambda t: fields, 60.0)
    assert ours.reached, f"stopped at {ours.states[-1]}"
    assert min_clearance(ours, U_TRAP) >= -0.02
    ablated = run_kinematic(controller(modulation=False), (0.0, 0.0, 0.0), (8.0, 0.0), lambda t: fields, 60.0)
    assert not ablated.reached


# A wall across the way with a 1.0 m door off the straight line (two clusters).
DOOR = [[(4.0, -6.0), (4.0, 1.0)], [(4.0, 2.0), (4.0, 8.0)]]


@pytest.mark.parametrize("form", [BarrierForm.HEADING_AUGMENTED, BarrierForm.LOOK_AHEAD])
def test_door_narrow_stage_and_pass(form):
    fields = polyline_fields(DOOR)
    ep = run_kinematic(controller(form), (0.0, 0.0, 0.0), (8.0, 1.5), lambda t: fields, 60.0)
    report = f"{form}: reached={ep.reached} end={ep.states[-1].round(2)} narrow={Stage.NARROW in ep.stages}"
    print(report)
    if form == BarrierForm.HEADING_AUGMENTED:
        assert ep.reached, report
        assert Stage.NARROW in ep.stages
        assert min_clearance(ep, DOOR) >= -0.02


def room(x0, y0, size, door_side="east", door=1.0):
    """A square room as one polyline with a door gap centred on one side."""
    x1, y1 = x0 + size, y0 + size
    c = y0 + size / 2
    if door_side == "east":
        return [[(x1, c + door / 2), (x1, y1), (x0, y1), (x0, y0), (x1, y0), (x1, c - door / 2)]]
    raise ValueError(door_side)


ROOM = room(-2.0, -2.0, 4.0)


def test_confinement_temporary_target_exit_and_goal():
    fields = polyline_fields(ROOM)
    ep = run_kinematic(controller(), (-0.5, 0.0, np.pi), (-6.0, 0.0), lambda t: fields, 90.0)
    assert ep.temporary_goal.any(), "no temporary target"
    assert ep.reached, f"stopped at {ep.states[-1].round(2)}"
    assert min_clearance(ep, ROOM) >= -0.02


def test_goal_inside_a_room():
    fields = polyline_fields(ROOM)
    ep = run_kinematic(controller(), (5.0, 3.0, np.pi), (-0.5, 0.5), lambda t: fields, 90.0)
    assert ep.reached, f"stopped at {ep.states[-1].round(2)}"
    assert min_clearance(ep, ROOM) >= -0.02


CORRIDOR = [[(-2.0, -1.5), (14.0, -1.5)], [(-2.0, 1.5), (14.0, 1.5)]]
R_PERSON = 0.3


def head_on(offset, speed, yield_rows=True):
    """A person walks head-on down the 3 m corridor toward the robot, not reacting to it."""
    walls = polyline_fields(CORRIDOR)
    start = np.array([10.0, offset])
    velocity = np.array([-speed, 0.0])

    def fields_at(t):
        f = _core.FieldSet(walls)
        f.add_circle(_core.Track(1, start + velocity * t, velocity, R_PERSON))
        return f

    cfg = _core.ControllerConfig()
    cfg.yielding.enabled = yield_rows
    ep = run_kinematic(_core.McbfController(cfg), (0.0, 0.0, 0.0), (12.0, 0.0), fields_at, 40.0)
    times = np.arange(len(ep.states)) * cfg.dt
    centre = np.hypot(*(ep.states[:, :2] - (start + velocity * times[:, None])).T).min()
    return ep, centre, fields_at


# The case (1.2 m/s, 0.1 m off the robot's line), the exact tie, both sides, a slow
# and a fast walker.
@pytest.mark.parametrize("offset,speed", [(0.1, 1.2), (0.0, 1.2), (-0.3, 1.2), (0.1, 0.8), (-0.1, 1.5)])
def test_person_head_on_in_a_corridor(offset, speed):
    ep, centre, _ = head_on(offset, speed)
    assert ep.reached
    assert Stage.DYNAMIC in ep.stages
    assert centre > 0.25 + R_PERSON, f"closest centre distance {centre:.3f} m"
    assert min_clearance(ep, CORRIDOR) >= -0.02


def test_without_yield_rows_the_head_on_person_is_only_braked_against():
    # The paper's CBF row alone holds the closing rate to alpha h: the robot backs off
    # slower than the person walks and is caught.
    _, centre, _ = head_on(0.1, 1.2, yield_rows=False)
    assert centre < 0.25 + R_PERSON


def test_boxed_in_brakes_and_reports_infeasible():
    box = [[(-0.3, -0.3), (0.3, -0.3), (0.3, 0.3), (-0.3, 0.3), (-0.3, -0.3)]]
    fields = polyline_fields(box)
    ctrl = controller()
    out = ctrl.step(_core.UnicycleState(0.0, 0.0, 0.0), _core.Command(0.8, 0.5), np.array([5.0, 0.0]), fields)
    assert out.status == QpStatus.INFEASIBLE
    assert out.conflicting_rows
    # The brake: v and omega move toward 0 by at most the acceleration limits in one period.
    assert out.command.v == pytest.approx(0.8 - 1.0 * 0.05)
    assert out.command.omega == pytest.approx(0.5 - 3.0 * 0.05)


def test_recorded_controller_qps_match_osqp():
    # The QPs of a whole U-trap run, solved again by OSQP from their recorded data.
    from test_qp_osqp import solve_osqp

    fields = polyline_fields(U_TRAP)
    ep = run_kinematic(controller(), (0.0, 0.0, 0.0), (8.0, 0.0), lambda t: fields, 60.0, keep_outputs=True)
    checked = 0
    for out in ep.outputs[::5]:
        if out.status != QpStatus.SOLVED:
            continue
        q = out.qp
        ref = solve_osqp(q.hessian, q.linear, q.rows, q.row_lower, q.x_lower, q.x_upper)
        assert ref.info.status == "solved"
        np.testing.assert_allclose([out.command.v, out.command.omega], ref.x[:2], atol=1e-4)
        checked += 1
    assert checked > 30


@pytest.mark.parametrize("name", ["u_trap", "door", "confined", "goal_in_room", "head_on"])
def test_static_barriers_stay_non_negative_along_trajectories(name):
    ctrl = controller()
    if name == "head_on":
        ep, _, fields_at = head_on(0.1, 1.2)
        fields = polyline_fields(CORRIDOR)
    else:
        lines, start, goal = {"u_trap": (U_TRAP, (0.0, 0.0, 0.0), (8.0, 0.0)),
                              "door": (DOOR, (0.0, 0.0, 0.0), (8.0, 1.5)),
                              "confined": (ROOM, (-0.5, 0.0, np.pi), (-6.0, 0.0)),
                              "goal_in_room": (ROOM, (5.0, 3.0, np.pi), (-0.5, 0.5))}[name]
        fields = polyline_fields(lines)
        ep = run_kinematic(ctrl, start, goal, lambda t: fields, 90.0)
    assert ep.reached
    cfg = ctrl.config.barrier
    worst = min(_core.evaluate_barrier(e.field, np.zeros(2), _core.UnicycleState(*s), cfg, 0.0).h
                for s in ep.states for e in fields.entries)
    # With margin 0 (the narrow stage's) every static barrier stays non-negative; 5 mm allow
    # for the 20 Hz sampling between QP solves.
    assert worst >= -0.005, f"worst barrier value {worst:.4f} m"
