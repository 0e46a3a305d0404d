"""The core's building blocks against independent implementations: scikit-learn's DBSCAN,
scikit-image's marching squares, and plain-Python Bresenham and resampling checks that
mirror the gtest cases."""

import numpy as np
import pytest
from skimage import measure
from sklearn.cluster import DBSCAN

from memnav import _core


def bresenham_reference(x0, y0, x1, y1):
    """Textbook integer Bresenham, written separately from the C++ one."""
    cells = []
    dx, dy = abs(x1 - x0), -abs(y1 - y0)
    sx, sy = (1 if x0 < x1 else -1), (1 if y0 < y1 else -1)
    err = dx + dy
    while True:
        cells.append((x0, y0))
        if (x0, y0) == (x1, y1):
            return cells
        e2 = 2 * err
        if e2 >= dy:
            err += dy
            x0 += sx
        if e2 <= dx:
            err += dx
            y0 += sy


@pytest.mark.parametrize("end", [(7, 3), (3, 7), (-3, 7), (-7, 3), (-7, -3), (-3, -7), (3, -7), (7, -3),
                                 (9, 0), (0, -9), (5, 5), (-5, 5)])
def test_bresenham_matches_reference_in_every_octant(end):
    cells = _core.bresenham(2, -1, 2 + end[0], -1 + end[1])
    assert cells.shape == (max(abs(end[0]), abs(end[1])) + 1, 2)
    assert [tuple(c) for c in cells] == bresenham_reference(2, -1, 2 + end[0], -1 + end[1])


def random_mask(rng, shape=(80, 90)):
    """Blobs, walls and speckle: a cluttered room at grid resolution."""
    mask = np.zeros(shape, dtype=np.uint8)
    for _ in range(12):
        y, x = rng.integers(0, shape[0]), rng.integers(0, shape[1])
        h, w = rng.integers(1, 8), rng.integers(1, 25)
        mask[y:y + h, x:x + w] = 1
    speckle = rng.random(shape) < 0.01
    mask[speckle] = 1
    return mask


def dense_mask(rng, shape=(60, 70), density=0.35):
    """Random speckle at a given density plus thick blobs and a hollow box: many cells
    whose neighbours above or beside are core, the cases the union step shortcuts."""
    mask = (rng.random(shape) < density).astype(np.uint8)
    mask[10:25, 5:30] = 1
    mask[35:55, 40:65] = 1
    mask[40:50, 45:60] = 0
    return mask


MASKS = [("clutter", random_mask), ("dense", dense_mask), ("sparse", lambda rng: dense_mask(rng, density=0.08))]


@pytest.mark.parametrize("seed", range(4))
@pytest.mark.parametrize("kind, make", MASKS, ids=[m[0] for m in MASKS])
@pytest.mark.parametrize("eps, min_pts", [(1.5, 2), (3.0, 4), (4.5, 12), (6.2, 10)])
def test_dbscan_matches_scikit_learn(seed, kind, make, eps, min_pts):
    mask = make(np.random.default_rng(seed))
    labels, core, n = _core.grid_dbscan(mask, eps, min_pts)
    ys, xs = np.nonzero(mask)
    pts = np.stack([xs, ys], axis=1).astype(float)
    ref = DBSCAN(eps=eps, min_samples=min_pts).fit(pts)
    ref_core = np.zeros(len(pts), bool)
    ref_core[ref.core_sample_indices_] = True
    ours = labels[ys, xs]
    np.testing.assert_array_equal(core[ys, xs], ref_core)
    assert n == len(set(ref.labels_[ref_core]))
    # Same partition of the core cells (labels may be numbered differently).
    pairs = set(zip(ours[ref_core], ref.labels_[ref_core]))
    assert len(pairs) == n
    # Noise agrees; every border cell joined a cluster with a core cell within eps.
    np.testing.assert_array_equal(ours == -1, ref.labels_ == -1)
    core_pts = pts[ref_core]
    for i in np.nonzero(~ref_core & (ours >= 0))[0]:
        d = np.hypot(*(core_pts - pts[i]).T)
        assert ours[i] in set(ours[ref_core][d <= eps + 1e-9])


def vertex_set(loops):
    return {(round(float(x), 6), round(float(y), 6)) for loop in loops for x, y in loop}


@pytest.mark.parametrize("seed", range(5))
def test_marching_squares_vertices_match_scikit_image(seed):
    mask = random_mask(np.random.default_rng(100 + seed), (40, 50))
    ours = _core.marching_squares(mask)
    padded = np.pad(mask.astype(float), 1)
    theirs = measure.find_contours(padded, 0.5)
    # skimage gives (row, col) in padded coordinates, first vertex repeated at the end.
    theirs_xy = [np.stack([c[:-1, 1] - 1, c[:-1, 0] - 1], axis=1) for c in theirs]
    assert vertex_set(ours) == vertex_set(theirs_xy)
    assert sum(len(l) for l in ours) == len(vertex_set(ours))  # every vertex once


def test_marching_squares_loop_counts_without_saddles():
    ring = np.zeros((9, 9), np.uint8)
    ring[1:8, 1:8] = 1
    ring[3:6, 3:6] = 0
    theirs = measure.find_contours(np.pad(ring.astype(float), 1), 0.5)
    assert len(_core.marching_squares(ring)) == len(theirs) == 2


def test_resample_sizes_and_seeds():
    t = np.linspace(0, 2 * np.pi, 333, endpoint=False)
    pts = np.stack([np.cos(t), np.sin(t)], axis=1)
    for n_s in (8, 100, 333, 400):
        out = _core.resample_points(pts, n_s, 0.01, 3)
        assert out.shape == (n_s, 2)
        np.testing.assert_array_equal(out, _core.resample_points(pts, n_s, 0.01, 3))
    down = _core.resample_points(pts, 50, 0.01, 3)
    assert len({tuple(p) for p in down}) == 50
    assert not np.array_equal(down, _core.resample_points(pts, 50, 0.01, 4))
    dup = np.vstack([pts[:10], pts[:10]])
    assert _core.remove_coincident(dup).shape == (10, 2)


def drawn(rows):
    """A mask from text rows, the first row on top (highest y), as in the gtest cases."""
    return np.array([[c == "#" for c in r] for r in rows[::-1]], dtype=np.uint8)


def test_gtest_cases_through_the_bindings():
    # tests/cpp/test_marching_squares.cpp: a 4 x 4 square, an L, a ring.
    square = _core.marching_squares(drawn(["......", ".####.", ".####.", ".####.", ".####.", "......"]))
    assert len(square) == 1 and square[0].shape == (16, 2)
    x, y = square[0].T
    assert 0.5 * np.sum(x * np.roll(y, -1) - np.roll(x, -1) * y) == pytest.approx(15.5)
    assert len(_core.marching_squares(drawn(["#...", "#...", "#...", "####"]))) == 1
    assert len(_core.marching_squares(drawn(["#####", "#...#", "#...#", "#...#", "#####"]))) == 2
    # tests/cpp/test_grid_dbscan.cpp: two walls 6 cells apart and a box, eps 5.
    img = np.zeros((40, 60), np.uint8)
    img[2:4, 2:21] = 1
    img[10:31, 2:4] = 1
    img[20:26, 40:46] = 1
    labels, core, n = _core.grid_dbscan(img, 5.0, 3)
    assert n == 3 and labels[2, 10] == 0 and labels[10, 2] == 1 and labels[20, 40] == 2
    assert labels[0, 0] == -2
