"""Laws of chapter 2: dot and cross products, norm, distance, normalisation, angle,
perpendicularity, projections."""
from __future__ import annotations

import math
from fractions import Fraction

import numpy as np
from hypothesis import strategies as st

from cgconform.spec import crmath as cr
from cgconform.spec import exact as X
from cgconform.spec import get

from .accuracy import (accuracy_law, call_in_domain, component_bounds, eta_for, examples_law, flushes, nan_law,
                       rejects_law)
from .law import OutOfDomain, Violation, law
from .strategies import case, cast, full_mantissas, nonzero_vectors, pairs, vectors

V = vectors


def _pair_cases(dtype, a="P", b="Q"):
    return pairs(dtype).map(lambda pq: {a: pq[0], b: pq[1]})


def _nonzero_pair_cases(dtype, a="P", b="Q"):
    return _pair_cases(dtype, a, b).filter(lambda c: np.any(c[a] != 0) and np.any(c[b] != 0))


def C(fid: str) -> float:
    """The spec's constant c for an ID: hand-written laws compose the spec's own bounds."""
    return get(fid).tolerance.c


def _f64(x):
    return np.asarray(x, dtype=np.float64)


def _check_exact(err: Fraction, bound: Fraction, what: str) -> float:
    """err <= bound for exact (Fraction) values, whatever their size."""
    if bound == 0:
        bound = Fraction(1, 10 ** 400)
    ratio = err / bound
    if ratio > 1:
        raise Violation(f"{what}: error {float(X.to_mp(err)):.3g} above the bound {float(X.to_mp(bound)):.3g}",
                        float(X.to_mp(ratio)))
    return float(ratio)


def _check(err, bound, what):
    """err <= bound componentwise, else Violation; returns the worst ratio."""
    err, bound = np.atleast_1d(_f64(err)), np.atleast_1d(_f64(bound))
    if not np.all(np.isfinite(err)):
        raise Violation(f"{what}: not finite", math.inf, severity="NaN or inf")
    ratio = float(np.max(err / bound))
    if ratio > 1:
        raise Violation(f"{what}: error {np.max(err):.3g} above the bound "
                        f"{float(bound[np.argmax(err / bound)]):.3g}", ratio)
    return ratio


# --- dot product -----------------------------------------------------------------------------

accuracy_law("euclid.dot", _pair_cases)
nan_law("euclid.dot", _pair_cases)
examples_law("euclid.dot")


@law("commutative", "euclid.dot", _pair_cases, "P . Q = Q . P, bit for bit")
def _dot_commutative(target, c):
    a = target.call("euclid.dot", P=c["P"], Q=c["Q"])
    b = target.call("euclid.dot", P=c["Q"], Q=c["P"])
    if not np.array_equal(a, b, equal_nan=True):
        raise Violation(f"P . Q = {a!r} but Q . P = {b!r}")


@law("geometric_form", ("euclid.dot", "euclid.norm", "euclid.angle"), _nonzero_pair_cases,
     "P . Q = |P||Q| cos(a), within the sum of the three operations' bounds")
def _dot_geometric(target, c):
    P, Q = c["P"], c["Q"]
    d = call_in_domain(target, get("euclid.dot"), c)
    nP = target.call("euclid.norm", P=P)
    nQ = target.call("euclid.norm", P=Q)
    a = target.call("euclid.angle", P=P, Q=Q)
    if not all(np.isfinite(x) for x in (d, nP, nQ)) or nP * nQ == 0 or not np.isfinite(float(nP) * float(nQ)):
        raise OutOfDomain("overflow or underflow")
    u, eta = X.unit_roundoff(P.dtype), eta_for(target, P.dtype)
    S = float(np.sum(np.abs(_f64(P) * _f64(Q))))
    NN, al = float(nP) * float(nQ), float(a)
    # dot: c u S; each norm: c u relative; the angle: c u (1 + a) absolute, so cos moves by
    # |sin a| c u (1 + a); the products in float64 here: 2 * 2^-53 relative.
    bound = (C("euclid.dot") * (u * S + eta) + 3 * eta +
             NN * (2 * C("euclid.norm") * u + C("euclid.angle") * u * (1 + al) * abs(cr.sin(al)) + 2 ** -51))
    return _check(abs(float(d) - NN * cr.cos(al)), bound, "P . Q vs |P||Q| cos a")


# --- norm, distance --------------------------------------------------------------------------

def _vector_case(dtype):
    return case(P=V(dtype))


accuracy_law("euclid.norm", _vector_case)
nan_law("euclid.norm", _vector_case)


def _pow2_scaled(dtype):
    return st.builds(lambda v, k: {"P": v, "k": k}, nonzero_vectors(dtype), st.integers(-1100, 1100))


def _scaled_by(P, k):
    """2^k P, when every component stays a normal float (then the scaling is exact)."""
    Pk = np.ldexp(_f64(P), k)
    fi = np.finfo(P.dtype)
    nz = P != 0
    if np.any(np.abs(Pk[nz]) < fi.tiny) or np.any(np.abs(Pk) > fi.max / 4) or np.any(np.abs(P[nz]) < fi.tiny):
        raise OutOfDomain("2^k P leaves the normal range")
    return Pk.astype(P.dtype)


@law("power_of_two_scaling", "euclid.norm", _pow2_scaled,
     "|2^k P| = 2^k |P| bit for bit, whenever 2^k P and 2^k |P| are normal floats: tiny and huge "
     "vectors are measured as accurately as any other")
def _norm_pow2(target, c):
    P, k = c["P"], c["k"]
    Pk = _scaled_by(P, k)
    a = target.call("euclid.norm", P=P)
    b = target.call("euclid.norm", P=Pk)
    want = np.ldexp(_f64(a), k)
    if not (np.finfo(P.dtype).tiny <= abs(want) <= np.finfo(P.dtype).max):
        raise OutOfDomain("2^k |P| leaves the normal range")
    if float(b) != float(want):
        raise Violation(f"|P| = {float(a)!r} but |2^{k} P| = {float(b)!r}, not {float(want)!r}")


@law("triangle_inequality", ("euclid.norm", "affine.vector_sum"), _pair_cases,
     "|P + Q| <= |P| + |Q|, up to the norms' bounds (and u for the sum's rounding)")
def _triangle(target, c):
    P, Q = c["P"], c["Q"]
    S = target.call("affine.vector_sum", P=P, Q=Q)
    if not np.all(np.isfinite(S)):
        raise OutOfDomain("P + Q overflows")
    n_s, n_p, n_q = (float(target.call("euclid.norm", P=x)) for x in (S, P, Q))
    if not all(map(math.isfinite, (n_s, n_p, n_q))):
        raise Violation(f"norms {n_s}, {n_p}, {n_q} not finite", math.inf, severity="NaN or inf")
    u, eta = X.unit_roundoff(P.dtype), eta_for(target, P.dtype)
    cn = C("euclid.norm")
    bound = u * ((cn + 1) * n_s + cn * (n_p + n_q)) + 3 * (cn + 1) * eta + 2 ** -52 * (n_p + n_q)
    excess = max(0.0, n_s - (n_p + n_q))
    return _check(excess, bound, f"|P + Q| = {n_s} > |P| + |Q| = {n_p + n_q}")


def _point_pair(dtype):
    return st.one_of(case(A=V(dtype), B=V(dtype)), _pair_cases(dtype, "A", "B"))


accuracy_law("euclid.distance", _point_pair)
nan_law("euclid.distance", _point_pair)


@law("symmetric", "euclid.distance", _point_pair, "|A, B| = |B, A|, bit for bit")
def _distance_symmetric(target, c):
    a = target.call("euclid.distance", A=c["A"], B=c["B"])
    b = target.call("euclid.distance", A=c["B"], B=c["A"])
    if not np.array_equal(a, b, equal_nan=True):
        raise Violation(f"|A, B| = {a!r} but |B, A| = {b!r}")


@law("zero_for_same_point", "euclid.distance", lambda dtype: case(A=V(dtype)), "|A, A| = 0 exactly")
def _distance_zero(target, c):
    d = target.call("euclid.distance", A=c["A"], B=c["A"])
    if float(d) != 0:
        raise Violation(f"|A, A| = {float(d)!r}")


# --- normalize -------------------------------------------------------------------------------

def _nonzero_case(dtype):
    return case(P=nonzero_vectors(dtype))


def _zero_case(dtype):
    return st.sampled_from([0.0, -0.0]).flatmap(
        lambda z: st.builds(lambda signs: {"P": cast(dtype, [z * s for s in signs])},
                            st.lists(st.sampled_from((1.0, -1.0)), min_size=3, max_size=3)))


accuracy_law("euclid.normalize", _nonzero_case)
nan_law("euclid.normalize", _nonzero_case)
examples_law("euclid.normalize")
rejects_law("euclid.normalize", _zero_case, "P", "must be a nonzero vector")


@law("unit_length", ("euclid.normalize",), _nonzero_case,
     "|P'| = 1 within the bound: each component is within c u (relative) of exact, so |P'|^2 "
     "(summed exactly here) is within 2 c u of 1")
def _unit_length(target, c):
    n = call_in_domain(target, get("euclid.normalize"), c)
    if not np.all(np.isfinite(n)):
        raise Violation(f"normalize({c['P'].tolist()}) = {n.tolist()}", math.inf)
    sq = sum((X.to_fraction(x) ** 2 for x in n.tolist()), Fraction(0))
    u = X.unit_roundoff(c["P"].dtype)
    return _check(abs(float(sq - 1)), 2 * C("euclid.normalize") * u * 1.01, "|P'|^2 - 1")


@law("power_of_two_scaling", "euclid.normalize", _pow2_scaled,
     "normalize(2^k P) = normalize(P) bit for bit whenever 2^k P is normal: the direction does not "
     "depend on the size")
def _normalize_pow2(target, c):
    P, k = c["P"], c["k"]
    Pk = _scaled_by(P, k)
    a = target.call("euclid.normalize", P=P)
    b = target.call("euclid.normalize", P=Pk)
    if not np.array_equal(a, b):
        raise Violation(f"normalize(P) = {a.tolist()} but normalize(2^{k} P) = {b.tolist()}")


# --- angle -----------------------------------------------------------------------------------

accuracy_law("euclid.angle", _nonzero_pair_cases)
nan_law("euclid.angle", _nonzero_pair_cases)
examples_law("euclid.angle")
rejects_law("euclid.angle", lambda dtype: st.builds(lambda z, q: {"P": z["P"], "Q": q}, _zero_case(dtype),
                                                     nonzero_vectors(dtype)), "P", "must be a nonzero vector")


@law("symmetric_and_in_range", "euclid.angle", _nonzero_pair_cases,
     "angle(P, Q) = angle(Q, P) bit for bit, and lies in [0, pi]")
def _angle_symmetric(target, c):
    a = float(target.call("euclid.angle", P=c["P"], Q=c["Q"]))
    b = float(target.call("euclid.angle", P=c["Q"], Q=c["P"]))
    if a != b:
        raise Violation(f"angle(P, Q) = {a!r} but angle(Q, P) = {b!r}")
    if not 0 <= a <= float(np.asarray(np.pi, dtype=c["P"].dtype)):
        raise Violation(f"angle {a!r} outside [0, pi]")


# --- perpendicular ---------------------------------------------------------------------------

def _exactly_perpendicular(dtype):
    """P . Q = 0 exactly, yet the float products round, so a computed P . Q is not 0:
    P = (p1, 2^i, 2^j), Q = (q1, -fl(p1 q1) / 2^i, (fl(p1 q1) - p1 q1) / 2^j); the product's
    rounding error is itself a float (no underflow here), and so is every Q component."""
    def build(p1, q1, i, j, perm, shift):
        p1, q1 = float(cast(dtype, p1)), float(cast(dtype, q1))
        prod = float(cast(dtype, p1 * q1)) if dtype == np.float32 else p1 * q1
        exact_err = Fraction(prod) - Fraction(p1) * Fraction(q1)
        P = [p1, 2.0 ** i, 2.0 ** j]
        Q = [q1, float(-Fraction(prod) / Fraction(2) ** i), float(exact_err / Fraction(2) ** j)]
        if float(cast(dtype, Q[2])) != float(exact_err / Fraction(2) ** j):
            return None
        # scaling P by 2^shift is exact and keeps P . Q = 0
        return {"P": cast(dtype, [math.ldexp(P[k], shift) for k in perm]), "Q": cast(dtype, [Q[k] for k in perm])}

    # sums run left to right, so the rounding error term is put last most of the time (summed
    # earlier, it is absorbed and the computed dot product is exactly 0)
    order = st.one_of(st.sampled_from([[0, 1, 2], [1, 0, 2]]), st.permutations([0, 1, 2]))
    wide = 60 if np.dtype(dtype) == np.float32 else 400
    return st.builds(build, full_mantissas(dtype), full_mantissas(dtype), st.integers(-6, 6),
                     st.integers(-6, 6), order, st.integers(-wide, wide)).filter(lambda c: c is not None)


def _perpendicular_cases(dtype):
    return st.one_of(_exactly_perpendicular(dtype), _pair_cases(dtype))


accuracy_law("euclid.perpendicular", _perpendicular_cases,
             doc="exactly perpendicular vectors always answer True, clearly non-perpendicular ones False")
nan_law("euclid.perpendicular", _pair_cases)
examples_law("euclid.perpendicular")


# --- projections -----------------------------------------------------------------------------

def _projection_cases(dtype):
    return _pair_cases(dtype, "A", "B").filter(lambda c: np.any(c["B"] != 0))


def _zero_B(dtype):
    return st.builds(lambda a, z: {"A": a, "B": z["P"]}, V(dtype), _zero_case(dtype))


for _fid in ("euclid.scalar_projection", "euclid.vector_projection"):
    accuracy_law(_fid, _projection_cases)
    nan_law(_fid, _projection_cases)
    rejects_law(_fid, _zero_B, "B", "must be a nonzero vector")


def _pow2_B(dtype):
    return st.builds(lambda c, k: dict(c, k=k), _projection_cases(dtype), st.integers(-1100, 1100))


@law("independent_of_B_length", "euclid.scalar_projection", _pow2_B,
     "comp_{2^k B} A = comp_B A bit for bit whenever 2^k B is normal: only B's direction matters")
def _comp_pow2(target, c):
    A, B, k = c["A"], c["B"], c["k"]
    Bk = _scaled_by(B, k)
    a = target.call("euclid.scalar_projection", A=A, B=B)
    b = target.call("euclid.scalar_projection", A=A, B=Bk)
    if not np.array_equal(a, b, equal_nan=True):
        raise Violation(f"comp_B A = {float(a)!r} but comp_(2^{k} B) A = {float(b)!r}")


@law("residual_perpendicular", "euclid.vector_projection", _projection_cases,
     "A - proj_B A is perpendicular to B: |(A - p) . B| (exact, from the computed p) is within the "
     "projection's bound times |B|")
def _residual_perp(target, c):
    A, B = c["A"], c["B"]
    p = call_in_domain(target, get("euclid.vector_projection"), c)
    f = get("euclid.vector_projection")
    ex = {"A": X.fractions_of(A), "B": X.fractions_of(B)}
    if not all(abs(X.to_fraction(v)) <= X.fmt(A.dtype)[2] for v in f.oracle(**ex)):
        raise OutOfDomain("projection overflows")
    if not np.all(np.isfinite(p)):
        raise Violation(f"proj = {p.tolist()}", math.inf)
    # exact A . B - p . B = (proj_exact - p) . B: at most sum_i bound_i |B_i|
    r = abs(X.vdot(X.vsub(ex["A"], X.fractions_of(p)), ex["B"]))
    bounds = component_bounds(f, ex, A.dtype, flushes(target))
    bound = sum((X.to_fraction(bi) * abs(b) for bi, b in zip(bounds, ex["B"])), Fraction(0))
    return _check_exact(r, bound, "(A - proj_B A) . B")


# --- cross product ---------------------------------------------------------------------------

accuracy_law("euclid.cross", _pair_cases)
nan_law("euclid.cross", _pair_cases)
examples_law("euclid.cross")


@law("anticommutative", "euclid.cross", _pair_cases, "Q x P = -(P x Q), bit for bit")
def _anticommutative(target, c):
    a = target.call("euclid.cross", P=c["P"], Q=c["Q"])
    b = target.call("euclid.cross", P=c["Q"], Q=c["P"])
    if not np.array_equal(a, -b, equal_nan=True):
        raise Violation(f"P x Q = {a.tolist()} but Q x P = {b.tolist()}")


def _cross_and_bound(target, c):
    """The computed R = P x Q, exact inputs, and the per-component bound of R."""
    f = get("euclid.cross")
    R = call_in_domain(target, f, c)
    ex = {"P": X.fractions_of(c["P"]), "Q": X.fractions_of(c["Q"])}
    fmax = X.fmt(c["P"].dtype)[2]
    if any(abs(s) > fmax for s in f.tolerance.scale(**ex)):
        raise OutOfDomain("products overflow")
    bounds = [X.to_fraction(b) for b in component_bounds(f, ex, c["P"].dtype, flushes(target))]
    if not np.all(np.isfinite(R)):
        raise Violation(f"P x Q = {R.tolist()}", math.inf)
    return [X.to_fraction(x) for x in R.tolist()], ex, bounds


@law("orthogonal", "euclid.cross", _pair_cases,
     "P . (P x Q) = Q . (P x Q) = 0: evaluated exactly on the computed R, within sum_i |P_i| bound_i")
def _orthogonal(target, c):
    R, ex, bounds = _cross_and_bound(target, c)
    worst = 0.0
    for name in ("P", "Q"):
        v = ex[name]
        err = abs(X.vdot(v, R))
        bound = sum((abs(a) * b for a, b in zip(v, bounds)), Fraction(0))
        worst = max(worst, _check_exact(err, bound, f"{name} . (P x Q)"))
    return worst


@law("right_handed", "euclid.cross", _pair_cases,
     "det[P, Q, P x Q] = |P x Q|^2 >= 0: (P, Q, P x Q) is a right-handed basis when P, Q are not "
     "parallel; checked exactly as R . (P x Q)_exact >= -sum_i |(P x Q)_i| bound_i")
def _right_handed(target, c):
    R, ex, bounds = _cross_and_bound(target, c)
    exact = X.vcross(ex["P"], ex["Q"])
    det = X.vdot(R, exact)
    slack = sum((abs(e) * b for e, b in zip(exact, bounds)), Fraction(0))
    if det < -slack:
        raise Violation(f"det[P, Q, P x Q] = {float(det):.3g} < 0: a left-handed product", math.inf)
    return None


@law("zero_iff_parallel", "euclid.cross",
     lambda dtype: st.builds(lambda p, k, sign: {"P": p, "k": k, "sign": sign},
                             V(dtype), st.integers(-8, 8), st.sampled_from((1.0, -1.0))),
     "P x (s P) = 0 exactly for s = +-2^k (the products are exact, so the differences are 0)")
def _parallel_zero(target, c):
    P = c["P"]
    Q64 = _f64(P) * 2.0 ** c["k"] * c["sign"]
    Q = Q64.astype(P.dtype)
    fi = np.finfo(P.dtype)
    prods = np.abs(np.outer(_f64(P), Q64))
    if (not np.array_equal(_f64(Q), Q64) or np.any((prods > 0) & (prods < fi.tiny))
            or np.any(prods > fi.max) or np.any((P != 0) & (np.abs(P) < fi.tiny))):
        raise OutOfDomain("the scaling or the products leave the normal range")
    R = target.call("euclid.cross", P=P, Q=Q)
    if np.any(R != 0):
        raise Violation(f"P x (s P) = {R.tolist()} for P = {P.tolist()}, s = {c['sign'] * 2.0 ** c['k']}")


@law("magnitude", ("euclid.cross", "euclid.norm", "euclid.angle"), _nonzero_pair_cases,
     "|P x Q| = |P||Q| sin(a), within the sum of the operations' bounds")
def _magnitude(target, c):
    P, Q = c["P"], c["Q"]
    R = target.call("euclid.cross", P=P, Q=Q)
    nR, nP, nQ = (float(target.call("euclid.norm", P=x)) for x in (R, P, Q))
    al = float(target.call("euclid.angle", P=P, Q=Q))
    NN = nP * nQ
    if not all(map(math.isfinite, (nR, NN))) or NN == 0 or not np.all(np.isfinite(R)):
        raise OutOfDomain("overflow or underflow")
    u, eta = X.unit_roundoff(P.dtype), eta_for(target, P.dtype)
    s = cr.hypot(*(float(x) for x in get("euclid.cross").tolerance.scale(P=X.fractions_of(P), Q=X.fractions_of(Q))))
    if not math.isfinite(s):
        raise OutOfDomain("the products overflow")
    # |R|: c_norm u |R| + the cross's c u per component (c u |s|); right side: two norms'
    # c_norm u, sin moves by |cos a| c_angle u (1 + a); float64 products here: 2^-51 relative.
    cn = C("euclid.norm")
    bound = (cn * u * nR + C("euclid.cross") * u * s + 20 * eta +
             NN * (2 * cn * u + C("euclid.angle") * u * (1 + al) * abs(cr.cos(al)) + 2 ** -51))
    return _check(abs(nR - NN * cr.sin(al)), bound, "|P x Q| vs |P||Q| sin a")
