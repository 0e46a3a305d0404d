"""The C++ GPDF against the JAX reference (autodiff derivatives), on random shapes."""

import numpy as np
import pytest

import memnav

jax_ref = pytest.importorskip("memnav.reference.gpdf_jax", reason="pip install .[reference]")


def shape_points(kind: str, n: int, rng) -> np.ndarray:
    t = np.sort(rng.uniform(0, 1, n))
    if kind == "circle":
        a = 2 * np.pi * t
        pts = np.stack([np.cos(a), np.sin(a)], axis=1) * rng.uniform(0.3, 2.0)
    elif kind == "wall":
        pts = np.stack([4.0 * t - 2.0, np.zeros(n)], axis=1)
    elif kind == "l_shape":
        s = 4.0 * t
        pts = np.where(s[:, None] < 2.0, np.stack([s, np.zeros(n)], 1), np.stack([np.zeros(n), s - 2.0], 1))
    elif kind == "noisy":
        a = 2 * np.pi * t
        pts = np.stack([1.5 * np.cos(a), 0.8 * np.sin(a)], axis=1) + rng.normal(0, 0.02, (n, 2))
    elif kind == "sparse":
        pts = rng.uniform(-2, 2, (n, 2))
    else:
        raise ValueError(kind)
    theta = rng.uniform(-np.pi, np.pi)
    rot = np.array([[np.cos(theta), -np.sin(theta)], [np.sin(theta), np.cos(theta)]])
    return pts @ rot.T + rng.uniform(-5, 5, 2)


def queries_around(points: np.ndarray, rng, m: int = 60) -> np.ndarray:
    """Points between 1 cm and 50 m from the set (log-uniform offsets from random members)."""
    base = points[rng.integers(0, len(points), m)]
    a = rng.uniform(-np.pi, np.pi, m)
    r = np.exp(rng.uniform(np.log(0.01), np.log(50.0), m))
    q = base + r[:, None] * np.stack([np.cos(a), np.sin(a)], axis=1)
    d = np.min(np.hypot(*(q[:, None, :] - points[None, :, :]).transpose(2, 0, 1)), axis=1)
    return q[d >= 0.01]


CASES = [(kind, n) for kind in ("circle", "wall", "l_shape", "noisy", "sparse") for n in (8, 50, 200, 400)]


@pytest.mark.parametrize("kind, n", CASES, ids=[f"{k}-{n}" for k, n in CASES])
def test_cpp_matches_jax(kind, n):
    rng = np.random.default_rng(hash((kind, n)) % 2**32)
    pts = shape_points(kind, n, rng)
    ours = memnav.Gpdf(pts, length_scale=0.2, noise=1e-6, offset=0.03)
    ref = jax_ref.fit(ours.points, length_scale=0.2, noise=1e-6, offset=0.03)
    q = queries_around(ours.points, rng)
    d, g, h = ours.evaluate(q)
    d_ref = np.asarray(jax_ref.distance(ref, q))
    g_ref = np.asarray(jax_ref.gradient(ref, q))
    h_ref = np.asarray(jax_ref.hessian(ref, q))
    np.testing.assert_allclose(d, d_ref, rtol=1e-9, atol=0)
    np.testing.assert_allclose(g, g_ref, rtol=0, atol=1e-7)
    np.testing.assert_allclose(h, h_ref, rtol=0, atol=1e-5)
    # The batch distance+gradient path agrees with evaluate().
    np.testing.assert_allclose(ours.distance(q), d, rtol=1e-14)
    np.testing.assert_allclose(ours.gradient(q), g, rtol=0, atol=1e-14)


def test_weights_match_jax_fit():
    rng = np.random.default_rng(7)
    pts = shape_points("noisy", 150, rng)
    ours = memnav.Gpdf(pts)
    ref = jax_ref.fit(ours.points)
    np.testing.assert_allclose(ours.weights, np.asarray(ref.weights), rtol=1e-8, atol=1e-10)
