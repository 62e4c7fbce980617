"""Hypothesis strategies for a library's own tests: the inputs where rotation and transform code
breaks, as the suite's laws draw them (docs/strategies.md has examples).

Each takes the dtype (numpy's float32 or float64; float64 by default) and draws values exactly
representable in it, built with correctly rounded arithmetic only (spec.crmath), so a
derandomised test draws the same inputs on every machine. Quaternions are [w, x, y, z], scalar
first; matrices act on column vectors (R v); Euler sequences are scipy's spelling ('XYZ' upper
case intrinsic, 'xyz' lower case extrinsic, all 24). Convert at your test's edge if your library
uses another convention.

This module is the public face of the strategies; the laws' modules may rename their own."""
from __future__ import annotations

import numpy as np

from . import axis_angle, directions, euler, strategies

__all__ = ["floats", "vectors", "unit_vectors", "vector_pairs", "rotation_angles", "unit_quaternions",
           "rotation_matrices", "rotation_vectors", "direction_pairs", "euler_angles", "euler_rotations"]


def floats(dtype=np.float64):
    """Python floats representable in the dtype: signed zeros, +-1, tiny and huge magnitudes,
    subnormals, full mantissas, and the usual suspects (0.1, 1/3, 1e3)."""
    return strategies.floats(np.dtype(dtype))


def vectors(dtype=np.float64):
    """3-vectors: on, near and off the coordinate axes and planes, tiny to huge, zero."""
    return strategies.vectors(np.dtype(dtype))


def unit_vectors(dtype=np.float64):
    """Unit 3-vectors (unit to rounding): the coordinate axes, near them, diagonals, generic."""
    return strategies.unit_vectors(np.dtype(dtype))


def vector_pairs(dtype=np.float64):
    """(a, b): parallel, antiparallel, perpendicular, nearly so, and independent pairs of 3-vectors."""
    return strategies.pairs(np.dtype(dtype))


def rotation_angles(dtype=np.float64):
    """Angles (0-d arrays): 0, tiny down to subnormal, pi - 1e-7, pi - 2^-k, the float nearest pi
    and its neighbours, pi/2, near every multiple of pi/2, huge."""
    return axis_angle.aa_angles(np.dtype(dtype))


def unit_quaternions(dtype=np.float64):
    """Unit quaternions [w, x, y, z]: the special rotations (+-1, +-i, +-j, +-k, signed zeros), w
    near 0 (half-turns, traces near -1), near the identity (|v| down to subnormal), axes on and
    near the coordinate axes and planes, generic."""
    return axis_angle.aa_unit_quaternions(np.dtype(dtype))


def rotation_matrices(dtype=np.float64):
    """3 x 3 rotation matrices (orthonormal to rounding, det +1): half-turns about every kind of
    axis, traces near -1, near the identity, signed permutations, generic."""
    return axis_angle.aa_rotations(np.dtype(dtype))


def rotation_vectors(dtype=np.float64):
    """Rotation vectors r = angle * axis at the angles of rotation_angles, r = 0, any length."""
    return axis_angle.rotation_vectors(np.dtype(dtype))


def direction_pairs(dtype=np.float64):
    """(a, b) unit 3-vectors: independent, equal, exactly antiparallel, nearly parallel and nearly
    antiparallel (2^-k apart), antiparallel but for a few ulps (where a plain cross product is all
    rounding noise), perpendicular axes. What rotation-between-two-vectors code gets wrong."""
    return directions.axis_pairs(np.dtype(dtype))


def euler_angles(dtype=np.float64):
    """{"seq": one of the 24 sequences, "angles": 3 angles}: any finite angles, the middle one also
    at the drawn sequence's gimbal lock (+-pi/2, or 0 and pi, rounded) and 2^-k off it."""
    return euler.triples(np.dtype(dtype))


def euler_rotations(dtype=np.float64):
    """{"seq": one of the 24 sequences, "R": a rotation matrix}: rotations at, within a few ulps of,
    and away from the sequence's gimbal lock, half-turns, traces near -1. What angles-from-a-matrix
    code gets wrong."""
    return euler.rotations(np.dtype(dtype))
