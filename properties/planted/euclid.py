"""Planted bugs of chapter 2: the Euclidean space."""
from __future__ import annotations

import numpy as np

from . import Planted
from .generic import float32_inside, nan_swallowed, xp_of


def _dot_2d(P, Q):
    return P[..., 0] * Q[..., 0] + P[..., 1] * Q[..., 1]  # legacy 2D code: z forgotten


def _dot_via_unit(P, Q):
    n = np.sqrt(np.sum(P * P, axis=-1))
    return n * np.sum((P / n[..., None]) * Q, axis=-1)


def _norm_naive(P):
    return np.sqrt(np.sum(P * P, axis=-1))  # squares overflow above ~1e154, underflow below ~1e-154


def _norm_squared(P):
    return np.sum(P * P, axis=-1)  # forgot the square root


def _distance_seed_literal(A, B):
    a, b = A, B
    # return sqrt(a[0]-b[0])*(a[0]-b[0]) + (a[1]-b[1])*(a[1]-b[1]) + (a[2]-b[2])*(a[2]-b[2]));
    return (np.sqrt(a[..., 0] - b[..., 0]) * (a[..., 0] - b[..., 0]) + (a[..., 1] - b[..., 1]) * (a[..., 1] - b[..., 1])
            + (a[..., 2] - b[..., 2]) * (a[..., 2] - b[..., 2]))


def _distance_eps(A, B):
    d = B - A
    return np.sqrt(np.sum(d * d, axis=-1) + A.dtype.type(1e-12))  # "safe" sqrt for gradients


def _distance_naive(A, B):
    return _norm_naive(B - A)


def _distance_one_sided(A, B):
    d = B - A
    fudge = np.where(np.sum(d, axis=-1) >= 0, 1, 1 + 2 ** -20)  # depends on which point comes first
    return np.sqrt(np.sum(d * d, axis=-1)) * fudge


def _normalize_naive(P):
    return P / np.sqrt(np.sum(P * P, axis=-1))[..., None]


def _normalize_eps(P):
    return P / (np.sqrt(np.sum(P * P, axis=-1)) + P.dtype.type(1e-8))[..., None]


def _normalize_zero_to_zero(P):
    n = np.sqrt(np.sum(P * P, axis=-1))[..., None]
    return np.where(n > 0, P / np.where(n > 0, n, 1), 0)  # the zero vector silently maps to 0


def _angle_seed_arccos(P, Q):
    p = P / np.sqrt(np.sum(P * P, axis=-1))[..., None]
    q = Q / np.sqrt(np.sum(Q * Q, axis=-1))[..., None]
    return xp_of(p).acos(np.sum(p * q, axis=-1))


def _angle_arccos_clipped(P, Q):
    return np.clip(_angle_seed_arccos(P, Q), 0, np.pi)


def _angle_parallel_snap(P, Q):
    """atan2(|P x Q|, P . Q), but "parallel" (0 or pi) below a relative threshold of u: right to
    within u absolutely, wrong by 100% relatively for every smaller angle."""
    c = np.cross(P, Q)
    s, d = np.sqrt(np.sum(c * c, axis=-1)), np.sum(P * Q, axis=-1)
    a = np.arctan2(s, d)
    snap = s <= np.finfo(P.dtype).eps / 2 * np.sqrt(np.sum(P * P, axis=-1) * np.sum(Q * Q, axis=-1))
    return np.where(snap, np.where(d >= 0, 0.0, np.pi), a).astype(P.dtype)


def _angle_signed_2d(P, Q):
    c = np.cross(P, Q)
    return np.arctan2(c[..., 2], np.sum(P * Q, axis=-1))  # the z component as if in 2D: signed


def _perpendicular_exact_zero(P, Q):
    return np.sum(P * Q, axis=-1) == 0


def _perpendicular_fixed_atol(P, Q):
    return np.abs(np.sum(P * Q, axis=-1)) < 1e-6


def _scalar_projection_squared(A, B):
    return np.sum(A * B, axis=-1) / np.sum(B * B, axis=-1)  # the vector projection's coefficient


def _scalar_projection_zero_B(A, B):
    n = np.sqrt(np.sum(B * B, axis=-1))
    return np.where(n > 0, np.sum(A * B, axis=-1) / np.where(n > 0, n, 1), 0)


def _vector_projection_unsquared(A, B):
    return (np.sum(A * B, axis=-1) / np.sqrt(np.sum(B * B, axis=-1)))[..., None] * B


def _vector_projection_swapped(A, B):
    return (np.sum(A * B, axis=-1) / np.sum(A * A, axis=-1))[..., None] * A


def _vector_projection_zero_B(A, B):
    bb = np.sum(B * B, axis=-1)[..., None]
    return np.where(bb > 0, np.sum(A * B, axis=-1)[..., None] * B / np.where(bb > 0, bb, 1), 0)


def _cross_middle_sign(P, Q):
    px, py, pz = P[..., 0], P[..., 1], P[..., 2]
    qx, qy, qz = Q[..., 0], Q[..., 1], Q[..., 2]
    return np.stack([py * qz - pz * qy, px * qz - pz * qx, px * qy - py * qx], axis=-1)  # lost the minus


def _cross_reversed(P, Q):
    return np.cross(Q, P)  # left-handed: Q x P


def _cross_of_units(P, Q):
    p = P / np.sqrt(np.sum(P * P, axis=-1))[..., None]
    q = Q / np.sqrt(np.sum(Q * Q, axis=-1))[..., None]
    return np.cross(p, q)  # the direction right, the length |P||Q| lost


def _fma(a, b, c):
    """a * b + c with one rounding (exactly, through Fractions), element-wise."""
    from fractions import Fraction

    flat = [float(Fraction(float(x)) * Fraction(float(y)) + Fraction(float(z)))
            for x, y, z in zip(a.reshape(-1), b.reshape(-1), c.reshape(-1))]
    return np.asarray(flat, dtype=np.float64).reshape(a.shape).astype(a.dtype)


def _cross_fma(P, Q):
    px, py, pz = P[..., 0], P[..., 1], P[..., 2]
    qx, qy, qz = Q[..., 0], Q[..., 1], Q[..., 2]
    return np.stack([_fma(py, qz, -(pz * qy)), _fma(pz, qx, -(px * qz)), _fma(px, qy, -(py * qx))], axis=-1)


PLANTED = [
    Planted("dot_2d", "euclid.dot", _dot_2d,
            ("euclid.dot:accuracy", "euclid.dot:seed_examples", "euclid.dot:geometric_form"),
            "forgets the z term"),
    Planted("dot_via_unit", "euclid.dot", _dot_via_unit, ("euclid.dot:commutative",),
            "|P| (P/|P| . Q): not symmetric in P and Q"),
    float32_inside("euclid.dot", ("euclid.dot:accuracy",)),
    Planted("norm_naive", "euclid.norm", _norm_naive,
            ("euclid.norm:accuracy", "euclid.norm:power_of_two_scaling"),
            "sqrt(sum P_i^2): the squares overflow or underflow", ("float32", "float64")),
    Planted("norm_squared", "euclid.norm", _norm_squared,
            ("euclid.norm:accuracy", "euclid.norm:triangle_inequality"), "forgets the square root"),
    Planted("distance_seed_literal", "euclid.distance", _distance_seed_literal,
            ("euclid.distance:accuracy",), "the seed's Dist: sqrt(dx) dx + dy^2 + dz^2",
            ("float32", "float64"), erratum="seed-dist-parenthesis"),
    Planted("distance_naive", "euclid.distance", _distance_naive,
            ("euclid.distance:accuracy",), "naive sqrt of the squared differences: overflows"),
    Planted("distance_eps", "euclid.distance", _distance_eps,
            ("euclid.distance:zero_for_same_point", "euclid.distance:accuracy"),
            "sqrt(|d|^2 + eps), the 'gradient-safe' distance: |A, A| != 0"),
    Planted("distance_one_sided", "euclid.distance", _distance_one_sided,
            ("euclid.distance:symmetric",), "depends on the order of A and B (a sign-dependent fudge)"),
    Planted("normalize_naive", "euclid.normalize", _normalize_naive,
            ("euclid.normalize:accuracy", "euclid.normalize:power_of_two_scaling"),
            "P / sqrt(sum P_i^2): tiny and huge vectors come out 0, inf or NaN", ("float32", "float64")),
    Planted("normalize_eps", "euclid.normalize", _normalize_eps,
            ("euclid.normalize:accuracy", "euclid.normalize:unit_length"),
            "P / (|P| + 1e-8): short vectors come out short"),
    Planted("normalize_zero_to_zero", "euclid.normalize", _normalize_zero_to_zero,
            ("euclid.normalize:rejects",), "the zero vector silently normalises to 0"),
    Planted("normalize_wrong_example", "euclid.normalize", lambda P: P / np.sum(np.abs(P), -1)[..., None] * 1.5,
            ("euclid.normalize:seed_examples",), "divides by 2/3 of the L1 norm"),
    Planted("angle_seed_arccos", "euclid.angle", _angle_seed_arccos,
            ("euclid.angle:accuracy",), "the seed's arccos(P' . Q'): loses half the digits near 0 and pi, NaN past 1",
            ("float32", "float64"), erratum="seed-angle-arccos"),
    Planted("angle_arccos_clipped", "euclid.angle", _angle_arccos_clipped, ("euclid.angle:accuracy",),
            "arccos with clipping: no NaN, still inaccurate near 0 and pi"),
    Planted("angle_parallel_snap", "euclid.angle", _angle_parallel_snap, ("euclid.angle:accuracy",),
            "0 or pi below |P x Q| = u |P||Q|: within u absolutely (the old bound), but a tiny nonzero angle is not 0"),
    Planted("angle_signed_2d", "euclid.angle", _angle_signed_2d,
            ("euclid.angle:symmetric_and_in_range", "euclid.angle:accuracy"),
            "atan2 of the z component only: a signed 2D angle"),
    Planted("angle_zero_vector_zero", "euclid.angle", lambda P, Q: np.nan_to_num(_angle_seed_arccos(P, Q), nan=0.0),
            ("euclid.angle:rejects",), "the angle with a zero vector silently 0"),
    Planted("angle_degrees", "euclid.angle", lambda P, Q: np.degrees(_angle_arccos_clipped(P, Q)),
            ("euclid.angle:seed_examples",), "degrees, not radians"),
    Planted("perpendicular_exact_zero", "euclid.perpendicular", _perpendicular_exact_zero,
            ("euclid.perpendicular:accuracy",), "P . Q == 0 on the rounded dot product", ("float32", "float64")),
    Planted("perpendicular_fixed_atol", "euclid.perpendicular", _perpendicular_fixed_atol,
            ("euclid.perpendicular:accuracy",), "|P . Q| < 1e-6, whatever the vectors' size", ("float32", "float64")),
    Planted("perpendicular_nan_false", "euclid.perpendicular", lambda P, Q: _perpendicular_fixed_atol(P, Q),
            ("euclid.perpendicular:nan",), "NaN input answers False instead of raising"),
    Planted("perpendicular_wrong_example", "euclid.perpendicular", lambda P, Q: np.sum(P * Q, -1) > 0,
            ("euclid.perpendicular:seed_examples",), "tests P . Q > 0"),
    Planted("scalar_projection_squared", "euclid.scalar_projection", _scalar_projection_squared,
            ("euclid.scalar_projection:accuracy", "euclid.scalar_projection:independent_of_B_length"),
            "A . B / |B|^2 (the vector projection's coefficient)"),
    Planted("scalar_projection_zero_B", "euclid.scalar_projection", _scalar_projection_zero_B,
            ("euclid.scalar_projection:rejects",), "projection onto the zero vector silently 0"),
    Planted("vector_projection_unsquared", "euclid.vector_projection", _vector_projection_unsquared,
            ("euclid.vector_projection:accuracy", "euclid.vector_projection:residual_perpendicular"),
            "(A . B) B / |B|: one |B| short"),
    Planted("vector_projection_swapped", "euclid.vector_projection", _vector_projection_swapped,
            ("euclid.vector_projection:accuracy", "euclid.vector_projection:residual_perpendicular"),
            "projects B onto A"),
    Planted("vector_projection_zero_B", "euclid.vector_projection", _vector_projection_zero_B,
            ("euclid.vector_projection:rejects",), "projection onto the zero vector silently 0"),
    Planted("cross_middle_sign", "euclid.cross", _cross_middle_sign,
            ("euclid.cross:accuracy", "euclid.cross:orthogonal", "euclid.cross:seed_examples"),
            "the middle component without its minus sign"),
    Planted("cross_reversed", "euclid.cross", _cross_reversed,
            ("euclid.cross:right_handed", "euclid.cross:accuracy"),
            "Q x P: orthogonal and anticommutative still, but left-handed"),
    Planted("cross_of_units", "euclid.cross", _cross_of_units,
            ("euclid.cross:magnitude", "euclid.cross:accuracy"), "cross of the normalised vectors"),
    Planted("cross_fma", "euclid.cross", _cross_fma, ("euclid.cross:anticommutative", "euclid.cross:zero_iff_parallel"),
            "each component as fma(a, b, -c d): one rounding fewer, but Q x P != -(P x Q) and P x P != 0"),
]
PLANTED += [nan_swallowed(fid) for fid in (
    "euclid.dot", "euclid.norm", "euclid.distance", "euclid.normalize", "euclid.angle",
    "euclid.scalar_projection", "euclid.vector_projection", "euclid.cross")]
