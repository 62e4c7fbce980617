"""Chapter 2: the Euclidean space. Dot and cross products, norm, distance, normalisation, the
angle between vectors, perpendicularity, projections.

Norms and angles scale each vector by its largest component first, so that tiny and huge
vectors neither underflow nor overflow where the answer is representable."""
from __future__ import annotations

from cgconform.spec.errors import DomainError

from .core import asarrays, implements, is_traced, lastdot, need_shape, reject, to_binade, unit_roundoff

__all__ = ["dot", "cross", "norm", "distance", "normalize", "angle", "perpendicular",
           "vector_projection", "scalar_projection"]


@implements("euclid.dot")
def dot(P, Q):
    """P . Q = Px Qx + Py Qy + Pz Qz."""
    xp, (P, Q) = asarrays(P=P, Q=Q)
    need_shape("P", P, (3,))
    need_shape("Q", Q, (3,))
    return lastdot(xp, P, Q)


def _cross(xp, P, Q):
    px, py, pz = P[..., 0], P[..., 1], P[..., 2]
    qx, qy, qz = Q[..., 0], Q[..., 1], Q[..., 2]
    return xp.stack([py * qz - pz * qy, pz * qx - px * qz, px * qy - py * qx], axis=-1)


@implements("euclid.cross")
def cross(P, Q):
    """P x Q = (Py Qz - Pz Qy, -(Px Qz - Pz Qx), Px Qy - Py Qx)."""
    xp, (P, Q) = asarrays(P=P, Q=Q)
    need_shape("P", P, (3,))
    need_shape("Q", Q, (3,))
    return _cross(xp, P, Q)


def _scaled(xp, P):
    """(P * 2^-E, 2^E) with max |P_i| 2^-E in [1, 2) (core.to_binade): the squares can neither
    overflow nor lose anything that matters, and directions keep every representable component."""
    return to_binade(xp, P)


def _sqrt_sumsq(xp, s):
    """sqrt(sum s^2) with a gradient that stays finite at 0."""
    ss = lastdot(xp, s, s)
    pos = ss > 0
    # ss * 0 keeps a NaN a NaN (and 0 a 0) without sqrt's infinite slope at 0
    return xp.where(pos, xp.sqrt(xp.where(pos, ss, xp.ones_like(ss))), ss * 0)


def _norm(xp, P):
    s, inv = _scaled(xp, P)
    return _sqrt_sumsq(xp, s) * inv


@implements("euclid.norm")
def norm(P):
    """|P| = sqrt(P . P), without overflow or underflow in the squares."""
    xp, (P,) = asarrays(P=P)
    need_shape("P", P, (3,))
    return _norm(xp, P)


@implements("euclid.distance")
def distance(A, B):
    """|A, B| = |B - A|."""
    xp, (A, B) = asarrays(A=A, B=B)
    need_shape("A", A, (3,))
    need_shape("B", B, (3,))
    return _norm(xp, B - A)


def _unit(xp, P, name):
    s, _ = _scaled(xp, P)
    n = _sqrt_sumsq(xp, s)
    safe = xp.where(n == 0, xp.ones_like(n), n)  # NaN stays NaN
    return reject(xp, n == 0, s / safe[..., None], name, "must be a nonzero vector (the zero vector has no direction)")


@implements("euclid.normalize")
def normalize(P):
    """P' = P / |P|; the zero vector is an error."""
    xp, (P,) = asarrays(P=P)
    need_shape("P", P, (3,))
    return _unit(xp, P, "P")


@implements("euclid.angle")
def angle(P, Q):
    """The angle in [0, pi] between P and Q, as atan2(|P x Q|, P . Q) of the scaled vectors:
    accurate for nearly parallel and antiparallel pairs, where acos(P' . Q') is not."""
    xp, (P, Q) = asarrays(P=P, Q=Q)
    need_shape("P", P, (3,))
    need_shape("Q", Q, (3,))
    p, _ = _scaled(xp, P)
    q, _ = _scaled(xp, Q)
    c = _cross(xp, p, q)
    result = xp.atan2(_norm(xp, c), lastdot(xp, p, q))
    rule = "must be a nonzero vector (no angle with the zero vector)"
    result = reject(xp, xp.all(P == 0, axis=-1), result, "P", rule)
    return reject(xp, xp.all(Q == 0, axis=-1), result, "Q", rule)


PERPENDICULAR_TOL = 6  # units of u * sum|P_i Q_i| (spec: euclid.perpendicular)


@implements("euclid.perpendicular")
def perpendicular(P, Q):
    """Is P . Q = 0? Float-aware: true when |P . Q| is within the dot product's rounding error
    (PERPENDICULAR_TOL (u sum|P_i Q_i| + tiny), on P and Q rescaled exactly to max component in
    [1, 2)), so exactly perpendicular inputs always answer True."""
    xp, (P, Q) = asarrays(P=P, Q=Q)
    need_shape("P", P, (3,))
    need_shape("Q", Q, (3,))
    for name, v in (("P", P), ("Q", Q)):  # a yes/no answer has no NaN to give
        if not is_traced(v) and not bool(xp.all(xp.isfinite(v))):
            raise DomainError(name, "must be finite (perpendicular is a yes/no question)")
    p, _ = _scaled(xp, P)
    q, _ = _scaled(xp, Q)
    u = unit_roundoff(xp, P.dtype)
    tiny = float(xp.finfo(P.dtype).smallest_normal)  # products that underflow (or are flushed)
    return xp.abs(lastdot(xp, p, q)) <= PERPENDICULAR_TOL * (u * lastdot(xp, xp.abs(p), xp.abs(q)) + tiny)


@implements("euclid.scalar_projection")
def scalar_projection(A, B):
    """A . B / |B|: the signed length of A along B."""
    xp, (A, B) = asarrays(A=A, B=B)
    need_shape("A", A, (3,))
    need_shape("B", B, (3,))
    return lastdot(xp, A, _unit(xp, B, "B"))


@implements("euclid.vector_projection")
def vector_projection(A, B):
    """proj_B A = (A . B) B / |B|^2, computed as (A . b) b with b = B / |B|."""
    xp, (A, B) = asarrays(A=A, B=B)
    need_shape("A", A, (3,))
    need_shape("B", B, (3,))
    b = _unit(xp, B, "B")
    return lastdot(xp, A, b)[..., None] * b
