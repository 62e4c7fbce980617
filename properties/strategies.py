"""Hypothesis strategies that reach, on purpose, where geometry code breaks (docs/design.md):
edge-biased floats (signed zeros, tiny, huge, subnormal), vectors on and
near the coordinate axes and planes, parallel, antiparallel and perpendicular pairs.

Every strategy takes the dtype and yields values exactly representable in it. What they compute
on the way (norms, sines, products) is correctly rounded (spec.crmath), never numpy's or the
platform's libm or BLAS: a derandomised draw gives the same inputs on every machine."""
from __future__ import annotations

import math

import numpy as np
from hypothesis import strategies as st

from cgconform.spec import crmath as cr

EDGE_VALUES = (0.0, -0.0, 1.0, -1.0, 0.5, -0.5, 2.0, 3.0, -3.0, 0.1, 1e-3, 1e3, 7.0, 1.0 / 3.0)


def width(dtype) -> int:
    return 32 if np.dtype(dtype) == np.float32 else 64


def exp_range(dtype):
    """(log2 of the smallest subnormal, log2 of the largest float rounded up), from frexp (exact)."""
    fi = np.finfo(dtype)
    return math.frexp(float(fi.smallest_subnormal))[1] - 1, math.frexp(float(fi.max))[1]


def cast(dtype, x) -> np.ndarray:
    return np.asarray(x, dtype=np.float64).astype(dtype)


def floats(dtype, lo=None, hi=None, edge=True):
    """Floats of ``dtype``: moderate ones with full mantissas, the edge values, and the whole
    finite range (subnormals and values near the maximum included). ``lo``/``hi`` restrict the
    value (a formula's domain, such as t in [0, 1])."""
    w = width(dtype)
    if lo is not None or hi is not None:
        inner = st.floats(lo, hi, width=w, allow_nan=False, allow_infinity=False)
        picks = [v for v in (0.0, -0.0, 1.0, 0.5, 0.25, 0.75, 1e-3, 1 - 2.0 ** -20) if
                 (lo is None or v >= lo) and (hi is None or v <= hi)]
        return st.one_of(st.sampled_from(picks), inner) if picks else inner
    moderate = st.builds(
        lambda m, e, s: s * math.ldexp(m, e),
        st.floats(1.0, 2.0, width=w, exclude_max=True), st.integers(-24, 24), st.sampled_from((1.0, -1.0)),
    ).map(lambda v: float(cast(dtype, v)))
    wide = st.floats(width=w, allow_nan=False, allow_infinity=False)
    parts = [moderate, wide]
    if edge:
        parts.insert(0, st.sampled_from(EDGE_VALUES).map(lambda v: float(cast(dtype, v))))
    return st.one_of(*parts)


def magnitudes(dtype):
    """A power of two anywhere in the dtype's range: to scale whole vectors tiny or huge."""
    lo, hi = exp_range(dtype)
    return st.one_of(st.just(0), st.integers(-8, 8), st.integers(lo + 30, hi - 2)).map(lambda e: 2.0 ** e)


def extreme_magnitudes(dtype):
    """A power of two whose square under- or overflows: where naive sums of squares break."""
    lo, hi = exp_range(dtype)
    return st.one_of(st.integers(lo + 30, lo // 2 - 2), st.integers(hi // 2 + 1, hi - 2)).map(lambda e: 2.0 ** e)


def full_mantissas(dtype, lo_exp=0, hi_exp=10):
    """Floats with every mantissa bit random (products of two of them almost always round)."""
    p = 24 if np.dtype(dtype) == np.float32 else 53
    return st.builds(lambda m, e: math.ldexp(m, e - p + 1), st.integers(2 ** (p - 1), 2 ** p - 1),
                     st.integers(lo_exp, hi_exp))


def arrays(dtype, shape, elements=None):
    n = int(np.prod(shape)) if shape else 1
    elements = floats(dtype) if elements is None else elements
    return st.lists(elements, min_size=n, max_size=n).map(lambda xs: cast(dtype, xs).reshape(shape))


def _axis(i, s, n=3):
    v = [0.0] * n
    v[i] = s
    return v


def vectors(dtype, n=3):
    """Vectors: generic, axis-aligned, near an axis, in a coordinate plane, and moderate
    directions scaled to tiny or huge magnitude."""
    f = floats(dtype)
    generic = arrays(dtype, (n,), f)
    axis = st.builds(lambda i, s: cast(dtype, _axis(i, s, n)), st.integers(0, n - 1), f)
    near_axis = st.builds(
        lambda i, s, d: cast(dtype, np.array(_axis(i, 1.0, n)) * s + np.array(d) * s * 2.0 ** -20),
        st.integers(0, n - 1), floats(dtype, 0.5, 4.0), st.lists(floats(dtype, -1.0, 1.0), min_size=n, max_size=n))
    in_plane = st.builds(lambda v, i: _zero(v, i), generic, st.integers(0, n - 1))
    scaled = st.builds(lambda v, m: cast(dtype, v.astype(np.float64) * m),
                       arrays(dtype, (n,), floats(dtype, -4.0, 4.0)), magnitudes(dtype))
    extreme = st.builds(lambda v, m: cast(dtype, v.astype(np.float64) * m),
                        arrays(dtype, (n,), floats(dtype, -4.0, 4.0)), extreme_magnitudes(dtype))
    return st.one_of(generic, axis, near_axis, in_plane, scaled, extreme).filter(lambda v: np.all(np.isfinite(v)))


def _zero(v, i):
    v = v.copy()
    v[i] = 0.0
    return v


def nonzero_vectors(dtype, n=3):
    return vectors(dtype, n).filter(lambda v: np.any(v != 0))


def unit_vectors(dtype):
    """Unit vectors (rounded to the dtype): exact axes, near-axis ones, in coordinate planes,
    and generic directions."""
    def unit(v):
        return cr.unit(np.asarray(v, dtype=np.float64), dtype)

    direction = arrays(np.float64, (3,), floats(np.float64, -1.0, 1.0)).filter(lambda v: cr.norm(v) > 1e-3)
    axis = st.builds(lambda i, s: cast(dtype, _axis(i, s)), st.integers(0, 2), st.sampled_from((1.0, -1.0)))
    near_axis = st.builds(lambda i, d: unit(np.array(_axis(i, 1.0)) + np.array(d) * 1e-6),
                          st.integers(0, 2), st.lists(floats(np.float64, -1.0, 1.0), min_size=3, max_size=3))
    in_plane = st.builds(lambda v, i: unit(_zero(v, i)), direction, st.integers(0, 2)).filter(
        lambda v: np.all(np.isfinite(v)))
    return st.one_of(axis, near_axis, in_plane, direction.map(unit))


def pairs(dtype):
    """Vector pairs (P, Q): independent, exactly parallel (Q = s P, s a power of two), exactly
    antiparallel, nearly parallel and nearly antiparallel, and exactly perpendicular."""
    v = nonzero_vectors(dtype)
    moderate = arrays(dtype, (3,), floats(dtype, -8.0, 8.0)).filter(lambda x: np.any(x != 0))
    pow2 = st.integers(-6, 6).map(lambda e: 2.0 ** e)
    independent = st.tuples(v, v)
    parallel = st.builds(lambda p, s, sign: (p, cast(dtype, p.astype(np.float64) * s * sign)),
                         moderate, pow2, st.sampled_from((1.0, -1.0)))
    nearly = st.builds(
        lambda p, d, e, sign: (p, cast(dtype, sign * (p.astype(np.float64)
                                                      + np.array(d) * 2.0 ** -e * np.abs(p).max()))),
        moderate, st.lists(floats(dtype, -1.0, 1.0), min_size=3, max_size=3), st.integers(4, 40),
        st.sampled_from((1.0, -1.0)))
    perpendicular = st.builds(lambda a, b, c: (cast(dtype, [a, b, 0.0]), cast(dtype, [-b, a, c])),
                              floats(dtype, -8.0, 8.0), floats(dtype, -8.0, 8.0), floats(dtype, -8.0, 8.0))
    # angles far below u: P with a zero component j, Q = +-(P + t e_j), t = m 2^-e down to the
    # subnormals (alpha ~ t / |P|, computed exactly by the cross product; a 0 there is wrong)
    low = -np.finfo(dtype).minexp - 4
    tiny = st.builds(
        lambda p, j, m, e, sign: (_zero(p, j), cast(dtype, sign * (_zero(p, j).astype(np.float64)
                                                                    + _axis(j, m * 2.0 ** -e)))),
        moderate, st.integers(0, 2), floats(np.float64, 1.0, 2.0), st.integers(20, low),
        st.sampled_from((1.0, -1.0))).filter(lambda pq: np.any(pq[0] != 0))
    return st.one_of(independent, parallel, nearly, perpendicular, tiny).filter(
        lambda pq: np.all(np.isfinite(pq[0])) and np.all(np.isfinite(pq[1])))


def parameters(dtype, lo=None, hi=None):
    return floats(dtype, lo, hi).map(lambda t: cast(dtype, t))


def scalars(dtype):
    return floats(dtype).map(lambda t: cast(dtype, t))


def case(**parts):
    """A case strategy: a dict of named parts."""
    return st.fixed_dictionaries(parts)
