"""Chapter 9: slerp along the shorter arc, cubic Bezier curves (the seed's matrix form, De Casteljau,
the derivative), Shoemake's Bisect and Double, the automatic interior control points, and the
spherical Bezier curve by repeated slerp. Batched over leading dimensions: quaternions (..., 4),
control points (..., 4, 3), the parameter u (...).

Quaternion inputs are checked unit (spec.quaternions.QUAT_UNIT_CHECK), never normalised; u must lie
in [0, 1]. Each function's arithmetic is one "core" returning (answer, bad masks); the masks raise or
give NaN afterwards (core.reject), as in impl.quaternions."""
from __future__ import annotations

from cgconform.spec import interpolation as S
from cgconform.spec.planes import unit_rule
from cgconform.spec.quaternions import QUAT_UNIT_CHECK
from cgconform.spec.transforms import FINITE_RULE

from .core import asarrays, implements, is_traced, lastdot, need_shape, to_binade
from .quaternions import has_inf, reject_each, unit_bad


def _checked(xp, out, checks):
    """quaternions.reject_each, with one device sync in the common case: eagerly, the masks are first
    reduced together and looked at one by one (raising for the first broken rule) only if any is set
    (eager jax pays per operation and per sync); under tracing every mask gives NaN as before."""
    if is_traced(out) or any(is_traced(m) for m, _, _ in checks):
        return reject_each(xp, out, checks)
    flag = None
    for m, _, _ in checks:
        f = xp.any(m)
        flag = f if flag is None else flag | f
    if flag is None or not bool(flag):
        return out
    return reject_each(xp, out, checks)

__all__ = ["slerp", "bezier_cubic", "bezier_de_casteljau", "bezier_derivative", "bisect", "double",
           "bezier_controls", "sph_bezier"]

# sin(x)/x = sum (-1)^k x^2k / (2k+1)!, to x^14: below |x| = 1/2 the first omitted term, x^16 / 17!,
# is under 2^-100; the series keeps sinc and its derivatives smooth (and finite) at and near 0
_SINC = (1.0, -1.0 / 6, 1.0 / 120, -1.0 / 5040, 1.0 / 362880, -1.0 / 39916800, 1.0 / 6227020800,
         -1.0 / 1307674368000)
_SERIES_BELOW = 0.5


def _sinc(xp, x):
    """sin(x) / x for x >= 0: the even series below 1/2 (exact limit 1 at 0, smooth gradient), the
    quotient above (where it is accurate and its derivative is free of cancellation)."""
    small = x < _SERIES_BELOW
    t = x * x
    p = xp.zeros_like(x) + _SINC[-1]
    for c in reversed(_SINC[:-1]):
        p = p * t + c
    xs = xp.where(small, xp.ones_like(x), x)
    return xp.where(small, p, xp.sin(xs) / xs)


def _safe_norm(xp, v):
    """|v| over the last axis, with a zero (not NaN) gradient at v = 0; NaN stays NaN."""
    s = lastdot(xp, v, v)
    pos = s > 0
    return xp.where(pos, xp.sqrt(xp.where(pos, s, xp.ones_like(s))), s * 0)


def slerp_unchecked(xp, q1, q2, u):
    """The shorter-arc slerp, unchecked: q2 negated where q1 . q2 < 0 (0 keeps it), theta = 2 atan2(
    |q1 - q2'|, |q1 + q2'|), weights a sinc(a theta) / sinc(theta) with a = 1 - u and u. u broadcasts
    against the quaternions' batch. The two norms and the three sincs are each one stacked call
    (elementwise the same arithmetic; a third of the operations, which eager jax pays per call)."""
    d = lastdot(xp, q1, q2)
    q2 = xp.where((d < 0)[..., None], -q2, q2)
    q1, q2 = xp.broadcast_arrays(q1, q2)
    n = _safe_norm(xp, xp.stack([q1 - q2, q1 + q2], axis=0))
    theta = 2 * xp.atan2(n[0], n[1])
    a = 1 - u
    args = xp.broadcast_arrays(theta, a * theta, u * theta)
    s = _sinc(xp, xp.stack(args, axis=0))
    A = a * s[1] / s[0]
    B = u * s[2] / s[0]
    return A[..., None] * q1 + B[..., None] * q2


def _u_bad(xp, u):
    return (u < 0) | (u > 1)


def _unit_checks(xp, named):
    checks = []
    for name, q in named:
        checks.append((unit_bad(xp, q, QUAT_UNIT_CHECK), name, unit_rule(name)))
    for name, q in named:
        checks.append((has_inf(xp, q, 1), name, FINITE_RULE))
    return checks


@implements("quat.slerp")
def slerp(q1, q2, u):
    """slerp(q1, q2, u) along the shorter arc, for unit q1, q2 (checked) and u in [0, 1]; u = 0 and u = 1
    give q1 and q2' exactly."""
    xp, (q1, q2, u) = asarrays(q1=q1, q2=q2, u=u)
    need_shape("q1", q1, (4,))
    need_shape("q2", q2, (4,))
    need_shape("u", u, ())
    out = slerp_unchecked(xp, q1, q2, u)
    return _checked(xp, out, _unit_checks(xp, [("q1", q1), ("q2", q2)])
                    + [(_u_bad(xp, u), "u", S.U_RULE), (has_inf(xp, u, 0), "u", FINITE_RULE)])


# --- Euclidean Bezier ---------------------------------------------------------------------------------

def _rows(P):
    return P[..., 0, :], P[..., 1, :], P[..., 2, :], P[..., 3, :]


def _lerp(a, b, u, v):
    return v * a + u * b


def _point_checks(xp, points, u):
    return [(_u_bad(xp, u), "u", S.U_RULE), (has_inf(xp, points, 2), "points", FINITE_RULE),
            (has_inf(xp, u, 0), "u", FINITE_RULE)]


def _points_u(points, u):
    xp, (points, u) = asarrays(points=points, u=u)
    need_shape("points", points, (4, 3))
    need_shape("u", u, ())
    return xp, points, u


@implements("bezier.cubic")
def bezier_cubic(points, u):
    """P(u) = [u^3 u^2 u 1] M [p0 p1 p2 p3]^T, evaluated as the same polynomial in the Bernstein form
    sum_j B_j(u) p_j: the matrix form's monomial coefficients M p cancel (up to 8 max|p| for an answer
    in the points' hull), losing the small points beside large ones; the weights are all >= 0. Exactly
    p0 at u = 0 and p3 at u = 1."""
    xp, points, u = _points_u(points, u)
    p0, p1, p2, p3 = _rows(points)
    w = u[..., None]
    v = 1 - w
    out = ((v * v * v * p0 + 3 * w * v * v * p1) + 3 * w * w * v * p2) + w * w * w * p3
    return _checked(xp, out, _point_checks(xp, points, u))


@implements("bezier.de_casteljau")
def bezier_de_casteljau(points, u):
    """Three levels of (1 - u) a + u b over the control points."""
    xp, points, u = _points_u(points, u)
    w, v = u[..., None], (1 - u)[..., None]
    p = list(_rows(points))
    while len(p) > 1:
        p = [_lerp(p[j], p[j + 1], w, v) for j in range(len(p) - 1)]
    return _checked(xp, p[0], _point_checks(xp, points, u))


@implements("bezier.derivative")
def bezier_derivative(points, u):
    """P'(u): the differences d_j = 3 (p_{j+1} - p_j), then two levels of lerp (the quadratic curve)."""
    xp, points, u = _points_u(points, u)
    w, v = u[..., None], (1 - u)[..., None]
    p = list(_rows(points))
    d = [3 * (p[j + 1] - p[j]) for j in range(3)]
    while len(d) > 1:
        d = [_lerp(d[j], d[j + 1], w, v) for j in range(len(d) - 1)]
    return _checked(xp, d[0], _point_checks(xp, points, u))


# --- Bisect, Double, the control points ------------------------------------------------------------------

def _bisect(xp, p, q):
    """(p + q) / |p + q|, p + q scaled exactly to max |s_i| in [1, 2) first; also the mask p + q = 0."""
    s = p + q
    zero = xp.all(s == 0, axis=-1)
    scaled, _ = to_binade(xp, s)
    n = _safe_norm(xp, scaled)
    n = xp.where(n > 0, n, xp.asarray(float("nan"), dtype=n.dtype))
    return scaled / n[..., None], zero


def _double(xp, p, q):
    return (2 * lastdot(xp, p, q))[..., None] * q - p


@implements("quat.bisect")
def bisect(p, q):
    """Bisect(p, q) = (p + q) / |p + q| for unit p, q (checked); q = -p raises, naming q."""
    xp, (p, q) = asarrays(p=p, q=q)
    need_shape("p", p, (4,))
    need_shape("q", q, (4,))
    out, zero = _bisect(xp, p, q)
    checks = _unit_checks(xp, [("p", p), ("q", q)])
    return _checked(xp, out, checks[:2] + [(zero & ~xp.any(xp.isnan(p) | xp.isnan(q), axis=-1), "q",
                                            S.ANTIPODAL_RULE)] + checks[2:])


@implements("quat.double")
def double(p, q):
    """Double(p, q) = 2 (p . q) q - p for unit p, q (checked): p reflected through q."""
    xp, (p, q) = asarrays(p=p, q=q)
    need_shape("p", p, (4,))
    need_shape("q", q, (4,))
    return _checked(xp, _double(xp, p, q), _unit_checks(xp, [("p", p), ("q", q)]))


@implements("quat.bezier_controls")
def bezier_controls(q_prev, q, q_next):
    """[a_n, b_n], shape (..., 2, 4): abar = Bisect(Double(q_prev, q), q_next), bbar = Double(abar, q), both
    drawn back to a third of their arcs from q (a_n = slerp(q, abar, 1/3), b_n = slerp(q, bbar, 1/3)):
    at full length the curve stops at every segment's midpoint (spec erratum seed-controls-one-third)."""
    xp, (q_prev, q, q_next) = asarrays(q_prev=q_prev, q=q, q_next=q_next)
    for name, x in (("q_prev", q_prev), ("q", q), ("q_next", q_next)):
        need_shape(name, x, (4,))
    a, zero = _bisect(xp, _double(xp, q_prev, q), q_next)
    b = _double(xp, a, q)
    # both 1/3 slerps from q as one stacked call
    qq = xp.stack(xp.broadcast_arrays(q, q), axis=-2)
    third = xp.asarray(1.0 / 3.0, dtype=qq.dtype)
    out = slerp_unchecked(xp, qq, xp.stack(xp.broadcast_arrays(a, b), axis=-2), third)
    checks = _unit_checks(xp, [("q_prev", q_prev), ("q", q), ("q_next", q_next)])
    nan = xp.any(xp.isnan(q_prev) | xp.isnan(q) | xp.isnan(q_next), axis=-1)
    return _checked(xp, out, checks[:3] + [(zero & ~nan, "q_next", S.CONTROL_RULE)] + checks[3:])


@implements("quat.bezier")
def sph_bezier(q0, a, b, q1, u):
    """De Casteljau on the sphere: three levels of shorter-arc slerp at u over q0, a, b, q1."""
    xp, (q0, a, b, q1, u) = asarrays(q0=q0, a=a, b=b, q1=q1, u=u)
    for name, x in (("q0", q0), ("a", a), ("b", b), ("q1", q1)):
        need_shape(name, x, (4,))
    need_shape("u", u, ())
    # each level's slerps as one call on stacked quaternions (..., k, 4), u broadcast over k
    P = xp.stack(xp.broadcast_arrays(q0, a, b, q1), axis=-2)
    w = u[..., None]
    R = P
    while R.shape[-2] > 1:
        R = slerp_unchecked(xp, R[..., :-1, :], R[..., 1:, :], w)
    out = R[..., 0, :]
    names = ("q0", "a", "b", "q1")
    if not (is_traced(out) or is_traced(P)):
        # the four unit checks as one on the stack; the named checks run only if something is wrong
        quick = (xp.any(unit_bad(xp, P, QUAT_UNIT_CHECK)) | xp.any(xp.isinf(P)) | xp.any(_u_bad(xp, u))
                 | xp.any(xp.isinf(u)))
        if not bool(quick):
            return out
    checks = _unit_checks(xp, list(zip(names, (q0, a, b, q1))))
    return reject_each(xp, out, checks[:4] + [(_u_bad(xp, u), "u", S.U_RULE)] + checks[4:]
                       + [(has_inf(xp, u, 0), "u", FINITE_RULE)])
