"""Laws of chapter 9: the Euclidean Bezier curves (bezier.cubic, bezier.de_casteljau, bezier.derivative).

Euclidean Bezier: the matrix form is De Casteljau's curve, both interpolate p0 and p3, affine
invariance, the endpoint derivatives and C1 across two segments.

Bounds are composed from the spec's bounds, plus the exact difference of the two sides at the float
inputs where they are equal only for exactly rounded control points."""
from __future__ import annotations

from fractions import Fraction

import numpy as np
from hypothesis import strategies as st

from cgconform.spec import interpolation as S
from cgconform.spec.exact import MP, to_fraction, to_mp

from .accuracy import call as _call, need as _need  # shared helpers
from .accuracy import accuracy_law, as_mp, check_errors, exact_of, examples_law, nan_law, rejects_law, spec_bounds
from .accuracy import finite_or_out_of_domain as _finite
from .interpolation import bad_u, params
from .law import Violation, dtype_of, law
from .strategies import cast, floats, vectors


def control_points(dtype):
    """Four control points: generic (edge-biased coordinates), collinear (p_j = A + t_j D), all equal
    (a degenerate curve), repeated ends (p1 = p0, p2 = p3), and scaled tiny or huge."""
    v = vectors(dtype)
    mod = st.lists(floats(dtype, -8.0, 8.0), min_size=3, max_size=3).map(lambda x: np.asarray(x, dtype=np.float64))
    generic = st.lists(v, min_size=4, max_size=4).map(lambda ps: np.stack(ps).astype(dtype))
    ts = st.lists(floats(np.float64, -2.0, 2.0), min_size=4, max_size=4)
    collinear = st.builds(lambda A, D, t: cast(dtype, [A + tj * D for tj in t]), mod, mod, ts)
    equal = v.map(lambda p: np.stack([p] * 4).astype(dtype))
    repeated = st.tuples(v, v).map(lambda ab: np.stack([ab[0], ab[0], ab[1], ab[1]]).astype(dtype))
    e = st.sampled_from([2.0 ** k for k in (-60, -20, 20, 60)] if np.dtype(dtype) == np.float32 else
                        [2.0 ** k for k in (-500, -200, 200, 500)])
    scaled = st.builds(lambda ps, m: cast(dtype, np.stack(ps) * m), st.lists(mod, min_size=4, max_size=4), e)
    return st.one_of(generic, collinear, equal, repeated, scaled).filter(lambda P: np.all(np.isfinite(P)))


def _curve_cases(dtype):
    return st.fixed_dictionaries({"points": control_points(dtype), "u": params(dtype)})


def _curve_fixed(dtype):
    P = cast(dtype, [[0.0, 0, 0], [1, 2, 0], [3, 2, 0], [4, 0, 0]])
    G = cast(dtype, [[0.3, -1.7, 2.2], [1.1, 0.4, -0.6], [-2.5, 1.9, 0.8], [0.7, 0.1, -1.3]])
    return [{"points": M, "u": cast(dtype, u)} for M in (P, G) for u in (0.0, 1.0, 0.5, 0.1, 0.9)]


def _bad_u_points(dtype):
    P = cast(dtype, [[0.0, 0, 0], [1, 2, 0], [3, 2, 0], [4, 0, 0]])
    return st.sampled_from(bad_u(dtype)).map(lambda u: {"points": P, "u": cast(dtype, u)})


for _fid in ("bezier.cubic", "bezier.de_casteljau", "bezier.derivative"):
    accuracy_law(_fid, _curve_cases, fixed=_curve_fixed)
    nan_law(_fid, _curve_cases)
    examples_law(_fid)
    rejects_law(_fid, _bad_u_points, "u", S.U_RULE)


def _curve(target, fid, dt, points, u):
    r = _call(target, fid, points=points, u=u)
    _finite(r)
    return r, spec_bounds(fid, target, dt, points=exact_of(points), u=exact_of(u))


def _end_cases(dtype):
    return st.fixed_dictionaries({"points": control_points(dtype)})


def _end_fixed(dtype):
    return [{"points": c["points"]} for c in _curve_fixed(dtype)[::5]]


def _endpoints_law(fid, exact_ends):
    @law("endpoints", fid, _end_cases,
         "P(0) = p0 and P(1) = p3" + (" exactly (every lerp at u = 0 or 1 returns one of its ends)" if exact_ends
                                      else ", within the spec's bound at u = 0 and 1 (Horner at u = 0 is p0 "
                                           "exactly; at u = 1 it sums the coefficients)"), fixed=_end_fixed)
    def check(target, c):
        dt = dtype_of(c)
        P = c["points"]
        worst = 0.0
        for u, j in ((0.0, 0), (1.0, 3)):
            ex = dict(points=exact_of(P), u=Fraction(u))
            _need(fid, dt, **ex)
            r, b = _curve(target, fid, dt, P, cast(dt, u))
            if exact_ends:
                if exact_of(r) != exact_of(P[j]):
                    raise Violation(f"P({u:g}) = {r.tolist()}, not p{j} = {P[j].tolist()}")
            else:
                err = [abs(as_mp(x) - as_mp(y)) for x, y in zip(exact_of(r), exact_of(P[j]))]
                worst = max(worst, check_errors(err, b, f"P({u:g}) vs p{j}"))
        return worst

    return check


_endpoints_law("bezier.cubic", False)
_endpoints_law("bezier.de_casteljau", True)


@law("matches_de_casteljau", ("bezier.cubic", "bezier.de_casteljau"), _curve_cases,
     "the matrix form and De Casteljau's construction are one curve: within the sum of their bounds",
     fixed=_curve_fixed)
def _matches(target, c):
    dt = dtype_of(c)
    a, ba = _curve(target, "bezier.cubic", dt, c["points"], c["u"])
    b, bb = _curve(target, "bezier.de_casteljau", dt, c["points"], c["u"])
    err = [abs(as_mp(x) - as_mp(y)) for x, y in zip(exact_of(a), exact_of(b))]
    return check_errors(err, [x + y for x, y in zip(ba, bb)], "matrix form vs De Casteljau")


def _affine_cases(dtype):
    # A small integers (an int array: not a float input), t in the dtype
    A = st.lists(st.integers(-3, 3), min_size=9, max_size=9).map(lambda x: np.asarray(x, dtype=np.int64).reshape(3, 3))
    t = st.lists(floats(dtype, -8.0, 8.0), min_size=3, max_size=3).map(lambda x: cast(dtype, x))
    pts = st.lists(st.lists(floats(dtype, -4.0, 4.0), min_size=3, max_size=3), min_size=4, max_size=4).map(
        lambda x: cast(dtype, x))
    return st.fixed_dictionaries({"points": pts, "u": params(dtype), "A": A, "t": t})


@law("affine_invariance", "bezier.cubic", _affine_cases,
     "the curve of transformed control points is the transformed curve: P'(u) for p'_j = A p_j + t "
     "(rounded to the dtype) against A P(u) + t formed exactly, within P'(u)'s bound, |A| times P(u)'s "
     "and the exact gap the rounding of p'_j makes (the basis weights sum to 1)")
def _affine(target, c):
    dt = c["points"].dtype
    P, u = c["points"], c["u"]
    A = [[Fraction(int(x)) for x in row] for row in c["A"]]
    t = [to_fraction(float(cast(dt, x))) for x in c["t"]]
    Pf = exact_of(P)
    Q = cast(dt, [[float(sum((A[i][k] * p[k] for k in range(3)), Fraction(0)) + t[i]) for i in range(3)] for p in Pf])
    _finite(Q)
    r, b = _curve(target, "bezier.cubic", dt, P, u)
    s, bs = _curve(target, "bezier.cubic", dt, Q, u)
    uf = exact_of(u)
    rf = exact_of(r)
    mapped = [sum((A[i][k] * rf[k] for k in range(3)), Fraction(0)) + t[i] for i in range(3)]
    ex_c = S.cubic(Pf, uf)
    ex_mapped = [sum((A[i][k] * ex_c[k] for k in range(3)), Fraction(0)) + t[i] for i in range(3)]
    gap = [abs(x - y) for x, y in zip(S.cubic(exact_of(Q), uf), ex_mapped)]
    bound = [bs[i] + sum((abs(to_mp(A[i][k])) * b[k] for k in range(3)), MP.mpf(0)) + to_mp(gap[i]) for i in range(3)]
    err = [abs(as_mp(x) - to_mp(y)) for x, y in zip(exact_of(s), mapped)]
    return check_errors(err, bound, "curve of A p + t vs A P(u) + t")


@law("endpoint_derivatives", "bezier.derivative", _end_cases,
     "the seed's P'(0) = 3(p1 - p0) and P'(1) = 3(p3 - p2), within the spec's bound", fixed=_end_fixed)
def _end_derivs(target, c):
    dt = dtype_of(c)
    P = c["points"]
    Pf = exact_of(P)
    worst = 0.0
    for u, (j, k) in ((0.0, (1, 0)), (1.0, (3, 2))):
        ex = dict(points=Pf, u=Fraction(u))
        _need("bezier.derivative", dt, **ex)
        r, b = _curve(target, "bezier.derivative", dt, P, cast(dt, u))
        want = [3 * (x - y) for x, y in zip(Pf[j], Pf[k])]
        err = [abs(as_mp(x) - to_mp(y)) for x, y in zip(exact_of(r), want)]
        worst = max(worst, check_errors(err, b, f"P'({u:g}) vs 3(p{j} - p{k})"))
    return worst


def _c1_cases(dtype):
    pts = st.lists(st.lists(floats(dtype, -4.0, 4.0), min_size=3, max_size=3), min_size=6, max_size=6).map(
        lambda x: cast(dtype, x))
    return st.fixed_dictionaries({"points": pts})


@law("c1", "bezier.derivative", _c1_cases,
     "two segments p0..p3 and q0..q3 with q0 = p3 and q1 = 2 p3 - p2 (p2, p3, q1 collinear, p3 the "
     "midpoint; q1 rounded to the dtype) have P'(1) = Q'(0): within the two bounds plus 3 times q1's "
     "rounding")
def _c1(target, c):
    dt = dtype_of(c)
    X = c["points"]
    p = X[:4]
    q1 = cast(dt, 2 * p[3].astype(np.float64) - p[2].astype(np.float64))
    q = np.stack([p[3], q1, X[4], X[5]]).astype(dt)
    _finite(q)
    a, ba = _curve(target, "bezier.derivative", dt, p, cast(dt, 1.0))
    b, bb = _curve(target, "bezier.derivative", dt, q, cast(dt, 0.0))
    pf = exact_of(p)
    gap = [3 * abs(to_fraction(float(x)) - (2 * y - z)) for x, y, z in zip(q1, pf[3], pf[2])]
    err = [abs(as_mp(x) - as_mp(y)) for x, y in zip(exact_of(a), exact_of(b))]
    return check_errors(err, [x + y + to_mp(g) for x, y, g in zip(ba, bb, gap)], "P'(1) vs Q'(0)")
