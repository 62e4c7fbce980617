"""Chapter 6: fixed angles and Euler angles in the 24 conventions (spec.euler: upper case
intrinsic, lower case extrinsic), batched over leading dimensions (..., 3).

Angles -> rotation multiplies chapter 4's elementary rotations (or the half-angle quaternions) in
the order of the product. Rotation -> angles reads the angles with atan2 forms only (the middle one
as atan2 of an entry and a hypot: never asin/acos of an entry, which loses half the digits near the
lock), and the third angle from a row consistent with the first, so the rebuilt rotation is right
at and near the gimbal lock too. Extrinsic sequences are the intrinsic reversed sequence with the
angles reversed."""
from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np

from cgconform.spec import euler as S
from cgconform.spec import quaternions as SQ
from cgconform.spec.errors import DomainError
from cgconform.spec.planes import unit_rule
from cgconform.spec.transforms import ORTHO_TOL

from .core import asarrays, folds_strings, implements, need_shape, reject, unit_roundoff
from .quaternions import det3, hamilton_product, unit_bad
from .transforms import matmul, rotation_rows

__all__ = ["euler_to_matrix", "euler_to_quat", "euler_from_matrix", "euler_from_quat"]


class FoldedSeq(NamedTuple):
    """A sequence inside a compiled call on jax (core.folds_strings): its axes i, j, k as traced
    integers, so that the sequences of one family, intrinsic or not and Tait-Bryan or proper, share
    one compilation (4 in all, not 24). The arithmetic is the same, element for element: an entry
    is read at a traced index instead of a fixed one, and a factor is selected among the three axes'
    instead of built for one."""
    i: object
    j: object
    k: object
    intrinsic: bool
    tait: bool


def _fold_seq(strings):
    parsed = S.axes_of(strings.get("seq"))
    if parsed is None:
        return None  # the call itself raises, naming seq
    i, j, k, intrinsic = parsed
    return ((intrinsic, i != k), {"seq": np.asarray([i, j, k], dtype=np.int32)},
            lambda traced: {"seq": FoldedSeq(traced["seq"][0], traced["seq"][1], traced["seq"][2], intrinsic, i != k)})


def parse_seq(seq):
    """(i, j, k, intrinsic), or a DomainError naming seq."""
    if isinstance(seq, FoldedSeq):
        return seq.i, seq.j, seq.k, seq.intrinsic
    parsed = S.axes_of(seq)
    if parsed is None:
        raise DomainError("seq", S.SEQ_RULE)
    return parsed


def _is_tait(seq):
    return seq.tait if isinstance(seq, FoldedSeq) else S.is_tait_bryan(seq)


def _order(seq, angles):
    """The (axis, angle) factors of the product, left to right (the axis 0, 1 or 2)."""
    i, j, k, intrinsic = parse_seq(seq)
    f = [(n, angles[..., m]) for m, n in enumerate((i, j, k))]
    return f if intrinsic else f[::-1]


def _rotation(xp, n, t):
    """R_n(t), 3 x 3; for a traced axis n the entries of R_x, R_y or R_z selected (the same values)."""
    if isinstance(n, int):
        return rotation_rows(xp, "xyz"[n], t, 3)
    c, s = xp.cos(t), xp.sin(t)
    z = xp.zeros_like(t)
    o = xp.ones_like(z)
    ms = -s
    rows = [[None] * 3 for _ in range(3)]
    for r in range(3):
        for q in range(3):
            # about axis a: rows[a][a] = 1, its plane (a + 1, a + 2): c on the diagonal, -s above, s below
            if r == q:
                rows[r][q] = xp.where(n == r, o, c)
            else:
                a = 3 - r - q  # the axis of the plane {r, q}
                above = (r - a) % 3 == 1  # (r, q) = (a + 1, a + 2)
                rows[r][q] = xp.where(n == a, ms if above else s, z)
    return xp.stack([xp.stack(row, axis=-1) for row in rows], axis=-2)


@implements("euler.to_matrix")
def euler_to_matrix(angles, seq):
    """'XYZ' (a, b, c) -> R_x(a) R_y(b) R_z(c); 'xyz' (a, b, c) -> R_z(c) R_y(b) R_x(a) (the first angle
    applied first, about the fixed x axis); likewise for the other 22 conventions."""
    xp, (angles,) = asarrays(angles=angles)
    need_shape("angles", angles, (3,))
    A, B, C = [_rotation(xp, n, t) for n, t in _order(seq, angles)]
    return matmul(xp, matmul(xp, A, B), C)


def _axis_quat(xp, n, t):
    h = t * 0.5
    z = xp.zeros_like(h)
    if isinstance(n, int):
        parts = [xp.cos(h), z, z, z]
        parts[1 + n] = xp.sin(h)
    else:
        sh = xp.sin(h)
        parts = [xp.cos(h)] + [xp.where(n == a, sh, z) for a in range(3)]
    return xp.stack(parts, axis=-1)


@implements("euler.to_quat")
def euler_to_quat(angles, seq):
    """The product of the three half-angle quaternions [cos(t/2), sin(t/2) e_axis] in the product's order
    (q_x(a) q_y(b) q_z(c) for 'XYZ', q_z(c) q_y(b) q_x(a) for 'xyz'); the plain product's sign."""
    xp, (angles,) = asarrays(angles=angles)
    need_shape("angles", angles, (3,))
    a, b, c = [_axis_quat(xp, n, t) for n, t in _order(seq, angles)]
    return hamilton_product(xp, hamilton_product(xp, a, b), c)


# --- rotation -> angles ----------------------------------------------------------------------------

def _hypot(xp, x, y):
    """sqrt(x^2 + y^2) with a guarded sqrt (gradient 0, not NaN, at 0). The entries are <= 1 in size;
    where their squares underflow the hypot is far below the lock tolerance anyway."""
    ss = x * x + y * y
    zero = ss == 0  # (NaN is not zero: it goes through the sqrt and propagates)
    return xp.where(zero, xp.zeros_like(ss), xp.sqrt(xp.where(zero, xp.ones_like(ss), ss)))


def _atan2_where(xp, use, y, x):
    """atan2(y, x) where ``use``; elsewhere atan2(0, 1), so the unused branch's gradient is 0, not the
    NaN of atan2 at (0, 0) (jnp.where / torch.where pass 0 * NaN = NaN back otherwise)."""
    return xp.atan2(xp.where(use, y, xp.zeros_like(y)), xp.where(use, x, xp.ones_like(x)))


def _intrinsic(xp, P, i, j, k3, zero_first, tait, lock_tol=S.LOCK_TOL):
    """spec.euler._intrinsic_angles on floats: (a, b, c) of R_i(a) R_j(b) R_k3(c) = P (tait: k3 != i)."""
    k = 3 - i - j
    if isinstance(i, int):
        eps = 1.0 if (j - i) % 3 == 1 else -1.0
    else:  # traced axes: the same +-1, in P's dtype (a float64 scalar would widen float32)
        eps = xp.where((j - i) % 3 == 1, xp.asarray(1.0, dtype=P.dtype), xp.asarray(-1.0, dtype=P.dtype))

    def E(r, c):
        return P[..., r, c]

    if tait:
        s = _hypot(xp, E(i, i), E(i, j))
        b = xp.atan2(eps * E(i, k), s)
    else:
        s = _hypot(xp, E(i, j), E(i, k))
        b = xp.atan2(s, E(i, i))
    locked = s <= lock_tol * unit_roundoff(xp, P.dtype)
    # in the lock b is the lock angle itself (+-pi/2, or 0 / pi), not atan2's pi/2 - s: with the third
    # angle set to 0 the rebuilt rotation is then off by s (a turn by s), not by 2 s (spec GEO_WHY)
    if tait:
        half = xp.asarray(math.pi / 2, dtype=P.dtype)
        b_lock = xp.where(eps * E(i, k) < 0, -half, half)
    else:
        b_lock = xp.where(E(i, i) < 0, xp.asarray(math.pi, dtype=P.dtype), xp.zeros_like(b))
    b = xp.where(locked, b_lock, b)
    if tait:
        a_gen = _atan2_where(xp, ~locked, -eps * E(j, k), E(k, k))
    else:
        a_gen = _atan2_where(xp, ~locked, E(j, i), -eps * E(k, i))
    # in the lock: column j of P is R_i(a) e_j (third angle 0), or a = 0 (for the extrinsic order)
    a_lock = xp.zeros_like(s) if zero_first else _atan2_where(xp, locked, eps * E(k, j), E(j, j))
    a = xp.where(locked, a_lock, a_gen)
    ca, sa = xp.cos(a), xp.sin(a)

    def m(n):  # row j of R_i(-a) P = R_j(b) R_k3(c): row j of R_k3(c)
        return ca * E(j, n) + eps * sa * E(k, n)

    c = xp.atan2(eps * m(i), m(j)) if tait else xp.atan2(-eps * m(k), m(j))
    if not zero_first:
        c = xp.where(locked, xp.zeros_like(c), c)
    return a, b, c


def wrap_pi(xp, a):
    """atan2's -fl(pi) (y = -0 or tiny negative, x < 0) to +fl(pi): the outer angles lie in (-pi, pi],
    and -fl(pi) is below -pi in float32 and within 2u of -pi (the same turn as +pi) in float64."""
    pi_f = xp.asarray(math.pi, dtype=a.dtype)
    return xp.where(a <= -pi_f, -a, a)


def extract_angles(xp, P, seq, lock_tol=S.LOCK_TOL):
    i, j, k, intrinsic = parse_seq(seq)
    tait = _is_tait(seq)
    if intrinsic:
        a, b, c = _intrinsic(xp, P, i, j, k, False, tait, lock_tol)
    else:  # extrinsic (a, b, c) = intrinsic reversed sequence (c, b, a); the lock zeroes our third angle
        c, b, a = _intrinsic(xp, P, k, j, i, True, tait, lock_tol)
    return xp.stack([wrap_pi(xp, a), b, wrap_pi(xp, c)], axis=-1)


@implements("euler.from_matrix")
def euler_from_matrix(R, seq):
    """The angles of the rotation R (orthonormal within ORTHO_TOL u and det +1, checked) in the canonical
    ranges; in gimbal lock the third angle is 0.

    First one Newton-Schulz step P = R (3I - R^T R) / 2, as quat.from_matrix (the answer is then that
    of R's orthogonal polar factor to second order, and so is its gradient), then the atan2 forms."""
    xp, (R,) = asarrays(R=R)
    need_shape("R", R, (3, 3))
    parse_seq(seq)
    G = matmul(xp, xp.matrix_transpose(R), R)
    eye = xp.eye(3, dtype=R.dtype)
    u = unit_roundoff(xp, R.dtype)
    bad = xp.any(xp.abs(G - eye) > ORTHO_TOL * u, axis=(-2, -1)) | (det3(xp, R) <= 0)
    bad = bad & ~xp.any(xp.isnan(R), axis=(-2, -1))
    P = matmul(xp, R, 3 * eye - G) * 0.5
    return reject(xp, bad, extract_angles(xp, P, seq), "R", SQ.ROTATION_RULE)


def quat_rotation(xp, q):
    """R(q) / (q . q), the rotation of q / |q| exactly (homogeneous in q)."""
    w, x, y, z = q[..., 0], q[..., 1], q[..., 2], q[..., 3]
    n = w * w + x * x + y * y + z * z
    t = 2 / n
    rows = [[1 - t * (y * y + z * z), t * (x * y - w * z), t * (x * z + w * y)],
            [t * (x * y + w * z), 1 - t * (x * x + z * z), t * (y * z - w * x)],
            [t * (x * z - w * y), t * (y * z + w * x), 1 - t * (x * x + y * y)]]
    return xp.stack([xp.stack(r, axis=-1) for r in rows], axis=-2)


@implements("euler.from_quat")
def euler_from_quat(q, seq):
    """The angles of the unit quaternion q (chapter 8's unit rule, checked, never normalised) in the
    canonical ranges; q and -q give the same angles; in gimbal lock the third angle is 0."""
    xp, (q,) = asarrays(q=q)
    need_shape("q", q, (4,))
    parse_seq(seq)
    bad = unit_bad(xp, q, SQ.QUAT_UNIT_CHECK)
    return reject(xp, bad, extract_angles(xp, quat_rotation(xp, q), seq), "q", unit_rule("q"))


for _id in ("euler.to_matrix", "euler.to_quat", "euler.from_matrix", "euler.from_quat"):
    folds_strings(_id, _fold_seq)
