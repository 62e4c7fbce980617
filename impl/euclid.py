"""Chapter 2: the Euclidean space. Dot and cross products, norm, distance, normalisation, the
angle between vectors, perpendicularity, projections.

Norms and angles scale each vector by its largest component first, so that tiny and huge
vectors neither underflow nor overflow where the answer is representable. euclid.norm then sums
the squares in double length (exact products, compensated sums) and corrects the square root by a
Newton step: correctly rounded but for ties within about u^2, as BLAS nrm2's 80-bit sum is."""
from __future__ import annotations


from .core import (asarrays, constant, implements, lastdot, need_shape, refuse, reject, to_binade,
                   unit_roundoff)

__all__ = ["dot", "cross", "norm", "distance", "normalize", "angle", "perpendicular",
           "vector_projection", "scalar_projection"]


@implements("euclid.dot")
def dot(P, Q):
    """P . Q = Px Qx + Py Qy + Pz Qz."""
    xp, (P, Q) = asarrays(P=P, Q=Q)
    need_shape("P", P, (3,))
    need_shape("Q", Q, (3,))
    return lastdot(xp, P, Q)


def cross_kernel(xp, P, Q):
    px, py, pz = P[..., 0], P[..., 1], P[..., 2]
    qx, qy, qz = Q[..., 0], Q[..., 1], Q[..., 2]
    return xp.stack([py * qz - pz * qy, pz * qx - px * qz, px * qy - py * qx], axis=-1)


@implements("euclid.cross")
def cross(P, Q):
    """P x Q = (Py Qz - Pz Qy, -(Px Qz - Pz Qx), Px Qy - Py Qx)."""
    xp, (P, Q) = asarrays(P=P, Q=Q)
    need_shape("P", P, (3,))
    need_shape("Q", Q, (3,))
    return cross_kernel(xp, P, Q)


def _scaled(xp, P):
    """(P * 2^-E, 2^E) with max |P_i| 2^-E in [1, 2) (core.to_binade): the squares can neither
    overflow nor lose anything that matters, and directions keep every representable component."""
    return to_binade(xp, P)


def sqrt_sumsq(xp, s):
    """sqrt(sum s^2) with a gradient that stays finite at 0."""
    ss = lastdot(xp, s, s)
    pos = ss > 0
    # ss * 0 keeps a NaN a NaN (and 0 a 0) without sqrt's infinite slope at 0
    return xp.where(pos, xp.sqrt(xp.where(pos, ss, xp.ones_like(ss))), ss * 0)


def plain_norm(xp, P):
    s, inv = _scaled(xp, P)
    return sqrt_sumsq(xp, s) * inv


# --- error-free transformations (Dekker, Knuth): IEEE +, -, * only, no FMA needed ----------------

def veltkamp_split(xp, x):
    """Veltkamp's split x = hi + lo, hi with the upper half of the mantissa (exact products of halves)."""
    f = 2.0 ** 27 + 1 if x.dtype == xp.float64 else 2.0 ** 12 + 1
    c = f * x
    hi = c - (c - x)
    return hi, x - hi


def two_product(xp, x, y):
    """(p, e) with p = fl(x y) and p + e = x y exactly (Dekker; no FMA needed; an FMA contraction
    under jit gives the same e, the products of halves being exact)."""
    p = x * y
    xh, xl = veltkamp_split(xp, x)
    yh, yl = veltkamp_split(xp, y)
    return p, ((xh * yh - p) + xh * yl + xl * yh) + xl * yl


def two_square(xp, x):
    """two_product(x, x) with one split: (p, e), p = fl(x^2), p + e = x^2 exactly."""
    p = x * x
    xh, xl = veltkamp_split(xp, x)
    return p, ((xh * xh - p) + 2 * (xh * xl)) + xl * xl


def two_sum(xp, a, b):
    """(s, e) with s = fl(a + b) and s + e = a + b exactly (Knuth: any order of magnitudes)."""
    s = a + b
    bb = s - a
    return s, (a - (s - bb)) + (b - bb)


def sumsq_dd(xp, s, p=None):
    """s . s over the last axis (3 components) as hi + lo, to about u^2 relative: the squares exact
    (two products; ``p``, if given, are they), their sum compensated."""
    p = [two_square(xp, s[..., i]) for i in range(3)] if p is None else p
    h, l1 = two_sum(xp, p[0][0], p[1][0])
    h, l2 = two_sum(xp, h, p[2][0])
    return h, (l1 + l2) + ((p[0][1] + p[1][1]) + p[2][1])


def sqrt_dd(xp, h, l, use):
    """(n, c): n = fl(sqrt(h)) and the Newton correction c = (h + l - n^2) / (2n) (h - n^2 from an
    exact square: h - fl(n^2) is exact), so n + c is sqrt(h + l) to about u^2. sqrt(1) where not
    ``use`` (h may be 0 there)."""
    n = xp.sqrt(xp.where(use, h, xp.ones_like(h)))
    nn, ne = two_square(xp, n)
    return n, (((h - nn) - ne) + l) / (2 * n)


def _norm_accurate(xp, P):
    """|P| rounded once, to within about u^2 of correctly rounded: P scaled exactly (to_binade), s . s
    in double length, then one Newton step on sqrt. fl(sqrt(fl(s . s))) adds the sum's rounding
    (halved) to sqrt's half ulp, over an ulp at worst; OpenBLAS's x86-64 nrm2 (scipy.linalg.norm of
    a 1-D array) accumulates in 80-bit x87 registers and rounds once, so being no worse than scipy
    takes this."""
    s, inv = _scaled(xp, P)
    plain = lastdot(xp, s, s)
    fin = xp.isfinite(plain)
    # rows with an inf or NaN: the plain sum's inf or NaN (the split of inf would be inf - inf)
    h, l = sumsq_dd(xp, xp.where(fin[..., None], s, xp.zeros_like(s)))
    pos = h > 0
    n, c = sqrt_dd(xp, h, l, pos)
    # the gradient through n = sqrt(fl(s . s)) alone: c ~ u n only corrects the value
    return xp.where(fin, xp.where(pos, n + constant(c), h * 0), plain) * inv


@implements("euclid.norm")
def norm(P):
    """|P| = sqrt(P . P), without overflow or underflow in the squares, to within about u^2 of
    the correctly rounded |P| (s . s in double length and a Newton step on the square root)."""
    xp, (P,) = asarrays(P=P)
    need_shape("P", P, (3,))
    return _norm_accurate(xp, P)


@implements("euclid.distance")
def distance(A, B):
    """|A, B| = |B - A|."""
    xp, (A, B) = asarrays(A=A, B=B)
    need_shape("A", A, (3,))
    need_shape("B", B, (3,))
    return plain_norm(xp, B - A)


def _unit(xp, P, name):
    s, _ = _scaled(xp, P)
    n = sqrt_sumsq(xp, s)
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
    c = cross_kernel(xp, p, q)
    result = xp.atan2(plain_norm(xp, c), lastdot(xp, p, q))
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
        refuse(xp, ~xp.isfinite(v), name, "must be finite (perpendicular is a yes/no question)")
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
