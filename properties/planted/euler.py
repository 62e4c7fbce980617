"""Planted bugs of chapter 6 (fixed and Euler angles): the seed's transposed matrices and its
moving-axes expansion, literally; fixed angles applied as Euler angles (the reversal forgotten), a
Tait-Bryan sequence whose third axis repeats the first, sin and cos swapped; half-angle quaternions
with the whole angle, scalar last, multiplied in the wrong order; asin for the middle angle (half
the digits lost near the lock), the outer angles read independently (wrong near the lock), a lock
threshold 8 times too wide, the other lock convention, angles in [0, 2 pi), the transpose read; the
seed's 'R_z R_y R_x: the Euler angles' literally; unchecked matrices, silently normalised quaternions, lenient
sequence names; NaN swallowed, float32 inside."""
from __future__ import annotations

import numpy as np

from cgconform.impl import euler as EI
from cgconform.spec import euler as S

from . import Planted
from .generic import float32_inside, matmul, nan_swallowed, xp_of


def _R(ax, t):
    """chapter 4's R_axis(t), batched numpy."""
    xp = xp_of(np.asarray(t))
    c, s = xp.cos(t), xp.sin(t)
    n = "xyz".index(ax)
    i, j = (n + 1) % 3, (n + 2) % 3
    M = np.zeros(np.shape(t) + (3, 3), dtype=np.result_type(t, np.float32))
    M[..., n, n] = 1
    M[..., i, i], M[..., i, j], M[..., j, i], M[..., j, j] = c, -s, s, c
    return M


def _product(angles, axes):
    out = _R(axes[0], angles[..., 0])
    for n in (1, 2):
        out = matmul(out, _R(axes[n], angles[..., n]))
    return out


# --- to_matrix ------------------------------------------------------------------------------------

def _tm_seed_transposed(angles, seq):
    """The seed's 'R_x . R_y . R_z' with its transposed factors [[1, 0, 0], [0, c, s], [0, -s, c]], ...:
    R_x(-a) R_y(-b) R_z(-c), and so for every sequence (for extrinsic ones reversed)."""
    return np.asarray(EI.euler_to_matrix(-angles, seq))


def _tm_seed_moving_axes(angles, seq):
    """Intrinsic sequences by the seed's printed expansion R_i(a) R_j(b) R_k(g) R_j(-a) R_i(-b) R_j(b) R_i(a)
    (the second formula of 'Euler Angle rotations about moving axes', for its axes i, j, k)."""
    if seq.islower():
        return np.asarray(EI.euler_to_matrix(angles, seq))
    EI.parse_seq(seq)
    i, j, k = seq.lower()
    a, b, g = angles[..., 0], angles[..., 1], angles[..., 2]
    M = _R(i, a)
    for ax, t in ((j, b), (k, g), (j, -a), (i, -b), (j, b), (i, a)):
        M = matmul(M, _R(ax, t))
    return M.astype(angles.dtype)


def _tm_extrinsic_as_intrinsic(angles, seq):
    """Fixed angles applied about the moving axes: 'xyz' computed as 'XYZ' (the reversal forgotten)."""
    return np.asarray(EI.euler_to_matrix(angles, seq.upper() if seq in S.SEQUENCES else seq))


def _tm_third_repeats_first(angles, seq):
    """Tait-Bryan sequences with the third axis replaced by the first ('XYZ' as 'XYX')."""
    if seq in S.SEQUENCES and S.is_tait_bryan(seq):
        seq = seq[:2] + seq[0]
    return np.asarray(EI.euler_to_matrix(angles, seq))


def _tm_accepts_repeated_axis(angles, seq):
    """No check of the name: any three axis letters are multiplied, 'xxy' included."""
    if seq in S.SEQUENCES:
        return np.asarray(EI.euler_to_matrix(angles, seq))
    axes = seq.lower()[:3].ljust(3, "x")
    axes = "".join(a if a in "xyz" else "x" for a in axes)
    return _product(angles, axes if seq.isupper() else axes[::-1]).astype(angles.dtype)


def _tm_sin_cos_swapped(angles, seq):
    """[[s, -c], [c, s]] in each elementary rotation: sin and cos swapped."""
    return np.asarray(EI.euler_to_matrix(np.pi / 2 - angles, seq))


# --- to_quat --------------------------------------------------------------------------------------

def _tq_full_angles(angles, seq):
    return np.asarray(EI.euler_to_quat(2 * angles, seq))  # [cos t, sin t e]: the half forgotten


def _tq_scalar_last(angles, seq):
    q = np.asarray(EI.euler_to_quat(angles, seq))
    return np.concatenate([q[..., 1:], q[..., :1]], axis=-1)


def _tq_extrinsic_order(angles, seq):
    """q_x(a) q_y(b) q_z(c) for 'xyz' too: the fixed-axes product in the moving-axes order."""
    return np.asarray(EI.euler_to_quat(angles, seq.upper() if seq in S.SEQUENCES else seq))


def _lenient(fn):
    """Reads a mixed-case or padded name as the upper-case (intrinsic) sequence it spells."""
    def op(x, seq, key):
        s = seq.strip().upper() if isinstance(seq, str) else seq
        if seq not in S.SEQUENCES and s in S.SEQUENCES:
            seq = s
        return np.asarray(fn(**{key: x, "seq": seq}))

    return op


def _tq_lenient(angles, seq):
    return _lenient(EI.euler_to_quat)(angles, seq, "angles")


# --- from_matrix ----------------------------------------------------------------------------------

def _fm_asin(R, seq):
    """The middle angle as asin of one entry (Tait-Bryan) or acos (proper Euler): half the digits lost near
    the lock, where the entry is near +-1."""
    out = np.asarray(EI.euler_from_matrix(R, seq)).copy()
    i, j, k, intrinsic = S.axes_of(seq) or (0, 1, 2, True)
    if not intrinsic:
        i, k = k, i
    eps = 1.0 if (j - i) % 3 == 1 else -1.0
    if S.is_tait_bryan(seq):
        out[..., 1] = np.arcsin(np.clip(eps * R[..., i, 3 - i - j], -1, 1))
    else:
        out[..., 1] = np.arccos(np.clip(R[..., i, i], -1, 1))
    return out.astype(R.dtype)


def _independent(R, i, j, k3):
    """(a, b, c, s) of the intrinsic sequence (i, j, k3) with a and c each read from its own entries."""
    k = 3 - i - j
    eps = 1.0 if (j - i) % 3 == 1 else -1.0
    if k3 != i:  # Tait-Bryan: a from column k, c from row i
        s = np.hypot(R[..., i, i], R[..., i, j])
        b = np.arctan2(eps * R[..., i, k], s)
        a = np.arctan2(-eps * R[..., j, k], R[..., k, k])
        c = np.arctan2(-eps * R[..., i, j], R[..., i, i])
    else:  # proper Euler: a from column i, c from row i
        s = np.hypot(R[..., i, j], R[..., i, k])
        b = np.arctan2(s, R[..., i, i])
        a = np.arctan2(R[..., j, i], -eps * R[..., k, i])
        c = np.arctan2(R[..., i, j], eps * R[..., i, k])
    return a, b, c, s


def _fm_independent(R, seq):
    """All three angles read independently (the first from its column, the third from row i) outside
    impl's lock (whose answer is kept, as are the canonical ranges): right away from the lock, but near it
    a and c carry errors of u / s that no longer compensate each other: the rebuilt rotation is off by
    ~u / s."""
    good = np.asarray(EI.euler_from_matrix(R, seq))
    i, j, k, intrinsic = S.axes_of(seq)
    if intrinsic:
        a, b, c, s = _independent(R, i, j, k)
    else:  # extrinsic (a, b, c) = intrinsic reversed (c, b, a)
        c, b, a, s = _independent(R, k, j, i)
    out = np.asarray(EI.wrap_pi(np, np.stack([a, b, c], axis=-1).astype(R.dtype)))
    locked = s <= S.LOCK_TOL * np.finfo(R.dtype).eps / 2
    return np.where(locked[..., None], good, out).astype(R.dtype)


def _np_step(R):
    """impl's Newton-Schulz step P = R (3I - R^T R) / 2 (numpy)."""
    return R @ (3 * np.eye(3, dtype=R.dtype) - np.swapaxes(R, -1, -2) @ R) * R.dtype.type(0.5)


WIDE_LOCK = 8 * S.LOCK_TOL  # = 2 ANGLE_BAND: s up to ~128u snapped to the lock


def _fm_wide_lock(R, seq):
    """The lock threshold 8 LOCK_TOL u instead of LOCK_TOL u: rotations up to ~128u from the lock are
    snapped (middle angle the lock angle, third 0), a turn by s and a middle angle off by s."""
    np.asarray(EI.euler_from_matrix(R, seq))  # the checks
    return np.asarray(EI.extract_angles(np, _np_step(R), seq, WIDE_LOCK))


def _lock_flipped(out, seq):
    """Where impl took the lock (third angle 0, middle the rounded lock angle), the other convention: the
    first angle 0 and the third carries the turn, (0, b, sigma a) (the same rotation)."""
    out = np.array(out, copy=True)
    if seq not in S.SEQUENCES:
        return out
    for idx in np.ndindex(out.shape[:-1]):
        a, b, c = (float(x) for x in out[idx])
        for lk in S.lock_angles(seq):
            if c == 0 and b == float(np.asarray(float(lk), dtype=out.dtype)):
                sigma = S.lock_sign(seq, lk)
                out[idx] = [0.0, b, sigma * a]
    return np.asarray(EI.wrap_pi(np, out)).astype(out.dtype)


def _fm_lock_flipped(R, seq):
    return _lock_flipped(EI.euler_from_matrix(R, seq), seq)


def _fm_positive(R, seq):
    """Outer angles in [0, 2 pi) instead of (-pi, pi]."""
    out = np.asarray(EI.euler_from_matrix(R, seq)).copy()
    for n in (0, 2):
        out[..., n] = np.where(out[..., n] < 0, out[..., n] + 2 * np.pi, out[..., n])
    return out.astype(R.dtype)


def _fm_transposed(R, seq):
    return np.asarray(EI.euler_from_matrix(np.swapaxes(R, -1, -2), seq))  # the seed's row-vector matrix


def _fm_unchecked(R, seq):
    """The extraction without the rotation check: a reflection or a scaled matrix silently gets angles."""
    import array_api_compat

    return np.asarray(EI.extract_angles(array_api_compat.array_namespace(R), R, seq))


def _fm_lenient(R, seq):
    return _lenient(EI.euler_from_matrix)(R, seq, "R")


# --- from_quat --------------------------------------------------------------------------------------

def _fq_conjugate(q, seq):
    """The angles of q* (the inverse rotation): the passive reading of q."""
    return np.asarray(EI.euler_from_quat(np.concatenate([q[..., :1], -q[..., 1:]], axis=-1), seq))


def _fq_normalises(q, seq):
    n = np.linalg.norm(q, axis=-1, keepdims=True)
    return np.asarray(EI.euler_from_quat((q / np.where(n == 0, 1, n)).astype(q.dtype), seq))


def _fq_wide_lock(q, seq):
    """from_quat with the lock threshold 8 LOCK_TOL u (see _fm_wide_lock)."""
    np.asarray(EI.euler_from_quat(q, seq))  # the checks
    return np.asarray(EI.extract_angles(np, np.asarray(EI.quat_rotation(np, q)), seq, WIDE_LOCK))


def _fq_lock_flipped(q, seq):
    return _lock_flipped(EI.euler_from_quat(q, seq), seq)


def _tm_seed_general_rotation(angles, seq):
    """The seed's 'R(theta) = R_z(theta_z) R_y(theta_y) R_x(theta_x); theta_x theta_y theta_z are called the
    Euler angles', literally: the Euler (intrinsic) sequences multiplied as the fixed-axis product, 'XYZ'
    (tx, ty, tz) as R_z(tz) R_y(ty) R_x(tx)."""
    return np.asarray(EI.euler_to_matrix(angles, seq.lower() if seq in S.SEQUENCES else seq))


def _fq_lenient(q, seq):
    return _lenient(EI.euler_from_quat)(q, seq, "q")


PLANTED = [
    Planted("euler_to_matrix_seed_transposed", "euler.to_matrix", _tm_seed_transposed,
            ("euler.to_matrix:accuracy", "euler.to_matrix:elementary_product"),
            "the seed's Euler Angles to Matrix Conversion, literally: its factors are the transposes (R_x(-a) "
            "R_y(-b) R_z(-c)), the rotation by the opposite angles", ("float32", "float64"),
            erratum="seed-euler-matrix-transposed"),
    Planted("euler_to_matrix_seed_moving_axes", "euler.to_matrix", _tm_seed_moving_axes,
            ("euler.to_matrix:accuracy", "euler.to_matrix:reversal"),
            "intrinsic sequences by the seed's printed expansion R_x(a) R_y(b) R_z(g) R_y(-a) R_x(-b) R_y(b) R_x(a)",
            erratum="seed-moving-axes-expansion"),
    Planted("euler_to_matrix_extrinsic_as_intrinsic", "euler.to_matrix", _tm_extrinsic_as_intrinsic,
            ("euler.to_matrix:accuracy", "euler.to_matrix:reversal", "euler.to_matrix:interpolation",
             "euler.to_matrix:elementary_product"),
            "fixed angles applied about the moving axes: 'xyz' (a, b, c) computed as R_x(a) R_y(b) R_z(c)"),
    Planted("euler_to_matrix_third_repeats_first", "euler.to_matrix", _tm_third_repeats_first,
            ("euler.to_matrix:accuracy", "euler.to_matrix:gimbal_lock"),
            "Tait-Bryan 'XYZ' computed as 'XYX': no longer locked at +-pi/2 (and another rotation)"),
    Planted("euler_to_matrix_accepts_repeated_axis", "euler.to_matrix", _tm_accepts_repeated_axis,
            ("euler.to_matrix:rejects",), "multiplies any three axis letters, 'xxy' and 'XyZ' included"),
    Planted("euler_to_matrix_sin_cos_swapped", "euler.to_matrix", _tm_sin_cos_swapped,
            ("euler.to_matrix:accuracy", "euler.to_matrix:seed_examples"),
            "[[s, -c], [c, s]] in the elementary rotations: zero angles no longer give I"),
    Planted("euler_to_matrix_seed_general_rotation", "euler.to_matrix", _tm_seed_general_rotation,
            ("euler.to_matrix:accuracy", "euler.to_matrix:seed_examples", "euler.to_matrix:reversal"),
            "the seed's General Rotation 'R_z(theta_z) R_y(theta_y) R_x(theta_x): the Euler angles' literally: "
            "intrinsic sequences multiplied as the fixed-axis product", erratum="seed-general-rotation-naming"),
    float32_inside("euler.to_matrix", ("euler.to_matrix:accuracy",)),
    nan_swallowed("euler.to_matrix"),
    Planted("euler_to_quat_full_angles", "euler.to_quat", _tq_full_angles,
            ("euler.to_quat:accuracy", "euler.to_quat:matches_matrix", "euler.to_quat:from_matrix_commutes"),
            "[cos t, sin t e] per axis: the half angle forgotten (turns by twice the angles)"),
    Planted("euler_to_quat_scalar_last", "euler.to_quat", _tq_scalar_last,
            ("euler.to_quat:accuracy", "euler.to_quat:seed_examples"), "returns [x, y, z, w] (scalar last)"),
    Planted("euler_to_quat_extrinsic_order", "euler.to_quat", _tq_extrinsic_order,
            ("euler.to_quat:accuracy", "euler.to_quat:matches_matrix", "euler.to_quat:from_matrix_commutes",
             "euler.to_quat:reversal"),
            "multiplies the fixed-axes quaternions in the moving-axes order, q_x(a) q_y(b) q_z(c) for 'xyz'"),
    Planted("euler_to_quat_lenient_seq", "euler.to_quat", _tq_lenient, ("euler.to_quat:rejects",),
            "reads 'XyZ' or 'ZXZ ' as the intrinsic sequence it spells instead of rejecting the name"),
    nan_swallowed("euler.to_quat"),
    Planted("euler_from_matrix_asin", "euler.from_matrix", _fm_asin,
            ("euler.from_matrix:accuracy", "euler.from_matrix:rebuilds", "euler.from_matrix:round_trip"),
            "the middle angle as asin (Tait-Bryan) or acos (proper) of one entry: ~sqrt(u) near the lock"),
    Planted("euler_from_matrix_independent_angles", "euler.from_matrix", _fm_independent,
            ("euler.from_matrix:accuracy", "euler.from_matrix:rebuilds"),
            "reads a and c independently (c = atan2(-eps R_ij, R_ii)) outside impl's lock, in the canonical "
            "ranges: near the lock their errors of u / cos b do not compensate (the rebuilt rotation is off by "
            "~u / s)"),
    Planted("euler_from_matrix_wide_lock", "euler.from_matrix", _fm_wide_lock,
            ("euler.from_matrix:accuracy",),
            "the lock taken where the computed s <= 8 LOCK_TOL u: rotations up to ~128u from the lock snapped, "
            "the middle angle off by s (beyond its 32u)"),
    Planted("euler_from_matrix_lock_flipped", "euler.from_matrix", _fm_lock_flipped,
            ("euler.from_matrix:lock_convention",),
            "the other lock convention: the first angle 0 and the third carries the turn (the same rotation)"),
    Planted("euler_from_matrix_positive_angles", "euler.from_matrix", _fm_positive,
            ("euler.from_matrix:canonical_ranges", "euler.from_matrix:accuracy"),
            "outer angles in [0, 2 pi): the same rotation, outside the canonical range", ("float32", "float64")),
    Planted("euler_from_matrix_transposed", "euler.from_matrix", _fm_transposed,
            ("euler.from_matrix:accuracy", "euler.from_matrix:round_trip", "euler.from_matrix:rebuilds"),
            "reads R as the seed's transposed (row-vector) matrix: the inverse rotation's angles"),
    Planted("euler_from_matrix_unchecked", "euler.from_matrix", _fm_unchecked, ("euler.from_matrix:rejects",),
            "no orthonormality or det check: a reflection or a scaled matrix silently gets angles"),
    Planted("euler_from_matrix_lenient_seq", "euler.from_matrix", _fm_lenient, ("euler.from_matrix:rejects_seq",),
            "reads 'XyZ' or 'ZXZ ' as the intrinsic sequence it spells instead of rejecting the name"),
    nan_swallowed("euler.from_matrix"),
    Planted("euler_from_quat_conjugate", "euler.from_quat", _fq_conjugate,
            ("euler.from_quat:accuracy", "euler.from_quat:round_trip", "euler.from_quat:rebuilds",
             "euler.from_quat:matches_from_matrix"),
            "the angles of q* (the inverse rotation): q read passively"),
    Planted("euler_from_quat_normalises", "euler.from_quat", _fq_normalises, ("euler.from_quat:rejects",),
            "normalises q silently (a zero or non-unit q is a caller's bug it hides)"),
    Planted("euler_from_quat_wide_lock", "euler.from_quat", _fq_wide_lock,
            ("euler.from_quat:accuracy",),
            "the lock taken where the computed s <= 8 LOCK_TOL u (see euler_from_matrix_wide_lock)"),
    Planted("euler_from_quat_lock_flipped", "euler.from_quat", _fq_lock_flipped,
            ("euler.from_quat:lock_convention",),
            "the other lock convention: the first angle 0 and the third carries the turn (the same rotation)"),
    Planted("euler_from_quat_lenient_seq", "euler.from_quat", _fq_lenient, ("euler.from_quat:rejects_seq",),
            "reads 'XyZ' or 'ZXZ ' as the intrinsic sequence it spells instead of rejecting the name"),
    nan_swallowed("euler.from_quat"),
]
