"""Deterministic, well-conditioned inputs for any spec ID, built from its Arg records (for the
batching, gradient and jit tests, which need generic points, not edge cases)."""
from __future__ import annotations

import numpy as np

from cgconform.spec import Formula

N_POINTS = 3  # the length n of ("n", ...) inputs


def _core(shape):
    return tuple(N_POINTS if s == "n" else s for s in shape)


def sample(formula: Formula, rng: np.random.Generator, batch=()) -> dict:
    case = {}
    for a in formula.inputs:
        shape = batch + _core(a.shape)
        if a.kind in ("point", "vector", "scalar", "direction"):
            v = rng.uniform(0.5, 2.0, shape) * rng.choice([-1.0, 1.0], shape)
        elif a.kind in ("unit_vector", "unit_normal"):
            v = rng.normal(size=shape)
            v /= np.linalg.norm(v, axis=-1, keepdims=True)
        elif a.kind == "parameter":
            lo, hi = (0.1, 0.9) if "<= 1" in a.domain or "[0, 1]" in a.domain else (-2.0, 2.0)
            v = rng.uniform(lo, hi, shape)
        elif a.kind == "weights":
            v = rng.uniform(0.1, 0.6, shape)
            v[..., -1] = 1.0 - v[..., :-1].sum(axis=-1)
        elif a.kind == "polygon":
            # a convex polygon: points on an ellipse at increasing angles
            ang = np.sort(rng.uniform(0, 2 * np.pi, shape[:-1]), axis=-1)
            v = np.stack([2 * np.cos(ang), np.sin(ang)], axis=-1)
        else:
            raise AssertionError(f"tests/samples.py: no generic sample for input kind {a.kind!r} of {formula.id}")
        case[a.name] = v
    return case
