"""Laws of chapter 1: the affine space's operations and types, affine combinations, midpoint,
linear interpolation and the parametric line."""
from __future__ import annotations

import numpy as np
from hypothesis import strategies as st

from cgconform.spec import get
from cgconform.spec.affine import KINDS, weight_tolerance
from cgconform.spec import exact as X
from cgconform.spec.exact import to_fraction, unit_roundoff

from .accuracy import accuracy_law, call_in_domain, eta_for, examples_law, in_domain, nan_law, rejects_law
from .law import OutOfDomain, Violation, law
from .strategies import case, cast, floats, pairs, parameters, scalars, vectors

V = vectors

# --- point/vector arithmetic ---------------------------------------------------------------

for _id, _a, _b in (("affine.point_difference", "B", "A"), ("affine.point_plus_vector", "A", "P"),
                    ("affine.vector_sum", "P", "Q")):
    def _strategy(dtype, a=_a, b=_b):
        return case(**{a: V(dtype), b: V(dtype)})

    accuracy_law(_id, _strategy)
    nan_law(_id, _strategy)

examples_law("affine.point_difference")
examples_law("affine.point_plus_vector")


def _scalar_multiple_cases(dtype):
    return case(a=scalars(dtype), P=V(dtype))


accuracy_law("affine.scalar_multiple", _scalar_multiple_cases)
nan_law("affine.scalar_multiple", _scalar_multiple_cases)


def _zero(dtype):
    return np.zeros(3, dtype=dtype)


@law("zero_is_identity", "affine.vector_sum", lambda dtype: case(P=V(dtype)),
     "0 + v = v + 0 = v, bit for bit (the zero vector is the identity of addition)")
def _zero_identity(target, c):
    P = c["P"]
    for got, how in ((target.call("affine.vector_sum", P=P, Q=_zero(P.dtype)), "v + 0"),
                     (target.call("affine.vector_sum", P=_zero(P.dtype), Q=P), "0 + v")):
        if not np.array_equal(got, P):
            raise Violation(f"{how} = {got.tolist()} for v = {P.tolist()}")


@law("zero_absorbs", "affine.scalar_multiple", lambda dtype: case(a=scalars(dtype)),
     "a * 0 = 0 for every finite scalar a")
def _zero_absorbs(target, c):
    a = c["a"]
    got = target.call("affine.scalar_multiple", a=a, P=_zero(a.dtype))
    if not np.all(got == 0):
        raise Violation(f"{float(a)} * 0 = {got.tolist()}")


@law("difference_then_add", ("affine.point_difference", "affine.point_plus_vector"),
     lambda dtype: case(A=V(dtype), B=V(dtype)),
     "A + (B - A) = B within the bound of the two roundings (|B - A| u + |B| u per component)")
def _difference_then_add(target, c):
    A, B = c["A"], c["B"]
    P = target.call("affine.point_difference", B=B, A=A)
    if not np.all(np.isfinite(P)):
        raise OutOfDomain("B - A overflows")
    got = target.call("affine.point_plus_vector", A=A, P=P)
    u = unit_roundoff(A.dtype)
    err = np.abs(got.astype(np.float64) - B.astype(np.float64))
    bound = 2 * u * (np.abs(B.astype(np.float64)) + np.abs(A.astype(np.float64)))
    tiny = eta_for(target, A.dtype)
    if np.any(err > bound + tiny):
        raise Violation(f"A + (B - A) = {got.tolist()} for B = {B.tolist()}", float(np.max(err / (bound + tiny))))
    return float(np.max(err / (bound + tiny)))


# --- the typing rules ----------------------------------------------------------------------

def _type_cases(dtype):
    return st.sampled_from(_all_type_cases(dtype))


def _all_type_cases(dtype):
    """Every operation with a point or a vector in it (scalar-scalar is not the affine space's)."""
    cases = [{"op": "neg", "left": k, "right": None} for k in ("point", "vector")]
    cases += [{"op": op, "left": l, "right": r} for op in ("+", "-", "*") for l in KINDS for r in KINDS
              if (l, r) != ("scalar", "scalar")]
    return cases


@law("table", "affine.types", _type_cases,
     "every operation on points, vectors and scalars gives the kind the affine space defines, "
     "and the undefined ones (point + point, scalar * point, vector - point, ...) raise",
     fixed=_all_type_cases, dtypes=("float64",))
def _type_table(target, c):
    formula = get("affine.types")
    want = formula.oracle(c["op"], c["left"], c["right"])
    got = target.call("affine.types", **c)
    if got != want:
        raise Violation(f"{c['left']} {c['op']} {c['right']}: got {got!r}, the affine space says {want!r}")


# --- affine combination --------------------------------------------------------------------

def _weights(dtype, n, total):
    """n weights whose exact sum is within rounding of ``total`` (1 or 0): the last is
    total - (sum of the others), rounded."""
    def build(ws):
        ws = [float(cast(dtype, w)) for w in ws]
        last = float(cast(dtype, total - float(np.sum(np.asarray(ws, dtype=np.float64)))))
        return cast(dtype, ws + [last])

    return st.lists(floats(dtype, -4.0, 4.0), min_size=n - 1, max_size=n - 1).map(build)


def _combination_cases(dtype):
    def one(n):
        return st.builds(lambda w, pts: {"weights": w, "points": cast(dtype, np.stack(pts))},
                         st.one_of(_weights(dtype, n, 1.0), _weights(dtype, n, 0.0)),
                         st.lists(V(dtype), min_size=n, max_size=n))

    return st.integers(2, 5).flatmap(one)


def _combination_fixed(dtype):
    pts = cast(dtype, [[1, 2, 0], [2, 1, 0], [0, 0, 3]])
    third = float(cast(dtype, 1 / 3))
    return [
        {"weights": cast(dtype, [third, third, third]), "points": pts},  # 1/3 is not a float
        {"weights": cast(dtype, [0.5, 0.5, 0.0]), "points": pts},
        {"weights": cast(dtype, [1.0, -1.0, 0.0]), "points": pts},
    ]


accuracy_law("affine.combination", _combination_cases, fixed=_combination_fixed)
nan_law("affine.combination", _combination_cases)


def _bad_weights(dtype):
    def far(ws):
        ws = cast(dtype, ws)
        s = float(np.sum(ws.astype(np.float64)))
        tol = 4 * weight_tolerance(len(ws)) * unit_roundoff(dtype) * float(np.sum(np.abs(ws.astype(np.float64))))
        return abs(s - 1) > tol and abs(s) > tol

    w = st.lists(floats(dtype, -4.0, 4.0), min_size=2, max_size=4).filter(far)
    return w.flatmap(lambda ws: st.lists(V(dtype), min_size=len(ws), max_size=len(ws)).map(
        lambda pts: {"weights": cast(dtype, ws), "points": cast(dtype, np.stack(pts))}))


rejects_law("affine.combination", _bad_weights, "weights", "must sum to 1 (a point) or 0 (a vector)")


@law("frame_independent", "affine.combination",
     lambda dtype: st.builds(lambda c, T: dict(c, T=T), _combination_cases(dtype), V(dtype)),
     "moving every point by T moves a point-combination by T and leaves a vector-combination "
     "unchanged (the result does not depend on the origin), within the bound of the extra sums")
def _frame_independent(target, c):
    w, pts, T = c["weights"], c["points"], c["T"]
    moved = (pts.astype(np.float64) + T.astype(np.float64)).astype(pts.dtype)
    f = get("affine.combination")
    if not np.all(np.isfinite(moved)) or not all(
            in_domain(f, {"weights": X.fractions_of(w), "points": X.fractions_of(p)}, w.dtype) for p in (pts, moved)):
        raise OutOfDomain("the translation or a combination's terms overflow")
    a = target.call("affine.combination", weights=w, points=pts).astype(np.float64)
    b = target.call("affine.combination", weights=w, points=moved).astype(np.float64)
    s = sum((to_fraction(x) for x in w), to_fraction(0))
    kind_point = abs(s - 1) < abs(s)
    k = 1 if kind_point else 0
    shift = T.astype(np.float64) * k
    # a and b are combinations, each within n u sum|a_i||A_i| of exact; moving the points
    # rounds (u |A_i + T| each, times |a_i|), and the weights' sum misses k by |s - k|.
    n = len(w)
    u = unit_roundoff(w.dtype)
    aw = np.abs(w.astype(np.float64))[:, None]
    bound = (u * (n * (aw * np.abs(pts)).sum(axis=0) + (n + 1) * (aw * np.abs(moved)).sum(axis=0))
             + float(abs(s - k)) * np.abs(T) + 4 * n * eta_for(target, w.dtype))
    bound = bound * (1 + 4 * n * u)  # the bound itself is computed in float64
    err = np.abs(b - (a + shift))
    if np.any(~np.isfinite(err)) or np.any(err > bound):
        ratio = float(np.max(err / bound))
        raise Violation(f"translating by {T.tolist()} changed the combination by {(b - a).tolist()}", ratio)
    return float(np.max(err / bound))


# --- midpoint, interpolation, the parametric line ------------------------------------------

def _two_points(dtype):
    """Independent points, and pairs from strategies.pairs: B near A, near -A, parallel."""
    return st.one_of(case(A=V(dtype), B=V(dtype)), pairs(dtype).map(lambda ab: {"A": ab[0], "B": ab[1]}))


def _huge_points(dtype):
    """Both coordinates above half the largest float: A + B overflows, the midpoint does not."""
    big = np.finfo(dtype).max
    return [{"A": cast(dtype, [big, -big, big]), "B": cast(dtype, [big / 2, -big / 1.5, big])}]


def _midpoint_edges(dtype):
    """Huge coordinates, and B close to -A (the midpoint is small and B - A is large)."""
    A = cast(dtype, [1e6 + 1 / 3, -7e5 - 0.1, 3.3e6])
    return _huge_points(dtype) + [{"A": A, "B": cast(dtype, -A.astype(np.float64) * (1 + 2.0 ** -10))}]


accuracy_law("affine.midpoint", _two_points, fixed=_midpoint_edges)
nan_law("affine.midpoint", _two_points)


@law("symmetric", "affine.midpoint", _two_points, "midpoint(A, B) = midpoint(B, A), bit for bit")
def _midpoint_symmetric(target, c):
    ab = target.call("affine.midpoint", A=c["A"], B=c["B"])
    ba = target.call("affine.midpoint", A=c["B"], B=c["A"])
    if not np.array_equal(ab, ba):
        raise Violation(f"midpoint(A, B) = {ab.tolist()} but midpoint(B, A) = {ba.tolist()}")


@law("is_combination", ("affine.midpoint", "affine.combination"), _two_points,
     "the midpoint is the affine combination with weights (1/2, 1/2), within both bounds",
     fixed=_huge_points)
def _midpoint_is_combination(target, c):
    A, B = c["A"], c["B"]
    m = target.call("affine.midpoint", A=A, B=B).astype(np.float64)
    w = np.array([0.5, 0.5], dtype=A.dtype)
    comb = target.call("affine.combination", weights=w, points=np.stack([A, B])).astype(np.float64)
    if not np.all(np.isfinite(comb)):
        raise OutOfDomain("the combination overflows")
    u = unit_roundoff(A.dtype)
    # midpoint: u |C| + eta; the combination: 2u (|A|/2 + |B|/2) + eta (n = 2 terms)
    bound = u * (np.abs(comb) + np.abs(A.astype(np.float64)) + np.abs(B.astype(np.float64))) * (1 + 4 * u) \
        + 2 * eta_for(target, A.dtype)
    err = np.abs(m - comb)
    if not np.all(np.isfinite(m)) or np.any(err > bound):
        raise Violation(f"midpoint {m.tolist()} vs combination {comb.tolist()}", float(np.max(err / bound)))
    return float(np.max(err / bound))


def _interp_cases(dtype):
    return case(A=V(dtype), B=V(dtype), t=parameters(dtype, 0.0, 1.0))


accuracy_law("affine.interpolate", _interp_cases)
nan_law("affine.interpolate", _interp_cases)
rejects_law("affine.interpolate",
            lambda dtype: case(A=V(dtype), B=V(dtype),
                               t=st.one_of(parameters(dtype, 1.0, 1e6), parameters(dtype, -1e6, 0.0)).filter(
                                   lambda t: not 0 <= t <= 1)),
            "t", "must lie in [0, 1]")


@law("endpoints_exact", "affine.interpolate", _two_points,
     "Q(0) = A and Q(1) = B, bit for bit (the blending form promises both; A + t(B - A) does not)")
def _interp_endpoints(target, c):
    A, B = c["A"], c["B"]
    for t, want, name in ((0.0, A, "A"), (1.0, B, "B")):
        got = target.call("affine.interpolate", A=A, B=B, t=np.asarray(t, dtype=A.dtype))
        if not np.array_equal(got, want):
            raise Violation(f"Q({t}) = {got.tolist()}, not {name} = {want.tolist()}")


def _line_cases(dtype):
    return case(A=V(dtype), B=V(dtype), t=st.one_of(parameters(dtype, -4.0, 4.0), scalars(dtype)))


accuracy_law("line.parametric", _line_cases)
nan_law("line.parametric", _line_cases)
examples_law("line.parametric")


@law("starts_at_A", "line.parametric", _two_points, "P(0) = A, bit for bit")
def _line_start(target, c):
    got = target.call("line.parametric", A=c["A"], B=c["B"], t=np.asarray(0.0, dtype=c["A"].dtype))
    if not np.array_equal(got, c["A"]):
        raise Violation(f"P(0) = {got.tolist()}, not A = {c['A'].tolist()}")


@law("blending_form_agrees", ("line.parametric", "affine.interpolate"), _interp_cases,
     "A + t(B - A) and (1 - t)A + tB agree on [0, 1] within the sum of their bounds")
def _forms_agree(target, c):
    A, B, t = c["A"], c["B"], c["t"]
    f_line, f_lerp = get("line.parametric"), get("affine.interpolate")
    p = call_in_domain(target, f_line, c)
    q = call_in_domain(target, f_lerp, c)
    if not (np.all(np.isfinite(p)) and np.all(np.isfinite(q))):
        raise OutOfDomain("overflow")
    u = unit_roundoff(A.dtype)
    tf, a64, b64 = float(t), A.astype(np.float64), B.astype(np.float64)
    bound = (3 * u * (np.abs(a64) + abs(tf) * np.abs(b64 - a64)) +
             3 * u * (abs(1 - tf) * np.abs(a64) + abs(tf) * np.abs(b64)) + 6 * eta_for(target, A.dtype))
    err = np.abs(p.astype(np.float64) - q.astype(np.float64))
    if np.any(err > bound):
        raise Violation(f"A + t(B - A) = {p.tolist()} but (1 - t)A + tB = {q.tolist()}", float(np.max(err / bound)))
    return float(np.max(err / bound))
