"""Distance fields through the Python API: shapes of results, circles, the FieldSet."""

import numpy as np
import pytest

import memnav
from conftest import planar_scan, sensor_pose


def test_single_and_batch_queries_have_the_documented_shapes():
    a = np.linspace(0, 2 * np.pi, 60, endpoint=False)
    field = memnav.Gpdf(np.stack([np.cos(a), np.sin(a)], 1))
    assert isinstance(field.distance([2.0, 0.0]), float)
    assert field.gradient([2.0, 0.0]).shape == (2,)
    assert field.hessian([2.0, 0.0]).shape == (2, 2)
    q = np.array([[2.0, 0.0], [0.0, 3.0], [0.1, 0.1]])
    d, g, h = field.evaluate(q)
    assert d.shape == (3,) and g.shape == (3, 2) and h.shape == (3, 2, 2)
    np.testing.assert_allclose(field.distance(q), d, rtol=1e-14)
    np.testing.assert_allclose(np.linalg.norm(field.normal(q), axis=1), 1.0)
    assert d[0] == pytest.approx(1.0, abs=0.25) and d[2] > d[0] - 0.5  # underestimates, as documented
    assert field.report.points_used == 60 and field.report.attempts == 1
    with pytest.raises(ValueError, match=r"\(2,\) or \(m, 2\)"):
        field.distance(np.zeros((3, 3)))
    with pytest.raises(ValueError, match="no points"):
        memnav.Gpdf(np.zeros((0, 2)))


def test_circle_field():
    c = memnav.CircleField((1.0, 1.0), 0.3)
    assert c.distance([2.0, 1.0]) == pytest.approx(0.7)
    np.testing.assert_allclose(c.gradient([1.0, 3.0]), [0.0, 1.0])
    np.testing.assert_allclose(c.hessian([2.0, 1.0]), [[0.0, 0.0], [0.0, 1.0]], atol=1e-15)


def test_field_set_from_a_scanned_room_reuses_fits(room_walls):
    person = ((1.5, -1.0), 0.3)
    tracks = [memnav.Track(5, person[0], (0.4, 0.0), 0.3), memnav.Track(6, (-1.0, 2.0), (0.0, -0.5), 0.3)]
    grid = memnav.OccupancyGrid()
    for _ in range(3):
        grid.integrate(planar_scan((0.0, 0.0), room_walls, [person]), sensor_pose(0, 0), tracks)
    extractor = memnav.SceneExtractor()
    scene = extractor.extract(grid, (0.0, 0.0), tracks)
    fields = memnav.FieldSet.from_scene(scene, tracks)
    kinds = [(e.kind, e.is_circle) for e in fields.entries]
    assert kinds.count((memnav.FieldKind.ENVIRONMENT, False)) == 1
    assert kinds.count((memnav.FieldKind.DYNAMIC, True)) == 2  # both people are circles
    walls = next(e for e in fields.entries if e.kind == memnav.FieldKind.ENVIRONMENT)
    assert walls.boundary_length > 15.0
    # The walls are 2.98 m from the robot. Inside a room every wall point adds to the
    # latent field, so the GPDF underestimates more than beside one wall (safe side).
    assert 2.0 < walls.field.distance(np.zeros(2)) <= 2.98
    people = {e.id: e for e in fields.entries if e.is_circle}
    np.testing.assert_allclose(people[6].velocity, [0.0, -0.5])
    again = memnav.FieldSet.from_scene(extractor.extract(grid, (0.0, 0.0), tracks), tracks, previous=fields)
    assert again.stats.fitted == 0 and again.stats.reused == 1
