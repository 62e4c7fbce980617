"""Chapter 1: points and vectors, affine combinations, midpoint, interpolation, the line.

Raw-array functions take points and vectors as (..., 3) arrays; the typed layer (``Point``,
``Vector``) enforces the affine space's rules on top of them."""
from __future__ import annotations

from cgconform.spec.affine import weight_tolerance
from cgconform.spec.errors import AffineTypeError, DomainError

from .core import asarrays, implements, need_shape, reject, unit_roundoff


@implements("affine.point_difference")
def point_difference(B, A):
    """P = B - A: the vector from A to B."""
    xp, (B, A) = asarrays(B=B, A=A)
    need_shape("B", B, (3,))
    need_shape("A", A, (3,))
    return B - A


@implements("affine.point_plus_vector")
def point_plus_vector(A, P):
    """A + P: the point A moved by the vector P."""
    xp, (A, P) = asarrays(A=A, P=P)
    need_shape("A", A, (3,))
    need_shape("P", P, (3,))
    return A + P


@implements("affine.vector_sum")
def vector_sum(P, Q):
    xp, (P, Q) = asarrays(P=P, Q=Q)
    need_shape("P", P, (3,))
    need_shape("Q", Q, (3,))
    return P + Q


@implements("affine.scalar_multiple")
def scalar_multiple(a, P):
    xp, (a, P) = asarrays(a=a, P=P)
    need_shape("P", P, (3,))
    return a[..., None] * P


def _weight_sum_kind(xp, weights):
    """(is_point, is_vector) per batch element, by the float-aware rule of the spec."""
    n = weights.shape[-1]
    u = unit_roundoff(xp, weights.dtype)
    s = xp.sum(weights, axis=-1)
    tol = weight_tolerance(n) * u * xp.sum(xp.abs(weights), axis=-1)
    return xp.abs(s - 1) <= tol, xp.abs(s) <= tol


@implements("affine.combination")
def affine_combination(weights, points):
    """sum_i a_i A_i over axis -2 of ``points`` (shape (..., n, 3)), ``weights`` (..., n).

    Weights that sum (float-aware) to 1 give a point, to 0 a vector; any other sum is an error.
    NaN weights give NaN."""
    xp, (w, pts) = asarrays(weights=weights, points=points)
    need_shape("points", pts, (None, 3))
    need_shape("weights", w, (None,))
    if w.shape[-1] != pts.shape[-2]:
        raise DomainError("weights", f"must have one weight per point: {w.shape[-1]} weights, {pts.shape[-2]} points")
    result = xp.sum(w[..., None] * pts, axis=-2)
    is_point, is_vector = _weight_sum_kind(xp, w)
    finite = xp.all(w == w, axis=-1)  # NaN weights propagate instead of raising
    bad = finite & ~is_point & ~is_vector
    return reject(xp, bad, result, "weights", "must sum to 1 (a point) or 0 (a vector)")


def combination_kind(weights) -> str:
    """'point' or 'vector' for a batch of weights (all of one kind), else DomainError."""
    xp, (w,) = asarrays(weights=weights)
    is_point, is_vector = _weight_sum_kind(xp, w)
    if bool(xp.all(is_point)):
        return "point"
    if bool(xp.all(is_vector)):
        return "vector"
    raise DomainError("weights", "must all sum to 1 (points) or all to 0 (vectors)")


@implements("affine.midpoint")
def midpoint(A, B):
    """C = A/2 + B/2: halving first cannot overflow (the seed's (a + b)/2 can)."""
    xp, (A, B) = asarrays(A=A, B=B)
    need_shape("A", A, (3,))
    need_shape("B", B, (3,))
    return 0.5 * A + 0.5 * B


@implements("affine.interpolate")
def interpolate(A, B, t):
    """Q = (1 - t) A + t B for 0 <= t <= 1: exactly A at t = 0 and exactly B at t = 1."""
    xp, (A, B, t) = asarrays(A=A, B=B, t=t)
    need_shape("A", A, (3,))
    need_shape("B", B, (3,))
    tt = t[..., None]
    result = (1 - tt) * A + tt * B
    bad = (t < 0) | (t > 1)
    return reject(xp, bad, result, "t", "must lie in [0, 1]; for other t use line.parametric")


@implements("line.parametric")
def line_point(A, B, t):
    """P(t) = A + t (B - A), any real t; P(0) = A exactly."""
    xp, (A, B, t) = asarrays(A=A, B=B, t=t)
    need_shape("A", A, (3,))
    need_shape("B", B, (3,))
    return A + t[..., None] * (B - A)


# --- the typed layer ----------------------------------------------------------------------

class _Affine:
    __slots__ = ("coords",)
    kind = ""

    def __init__(self, coords):
        xp, (c,) = asarrays(coords=coords)
        need_shape(self.kind, c, (3,))
        self.coords = c

    def __repr__(self):
        return f"{type(self).__name__}({self.coords!r})"

    def _undefined(self, op, other, hint=""):
        left = self.kind
        right = _kind_of(other)
        raise AffineTypeError(
            "right" if op != "neg" else "operand",
            f"{left} {op} {right} is undefined in an affine space" + (f"; {hint}" if hint else ""),
        )

    __array_priority__ = 1000  # numpy scalars and arrays defer to our operators


def _kind_of(x) -> str:
    if isinstance(x, _Affine):
        return x.kind
    return "scalar"


class Point(_Affine):
    """A point [x, y, z] of the affine space."""

    kind = "point"

    def __sub__(self, other):
        if isinstance(other, Point):
            return Vector(point_difference(self.coords, other.coords))
        if isinstance(other, Vector):
            return Point(point_plus_vector(self.coords, -other.coords))
        self._undefined("-", other)

    def __add__(self, other):
        if isinstance(other, Vector):
            return Point(point_plus_vector(self.coords, other.coords))
        hint = "use affine_combination (weights summing to 1) or midpoint" if isinstance(other, Point) else ""
        self._undefined("+", other, hint)

    def __radd__(self, other):
        raise AffineTypeError("left", f"{_kind_of(other)} + point is undefined in an affine space")

    def __rsub__(self, other):
        raise AffineTypeError("left", f"{_kind_of(other)} - point is undefined in an affine space")

    def __mul__(self, other):
        self._undefined("*", other, "scale a vector (B - A), or use affine_combination")

    def __rmul__(self, other):
        raise AffineTypeError("left", "scalar * point is undefined in an affine space; use affine_combination")

    def __truediv__(self, other):
        self._undefined("/", other, "use midpoint or affine_combination")

    def __neg__(self):
        raise AffineTypeError("operand", "-point is undefined in an affine space")


class Vector(_Affine):
    """A vector (x, y, z) of the associated vector space."""

    kind = "vector"

    def __add__(self, other):
        if isinstance(other, Vector):
            return Vector(vector_sum(self.coords, other.coords))
        if isinstance(other, Point):
            return Point(point_plus_vector(other.coords, self.coords))
        self._undefined("+", other)

    def __sub__(self, other):
        if isinstance(other, Vector):
            return Vector(vector_sum(self.coords, -other.coords))
        self._undefined("-", other)

    def __rsub__(self, other):
        raise AffineTypeError("left", f"{_kind_of(other)} - vector is undefined in an affine space")

    def __radd__(self, other):
        raise AffineTypeError("left", f"{_kind_of(other)} + vector is undefined in an affine space")

    def __mul__(self, other):
        if isinstance(other, _Affine):
            self._undefined("*", other, "use euclid.dot or euclid.cross")
        return Vector(scalar_multiple(other, self.coords))

    def __rmul__(self, other):
        if isinstance(other, _Affine):
            raise AffineTypeError("left", f"{other.kind} * vector is undefined")
        return Vector(scalar_multiple(other, self.coords))

    def __truediv__(self, other):
        if isinstance(other, _Affine):
            self._undefined("/", other)
        return self * (1 / other)

    def __neg__(self):
        return Vector(-self.coords)


def combine(weights, points):
    """The typed affine combination: a ``Point`` (weights sum to 1) or a ``Vector`` (sum 0)."""
    coords = [p.coords if isinstance(p, Point) else p for p in points]
    if any(isinstance(p, Vector) for p in points):
        raise AffineTypeError("points", "an affine combination combines points, not vectors")
    xp, (w, *cs) = asarrays(weights=weights, **{f"points[{i}]": c for i, c in enumerate(coords)})
    pts = xp.stack(cs, axis=-2)
    value = affine_combination(w, pts)
    return (Point if combination_kind(w) == "point" else Vector)(value)


implements("affine.types")((Point, Vector))  # the typed layer implements the typing rules
