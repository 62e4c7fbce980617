"""Chapter 8: quaternions, scalar first [w, x, y, z], Hamilton's product, batched over leading
dimensions (..., 4).

Unit quaternions and axes are checked (spec.quaternions.QUAT_UNIT_CHECK, spec.planes'
unit_check_tolerance for axes), never normalised; rotation matrices are checked for
orthonormality and det +1. Norm and inverse scale q exactly by a power of two first, so tiny
and huge quaternions neither underflow nor overflow in |q|^2.

Each function's arithmetic is one "core" (xp, arrays) -> (answer, bad masks); the masks raise or
give NaN after it (core.reject)."""
from __future__ import annotations

from functools import partial

from cgconform.spec import quaternions as S
from cgconform.spec.planes import unit_check_tolerance, unit_rule
from cgconform.spec.transforms import ORTHO_TOL

from cgconform.spec.transforms import FINITE_RULE

from .core import (Entries, asarrays, blockwise, exact_jit, frexp, implements, is_traced, lastdot, need_shape, reject,
                   times_pow2, to_binade, to_binade_parts, unit_roundoff)
from .transforms import matmul

__all__ = ["quat_mul", "quat_conjugate", "quat_norm", "quat_inverse", "quat_from_axis_angle", "quat_rotate",
           "quat_to_matrix", "quat_from_matrix"]


def run_core(xp, core, *arrays):
    return core(xp, *arrays)


def has_inf(xp, x, core):
    """True where x (core dimensions ``core``) has an infinite entry."""
    inf = xp.isinf(x)
    if not is_traced(inf) and not bool(xp.any(inf)):
        return xp.asarray(False)  # eager and all finite: one reduction instead of one per element
    return xp.any(inf, axis=tuple(range(-core, 0))) if core else inf


def finite_checks(xp, given):
    """The +-inf checks, (mask, argument, FINITE_RULE) for reject_each in the order given, of (argument,
    as passed, as converted, core dimensions). None where every argument came as the array used: the
    wrapper (core._finite_inputs) checks exactly those after the call, in the same order, so checking them
    here too would only repeat it; a converted argument (a list, a narrower dtype) may have overflowed to
    inf in its conversion, unseen by the wrapper, and all are checked here then."""
    if all(passed is x for _, passed, x, _ in given):
        return []
    return [(has_inf(xp, x, core), name, FINITE_RULE) for name, _, x, core in given]


def reject_each(xp, out, checks):
    """Apply reject for each (mask, argument, rule), in order."""
    for bad, name, rule in checks:
        out = reject(xp, bad, out, name, rule)
    return out


def _parts(q):
    return q[..., 0], q[..., 1], q[..., 2], q[..., 3]


def hamilton_product(xp, p, q):
    a0, a1, a2, a3 = _parts(p)
    b0, b1, b2, b3 = _parts(q)
    return xp.stack([a0 * b0 - a1 * b1 - a2 * b2 - a3 * b3,
                     a0 * b1 + a1 * b0 + a2 * b3 - a3 * b2,
                     a0 * b2 - a1 * b3 + a2 * b0 + a3 * b1,
                     a0 * b3 + a1 * b2 - a2 * b1 + a3 * b0], axis=-1)


def _mul_core(xp, p, q):
    return hamilton_product(xp, p, q), has_inf(xp, p, 1), has_inf(xp, q, 1)


@implements("quat.mul")
def quat_mul(p, q):
    """Hamilton's product pq = [s1 s2 - v1 . v2, s1 v2 + s2 v1 + v1 x v2] (apply q first, then p)."""
    xp, (p, q) = asarrays(p=p, q=q)
    need_shape("p", p, (4,))
    need_shape("q", q, (4,))
    out, ip, iq = run_core(xp, _mul_core, p, q)
    return reject_each(xp, out, [(ip, "p", FINITE_RULE), (iq, "q", FINITE_RULE)])


def _conj(xp, q):
    return xp.concat([q[..., :1], -q[..., 1:]], axis=-1)


def _conj_core(xp, q):
    return _conj(xp, q), has_inf(xp, q, 1)


@implements("quat.conjugate")
def quat_conjugate(q):
    """q* = [w, -x, -y, -z]."""
    xp, (q,) = asarrays(q=q)
    need_shape("q", q, (4,))
    out, iq = run_core(xp, _conj_core, q)
    return reject_each(xp, out, [(iq, "q", FINITE_RULE)])


def _sqrt_pos(xp, ss):
    pos = ss > 0
    return xp.where(pos, xp.sqrt(xp.where(pos, ss, xp.ones_like(ss))), ss * 0)


def _norm_core(xp, q):
    s, inv = to_binade(xp, q)
    return _sqrt_pos(xp, lastdot(xp, s, s)) * inv, has_inf(xp, q, 1)


@implements("quat.norm")
def quat_norm(q):
    """|q| = sqrt(w^2 + x^2 + y^2 + z^2), q scaled exactly to max |q_i| in [1, 2) first."""
    xp, (q,) = asarrays(q=q)
    need_shape("q", q, (4,))
    out, iq = run_core(xp, _norm_core, q)
    return reject_each(xp, out, [(iq, "q", FINITE_RULE)])


def _inverse_core(xp, q):
    s, inv = to_binade(xp, q)
    n2 = lastdot(xp, s, s)
    zero = n2 == 0
    safe = xp.where(zero, xp.ones_like(n2), n2)
    y = _conj(xp, s) / safe[..., None]

    def scale_back(y, inv):  # y 2^-E, inv = 2^E exactly (frexp gives 0.5 * 2^(E + 1)); exact unless it underflows
        _, e = frexp(xp, inv)
        return times_pow2(xp, y, -(e - 1)[..., None] * xp.ones_like(y, dtype=e.dtype))

    out = exact_jit(xp, "quat_scale_back", scale_back, y, inv)
    return out, zero, has_inf(xp, q, 1)


@implements("quat.inverse")
def quat_inverse(q):
    """q^-1 = q* / |q|^2, as s* / (s . s) 2^-E with q = s 2^E exactly; the zero quaternion raises."""
    xp, (q,) = asarrays(q=q)
    need_shape("q", q, (4,))
    out, zero, iq = run_core(xp, _inverse_core, q)
    return reject_each(xp, out, [(zero, "q", S.ZERO_RULE), (iq, "q", FINITE_RULE)])


def unit_bad(xp, q, tol):
    u = unit_roundoff(xp, q.dtype)
    return xp.abs(lastdot(xp, q, q) - 1) > tol * u


def _aa_core(xp, axis, angle):
    h = angle * 0.5
    c, s = xp.cos(h), xp.sin(h)
    batch = tuple(xp.broadcast_arrays(axis[..., 0], h)[0].shape)
    a = xp.broadcast_to(axis, batch + (3,))
    out = xp.concat([xp.broadcast_to(c, batch)[..., None], xp.broadcast_to(s, batch)[..., None] * a], axis=-1)
    return out, unit_bad(xp, axis, unit_check_tolerance()), has_inf(xp, axis, 1), has_inf(xp, angle, 0)


@implements("quat.from_axis_angle")
def quat_from_axis_angle(axis, angle):
    """[cos(angle/2), sin(angle/2) axis] for a unit axis (checked, never normalised)."""
    xp, (axis, angle) = asarrays(axis=axis, angle=angle)
    need_shape("axis", axis, (3,))
    out, bad, ia, it = run_core(xp, _aa_core, axis, angle)
    return reject_each(xp, out, [(bad, "axis", unit_rule("axis")), (ia, "axis", FINITE_RULE),
                                 (it, "angle", FINITE_RULE)])


def plain_cross(xp, a, b):
    a0, a1, a2 = a[..., 0], a[..., 1], a[..., 2]
    b0, b1, b2 = b[..., 0], b[..., 1], b[..., 2]
    return xp.stack([a1 * b2 - a2 * b1, a2 * b0 - a0 * b2, a0 * b1 - a1 * b0], axis=-1)


def _rotate_block(xp, w, u0, u1, u2, v0, v1, v2):
    # per component (no (..., 3) x (..., 1) broadcasts): t = 2 u x s, r = (s + w t + u x t) 2^E
    (s0, s1, s2), inv = to_binade_parts(xp, [v0, v1, v2])
    t0, t1, t2 = 2 * (u1 * s2 - u2 * s1), 2 * (u2 * s0 - u0 * s2), 2 * (u0 * s1 - u1 * s0)
    r = [((s0 + w * t0) + (u1 * t2 - u2 * t1)) * inv, ((s1 + w * t1) + (u2 * t0 - u0 * t2)) * inv,
         ((s2 + w * t2) + (u0 * t1 - u1 * t0)) * inv]
    return (Entries(r, (3,)),)


def _rotate_core(xp, q, v):
    # few temporaries a block: larger blocks (fewer calls)
    (r,) = blockwise(xp, partial(_rotate_block, xp), *(q[..., i] for i in range(4)), *(v[..., i] for i in range(3)),
                     block=1 << 16)
    return r, unit_bad(xp, q, S.QUAT_UNIT_CHECK)


@implements("quat.rotate")
def quat_rotate(q, v):
    """v' = q [0, v] q^-1 for a unit q (checked): v + w t + u x t with t = 2 u x v, v scaled exactly
    by a power of two (so huge and tiny v neither overflow nor underflow in t)."""
    xp, (qa, va) = asarrays(q=q, v=v)
    need_shape("q", qa, (4,))
    need_shape("v", va, (3,))
    r, bad = run_core(xp, _rotate_core, qa, va)
    return reject_each(xp, r, [(bad, "q", unit_rule("q"))] + finite_checks(xp, [("q", q, qa, 1), ("v", v, va, 1)]))


def _to_matrix_block(xp, w, x, y, z):
    # per component, each product once; the unit check shares the squares (lastdot(q, q) - 1)
    xx, yy, zz = x * x, y * y, z * z
    xy, xz, yz, wx, wy, wz = x * y, x * z, y * z, w * x, w * y, w * z
    bad = xp.abs((((w * w + xx) + yy) + zz) - 1) > S.QUAT_UNIT_CHECK * unit_roundoff(xp, w.dtype)  # unit_bad

    def entries():  # one at a time (core.Entries), row-major
        yield 1 - 2 * (yy + zz)
        yield 2 * (xy - wz)
        yield 2 * (xz + wy)
        yield 2 * (xy + wz)
        yield 1 - 2 * (xx + zz)
        yield 2 * (yz - wx)
        yield 2 * (xz - wy)
        yield 2 * (yz + wx)
        yield 1 - 2 * (xx + yy)

    return Entries(entries(), (3, 3)), bad


def _to_matrix_core(xp, q):
    return blockwise(xp, partial(_to_matrix_block, xp), *(q[..., i] for i in range(4)))


@implements("quat.to_matrix")
def quat_to_matrix(q):
    """The rotation matrix (column vectors, p' = R p) of a unit q (checked, never normalised)."""
    xp, (qa,) = asarrays(q=q)
    need_shape("q", qa, (4,))
    R, bad = run_core(xp, _to_matrix_core, qa)
    return reject_each(xp, R, [(bad, "q", unit_rule("q"))] + finite_checks(xp, [("q", q, qa, 1)]))


def det3(xp, R):
    """det R = R_0 . (R_1 x R_2) (rows)."""
    return lastdot(xp, R[..., 0, :], plain_cross(xp, R[..., 1, :], R[..., 2, :]))


def _shepperd(xp, P):
    """Shepperd's branch on P: the largest m of 4w^2, 4x^2, 4y^2, 4z^2, and q = N / (2 sqrt m)."""
    r00, r11, r22 = P[..., 0, 0], P[..., 1, 1], P[..., 2, 2]
    d = xp.stack([1 + r00 + r11 + r22, 1 + r00 - r11 - r22, 1 - r00 + r11 - r22, 1 - r00 - r11 + r22], axis=-1)
    k = xp.argmax(d, axis=-1)  # the first largest (ties: w, then x, y, z)
    # m = d[k], selected (not max(d)): at a tie, max's derivative is split among the tied entries,
    # and the branch's formula must see the derivative of its own d_k alone
    m = d[..., 3]
    for j in (2, 1, 0):
        m = xp.where(k == j, d[..., j], m)
    a = P[..., 2, 1] - P[..., 1, 2]
    b = P[..., 0, 2] - P[..., 2, 0]
    c = P[..., 1, 0] - P[..., 0, 1]
    pxy, pxz, pyz = P[..., 0, 1] + P[..., 1, 0], P[..., 0, 2] + P[..., 2, 0], P[..., 1, 2] + P[..., 2, 1]
    branches = [[m, a, b, c], [a, m, pxy, pxz], [b, pxy, m, pyz], [c, pxz, pyz, m]]
    N = xp.stack(branches[3], axis=-1)
    for j in (2, 1, 0):
        N = xp.where((k == j)[..., None], xp.stack(branches[j], axis=-1), N)
    ok = m > 0
    root = xp.sqrt(xp.where(ok, m, xp.ones_like(m)))
    q = N / (2 * root)[..., None]
    return xp.where(xp.isnan(m)[..., None], xp.asarray(float("nan"), dtype=q.dtype), q)


def from_matrix_core(xp, R):
    G = matmul(xp, xp.matrix_transpose(R), R)
    eye = xp.eye(3, dtype=R.dtype)
    u = unit_roundoff(xp, R.dtype)
    bad = xp.any(xp.abs(G - eye) > ORTHO_TOL * u, axis=(-2, -1)) | (det3(xp, R) <= 0)
    P = matmul(xp, R, 3 * eye - G) * 0.5
    q = _shepperd(xp, P)
    return q, bad & ~xp.any(xp.isnan(R), axis=(-2, -1)), has_inf(xp, R, 2)


@implements("quat.from_matrix")
def quat_from_matrix(R):
    """The unit quaternion of a rotation matrix R (orthonormal within ORTHO_TOL u and det +1, checked).

    One Newton-Schulz step R' = R (3I - R^T R) / 2 (the answer is then the quaternion of R's
    orthogonal polar factor to second order in |R^T R - I|), then Shepperd's branch: the largest of
    m = 4w^2 = 1 + tr, 4x^2 = 1 + R00 - R11 - R22, ... (m >= 1 always), and q = N / (2 sqrt m) with N
    that branch's numerators; the chosen component comes out positive. Right for every trace,
    180-degree turns included."""
    xp, (R,) = asarrays(R=R)
    need_shape("R", R, (3, 3))
    q, bad, iR = run_core(xp, from_matrix_core, R)
    return reject_each(xp, q, [(bad, "R", S.ROTATION_RULE), (iR, "R", FINITE_RULE)])
