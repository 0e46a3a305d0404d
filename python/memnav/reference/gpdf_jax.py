"""GPDF in JAX, float64: the numerical reference for the C++ field.

Written from the paper's formulas (Sec. II-B, III-D), not from the C++ code: the fit
solves (K + sigma_o^2 I) w = 1 with JAX's Cholesky, the distance is
-L log sum_i w_i exp(-|q - p_i| / L) + offset through ``logsumexp``, and the gradient and
Hessian come from ``jax.grad`` and ``jax.hessian`` of that distance, so they check the
analytic C++ formulas rather than repeat them. Needs the ``reference`` extra (jax).
"""

from __future__ import annotations

from dataclasses import dataclass

import jax

jax.config.update("jax_enable_x64", True)

import jax.numpy as jnp  # noqa: E402
from jax.scipy.linalg import cho_factor, cho_solve  # noqa: E402
from jax.scipy.special import logsumexp  # noqa: E402

__all__ = ["GpdfJax", "fit", "distance", "gradient", "distance_and_gradient", "hessian"]


@dataclass(frozen=True)
class GpdfJax:
    points: jnp.ndarray   # (n, 2) [m]
    weights: jnp.ndarray  # (n,)
    length_scale: float
    offset: float


def _kernel(points: jnp.ndarray, length_scale: float) -> jnp.ndarray:
    diff = points[:, None, :] - points[None, :, :]
    # sqrt of a sum with zeros on the diagonal: fine for values, never differentiated.
    return jnp.exp(-jnp.sqrt(jnp.sum(diff * diff, axis=-1)) / length_scale)


@jax.jit
def _solve(points, length_scale, noise):
    k = _kernel(points, length_scale) + noise * jnp.eye(points.shape[0])
    return cho_solve(cho_factor(k, lower=True), jnp.ones(points.shape[0]))


def fit(points, length_scale: float = 0.2, noise: float = 1e-6, offset: float = 0.0) -> GpdfJax:
    """Fits the weights; ``points`` must hold no coincident points."""
    p = jnp.asarray(points, dtype=jnp.float64)
    return GpdfJax(p, _solve(p, length_scale, noise), float(length_scale), float(offset))


def _distance(q, points, weights, length_scale, offset):
    r = jnp.sqrt(jnp.sum((q - points) ** 2, axis=-1))
    return -length_scale * logsumexp(-r / length_scale, b=weights) + offset


_distance_jit = jax.jit(jax.vmap(_distance, in_axes=(0, None, None, None, None)))
_gradient_jit = jax.jit(jax.vmap(jax.grad(_distance), in_axes=(0, None, None, None, None)))
_hessian_jit = jax.jit(jax.vmap(jax.hessian(_distance), in_axes=(0, None, None, None, None)))
_value_and_grad_jit = jax.jit(jax.vmap(jax.value_and_grad(_distance), in_axes=(0, None, None, None, None)))


def _batch(fn, field: GpdfJax, queries):
    q = jnp.atleast_2d(jnp.asarray(queries, dtype=jnp.float64))
    return fn(q, field.points, field.weights, field.length_scale, field.offset)


def distance(field: GpdfJax, queries) -> jnp.ndarray:
    """(m,) distances [m] for (m, 2) queries."""
    return _batch(_distance_jit, field, queries)


def gradient(field: GpdfJax, queries) -> jnp.ndarray:
    """(m, 2) gradients by autodiff."""
    return _batch(_gradient_jit, field, queries)


def distance_and_gradient(field: GpdfJax, queries):
    """((m,), (m, 2)) distances and gradients in one pass, as a controller would ask."""
    return _batch(_value_and_grad_jit, field, queries)


def hessian(field: GpdfJax, queries) -> jnp.ndarray:
    """(m, 2, 2) Hessians by autodiff."""
    return _batch(_hessian_jit, field, queries)
