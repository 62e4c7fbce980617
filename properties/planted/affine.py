"""Planted bugs of chapter 1: the affine space, combinations, midpoint, interpolation, the line."""
from __future__ import annotations

import numpy as np

from cgconform.impl import Point, Vector
from cgconform.properties.target import typed_probe

from . import Planted
from .generic import float32_inside, nan_swallowed


def _difference_reversed(B, A):
    return A - B


def _plus_subtracts(A, P):
    return A - P


def _scalar_multiple_regularised(a, P):
    return a[..., None] * P + 1e-30  # an "epsilon to avoid exact zeros"


class _SloppyPoint(Point):
    """point + point allowed, as on plain coordinate arrays."""

    def __add__(self, other):
        if isinstance(other, Point):
            return _SloppyPoint(self.coords + other.coords)
        return super().__add__(other)


class _SloppyVector(Vector):
    """vector - point allowed (it returns a point)."""

    def __sub__(self, other):
        if isinstance(other, Point):
            return Point(self.coords - other.coords)
        return super().__sub__(other)


def _combination_unchecked(weights, points):
    return np.sum(weights[..., None] * points, axis=-2)


def _combination_normalised(weights, points):
    return np.sum(weights[..., None] * points, axis=-2) / np.sum(weights, axis=-1)[..., None]


def _combination_drops_last(weights, points):
    return np.sum(weights[..., :-1, None] * points[..., :-1, :], axis=-2)  # off by one


def _midpoint_seed_literal(A, B):
    return (A + B) / A.dtype.type(2)  # ret[i] = (a[i] + b[i]) / 2.f


def _midpoint_via_difference(A, B):
    return A + (B - A) / 2


def _interpolate_seed_static():
    state = {}

    def fn(A, B, t):
        # static float t1 = 1 - t;  -- initialised on the first call only
        t1 = state.setdefault("t1", (1 - t)[..., None])
        return t1 * A + t[..., None] * B

    return fn


def _interpolate_via_difference(A, B, t):
    return A + t[..., None] * (B - A)


def _interpolate_clamps(A, B, t):
    tc = np.clip(t, 0, 1)[..., None]
    return (1 - tc) * A + tc * B


def _line_backwards(A, B, t):
    return A + t[..., None] * (A - B)  # the direction vector the wrong way round


def _line_from_B(A, B, t):
    return B + (1 - t[..., None]) * (A - B)


PLANTED = [
    Planted("point_difference_reversed", "affine.point_difference", _difference_reversed,
            ("affine.point_difference:accuracy", "affine.point_difference:seed_examples",
             "affine.point_difference:difference_then_add"), "A - B instead of B - A"),
    Planted("point_plus_vector_subtracts", "affine.point_plus_vector", _plus_subtracts,
            ("affine.point_plus_vector:accuracy", "affine.point_plus_vector:seed_examples"), "A - P"),
    float32_inside("affine.vector_sum", ("affine.vector_sum:accuracy", "affine.vector_sum:zero_is_identity")),
    Planted("scalar_multiple_regularised", "affine.scalar_multiple", _scalar_multiple_regularised,
            ("affine.scalar_multiple:zero_absorbs", "affine.scalar_multiple:accuracy"),
            "adds a tiny epsilon 'to avoid zeros': a * 0 is no longer 0"),
    Planted("types_point_plus_point", "affine.types", lambda **kw: typed_probe((_SloppyPoint, Vector), "numpy", **kw),
            ("affine.types:table",), "point + point allowed, as on raw coordinate arrays"),
    Planted("types_vector_minus_point", "affine.types", lambda **kw: typed_probe((Point, _SloppyVector), "numpy", **kw),
            ("affine.types:table",), "vector - point allowed"),
    Planted("combination_unchecked", "affine.combination", _combination_unchecked,
            ("affine.combination:rejects",),
            "any weights accepted: sum a_i A_i of points with sum 2 is silently returned"),
    Planted("combination_normalised", "affine.combination", _combination_normalised,
            ("affine.combination:rejects", "affine.combination:accuracy"),
            "divides by the weights' sum: silently normalises, and divides by ~0 for vectors"),
    Planted("combination_drops_last", "affine.combination", _combination_drops_last,
            ("affine.combination:accuracy", "affine.combination:frame_independent"),
            "off-by-one loop that skips the last point"),
    Planted("midpoint_seed_literal", "affine.midpoint", _midpoint_seed_literal,
            ("affine.midpoint:accuracy", "affine.midpoint:is_combination"),
            "the seed's MidPoint: (a + b) / 2 overflows for large coordinates", ("float32", "float64"),
            erratum="seed-midpoint-overflow"),
    Planted("midpoint_via_difference", "affine.midpoint", _midpoint_via_difference,
            ("affine.midpoint:symmetric", "affine.midpoint:accuracy"), "A + (B - A)/2: not symmetric in A, B"),
    Planted("interpolate_seed_static", "affine.interpolate", _interpolate_seed_static,
            ("affine.interpolate:accuracy",), "the seed's Interpolate: static t1 = 1 - t keeps the first call's t",
            ("float32", "float64"), erratum="seed-interpolate-static", factory=True),
    Planted("interpolate_via_difference", "affine.interpolate", _interpolate_via_difference,
            ("affine.interpolate:endpoints_exact",), "A + t(B - A): B is not reached exactly at t = 1",
            erratum="seed-lerp-forms-differ"),
    Planted("interpolate_clamps", "affine.interpolate", _interpolate_clamps,
            ("affine.interpolate:rejects",), "clamps t to [0, 1] silently instead of rejecting it"),
    Planted("line_from_B", "line.parametric", _line_from_B,
            ("line.parametric:starts_at_A", "line.parametric:accuracy"),
            "B + (1 - t)(A - B): equal in exact arithmetic, but P(0) is not A"),
    Planted("line_backwards", "line.parametric", _line_backwards,
            ("line.parametric:seed_examples", "line.parametric:accuracy"), "A + t(A - B): runs away from B"),
    float32_inside("line.parametric", ("line.parametric:blending_form_agrees", "line.parametric:accuracy")),
]
PLANTED += [nan_swallowed(fid) for fid in (
    "affine.point_difference", "affine.point_plus_vector", "affine.vector_sum", "affine.scalar_multiple",
    "affine.combination", "affine.midpoint", "affine.interpolate", "line.parametric")]
