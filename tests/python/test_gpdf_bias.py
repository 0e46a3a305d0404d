"""GPDF distance and clearance against the true Euclidean distance: the safe side, and the
bias table recorded in docs/fields.md (regenerate it with bench/gpdf_bias.py)."""

import numpy as np
import pytest

import memnav
from memnav.reference.shapes import SHAPES, boundary_points, true_distance


@pytest.mark.parametrize("name", list(SHAPES))
@pytest.mark.parametrize("n_s", [100, 200, 400])
def test_gpdf_never_overestimates_beyond_20_cm(name, n_s):
    shape = SHAPES[name]
    field = memnav.Gpdf(boundary_points(shape, n_s))
    rng = np.random.default_rng(1)
    q = rng.uniform(-8, 8, (6000, 2))
    d_true = true_distance(shape, q)
    keep = d_true >= 0.2
    d = field.distance(q[keep])
    excess = d - d_true[keep]
    assert excess.max() <= 0.01, f"worst over-estimate {excess.max():.4f} m at {q[keep][np.argmax(excess)]}"


def test_bias_follows_the_published_pattern():
    # The paper's authors measured, for two parallel 3.2 m walls of 400 points: true 0.05 -> 0.017,
    # 0.5 -> 0.35, 5.5 -> 5.16.
    shape = SHAPES["two parallel walls 3.2 m, 1 m apart"]
    field = memnav.Gpdf(boundary_points(shape, 400))
    for true, published in ((0.5, 0.35), (5.5, 5.16)):
        q = np.array([[0.0, 0.5 + true]])
        assert field.distance(q)[0] == pytest.approx(published, abs=0.06)
    assert field.distance(np.array([[0.0, 0.55]]))[0] < 0.05


@pytest.mark.parametrize("name", list(SHAPES))
def test_the_clearance_is_a_lower_bound_within_a_centimetre_beyond_20_cm(name):
    shape = SHAPES[name]
    field = memnav.Gpdf(boundary_points(shape, 400))
    rng = np.random.default_rng(2)
    q = rng.uniform(-8, 8, (3000, 2))
    d_true = true_distance(shape, q)
    c = field.clearance(q)
    # It bounds the distance to the polyline through the points, which cuts a corner or a
    # curve between two of them by less than half their gap.
    assert np.all(c <= d_true + field.largest_gap / 2), f"over-estimate at {q[np.argmax(c - d_true)]}"
    far = d_true >= 0.2
    assert np.max(d_true[far] - c[far]) < 0.01
