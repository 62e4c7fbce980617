"""Chapter 7: axis-angle and the rotation vector, batched over leading dimensions.

Rodrigues with 1 - cos t as 2 sin^2(t/2) (no cancellation near 0); rotation vectors scaled
exactly by a power of two before their norm (any length, tiny and huge); series for sin(t/2)/t,
sin t / t, (1 - cos t)/t^2 and atan2(n, w)/n below u^(1/4) (no 0/0 at the identity, and the
right gradient there: the unselected branch sees only safe values, so no NaN leaks into it).
Within pi/2 of a half-turn, the matrix of a rotation vector comes from the homogeneous quaternion
(cot(t/2) |s|, s) of the exact scaled s, with t = |r| in double length (Rodrigues' diagonal cancels
there). From a matrix: quat.from_matrix's Newton-Schulz step and Shepperd branch, then the angle as
2 atan2(|v|, |w|), never acos((tr R - 1)/2); below about 1e-4 rad the rotation vector straight from
the double-length skew part of the Newton-Schulz step (one rounding, not quat.from_matrix's few). Inputs are checked
(unit axes and quaternions,
rotation matrices, nonzero directions, k in [0, 1]), never normalised; +-inf is named first (it
breaks the other rules too)."""
from __future__ import annotations

from functools import partial

import numpy as np

from cgconform.spec import axis_angle as S
from cgconform.spec import quaternions as SQ
from cgconform.spec.planes import unit_check_tolerance, unit_rule
from cgconform.spec.transforms import FINITE_RULE

from .core import (Entries, asarrays, assemble, blockwise, branches, guard, implements, lastdot, need_shape, to_binade,
                   to_binade_parts, unit_roundoff)
from .euclid import sumsq_dd, two_product, two_square, two_sum, veltkamp_split
from .quaternions import finite_checks, from_matrix_core, has_inf, plain_cross, reject_each, run_core, unit_bad

__all__ = ["axis_angle_to_matrix", "axis_angle_from_matrix", "rotvec_to_matrix", "rotvec_from_matrix",
           "rotvec_to_quat", "rotvec_from_quat", "quat_to_axis_angle", "axis_angle_interpolate",
           "rotation_align"]


def _batch(xp, *arrays_core):
    """The broadcast batch shape of (array, number of core dims) pairs."""
    shapes = [tuple(x.shape[:x.ndim - c]) for x, c in arrays_core]
    return tuple(np.broadcast_shapes(*shapes))


def _rodrigues(xp, a, Sv, Vv):
    """I + S [a]_x + V [a]_x^2 with [a]_x^2 = a a^T - |a|^2 I written as a_i a_j off the diagonal and
    -(a_j^2 + a_k^2) on it (no 1 - a_i^2 cancellation)."""
    x, y, z = a[..., 0], a[..., 1], a[..., 2]
    xx, yy, zz = x * x, y * y, z * z
    one = xp.ones_like(Sv * x)
    entries = [one + Vv * -(yy + zz), Vv * (x * y) - Sv * z, Vv * (x * z) + Sv * y,
               Vv * (x * y) + Sv * z, one + Vv * -(xx + zz), Vv * (y * z) - Sv * x,
               Vv * (x * z) - Sv * y, Vv * (y * z) + Sv * x, one + Vv * -(xx + yy)]
    entries = xp.broadcast_arrays(*entries)
    return assemble(xp, entries, tuple(entries[0].shape), (3, 3))


def _safe_sqrt(xp, x, use):
    """sqrt(x) where ``use``, sqrt(1) elsewhere (so no infinite derivative at 0 reaches a gradient)."""
    return xp.sqrt(xp.where(use, x, xp.ones_like(x)))


def _threshold(xp, dtype):
    """sqrt(u): below t^2 = sqrt(u) (t < u^(1/4)) the series are exact to far below u."""
    return float(unit_roundoff(xp, dtype)) ** 0.5


def defined_perpendicular(xp, a):
    """a x e_m / |a x e_m|, e_m the axis of a's smallest |component| (first of ties): S.defined_perpendicular."""
    m = xp.argmin(xp.abs(a), axis=-1)
    eye = xp.eye(3, dtype=a.dtype)
    e = xp.take(eye, xp.reshape(m, (-1,)), axis=0)
    e = xp.reshape(e, tuple(a.shape))
    c = plain_cross(xp, a, e)
    cc = lastdot(xp, c, c)
    return c / _safe_sqrt(xp, cc, cc > 0)[..., None]


# --- axis_angle.to_matrix -------------------------------------------------------------------------

def _to_matrix_core(xp, axis, angle):
    Sv = xp.sin(angle)
    h = xp.sin(angle * 0.5)
    Vv = 2 * (h * h)
    R = _rodrigues(xp, axis, Sv, Vv)
    return R, unit_bad(xp, axis, unit_check_tolerance()), has_inf(xp, axis, 1), has_inf(xp, angle, 0)


@implements("axis_angle.to_matrix")
def axis_angle_to_matrix(axis, angle):
    """Rodrigues: I + sin t K + 2 sin^2(t/2) K^2, K = [axis]_x, for a unit axis (checked)."""
    xp, (axis, angle) = asarrays(axis=axis, angle=angle)
    need_shape("axis", axis, (3,))
    R, bad, ia, it = run_core(xp, _to_matrix_core, axis, angle)
    return reject_each(xp, R, [(ia, "axis", FINITE_RULE), (it, "angle", FINITE_RULE), (bad, "axis", unit_rule("axis"))])


# --- rotation vectors -----------------------------------------------------------------------------

def _fast_two_sum(xp, a, b):
    """(s, e), s = fl(a + b), s + e = a + b exactly, for |a| >= |b| (or a = 0)."""
    s = a + b
    return s, b - (s - a)


def _rv_to_matrix_half_turns(xp, x, y, z, p0, e0, p1, e1, p2, e2, h, l, n, ch, sh, use):
    """The entries of R of the quaternion (cot(t/2) |s|, s), s = (x, y, z), for t/2 within pi/4 of pi/2
    (|cos(t/2)| <= |sin(t/2)|), in the homogeneous form R = I + 2 (w [s]_x + [s]_x^2) / (w^2 + s . s) with
    the diagonal as (w^2 + s_i^2 - s_j^2 - s_k^2) / (w^2 + s . s). Near a half-turn Rodrigues'
    1 - 2 sin^2(t/2)(1 - a_i^2) cancels (R_ii ~ -1 from terms ~ 1 and 2, each carrying the rounding of
    a = s / |s| and of sin); here s is exact, its squares and products are exact (two products, p_i + e_i
    = s_i^2), s . s = h + l is double length, and the one inexact scalar, w = cot(t/2) |s|, is small (its
    error ~ u |w| |R_ij|): each entry is within about 1.5u of itself. Only where ``use`` (elsewhere
    sin(t/2) may be 0)."""
    k = ch / guard(xp, use, sh)
    w = k * n
    w2 = (k * k) * h
    d = guard(xp, use, h + (l + w2))  # h = 0 at r = 0 (the series' inputs)
    (xh, xl), (yh, yl), (zh, zl) = veltkamp_split(xp, x), veltkamp_split(xp, y), veltkamp_split(xp, z)

    def off(a, ah, al, b, bh, bl, c):  # 2 (a b - w c) / d and 2 (a b + w c) / d, a b = q + e (two_product)
        q = a * b
        e = ((ah * bh - q) + ah * bl + al * bh) + al * bl
        wc = w * c
        return 2 * (q + (e - wc)) / d, 2 * (q + (e + wc)) / d

    e01, e10 = off(x, xh, xl, y, yh, yl, z)
    e20, e02 = off(x, xh, xl, z, zh, zl, y)
    e12, e21 = off(y, yh, yl, z, zh, zl, x)
    # the diagonal: s_i^2 - s_j^2 - s_k^2 from the exact squares, rounded once (each -p_j negated once)
    n0, n1, n2 = -p0, -p1, -p2

    def diag(pi, ei, nj, ej, nk, ek):
        a, f1 = two_sum(xp, pi, nj)
        a, f2 = two_sum(xp, a, nk)
        return (w2 + (a + ((f1 + f2) + ((ei - ej) - ek)))) / d

    return (diag(p0, e0, n1, e1, n2, e2), e01, e02,
            e10, diag(p1, e1, n0, e0, n2, e2), e12,
            e20, e21, diag(p2, e2, n0, e0, n1, e1))


def _rv_rodrigues(xp, x, y, z, Sv, Vv):
    """The entries of I + Sv [a]_x + Vv [a]_x^2, a = (x, y, z), as _rodrigues gives them (1 - Vv q is
    1 + Vv * -q, bit for bit)."""
    xy, xz, yz = Vv * (x * y), Vv * (x * z), Vv * (y * z)
    sx, sy, sz = Sv * x, Sv * y, Sv * z
    return (1 - Vv * (y * y + z * z), xy - sz, xz + sy,
            xy + sz, 1 - Vv * (x * x + z * z), yz - sx,
            xz - sy, yz + sx, 1 - Vv * (x * x + y * y))


def _rv_series_matrix(xp, x, y, z, t2, small):
    t2 = guard(xp, small, t2, 0)
    A = 1 - t2 / 6 + t2 * t2 / 120  # sin t / t
    B = 0.5 - t2 / 24 + t2 * t2 / 720  # (1 - cos t) / t^2
    return _rv_rodrigues(xp, x, y, z, A, B)


def _rv_closed_matrix(xp, x, y, z, use):
    # r scaled exactly; |s| in double length (n + nl), so t = |r| is t + tl to about u^2 and the
    # argument of sin and cos is right to far below an ulp of t (near a half-turn the off-diagonal
    # entries move with t: an ulp of pi is 4u)
    (sx, sy, sz), inv = to_binade_parts(xp, [x, y, z])
    (p0, e0), (p1, e1), (p2, e2) = two_square(xp, sx), two_square(xp, sy), two_square(xp, sz)
    h, l = sumsq_dd(xp, None, [(p0, e0), (p1, e1), (p2, e2)])
    n0 = xp.sqrt(guard(xp, use, h))  # sqrt_dd
    nn, ne = two_square(xp, n0)
    n, nl = _fast_two_sum(xp, n0, (((h - nn) - ne) + l) / (2 * n0))
    t = n * inv
    # the low part only where it is small against 1 (for t >= 64, t's own ulp is far beyond u,
    # and the bound's share t |cos t| covers it)
    tl = guard(xp, t < 64, nl * inv, 0)
    th, tlh = t * 0.5, tl * 0.5
    sh0, ch0 = xp.sin(th), xp.cos(th)
    sh = sh0 + ch0 * tlh  # sin((t + tl) / 2), first order in tl (tl^2 ~ u^2)
    ch = ch0 - sh0 * tlh
    turn = (xp.abs(ch) <= xp.abs(sh)) & use  # t within pi/2 of an odd multiple of pi
    return branches(xp, [turn], [(partial(_rv_to_matrix_half_turns, xp), (sx, sy, sz, p0, e0, p1, e1, p2, e2, h, l, n,
                                                                         ch, sh, turn)),
                                 (partial(_rv_rodrigues_of, xp), (sx, sy, sz, n, t, tl, sh))])


def _rv_rodrigues_of(xp, sx, sy, sz, n, t, tl, sh):
    # about a = s / |s| with sin t and 2 sin^2(t/2)
    return _rv_rodrigues(xp, sx / n, sy / n, sz / n, xp.sin(t) + xp.cos(t) * tl, 2 * (sh * sh))


def _rv_to_matrix_block(xp, x, y, z):
    # per component, each form only where it is taken (core.branches): the series, the half-turn
    # form, Rodrigues; each element's operations as they were
    t2 = (x * x + y * y) + z * z  # lastdot(r, r)
    small = t2 < _threshold(xp, t2.dtype)
    entries = branches(xp, [small], [(partial(_rv_series_matrix, xp), (x, y, z, t2, small)),
                                     (partial(_rv_closed_matrix, xp), (x, y, z, ~small))])
    return (Entries(entries, (3, 3)),)


def _rv_to_matrix_core(xp, r):
    (R,) = blockwise(xp, partial(_rv_to_matrix_block, xp), r[..., 0], r[..., 1], r[..., 2])
    return R


@implements("rotvec.to_matrix")
def rotvec_to_matrix(r):
    """R(r) = I + sin t K + (1 - cos t) K^2 about a = r/|r| (t = |r|, any length); series near 0;
    within pi/2 of a half-turn the homogeneous quaternion form on the exact scaled r."""
    xp, (ra,) = asarrays(r=r)
    need_shape("r", ra, (3,))
    R = run_core(xp, _rv_to_matrix_core, ra)
    return reject_each(xp, R, finite_checks(xp, [("r", r, ra, 1)]))


def _rv_series_quat(xp, x, y, z, t2, small):
    t2 = guard(xp, small, t2, 0)
    f = 0.5 - t2 / 48 + t2 * t2 / 3840  # sin(t/2) / t
    return 1 - t2 / 8 + t2 * t2 / 384, f * x, f * y, f * z  # cos(t/2), f r


# Where every nonzero |r_i| is within [2^-k, 2^k], the scaled and the unscaled r's squares and their
# sums are normal numbers (at least 2^-4k) and finite: the closed form's operations (squares, sum,
# sqrt, quotients, |s| 2^E) then give the same bits on either (core.to_binade_parts).
_QUAT_EQUIVARIANT = {np.dtype(np.float64): 200, np.dtype(np.float32): 30}


def _rv_closed_quat(xp, x, y, z, use):
    # r scaled exactly to max |r_i| in [1, 2), a = s / |s|, t = |s| 2^E
    (sx, sy, sz), inv = to_binade_parts(xp, [x, y, z], _QUAT_EQUIVARIANT)
    ns = xp.sqrt(guard(xp, use, (sx * sx + sy * sy) + sz * sz))
    h = (ns * inv) * 0.5
    sh = xp.sin(h)
    return xp.cos(h), sh * (sx / ns), sh * (sy / ns), sh * (sz / ns)


def _rv_to_quat_block(xp, x, y, z):
    # per component (no (..., 3) x (..., 1) broadcasts), the closed form only where the series is not
    # taken (core.branches); each element's operations as they were
    t2 = (x * x + y * y) + z * z  # lastdot(r, r)
    small = t2 < _threshold(xp, t2.dtype)
    q = branches(xp, [small], [(partial(_rv_series_quat, xp), (x, y, z, t2, small)),
                               (partial(_rv_closed_quat, xp), (x, y, z, ~small))])
    return (Entries(q, (4,)),)


def _rv_to_quat_core(xp, r):
    # few temporaries a block: larger blocks (fewer calls)
    (q,) = blockwise(xp, partial(_rv_to_quat_block, xp), r[..., 0], r[..., 1], r[..., 2], block=1 << 16)
    return q


@implements("rotvec.to_quat")
def rotvec_to_quat(r):
    """[cos(t/2), sin(t/2)/t r], t = |r| (any length); the series of sin(t/2)/t near 0 (never 0/0)."""
    xp, (ra,) = asarrays(r=r)
    need_shape("r", ra, (3,))
    q = run_core(xp, _rv_to_quat_core, ra)
    return reject_each(xp, q, finite_checks(xp, [("r", r, ra, 1)]))


def _canonical(xp, q):
    """q or -q, whichever has w >= 0 (at w = 0, q as it is)."""
    return xp.where((q[..., 0] < 0)[..., None], -q, q)


def _rv_from_quat(xp, q):
    q = _canonical(xp, q)
    w, v = q[..., 0], q[..., 1:]
    vv = lastdot(xp, v, v)
    small = vv < _threshold(xp, q.dtype) * (w * w)
    ws = xp.where(small, w, xp.ones_like(w))
    x = xp.where(small, vv / (ws * ws), xp.zeros_like(vv))
    series = (2 / ws * (1 - x / 3 + x * x / 5))[..., None] * v  # 2 atan2(n, w) / n
    s, inv = to_binade(xp, v)
    ss = lastdot(xp, s, s)
    ns = _safe_sqrt(xp, ss, ~small)
    theta = 2 * xp.atan2(ns * inv, w)
    big = theta[..., None] * (s / ns[..., None])
    return xp.where(small[..., None], series, big)


def _rv_from_quat_core(xp, q):
    return _rv_from_quat(xp, q), unit_bad(xp, q, SQ.QUAT_UNIT_CHECK), has_inf(xp, q, 1)


@implements("rotvec.from_quat")
def rotvec_from_quat(q):
    """r = 2 atan2(|v|, w) v / |v| of the unit q (checked) taken with w >= 0; the series of
    atan2(n, w)/n near the identity (never 0/0), v scaled before its norm."""
    xp, (q,) = asarrays(q=q)
    need_shape("q", q, (4,))
    r, bad, iq = run_core(xp, _rv_from_quat_core, q)
    return reject_each(xp, r, [(iq, "q", FINITE_RULE), (bad, "q", unit_rule("q"))])


def _aa_of_quat(xp, q):
    q = _canonical(xp, q)
    w, v = q[..., 0], q[..., 1:]
    s, inv = to_binade(xp, v)
    ss = lastdot(xp, s, s)
    pos = ss > 0
    ns = _safe_sqrt(xp, ss, pos)
    theta = 2 * xp.atan2(xp.where(pos, ns, xp.zeros_like(ns)) * inv, w)
    ex = xp.broadcast_to(xp.asarray([1.0, 0.0, 0.0], dtype=q.dtype), tuple(v.shape))
    a = xp.where(pos[..., None], s / ns[..., None], ex)
    a = xp.where(xp.isnan(ss)[..., None], s, a)  # NaN in v: NaN out (not e_x)
    return xp.concat([theta[..., None], a], axis=-1)


def _q_to_aa_core(xp, q):
    return _aa_of_quat(xp, q), unit_bad(xp, q, SQ.QUAT_UNIT_CHECK), has_inf(xp, q, 1)


@implements("quat.to_axis_angle")
def quat_to_axis_angle(q):
    """[theta, a] of a unit q (checked): theta = 2 atan2(|v|, |w|) in [0, pi], a = sign(w) v / |v|
    (e_x for v = 0)."""
    xp, (q,) = asarrays(q=q)
    need_shape("q", q, (4,))
    out, bad, iq = run_core(xp, _q_to_aa_core, q)
    return reject_each(xp, out, [(iq, "q", FINITE_RULE), (bad, "q", unit_rule("q"))])


def aa_from_matrix_core(xp, R):
    q, bad, iR = from_matrix_core(xp, R)
    return _aa_of_quat(xp, q), bad, iR


@implements("axis_angle.from_matrix")
def axis_angle_from_matrix(R):
    """[theta, a] of a rotation matrix (checked: orthonormal within ORTHO_TOL u, det +1), theta in
    [0, pi], via quat.from_matrix (Newton-Schulz step, Shepperd's branch): accurate at 0 and pi."""
    xp, (R,) = asarrays(R=R)
    need_shape("R", R, (3, 3))
    out, bad, iR = run_core(xp, aa_from_matrix_core, R)
    return reject_each(xp, out, [(iR, "R", FINITE_RULE), (bad, "R", SQ.ROTATION_RULE)])


def _rv_near_identity(xp, R):
    """(r, use): r of R where the angle is below about 2 u^(1/4) (``use``), nearly correctly rounded.

    There q = N / (2 sqrt m) is Shepperd's w-branch, N = [m, R21 - R12, R02 - R20, R10 - R01] of the
    Newton-Schulz step P = R - C, C = R (R^T R - I) / 2, and r = N_v (2/m)(1 - x/3 + x^2/5), x =
    |N_v|^2 / m^2 (homogeneous in N: no sqrt m). quat.from_matrix's route rounds P entry by entry (the
    symmetric parts of C, far larger than an ulp of the skew part it leaves), then q, 2/w and the
    series: 2 to 3 ulps, where R21 - R12 alone is within one. Here R^T R - I comes from exact
    products (in plain floats it is rounding noise of the size of an ulp of R21), the skew numerators
    (R21 - R12) - (C21 - C12) are double length (the symmetric parts cancel before any rounding), and
    r_i = N_i / 2 + N_i d with d = 2/m (1 - x/3 + x^2/5) - 1/2 = (4 - m) / (2m) - (2/m)(x/3 - x^2/5)
    small: one rounding at the end."""
    R = xp.where(xp.isinf(R), xp.zeros_like(R), R)  # inf is rejected: keep inf - inf out of the splits (NaN stays)
    D = [[None] * 3 for _ in range(3)]
    for i in range(3):
        for j in range(i, 3):
            hi, lo = two_product(xp, R[..., 0, i], R[..., 0, j])
            for k in (1, 2):
                q, e = two_product(xp, R[..., k, i], R[..., k, j])
                hi, f = two_sum(xp, hi, q)
                lo = lo + (f + e)
            D[i][j] = D[j][i] = ((hi - 1) if i == j else hi) + lo  # hi - 1 exact (Sterbenz) near I
    C = [[0.5 * ((R[..., i, 0] * D[0][j] + R[..., i, 1] * D[1][j]) + R[..., i, 2] * D[2][j]) for j in range(3)]
         for i in range(3)]

    def skew(i, j):  # (R_ij - R_ji) - (C_ij - C_ji) as hi + lo
        hi, lo = two_sum(xp, R[..., i, j], -R[..., j, i])
        return _fast_two_sum(xp, hi, lo - (C[i][j] - C[j][i]))

    N = [skew(2, 1), skew(0, 2), skew(1, 0)]
    e4 = ((1 - R[..., 0, 0]) + C[0][0]) + ((1 - R[..., 1, 1]) + C[1][1]) + ((1 - R[..., 2, 2]) + C[2][2])  # 4 - m
    m = 4 - e4
    vv = (N[0][0] * N[0][0] + N[1][0] * N[1][0]) + N[2][0] * N[2][0]
    use = (m > 2) & (vv < _threshold(xp, R.dtype) * (m * m))
    ms = xp.where(use, m, xp.ones_like(m))
    x = xp.where(use, vv / (ms * ms), xp.zeros_like(vv))
    d = e4 / (2 * ms) - (2 / ms) * (x / 3 - x * x / 5)
    return xp.stack([hi * 0.5 + (lo * 0.5 + hi * d) for hi, lo in N], axis=-1), use


def rv_from_matrix_core(xp, R):
    q, bad, iR = from_matrix_core(xp, R)
    near, use = _rv_near_identity(xp, R)
    return xp.where(use[..., None], near, _rv_from_quat(xp, q)), bad, iR


@implements("rotvec.from_matrix")
def rotvec_from_matrix(R):
    """r = theta a of a rotation matrix (checked), theta in [0, pi]; at pi either sign."""
    xp, (R,) = asarrays(R=R)
    need_shape("R", R, (3, 3))
    out, bad, iR = run_core(xp, rv_from_matrix_core, R)
    return reject_each(xp, out, [(iR, "R", FINITE_RULE), (bad, "R", SQ.ROTATION_RULE)])


# --- interpolation --------------------------------------------------------------------------------

def cross_accurate(xp, a, b):
    """a x b with each component a_j b_k - a_k b_j from exact products: within 2u |c_i| plus u^2 of the
    products, so the direction of a x b stays right where it is tiny (nearly (anti)parallel a, b),
    where the plain cross product is rounding noise (u |a||b| absolute)."""
    out = []
    for i, j, k in ((0, 1, 2), (1, 2, 0), (2, 0, 1)):
        p1, e1 = two_product(xp, a[..., j], b[..., k])
        p2, e2 = two_product(xp, a[..., k], b[..., j])
        out.append((p1 - p2) + (e1 - e2))
    return xp.stack(out, axis=-1)


def _plane(xp, a1, a2):
    """(phi, B, d): phi = atan2(|a1 x a2|, a1 . a2), B = a1 x a2 / |a1 x a2| (the defined perpendicular
    of a1 where a1 x a2 = 0), d = a1 . a2."""
    c = cross_accurate(xp, a1, a2)
    # c scaled exactly before its norm: near antiparallel (or parallel) c . c underflows (|c| ~ 1e-23 in
    # float32) and a subnormal c . c has too few digits for a unit B. c's absolute error is a few eta where
    # partial products underflow (Dekker's error terms of subnormal products are not exact), so a c below
    # the smallest normal has no direction: a1, a2 are (anti)parallel to far below u there, and B is the
    # defined perpendicular (as for c = 0)
    sc, inv = to_binade(xp, c)
    cc = lastdot(xp, sc, sc)
    ac = xp.abs(c)
    pos = xp.maximum(xp.maximum(ac[..., 0], ac[..., 1]), ac[..., 2]) >= float(np.finfo(_np_dtype(c)).tiny)
    ns = _safe_sqrt(xp, cc, pos)
    d = lastdot(xp, a1, a2)
    phi = xp.atan2(xp.where(pos, ns * inv, xp.zeros_like(ns)), d)
    B = xp.where(pos[..., None], sc / ns[..., None], defined_perpendicular(xp, a1))
    B = xp.where(xp.isnan(cc)[..., None], c, B)
    return phi, B, d


def _np_dtype(x):
    return np.float64 if "64" in str(x.dtype) else np.float32


def _sinc(xp, x):
    """sin x / x, the series 1 - x^2/6 + x^4/120 below x^2 = sqrt(u) (no 0/0, smooth at 0)."""
    x2 = x * x
    small = x2 < _threshold(xp, x.dtype)
    xs = xp.where(small, xp.ones_like(x), x)
    return xp.where(small, 1 - x2 / 6 + x2 * x2 / 120, xp.sin(xs) / xs)


def _interpolate_core(xp, a1, theta1, a2, theta2, k):
    batch = _batch(xp, (a1, 1), (theta1, 0), (a2, 1), (theta2, 0), (k, 0))
    a1b, a2b = xp.broadcast_to(a1, batch + (3,)), xp.broadcast_to(a2, batch + (3,))
    phi, B, d = _plane(xp, a1b, a2b)
    w = plain_cross(xp, B, a1b)
    kb = xp.broadcast_to(k, batch)
    kp = kb * phi
    # phi <= pi/2 (d >= 0): the slerp weights sin((1 - k) phi) / sin phi = (1 - k) s1 and sin(k phi) / sin phi
    # = k s2 on a1, a2, s1 = sinc((1 - k) phi) / sinc phi, s2 = sinc(k phi) / sinc phi: smooth at phi = 0, so
    # the gradient at a1 = a2 is right (the rotation form takes its axis from B, undefined there). Written
    # a1 + k s2 (a2 - a1) + m a1, m = (1 - k)(s1 - 1) + k (s2 - 1) (= the weights' sum - 1 exactly, the 1 - k
    # + k - 1 = 0 taken out): exactly a1 for parallel axes (s1 = s2 = 1) and at k = 0. d < 0: cos(k phi) a1
    # + sin(k phi) (B x a1), which needs no division by sin phi ~ 0.
    sp = _sinc(xp, phi)
    j = 1 - kb
    s1 = _sinc(xp, j * phi) / sp
    s2 = _sinc(xp, kp) / sp
    m = j * (s1 - 1) + kb * (s2 - 1)
    # a2 taken at a1's length, |a1| / |a2| a2 (1 to within a few u for checked axes): the function is then the
    # spec's for any lengths (A_k linear in a1, only a2's direction read), and so is its gradient off the sphere
    n2 = lastdot(xp, a2b, a2b)
    rho = xp.sqrt(lastdot(xp, a1b, a1b) / xp.where(n2 > 0, n2, xp.ones_like(n2)))
    a2r = rho[..., None] * a2b
    slerp = a1b + (kb * s2)[..., None] * (a2r - a1b) + m[..., None] * a1b
    rot = xp.cos(kp)[..., None] * a1b + xp.sin(kp)[..., None] * w
    A = xp.where((d >= 0)[..., None], slerp, rot)
    tk = xp.broadcast_to((1 - k) * theta1 + k * theta2, batch)
    out = xp.concat([tk[..., None], A], axis=-1)
    tol = unit_check_tolerance()
    kbad = (k < 0) | (k > 1)
    return (out, unit_bad(xp, a1, tol), unit_bad(xp, a2, tol), kbad,
            has_inf(xp, a1, 1), has_inf(xp, theta1, 0), has_inf(xp, a2, 1), has_inf(xp, theta2, 0), has_inf(xp, k, 0))


@implements("axis_angle.interpolate")
def axis_angle_interpolate(a1, theta1, a2, theta2, k):
    """[theta_k, A_k]: A_k = R_B(k phi) a1 = cos(k phi) a1 + sin(k phi) (B x a1) about the unit B = a1 x a2
    / |a1 x a2|, phi = atan2(|a1 x a2|, a1 . a2) (for a1 . a2 >= 0 the same point as the slerp
    (sin((1 - k) phi) a1 + sin(k phi) a2) / sin phi, smooth at a1 = a2); theta_k = (1 - k) theta1 + k theta2.
    Unit axes and k in [0, 1] checked; parallel axes give a1; antiparallel ones the spec's defined
    perpendicular B."""
    xp, (a1, theta1, a2, theta2, k) = asarrays(a1=a1, theta1=theta1, a2=a2, theta2=theta2, k=k)
    need_shape("a1", a1, (3,))
    need_shape("a2", a2, (3,))
    out, b1, b2, bk, i1, it1, i2, it2, ik = run_core(xp, _interpolate_core, a1, theta1, a2, theta2, k)
    return reject_each(xp, out, [(i1, "a1", FINITE_RULE), (it1, "theta1", FINITE_RULE), (i2, "a2", FINITE_RULE),
                                 (it2, "theta2", FINITE_RULE), (ik, "k", FINITE_RULE), (b1, "a1", unit_rule("a1")),
                                 (b2, "a2", unit_rule("a2")), (bk, "k", S.K_RULE)])


# --- rotation.align -------------------------------------------------------------------------------

def _align_core(xp, a, b):
    batch = _batch(xp, (a, 1), (b, 1))
    a, b = xp.broadcast_to(a, batch + (3,)), xp.broadcast_to(b, batch + (3,))
    sa, _ = to_binade(xp, a)
    sb, _ = to_binade(xp, b)
    phi, B, d = _plane(xp, sa, sb)
    h = xp.sin(phi * 0.5)
    rot = _rodrigues(xp, B, xp.sin(phi), 2 * (h * h))
    # a . b >= 0: I + [c]_x + [c]_x^2 / (1 + d) with c = a^ x b^, d = a^ . b^ (1 + d >= 1, accurate; smooth
    # at a = b, where the atan2 form's axis is undefined and its gradient would vanish). d < 0 keeps the
    # atan2 / Rodrigues form (1 + d ~ 0 near antiparallel). The unselected branch sees only safe values.
    pos = d >= 0
    ua = sa / xp.sqrt(lastdot(xp, sa, sa))[..., None]
    ub = sb / xp.sqrt(lastdot(xp, sb, sb))[..., None]
    ch = cross_accurate(xp, ua, ub)
    den = xp.where(pos, 1 + lastdot(xp, ua, ub), xp.ones_like(d))
    near = _rodrigues(xp, ch, xp.ones_like(d), 1 / den)
    R = xp.where(pos[..., None, None], near, rot)
    za = xp.all(a == 0, axis=-1)
    zb = xp.all(b == 0, axis=-1)
    return R, za, zb, has_inf(xp, a, 1), has_inf(xp, b, 1)


@implements("rotation.align")
def rotation_align(a, b):
    """The smallest rotation taking a/|a| to b/|b|: I + [c]_x + [c]_x^2 / (1 + d) (c = a^ x b^, d = a^ . b^)
    for d >= 0, else Rodrigues about a x b / |a x b| by atan2(|a x b|, a . b) (a, b scaled exactly first); I
    for parallel, the half-turn about the defined perpendicular for antiparallel directions. Zero a or b
    raises naming it."""
    xp, (a, b) = asarrays(a=a, b=b)
    need_shape("a", a, (3,))
    need_shape("b", b, (3,))
    R, za, zb, ia, ib = run_core(xp, _align_core, a, b)
    return reject_each(xp, R, [(za, "a", S.NONZERO_RULE), (zb, "b", S.NONZERO_RULE), (ia, "a", FINITE_RULE),
                               (ib, "b", FINITE_RULE)])
