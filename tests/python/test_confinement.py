"""The confinement stage on known outlines (paper Sec. III-E.2): the single-barrier
indicator, openings at jumps of d_bin, and the temporary target through them."""

import numpy as np

from memnav import _core
from memnav.eval.control_scenarios import TRAP_SCENARIOS, min_clearance, polyline_fields
from memnav.sim.kinematic import run_kinematic

# The only door, 0.9 m at x in [-3.3, -2.4] on y = 0, is in the north wall of an alcove that
# the start (-1.6, -4.6) cannot see into.
OFFICE = TRAP_SCENARIOS["office"].polylines


def first_decision(polylines, at, goal, stages=None):
    """The stage decision of a fresh controller's first step at `at` (x, y, theta)."""
    cfg = _core.ControllerConfig()
    for key, value in (stages or {}).items():
        setattr(cfg.stages, key, value)
    ctrl = _core.McbfController(cfg)
    out = ctrl.step(_core.UnicycleState(*at), _core.Command(0.0, 0.0), np.asarray(goal, float),
                    polyline_fields(polylines))
    return out.decision


def test_the_first_temporary_target_leads_round_the_corner_that_hides_the_door():
    # From the start the door is hidden behind the alcove's corner (-2.5, -2): the jump of
    # d_bin at that corner is the opening, and the target lies in the alcove, not in the
    # part of the room the robot stands in (the far, unblocked bins of the room's north
    # end are no opening: no jump between neighbouring bins leads into them).
    d = first_decision(OFFICE, (-1.6, -4.6, -np.pi / 2), (3.0, -9.0))
    assert d.robot_confined and d.temporary_goal
    assert d.goal[0] < -2.5 and -2.0 < d.goal[1] < 0.0, d.goal


def test_the_far_end_of_a_long_room_is_no_opening():
    # A 3 x 6 m room with a 1.2 m door low in its west wall; from its south end the north
    # end lies beyond d_confined. Far bins alone are no opening (no jump of d_bin leads into
    # them); jumps where the side walls are seen edge-on do not lead out (their targets lie
    # behind the walls); the target goes through the door.
    room = [[(0.0, 2.8), (0.0, 6.0), (3.0, 6.0), (3.0, 0.0), (0.0, 0.0), (0.0, 1.6)]]
    d = first_decision(room, (1.5, 0.6, np.pi / 2), (-4.0, 8.0), {"confined_fraction": 0.85})
    assert d.robot_confined and d.temporary_goal
    assert d.goal[0] < 0.0 and 1.6 < d.goal[1] < 2.8, d.goal


def test_the_way_is_not_blocked_by_the_wall_beside_its_start():
    fields = polyline_fields([[(-5.0, 0.0), (5.0, 0.0)]])
    beside = np.array([0.0, 0.15])  # 0.15 m from the wall, less than the clearance
    assert not _core.way_blocked(fields, beside, np.array([2.0, 1.5]), 0.25)
    assert _core.way_blocked(fields, beside, np.array([2.0, -1.5]), 0.25)  # through it


def test_clusters_the_robot_can_pass_between_enclose_nothing():
    # A 1 m corridor, 20 m long: its two walls block every bin between them, but the robot
    # (0.6 m impassable gap) drives along it; each wall alone blocks half the bins.
    corridor = [[(-10.0, -0.5), (10.0, -0.5)], [(-10.0, 0.5), (10.0, 0.5)]]
    c = _core.confinement(polyline_fields(corridor), np.zeros(2), _core.StageConfig())
    assert max(c.d_bin) < 4.0 and not c.confined and c.blocked_fraction == 0.5


def test_a_wall_cut_into_pieces_too_close_to_pass_between_is_one_barrier():
    # A ring of radius 2 m cut into four arcs with 0.1 m gaps (as the grid cuts a wall at
    # grazing rays) encloses like the whole ring; pieces 1 m apart are barriers of their own.
    def ring(gap):
        half = 0.5 * gap / 2.0  # half the gap's angle on the 2 m ring [rad]
        return [np.stack([2.0 * np.cos(a), 2.0 * np.sin(a)], 1)
                for a in [np.linspace(k * np.pi / 2 + half, (k + 1) * np.pi / 2 - half, 30) for k in range(4)]]
    fields = polyline_fields(ring(0.1))
    assert list(_core.barrier_of_entry(fields, 0.6)) == [0, 0, 0, 0]
    split = _core.confinement(fields, np.zeros(2), _core.StageConfig())
    assert split.confined and split.enclosing == 0 and not split.openings
    assert list(_core.barrier_of_entry(polyline_fields(ring(1.0)), 0.6)) == [0, 1, 2, 3]


def test_a_confined_robot_stays_confined_near_the_door():
    # In the alcove, beside the door, the door's bins are open: a fresh test there finds no
    # confinement, but a robot that was confined stays so until confined_release.
    fields = polyline_fields(OFFICE)
    cfg = _core.StageConfig()
    alcove = np.array([-2.8, -0.9])
    c = _core.confinement(fields, alcove, cfg)
    assert not c.confined and c.blocked_fraction >= cfg.confined_release
    ctrl = _core.McbfController(_core.ControllerConfig())
    goal = np.array([3.0, -9.0])
    ctrl.step(_core.UnicycleState(-1.6, -4.6, 0.0), _core.Command(0.0, 0.0), goal, fields)
    out = ctrl.step(_core.UnicycleState(*alcove, np.pi / 2), _core.Command(0.0, 0.0), goal, fields)
    assert out.decision.robot_confined
    assert not first_decision(OFFICE, (*alcove, np.pi / 2), goal).robot_confined


def test_the_target_is_the_opening_that_leads_out_not_the_farthest():
    # From the alcove the farthest opening the robot can take is the gap back into the room
    # behind the corner; the door's target is the least enclosed.
    d = first_decision(OFFICE, (-2.8, -0.9, np.pi / 2), (3.0, -9.0), {"confined_fraction": 0.8})
    assert d.temporary_goal and d.goal[1] > 0.0, d.goal


def cut_into_pieces(polylines, piece: float, gap: float):
    """Each polyline resampled every 0.05 m and cut every `piece` metres by a `gap` [m], as
    the grid and the clustering cut a wall where rays graze it."""
    pieces = []
    for line in polylines:
        line = np.asarray(line, float)
        seg = np.linalg.norm(np.diff(line, axis=0), axis=1)
        s = np.concatenate([[0.0], np.cumsum(seg)])
        at = np.arange(0.0, s[-1], 0.05)
        pts = np.stack([np.interp(at, s, line[:, 0]), np.interp(at, s, line[:, 1])], 1)
        keep = (at % piece) >= gap
        labels = np.cumsum(np.concatenate([[0], np.diff(keep.astype(int)) == 1]))
        pieces += [pts[keep & (labels == k)] for k in np.unique(labels[keep])]
    return [p for p in pieces if len(p) >= 2]


def test_an_office_whose_walls_are_cut_into_pieces_is_left_through_its_door():
    # H1's office with every wall cut every 1.5 m by a 0.2 m gap: no cluster alone encloses
    # the start, the pieces as one barrier do (a robot that fits through 0.2 m would not be
    # confined); the robot takes the temporary target and leaves through the door.
    sc = TRAP_SCENARIOS["office"]
    pieces = cut_into_pieces(sc.polylines, 1.5, 0.2)
    fields = polyline_fields(pieces)
    start = np.asarray(sc.start[:2])
    assert len(pieces) > 10
    assert _core.confinement(fields, start, _core.StageConfig()).confined
    assert not _core.confinement(fields, start, _core.StageConfig(), robot_radius=0.0).confined
    ep = run_kinematic(_core.McbfController(_core.ControllerConfig()), sc.start, sc.goal, lambda t: fields, 30.0)
    out = np.flatnonzero(ep.states[:, 1] > 0.3)  # beyond the door in the office's north wall (y = 0)
    assert ep.temporary_goal[0] and len(out), ep.states[-1].round(2)
    assert min_clearance(ep, pieces) >= -0.02  # against what it was given: the gaps are walls it cannot see
