"""Planted bugs of chapter 8 (quaternions): scalar-last (JPL) order, the product with v2 x v1, the
conjugate where the inverse is needed, the seed's transposed matrix, the passive rotation, the trace
branch alone in from_matrix (which fails near trace -1), acos-based angle extraction, unchecked and
silently normalised inputs, w recomputed from the vector part, float32 inside."""
from __future__ import annotations

import numpy as np

from cgconform.impl import quaternions as Q

from . import Planted
from .generic import float32_inside, nan_swallowed


def _last(q):
    return np.concatenate([q[..., 1:], q[..., :1]], axis=-1)  # [w, x, y, z] read as [x, y, z, w]


def _first(q):
    return np.concatenate([q[..., 3:], q[..., :3]], axis=-1)


# --- mul ---------------------------------------------------------------------------------------

def _mul_scalar_last(p, q):
    """The caller's [w, x, y, z] taken as JPL/scalar-last [x, y, z, w]."""
    return _last(np.asarray(Q.quat_mul(_first(p), _first(q))))


def _mul_reversed_cross(p, q):
    """[s1 s2 - v1 . v2, s1 v2 + s2 v1 + v2 x v1]: the cross product the wrong way round."""
    m = np.asarray(Q.quat_mul(p, q)).copy()
    c = np.cross(p[..., 1:], q[..., 1:])
    m[..., 1:] -= 2 * c
    return m


# --- conjugate, norm, inverse ------------------------------------------------------------------

def _conjugate_negates_w(q):
    return np.concatenate([-q[..., :1], q[..., 1:]], axis=-1)


def _norm_naive(q):
    return np.sqrt(np.sum(q * q, axis=-1))  # |q|^2 overflows past 1e154 and underflows below 1e-154


def _inverse_is_conjugate(q):
    return np.asarray(Q.quat_conjugate(q))  # right for unit q only


def _inverse_naive(q):
    return np.asarray(Q.quat_conjugate(q)) / np.sum(q * q, axis=-1, keepdims=True)


def _inverse_epsilon(q):
    """Adds a tiny epsilon 'to avoid division by zero': the zero quaternion gets the inverse 0."""
    return np.asarray(Q.quat_conjugate(q)) / (np.sum(q * q, axis=-1, keepdims=True) + 1e-300)


# --- from_axis_angle ---------------------------------------------------------------------------

def _aa_full_angle(axis, angle):
    return np.asarray(Q.quat_from_axis_angle(axis, 2 * angle))  # [cos theta, sin theta a]: the half forgotten


def _aa_scalar_last(axis, angle):
    return _last(np.asarray(Q.quat_from_axis_angle(axis, angle)))


def _aa_normalises(axis, angle):
    n = np.linalg.norm(axis, axis=-1, keepdims=True)
    return np.asarray(Q.quat_from_axis_angle(axis / np.where(n == 0, 1, n), angle))


# --- rotate --------------------------------------------------------------------------------------

def _rotate_passive(q, v):
    return np.asarray(Q.quat_rotate(np.asarray(Q.quat_conjugate(q)), v))  # q^-1 v q


def _rotate_no_two(q, v):
    w, u = q[..., :1], q[..., 1:]
    t = np.cross(u, v)  # t = u x v: the factor 2 forgotten
    return v + w * t + np.cross(u, t)


def _w_from_vector(q):
    """The 'compressed quaternion' shortcut: w recomputed as sqrt(1 - |v|^2), w's sign lost."""
    w = np.sqrt(np.maximum(0.0, 1 - np.sum(q[..., 1:] ** 2, axis=-1, keepdims=True)))
    return np.concatenate([w.astype(q.dtype), q[..., 1:]], axis=-1)


def _rotate_w_from_vector(q, v):
    return np.asarray(Q.quat_rotate(_w_from_vector(q), v))


def _rotate_conjugate_any_q(q, v):
    """The seed's expansion, literally: q [0, v] [w, -v] for any q (no unit check): |q|^2 R v."""
    p = np.concatenate([np.zeros_like(v[..., :1]), v], axis=-1)
    conj = np.concatenate([q[..., :1], -q[..., 1:]], axis=-1)
    return Q.quat_mul(Q.quat_mul(q, p), conj)[..., 1:]


# --- to_matrix -----------------------------------------------------------------------------------

def _tm_seed_transposed(q):
    """The seed's 'Quaternion to Matrix', literally (the transpose of the column-vector matrix)."""
    return np.swapaxes(np.asarray(Q.quat_to_matrix(q)), -1, -2)


def _tm_scalar_last(q):
    return np.asarray(Q.quat_to_matrix(_first(q)))  # reads [w, x, y, z] as [x, y, z, w]


def _tm_w_from_vector(q):
    return np.asarray(Q.quat_to_matrix(_w_from_vector(q)))


def _tm_normalises(q):
    n = np.linalg.norm(q, axis=-1, keepdims=True)
    return np.asarray(Q.quat_to_matrix((q / np.where(n == 0, 1, n)).astype(q.dtype)))


# --- from_matrix ---------------------------------------------------------------------------------

def _fm_trace_only(R):
    """w = sqrt(1 + tr R) / 2, v = (R21 - R12, R02 - R20, R10 - R01) / (4w): the trace branch alone."""
    w = np.sqrt(np.maximum(0.0, 1 + np.trace(R, axis1=-2, axis2=-1))) / 2
    v = np.stack([R[..., 2, 1] - R[..., 1, 2], R[..., 0, 2] - R[..., 2, 0], R[..., 1, 0] - R[..., 0, 1]], axis=-1)
    return np.concatenate([w[..., None], v / (4 * w[..., None])], axis=-1).astype(R.dtype)


def _fm_transposed(R):
    return np.asarray(Q.quat_from_matrix(np.swapaxes(R, -1, -2)))  # the seed's row-vector matrix read back


def _fm_snaps_small(R):
    """impl's q, but the identity [1, 0, 0, 0] where |v| < 1e-15 (within the old absolute bound)."""
    q = np.asarray(Q.quat_from_matrix(R))
    small = np.linalg.norm(q[..., 1:].astype(np.float64), axis=-1) < 1e-15
    return np.where(small[..., None], np.array([1, 0, 0, 0], dtype=q.dtype), q)


def _fm_unchecked(R):
    """Shepperd without the checks: a reflection (det -1) or a scaled matrix gets some quaternion."""
    d = np.stack([1 + np.trace(R, axis1=-2, axis2=-1), 1 + R[..., 0, 0] - R[..., 1, 1] - R[..., 2, 2],
                  1 - R[..., 0, 0] + R[..., 1, 1] - R[..., 2, 2], 1 - R[..., 0, 0] - R[..., 1, 1] + R[..., 2, 2]], -1)
    k = np.argmax(d, axis=-1)
    m = np.take_along_axis(d, k[..., None], -1)[..., 0]
    a, b, c = R[..., 2, 1] - R[..., 1, 2], R[..., 0, 2] - R[..., 2, 0], R[..., 1, 0] - R[..., 0, 1]
    xy, xz, yz = R[..., 0, 1] + R[..., 1, 0], R[..., 0, 2] + R[..., 2, 0], R[..., 1, 2] + R[..., 2, 1]
    N = np.stack([np.stack(b_, -1) for b_ in ([m, a, b, c], [a, m, xy, xz], [b, xy, m, yz], [c, xz, yz, m])], -2)
    N = np.take_along_axis(N, k[..., None, None], -2)[..., 0, :]
    return (N / (2 * np.sqrt(np.abs(m)) + (m == 0))[..., None]).astype(R.dtype)


def _fm_acos(R):
    """Angle from acos((tr - 1) / 2), axis from the skew part / (2 sin angle): loses the digits near 0
    and pi (and the axis at pi)."""
    c = np.clip((np.trace(R, axis1=-2, axis2=-1) - 1) / 2, -1, 1)
    th = np.arccos(c)
    v = np.stack([R[..., 2, 1] - R[..., 1, 2], R[..., 0, 2] - R[..., 2, 0], R[..., 1, 0] - R[..., 0, 1]], axis=-1)
    s = 2 * np.sin(th)
    a = v / np.where(s == 0, 1, s)[..., None]
    return np.concatenate([np.cos(th / 2)[..., None], np.sin(th / 2)[..., None] * a], axis=-1).astype(R.dtype)


PLANTED = [
    Planted("mul_scalar_last", "quat.mul", _mul_scalar_last,
            ("quat.mul:accuracy", "quat.mul:seed_examples", "quat.mul:commutator"),
            "reads [w, x, y, z] as JPL/scalar-last [x, y, z, w] (and writes back the same way)"),
    Planted("mul_reversed_cross", "quat.mul", _mul_reversed_cross,
            ("quat.mul:accuracy", "quat.mul:seed_examples", "quat.mul:commutator", "quat.mul:ijk"),
            "s1 v2 + s2 v1 + v2 x v1: the opposite algebra (ij = -k)"),
    float32_inside("quat.mul", ("quat.mul:accuracy", "quat.mul:associative", "quat.mul:norm_multiplicative",
                                "quat.conjugate:reverses_products")),
    nan_swallowed("quat.mul"),
    Planted("conjugate_negates_w", "quat.conjugate", _conjugate_negates_w,
            ("quat.conjugate:accuracy", "quat.conjugate:reverses_products"),
            "negates the scalar part instead of the vector part (-q*)", ("float32", "float64")),
    nan_swallowed("quat.conjugate"),
    Planted("quat_norm_naive", "quat.norm", _norm_naive, ("quat.norm:accuracy",),
            "sqrt(sum q_i^2) unscaled: overflows for |q| > 1e154, underflows for tiny q", ("float32", "float64")),
    nan_swallowed("quat.norm"),
    Planted("inverse_is_conjugate", "quat.inverse", _inverse_is_conjugate,
            ("quat.inverse:accuracy", "quat.inverse:inverse"),
            "q* where q* / |q|^2 is needed: right for unit q only", ("float32", "float64")),
    Planted("quat_inverse_naive", "quat.inverse", _inverse_naive, ("quat.inverse:accuracy",),
            "q* / (q . q) unscaled: |q|^2 overflows or underflows for huge and tiny q"),
    Planted("inverse_epsilon", "quat.inverse", _inverse_epsilon, ("quat.inverse:rejects",),
            "adds 1e-300 to |q|^2 'to avoid division by zero': the zero quaternion silently gets 0"),
    nan_swallowed("quat.inverse"),
    Planted("from_axis_angle_full_angle", "quat.from_axis_angle", _aa_full_angle,
            ("quat.from_axis_angle:accuracy", "quat.from_axis_angle:matches_axis_rotations"),
            "[cos theta, sin theta a]: the half angle forgotten (turns by 2 theta)"),
    Planted("from_axis_angle_scalar_last", "quat.from_axis_angle", _aa_scalar_last,
            ("quat.from_axis_angle:accuracy", "quat.from_axis_angle:seed_examples"),
            "returns [sin(theta/2) a, cos(theta/2)]: scalar last (JPL, Eigen's storage order)"),
    Planted("from_axis_angle_normalises", "quat.from_axis_angle", _aa_normalises, ("quat.from_axis_angle:rejects",),
            "normalises the axis silently (a non-unit axis is a caller's bug it hides)"),
    nan_swallowed("quat.from_axis_angle"),
    Planted("rotate_passive", "quat.rotate", _rotate_passive,
            ("quat.rotate:accuracy", "quat.rotate:matches_matrix", "quat.rotate:right_handed"),
            "q^-1 v q: the frame turns instead of the vector (passive), the inverse rotation"),
    Planted("rotate_no_two", "quat.rotate", _rotate_no_two,
            ("quat.rotate:accuracy", "quat.rotate:preserves_length"),
            "v + w t + u x t with t = u x v: the factor 2 of t = 2 u x v forgotten"),
    Planted("rotate_w_from_vector", "quat.rotate", _rotate_w_from_vector,
            ("quat.rotate:accuracy", "quat.rotate:sign_invariant"),
            "recomputes w = sqrt(1 - |v|^2) from the vector part: -q becomes another rotation"),
    Planted("rotate_conjugate_any_q", "quat.rotate", _rotate_conjugate_any_q, ("quat.rotate:rejects",),
            "the seed's expansion q [0, v] [w, -v] for any q: a non-unit q scales v by |q|^2, silently",
            erratum="seed-rotate-conjugate-as-inverse"),
    nan_swallowed("quat.rotate"),
    Planted("to_matrix_seed_transposed", "quat.to_matrix", _tm_seed_transposed,
            ("quat.to_matrix:accuracy", "quat.to_matrix:composition", "quat.from_axis_angle:matches_axis_rotations"),
            "the seed's quaternion-to-matrix, literally: the transpose (row vectors; the rotation by -theta)",
            ("float32", "float64"), erratum="seed-quat-matrix-transposed"),
    Planted("to_matrix_scalar_last", "quat.to_matrix", _tm_scalar_last,
            ("quat.to_matrix:accuracy", "quat.to_matrix:seed_examples"),
            "reads [w, x, y, z] as scalar-last [x, y, z, w]"),
    Planted("to_matrix_w_from_vector", "quat.to_matrix", _tm_w_from_vector,
            ("quat.to_matrix:accuracy", "quat.to_matrix:sign_invariant"),
            "recomputes w = sqrt(1 - |v|^2) from the vector part: -q becomes another rotation"),
    Planted("to_matrix_normalises", "quat.to_matrix", _tm_normalises, ("quat.to_matrix:rejects",),
            "normalises q silently (a non-unit q is a caller's bug it hides)"),
    nan_swallowed("quat.to_matrix"),
    Planted("from_matrix_trace_only", "quat.from_matrix", _fm_trace_only,
            ("quat.from_matrix:accuracy", "quat.from_matrix:special_rotations", "quat.from_matrix:round_trip"),
            "the trace branch alone: divides by w ~ 0 near trace -1 (every turn near 180 degrees)"),
    Planted("from_matrix_transposed", "quat.from_matrix", _fm_transposed,
            ("quat.from_matrix:accuracy", "quat.from_matrix:round_trip"),
            "reads R as the seed's transposed matrix: returns the conjugate, the inverse rotation"),
    Planted("from_matrix_acos", "quat.from_matrix", _fm_acos, ("quat.from_matrix:accuracy",),
            "angle = acos((tr R - 1) / 2), axis = skew part / (2 sin angle): no digits near 0 and pi"),
    Planted("from_matrix_snaps_small", "quat.from_matrix", _fm_snaps_small, ("quat.from_matrix:accuracy",),
            "the identity for every rotation below 2e-15 rad (an absolute bound passes it)"),
    Planted("from_matrix_unchecked", "quat.from_matrix", _fm_unchecked, ("quat.from_matrix:rejects",),
            "no orthonormality or det check: a reflection or a scaled matrix silently gets a quaternion"),
    nan_swallowed("quat.from_matrix"),
]
