"""Chapter 3: lines and planes. The parametric plane, the normal form and membership, the
explicit line y = mx + b, convex polygons, mirroring and reflection, distances from a plane and
from a line.

Unit normals and directions are checked (spec.planes.unit_check_tolerance), never normalised.
Differences of points that overflow, although the answer does not, are taken from halves."""
from __future__ import annotations

from cgconform.spec.errors import DomainError
from cgconform.spec.planes import contains_tolerance, convex_tolerance, unit_check_tolerance, unit_rule

from .core import (asarrays, deferring, implements, is_traced, lastdot, need_shape, refuse, reject, to_binade,
                   unit_roundoff)
from .euclid import cross_kernel, plain_norm

__all__ = ["plane_point", "plane_residual", "plane_contains", "line_explicit", "polygon_convex",
           "mirror_about_normal", "reflect", "plane_point_distance", "line_point_distance"]


def _unit_bad(xp, n):
    """True where n is not unit by the spec's rule (NaN is not 'bad': it propagates)."""
    u = unit_roundoff(xp, n.dtype)
    return xp.abs(lastdot(xp, n, n) - 1) > unit_check_tolerance() * u


def _need_unit(xp, n, name, result):
    return reject(xp, _unit_bad(xp, n), result, name, unit_rule(name))


def _need_finite(xp, name, x, what):
    """A yes/no answer has no NaN to give: non-finite input raises (eagerly; not under tracing)."""
    refuse(xp, ~xp.isfinite(x), name, f"must be finite ({what} is a yes/no question)")


def _predicate_reject(xp, bad, result, name, rule):
    """reject() for a boolean answer: under tracing, where there is neither an error nor a NaN
    to give, bad input answers False."""
    if not deferring() and (is_traced(bad) or is_traced(result)):
        return result & ~bad
    refuse(xp, bad, name, rule)
    return result


def _overflowed(xp, d, a, b):
    """Where a - b = d overflowed although a and b are finite."""
    return xp.isinf(d) & xp.isfinite(a) & xp.isfinite(b)


def _to_binade(xp, P):
    """P scaled exactly to max component in [1, 2) (core.to_binade). For the predicates, whose
    answers only need directions and whose underflow allowance is tiny * max|P_i| (spec.planes)."""
    return to_binade(xp, P)[0]


def _offset(xp, X, A, n):
    """(X - A) . n as a sum of terms (X_i - A_i) n_i. A term whose difference overflows is
    (X_i/2 - A_i/2)(2 n_i): halving numbers that large is exact, doubling n is, and the
    roundings are those of the plain term."""
    d = X - A
    ovf = _overflowed(xp, d, X, A)
    zero = xp.zeros_like(d)
    plain = xp.where(ovf, zero, d) * n
    halves = xp.where(ovf, 0.5 * X - 0.5 * A, zero) * (2 * n)
    return xp.sum(xp.where(ovf, halves, plain), axis=-1)


@implements("plane.parametric")
def plane_point(A, P, Q, u, v):
    """R(u, v) = A + uP + vQ."""
    xp, (A, P, Q, u, v) = asarrays(A=A, P=P, Q=Q, u=u, v=v)
    for name, x in (("A", A), ("P", P), ("Q", Q)):
        need_shape(name, x, (3,))
    return (A + u[..., None] * P) + v[..., None] * Q


@implements("plane.residual")
def plane_residual(X, A, n):
    """(X - A) . n: 0 iff X lies in the plane through A with unit normal n."""
    xp, (X, A, n) = asarrays(X=X, A=A, n=n)
    for name, x in (("X", X), ("A", A), ("n", n)):
        need_shape(name, x, (3,))
    return _need_unit(xp, n, "n", _offset(xp, X, A, n))


@implements("plane.contains")
def plane_contains(X, A, n):
    """Is X in the plane (A, n)? |(X - A) . n| within its rounding error, evaluated on X - A
    scaled by a power of two to max component in [1, 2) (spec.planes.contains_tolerance)."""
    xp, (X, A, n) = asarrays(X=X, A=A, n=n)
    for name, x in (("X", X), ("A", A), ("n", n)):
        need_shape(name, x, (3,))
        _need_finite(xp, name, x, "membership")
    d = X - A
    ovf = xp.any(_overflowed(xp, d, X, A), axis=-1, keepdims=True)
    d = xp.where(ovf, 0.5 * X - 0.5 * A, d)  # only the direction of d matters
    s = _to_binade(xp, d)
    u = unit_roundoff(xp, X.dtype)
    tiny = float(xp.finfo(X.dtype).smallest_normal)
    tol = contains_tolerance() * (u * lastdot(xp, xp.abs(s), xp.abs(n)) + tiny)
    result = xp.abs(lastdot(xp, s, n)) <= tol
    return _predicate_reject(xp, _unit_bad(xp, n), result, "n", unit_rule("n"))


VERTICAL = ("must not have the same x as P1: the line through them is vertical (x = c), which "
            "y = mx + b cannot represent; use the parametric line")


@implements("line.explicit")
def line_explicit(P1, P2):
    """(m, b) of y = mx + b through P1 = (x1, y1) and P2 = (x2, y2), x1 != x2.

    m = (y2 - y1)/(x2 - x1); b = y_k - m x_k at the point nearer the y axis, with m x_k formed so
    that an underflowing quotient is multiplied by the smaller factor (see the spec's why)."""
    xp, (P1, P2) = asarrays(P1=P1, P2=P2)
    need_shape("P1", P1, (2,))
    need_shape("P2", P2, (2,))
    x1, y1, x2, y2 = P1[..., 0], P1[..., 1], P2[..., 0], P2[..., 1]
    one = xp.ones_like(x1)
    dx, dy = x2 - x1, y2 - y1
    ovx, ovy = _overflowed(xp, dx, x2, x1), _overflowed(xp, dy, y2, y1)
    dxs = xp.where(ovx, 0.5 * x2 - 0.5 * x1, dx)  # halves where the difference overflowed
    dys = xp.where(ovy, 0.5 * y2 - 0.5 * y1, dy)
    den = xp.where(dxs == 0, one, dxs)
    q = dys / den
    f = xp.where(ovy & ~ovx, 2 * one, xp.where(ovx & ~ovy, 0.5 * one, one))
    m = q * f
    first = xp.abs(x1) <= xp.abs(x2)
    xk, yk = xp.where(first, x1, x2), xp.where(first, y1, y2)
    via_m = m * xk
    rho = xp.where(ovx, 0.5 * xk, xk) / den  # x_k / dx, no overflow: |x_k| <= |x_other|
    via_rho = (rho * dys) * xp.where(ovy, 2 * one, one)
    t = xp.where(xp.abs(xk) <= xp.abs(dy), via_m, via_rho)
    b = yk - t
    result = xp.stack([m, b], axis=-1)
    return reject(xp, dx == 0, result, "P2", VERTICAL)


@implements("polygon.convex")
def polygon_convex(V):
    """Is the polygon V (..., n, 2), n >= 3, convex? All turns one way (float-aware: within
    rounding of collinear reads as collinear), no reversal, and turning number +-1 (the edge
    direction leaves the half-plane x > 0 exactly once)."""
    xp, (V,) = asarrays(V=V)
    need_shape("V", V, (None, 2))
    if V.shape[-2] < 3:
        raise DomainError("V", f"must have at least 3 vertices, got {V.shape[-2]}")
    _need_finite(xp, "V", V, "convexity")
    W = xp.concat([V[..., 1:, :], V[..., :1, :]], axis=-2)  # the next vertex
    E = W - V
    ovf = xp.any(_overflowed(xp, E, W, V), axis=-1, keepdims=True)
    E = xp.where(ovf, 0.5 * W - 0.5 * V, E)  # a positive factor per edge keeps every turn's sign
    N = _to_binade(xp, E)  # each edge scaled by a power of two to max component in [1, 2)
    Nn = xp.concat([N[..., 1:, :], N[..., :1, :]], axis=-2)  # the next edge
    ax, ay, bx, by = N[..., 0], N[..., 1], Nn[..., 0], Nn[..., 1]
    z = ax * by - ay * bx
    u = unit_roundoff(xp, V.dtype)
    tiny = float(xp.finfo(V.dtype).smallest_normal)
    tol = convex_tolerance() * (u * (xp.abs(ax * by) + xp.abs(ay * bx)) + tiny)
    left, right = z > tol, z < -tol
    flat = ~left & ~right
    reversal = flat & (ax * bx + ay * by < 0)
    one_way = ~(xp.any(left, axis=-1) & xp.any(right, axis=-1)) & xp.any(~flat, axis=-1)
    xpos = W[..., 0] > V[..., 0]  # exact, however the edges were scaled
    xpos_next = xp.concat([xpos[..., 1:], xpos[..., :1]], axis=-1)
    leaves = xp.sum(xp.astype(xpos & ~xpos_next, xp.int32), axis=-1)
    result = one_way & ~xp.any(reversal, axis=-1) & (leaves == 1)
    repeated = xp.any((W[..., 0] == V[..., 0]) & (W[..., 1] == V[..., 1]), axis=-1)
    return _predicate_reject(xp, repeated, result, "V",
                             "consecutive vertices must be distinct (a zero-length edge has no direction)")


def _two_s(xp, v, n):
    """(n . v) * 2n, never forming 2(n . v) (it may overflow where the result does not)."""
    return lastdot(xp, n, v)[..., None] * (2 * n)


@implements("plane.mirror_about_normal")
def mirror_about_normal(v, n):
    """The seed's fast mirroring v_par - v_perp = 2(n . v) n - v: the half-turn about n (the
    mirror image about the normal line; spec erratum seed-mirror-is-half-turn)."""
    xp, (v, n) = asarrays(v=v, n=n)
    need_shape("v", v, (3,))
    need_shape("n", n, (3,))
    return _need_unit(xp, n, "n", _two_s(xp, v, n) - v)


@implements("plane.reflect")
def reflect(v, n):
    """Reflection in the plane with unit normal n: v - 2(n . v) n = v_perp - v_par."""
    xp, (v, n) = asarrays(v=v, n=n)
    need_shape("v", v, (3,))
    need_shape("n", n, (3,))
    return _need_unit(xp, n, "n", v - _two_s(xp, v, n))


@implements("plane.point_distance")
def plane_point_distance(Q, B, n):
    """Signed distance n . (Q - B) of Q from the plane (B, n): positive on n's side."""
    xp, (Q, B, n) = asarrays(Q=Q, B=B, n=n)
    for name, x in (("Q", Q), ("B", B), ("n", n)):
        need_shape(name, x, (3,))
    return _need_unit(xp, n, "n", _offset(xp, Q, B, n))


@implements("line.point_distance")
def line_point_distance(Q, B, w):
    """Distance of Q from the line (B, unit w): |v_perp| = |w x v|, v = Q - B. The cross product
    does not cancel where sqrt(|v|^2 - (w . v)^2) does (points near the line, far from B)."""
    xp, (Q, B, w) = asarrays(Q=Q, B=B, w=w)
    for name, x in (("Q", Q), ("B", B), ("w", w)):
        need_shape(name, x, (3,))
    return _need_unit(xp, w, "w", plain_norm(xp, cross_kernel(xp, w, Q - B)))
