"""Chapter 1 of the seed: points and vectors in an affine space, affine combinations, the
midpoint, linear interpolation and the parametric line."""
from __future__ import annotations

from fractions import Fraction

from . import conventions as C
from .exact import vabs, vadd, vscale, vsub
from .formula import Arg, Erratum, Example, Formula, Output, Tolerance, register

SEC_AFFINE = "affine space: vector space, points, POINT + POINT, affine combination"
HALF = Fraction(1, 2)


def _correctly_rounded(oracle):
    """Scale for a correctly rounded result: the exact value itself (kappa = 1)."""

    def scale(**kw):
        return vabs(oracle(**kw))

    return Tolerance(
        c=1.0,
        condition="kappa = 1 (each component is one IEEE operation, correctly rounded)",
        why="IEEE 754 rounds + and * correctly: error <= u |exact|, plus eta once the result is subnormal",
        scale=scale,
    )


def _difference(B, A):
    return vsub(B, A)


register(Formula(
    id="affine.point_difference",
    title="Point minus point is a vector",
    chapter=1,
    section=SEC_AFFINE,
    statement=r"\mathbf{P} = B - A",
    inputs=(Arg("B", (3,), "point"), Arg("A", (3,), "point")),
    output=Output("P", (3,), "vector"),
    oracle=_difference,
    tolerance=_correctly_rounded(_difference),
    conventions=(C.AFFINE_TYPES,),
    examples=(
        Example({"B": [2, 1, 0], "A": [1, 2, 0]}, [1, -1, 0], "seed: A=[1,2,0], B=[2,1,0], P=(1,-1,0)"),
        Example({"B": [1, -1, 0], "A": [0, 0, 0]}, [1, -1, 0], "seed: the same vector from A=[0,0,0], B=[1,-1,0]"),
        Example({"B": [-1, 1, -1], "A": [1, 0, 0]}, [-2, 1, -1], "seed: AC = C - A, corrected (seed-ac-difference)"),
        Example({"B": [1, 1, 1], "A": [1, 0, 0]}, [0, 1, 1], "seed: AB = B - A = (0,1,1)"),
    ),
    bad_input=(("B", "must have shape (..., 3)"),),
))


def _point_plus_vector(A, P):
    return vadd(A, P)


register(Formula(
    id="affine.point_plus_vector",
    title="Point plus vector is a point",
    chapter=1,
    section=SEC_AFFINE,
    statement=r"A + \mathbf{P}",
    inputs=(Arg("A", (3,), "point"), Arg("P", (3,), "vector")),
    output=Output("point", (3,), "point"),
    oracle=_point_plus_vector,
    tolerance=_correctly_rounded(_point_plus_vector),
    conventions=(C.AFFINE_TYPES,),
    examples=(Example({"A": [1, 2, 0], "P": [1, -1, 0]}, [2, 1, 0], "seed: [1,2,0] + (1,-1,0) = [2,1,0]"),),
))


def _vector_sum(P, Q):
    return vadd(P, Q)


register(Formula(
    id="affine.vector_sum",
    title="Vector plus vector (the vector space's addition; the zero vector is its identity)",
    chapter=1,
    section="vector space: addition, zero vector",
    statement=r"\mathbf{P} + \mathbf{Q}, \qquad \mathbf{0} + \mathbf{v} = \mathbf{v} + \mathbf{0} = \mathbf{v}",
    inputs=(Arg("P", (3,), "vector"), Arg("Q", (3,), "vector")),
    output=Output("sum", (3,), "vector"),
    oracle=_vector_sum,
    tolerance=_correctly_rounded(_vector_sum),
    conventions=(C.AFFINE_TYPES,),
))


def _scalar_multiple(a, P):
    return vscale(a, P)


register(Formula(
    id="affine.scalar_multiple",
    title="Scalar times vector (a * 0 = 0 for every scalar a)",
    chapter=1,
    section="vector space: scalar multiplication, zero vector",
    statement=r"a\,\mathbf{P}, \qquad a \cdot \mathbf{0} = \mathbf{0}",
    inputs=(Arg("a", (), "scalar"), Arg("P", (3,), "vector")),
    output=Output("aP", (3,), "vector"),
    oracle=_scalar_multiple,
    tolerance=_correctly_rounded(_scalar_multiple),
    conventions=(C.AFFINE_TYPES,),
))


# --- the typing rules of the affine space -------------------------------------------------

# (operation, left kind, right kind) -> result kind; anything missing is undefined (an error).
TYPE_TABLE = {
    ("-", "point", "point"): "vector",
    ("+", "point", "vector"): "point",
    ("+", "vector", "point"): "point",
    ("-", "point", "vector"): "point",
    ("+", "vector", "vector"): "vector",
    ("-", "vector", "vector"): "vector",
    ("*", "scalar", "vector"): "vector",
    ("*", "vector", "scalar"): "vector",
    ("neg", "vector", None): "vector",
}
KINDS = ("point", "vector", "scalar")
TYPE_OPS = ("+", "-", "*", "neg")


def _types(op, left, right):
    return TYPE_TABLE.get((op, left, right), "error")


register(Formula(
    id="affine.types",
    title="Which operations the affine space defines: point - point = vector, "
          "point + vector = point, point + point undefined",
    chapter=1,
    section=SEC_AFFINE,
    statement=r"B - A \in V,\; A + \mathbf{v} \in \mathcal{A},\; \mathbf{u} + \mathbf{v} \in V,\; "
              r"a\mathbf{v} \in V;\; A + B \text{ undefined}",
    inputs=(Arg("op", (), "op", "one of + - * neg"), Arg("left", (), "kind", "point | vector | scalar"),
            Arg("right", (), "kind", "point | vector | scalar | None")),
    output=Output("kind", (), "kind"),
    oracle=_types,
    conventions=(C.AFFINE_TYPES,),
    differentiable=False,
    notes="An undefined operation raises AffineTypeError (a DomainError and a TypeError) that says "
          "what to use instead (affine_combination, midpoint). Combinations of points are "
          "affine.combination's business, never '+'.",
))


# --- affine combination ------------------------------------------------------------------

def weight_tolerance(n: int) -> int:
    """How many units u * sum|a_i| the weights' sum may miss 1 (or 0) by and still count.

    The weights are floats, each the rounding of an intended real weight (1/3 is not a float):
    that is up to n u sum|a_i|; summing them in floating point adds up to (n - 1) u sum|a_i|.
    2n covers both, so (1/3, 1/3, 1/3) is a point and (1, 1) is not."""
    return 2 * n


def combination_kind(weights, u):
    """'point' (sum 1), 'vector' (sum 0) or 'error', from exact weights, float-aware."""
    n = len(weights)
    s = sum(weights, Fraction(0))
    tol = weight_tolerance(n) * Fraction(u) * sum((abs(a) for a in weights), Fraction(0))
    if abs(s - 1) <= tol:
        return "point"
    if abs(s) <= tol:
        return "vector"
    return "error"


def _combination(weights, points):
    out = [Fraction(0)] * 3
    for a, p in zip(weights, points):
        out = vadd(out, vscale(a, p))
    return out


def _combination_scale(weights, points):
    n = len(weights)
    return [n * sum((abs(a) * abs(p[j]) for a, p in zip(weights, points)), Fraction(0)) for j in range(3)]


register(Formula(
    id="affine.combination",
    title="Affine combination sum a_i A_i: a point when the weights sum to 1, a vector when they sum to 0",
    chapter=1,
    section="affine combination (affine sum)",
    statement=r"\sum_i a_i A_i \text{ is defined iff } \sum_i a_i = 1 "
              r"\text{ (a point) or } \sum_i a_i = 0 \text{ (a vector)}",
    inputs=(Arg("weights", ("n",), "weights", "sum within 2n u sum|a_i| of 1 or of 0"),
            Arg("points", ("n", 3), "point")),
    output=Output("combination", (3,), "point_or_vector"),
    oracle=_combination,
    tolerance=Tolerance(
        c=1.0,
        condition=r"kappa_j = n \sum_i |a_i||A_{ij}| / |\sum_i a_i A_{ij}| (large when the terms cancel)",
        why="recursive summation of n products: |error| <= gamma_n sum|a_i A_ij| with gamma_n ~ n u; "
            "each of the n products may underflow: n eta",
        scale=_combination_scale,
        eta_scale=lambda weights, points: len(weights),
    ),
    conventions=(C.AFFINE_TYPES,),
    bad_input=(("weights", "must sum to 1 (a point) or 0 (a vector)"),
               ("points", "must have shape (..., n, 3) with n matching weights")),
    notes="The sum test is float-aware (weight_tolerance): it accepts the rounding of intended weights "
          "such as 1/3, and rejects anything further from 1 and 0. NaN weights give NaN, not an error.",
))


# --- midpoint, interpolation, parametric line --------------------------------------------

def _midpoint(A, B):
    return [HALF * (a + b) for a, b in zip(A, B)]


register(Formula(
    id="affine.midpoint",
    title="Midpoint of a line segment, C = (A + B)/2",
    chapter=1,
    section="POINT + POINT exceptions: the mid point; example MidPoint",
    statement=r"C = \tfrac{1}{2}(A + B) = \tfrac12 A + \tfrac12 B",
    inputs=(Arg("A", (3,), "point"), Arg("B", (3,), "point")),
    output=Output("C", (3,), "point"),
    oracle=_midpoint,
    tolerance=Tolerance(
        c=1.0,
        condition="kappa = 1",
        why="0.5 A and 0.5 B are exact above the subnormals, the sum is correctly rounded: u |C|; "
            "below, each halving may lose eta (the smallest normal where subnormals are flushed): 2 eta",
        scale=lambda A, B: vabs(_midpoint(A, B)),
        eta_scale=lambda A, B: 2,
    ),
    errata=(Erratum(
        key="seed-midpoint-overflow",
        seed_says="ret[i] = (a[i] + b[i]) / 2.f",
        correct="ret[i] = 0.5f * a[i] + 0.5f * b[i]",
        why="a[i] + b[i] overflows to inf when both are above half the largest float, although the "
            "midpoint itself is representable; halving first is exact (above the subnormals) and "
            "leaves one correctly rounded addition. It is an affine combination with weights 1/2, 1/2.",
        literal="midpoint_seed_literal",
    ),),
    notes="The seed's note 'a cycle will be slow' is about loop overhead in C; impl is vectorised.",
))


def _interpolate(A, B, t):
    return [(1 - t) * a + t * b for a, b in zip(A, B)]


def _interpolate_scale(A, B, t):
    return [abs(1 - t) * abs(a) + abs(t) * abs(b) for a, b in zip(A, B)]


register(Formula(
    id="affine.interpolate",
    title="Linear interpolation Q = (1 - t) A + t B, 0 <= t <= 1",
    chapter=1,
    section="example: linear interpolation; example Interpolate",
    statement=r"Q = (1-t)A + tB, \quad 0 \le t \le 1; \quad Q(0) = A,\ Q(1) = B,\ Q(\tfrac12) = \text{midpoint}",
    inputs=(Arg("A", (3,), "point"), Arg("B", (3,), "point"), Arg("t", (), "parameter", "0 <= t <= 1")),
    output=Output("Q", (3,), "point"),
    oracle=_interpolate,
    tolerance=Tolerance(
        c=3.0,
        condition=r"kappa_i = (|1-t||A_i| + |t||B_i|) / |Q_i|",
        why="three roundings: 1 - t, the two products, the sum; each at most u of the terms",
        scale=_interpolate_scale,
    ),
    conventions=(C.AFFINE_TYPES,),
    domain=lambda A, B, t: 0 <= t <= 1,
    bad_input=(("t", "must lie in [0, 1]; for other t use line.parametric"),),
    errata=(
        Erratum(
            key="seed-interpolate-static",
            seed_says="static float t1 = 1 - t;  (and no semicolons after the three assignments)",
            correct="float t1 = 1 - t;",
            why="a static local is initialised once, on the first call (C++; in C it does not even "
                "compile), so every later call interpolates with the first call's t.",
            literal="interpolate_seed_static",
        ),
        Erratum(
            key="seed-lerp-forms-differ",
            seed_says="P(t) = A + t(B - A) and P(t) = (1 - t)A + tB are the same blending",
            correct="they are equal in exact arithmetic only: (1 - t)A + tB gives B exactly at t = 1, "
                    "A + t(B - A) need not (A + (B - A) != B when B - A rounds)",
            why="floating-point subtraction rounds; the spec's interpolate uses the blending form and "
                "promises exact endpoints, line.parametric promises P(0) = A only",
            literal="interpolate_via_difference",
        ),
    ),
))


def _parametric(A, B, t):
    return [a + t * (b - a) for a, b in zip(A, B)]


def _parametric_scale(A, B, t):
    return [abs(a) + abs(t) * abs(b - a) for a, b in zip(A, B)]


register(Formula(
    id="line.parametric",
    title="Parametric line P(t) = A + t (B - A), -inf < t < inf",
    chapter=1,
    section="parametric equation of a line",
    statement=r"P(t) = A + t(B - A),\ -\infty < t < \infty;\quad P(0) = A,\ P(1) = B",
    inputs=(Arg("A", (3,), "point"), Arg("B", (3,), "point"), Arg("t", (), "parameter")),
    output=Output("P", (3,), "point"),
    oracle=_parametric,
    tolerance=Tolerance(
        c=3.0,
        condition=r"kappa_i = (|A_i| + |t||B_i - A_i|) / |P_i(t)|",
        why="three roundings: B - A, the product by t, the sum",
        scale=_parametric_scale,
    ),
    conventions=(C.AFFINE_TYPES,),
    examples=tuple(
        Example({"A": [1, 2, 3], "B": [0, 1, 6], "t": t}, [1 - Fraction(t), 2 - Fraction(t), 3 + 3 * Fraction(t)],
                "seed: A=[1,2,3], B=[0,1,6], P(t) = [1-t, 2-t, 3+3t]")
        for t in (0, 1, 0.5, 2, -1, 0.25)
    ),
    notes="The blending form (1 - t)A + tB is affine.interpolate; the two agree within their bounds.",
))
