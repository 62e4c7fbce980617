"""Laws of chapter 5: projections and the display pipeline. The seed's projections (project.parallel,
project.perspective and their matrices) are here, with the helpers the chapter's law modules share; the
laws of view.look_at, the projection matrices and the viewport and pixels (view.*) are in
properties/views.py.

As in chapter 3 (properties/planes.py), every bound is composed from the spec bounds of what the
law composes (``bound_of``: c (u scale + eta) per component at the exact inputs actually used),
propagated exactly through what the law itself computes: products of a target's matrix with a
point are formed exactly (Fractions), their errors bounded by interval propagation
(``mv_err``: sum_j (|M_ij| + B_ij) E_j + B_ij |p_j|), and perspective divisions by the exact
quotient rule (``quot_err``). Where the law rounds (a sum of points, a point passed on to
the next stage) the rounding is known exactly and added as it is. No hand-set tolerances."""
from __future__ import annotations

import math
from fractions import Fraction

import numpy as np
from hypothesis import strategies as st

from cgconform.spec import exact as EX
from cgconform.spec import get
from cgconform.spec.exact import MP, vsub

from .accuracy import finite_or_out_of_domain as _finite
from .accuracy import (accuracy_law, as_mp, call_in_domain, component_bounds, flat, flushes, in_domain, nan_law,
                       rejects_law, skip_if_flushed)
from .law import OutOfDomain, Violation, dtype_of, law
from .strategies import case, cast, exp_range, floats, scalars, vectors

V = vectors


# --- helpers --------------------------------------------------------------------------------

def as_fractions(a):
    return EX.fractions_of(np.asarray(a))


def bound_of(fid, target, dtype, /, **ex):
    f = get(fid)
    if not in_domain(f, ex, dtype):
        raise OutOfDomain(f"{fid} out of its domain")
    return component_bounds(f, ex, dtype, flushes(target))


def bound4(fid, target, dtype, /, **ex):
    b = bound_of(fid, target, dtype, **ex)
    return [b[4 * i:4 * i + 4] for i in range(4)]


def exact_answer(fid, **ex):
    return get(fid).oracle(**ex)


def as_float(x):
    """A float for messages (inf beyond the range, never an OverflowError)."""
    return float(as_mp(x))




def call(target, fid, /, **case):
    return call_in_domain(target, get(fid), case)


def answer(target, fid, /, **case):
    """The target's answer as exact numbers, for laws whose bounds say the exact answer is finite:
    an inf or NaN there (a naive glFrustum's -2fn/(f - n) overflowing, say) is a violation."""
    got = np.asarray(call(target, fid, **case))
    if not np.all(np.isfinite(np.asarray(got, dtype=np.float64))):
        raise Violation(f"{fid} gave {got.tolist()}: not finite, though the exact answer is", math.inf,
                        severity="NaN or inf")
    return as_fractions(got)


def check_bound(err, bound, what):
    worst, at = 0.0, 0
    for i, (e, b) in enumerate(zip(err, bound)):
        e, b = as_mp(e), as_mp(b)
        r = math.inf if not MP.isfinite(e) else (float(e / b) if b > 0 else (0.0 if e == 0 else math.inf))
        if r > worst:
            worst, at = r, i
    if worst > 1:
        raise Violation(f"{what}: component {at} off by {float(as_mp(err[at])):.3g}, "
                        f"bound {float(as_mp(bound[at])):.3g}", worst)
    return worst


def abs_err(got, exact):
    out = []
    got = flat(got.tolist()) if isinstance(got, np.ndarray) else flat(got)
    for g, x in zip(got, flat(exact)):
        if isinstance(g, float) and not math.isfinite(g):
            out.append(MP.inf)
        else:
            out.append(abs(as_mp(g) - as_mp(x)))
    return out


def _is_rational(x):
    return isinstance(x, (int, Fraction))


def mv(M, p):
    """M p exactly (M nested lists, p a list): Fractions where all are rational, else mpf."""
    if all(_is_rational(x) for x in p) and all(_is_rational(m) for row in M for m in row):
        return [sum((m * x for m, x in zip(row, p)), Fraction(0)) for row in M]
    return [sum((as_mp(m) * as_mp(x) for m, x in zip(row, p)), MP.mpf(0)) for row in M]


def mv_err(M, B, p, E):
    """|M^ p^ - M p|_i <= sum_j (|M_ij| + B_ij) E_j + B_ij |p_j| for |M^ - M| <= B, |p^ - p| <= E."""
    return [sum(((abs(as_mp(m)) + b) * as_mp(e) + b * abs(as_mp(x)) for m, b, x, e in zip(row, brow, p, E)),
                MP.mpf(0)) for row, brow in zip(M, B)]


def quot_err(X, EX_, W, EW):
    """|X^/W^ - X/W| <= (E_X |W| + |X| E_W) / ((|W| - E_W) |W|), for |X^ - X| <= E_X, |W^ - W| <= E_W."""
    aW = abs(as_mp(W))
    if not aW > EW:
        raise OutOfDomain("W within its error of 0")
    return (EX_ * aW + abs(as_mp(X)) * EW) / ((aW - EW) * aW)


def homogeneous(p):
    return list(p) + [Fraction(1)]


def scalar(x, dtype):
    return np.asarray(x, dtype=dtype)


def positives(dtype, lo_exp=-30, hi_exp=30, extreme=True):
    """Positive floats: full mantissas at exponents lo..hi and, optionally, near the range's ends."""
    lo, hi = exp_range(dtype)
    exps = st.integers(lo_exp, hi_exp)
    if extreme:
        exps = st.one_of(exps, st.integers(lo + 30, hi - 30))
    return st.builds(lambda m, e: float(cast(dtype, m * 2.0 ** e)), floats(dtype, 1.0, 2.0), exps)


# --- the seed's projections ------------------------------------------------------------------

def _nonzero(dtype):
    return scalars(dtype).filter(lambda x: x != 0)


def _with_z(v, z):
    v = v.copy()
    v[2] = z
    return v


def _persp_cases(dtype):
    A = V(dtype).filter(lambda a: a[2] != 0)
    near_cop = st.builds(lambda a, k: cast(dtype, _with_z(a.astype(np.float64), 2.0 ** -k)), V(dtype),
                         st.integers(10, 140 if np.dtype(dtype) == np.float64 else 100)).filter(lambda a: a[2] != 0)
    return case(A=st.one_of(A, near_cop), d=st.one_of(_nonzero(dtype), st.sampled_from([1.0, -1.0, 2.0]).map(
        lambda x: cast(dtype, x))))


def _persp_fixed(dtype):
    """x d overflows, d / z overflows, x / z underflows: the answer is representable throughout."""
    if np.dtype(dtype) == np.float64:
        rows = [([1e300, -3e-300, 1e200], 1e-10), ([3e-320, 1.5, 1e-300], 1e-10), ([1e-200, 1e-200, 1e-300], 1e250),
                ([1e308, 1e-308, 1e308], 1e308), ([5.0, -7.0, 1e-310], 1e-300)]
    else:
        rows = [([1e38, -3e-38, 1e30], 1e-10), ([3e-44, 1.5, 1e-37], 1e-4), ([1e-30, 1e-30, 1e-37], 1e30),
                ([3e38, 1e-38, 3e38], 3e38)]
    return [{"A": cast(dtype, a), "d": cast(dtype, d)} for a, d in rows]


accuracy_law("project.perspective", _persp_cases, fixed=_persp_fixed)
nan_law("project.perspective", _persp_cases)
rejects_law("project.perspective",
            lambda dtype: case(A=st.builds(lambda a, z: cast(dtype, _with_z(a.astype(np.float64), z)), V(dtype),
                                           st.sampled_from([0.0, -0.0])), d=_nonzero(dtype)),
            "A", "must not lie in the plane z = 0 of the COP")
rejects_law("project.perspective",
            lambda dtype: case(A=V(dtype).filter(lambda a: a[2] != 0), d=st.sampled_from([0.0, -0.0]).map(
                lambda x: cast(dtype, x))), "d", "must be nonzero", name="rejects_d")

accuracy_law("project.perspective_matrix", lambda dtype: case(d=_nonzero(dtype)))
nan_law("project.perspective_matrix", lambda dtype: case(d=_nonzero(dtype)))
rejects_law("project.perspective_matrix",
            lambda dtype: st.builds(lambda z, others, i: {"d": cast(dtype, np.insert(
                                        np.asarray(others, dtype=np.float64), i, z))},
                                    st.sampled_from([0.0, -0.0]), st.lists(_nonzero(dtype).map(float), min_size=2,
                                                                           max_size=2), st.integers(0, 2)),
            "d", "must be nonzero (a batch with one zero d)")

_par_cases = lambda dtype: case(A=V(dtype), d=scalars(dtype))  # noqa: E731
accuracy_law("project.parallel", _par_cases)
nan_law("project.parallel", _par_cases)
accuracy_law("project.parallel_matrix", lambda dtype: case(d=scalars(dtype)))
nan_law("project.parallel_matrix", lambda dtype: case(d=scalars(dtype)))


def _matrix_then_divide(pid, mid):
    @law("matrix_then_divide", (pid, mid), _persp_cases if pid == "project.perspective" else _par_cases,
         f"{mid} applied to [A, 1], then divided by W (exactly, in the law), is {pid}(A, d): within "
         f"{pid}'s bound plus the matrix's bounds carried through the product and the division")
    def check(target, c):
        dt = dtype_of(c)
        A, d = c["A"], c["d"]
        Af, df = as_fractions(A), as_fractions(d)
        Bp = bound_of(pid, target, dt, A=Af, d=df)
        M = exact_answer(mid, d=df)
        BM = bound4(mid, target, dt, d=df)
        Mh = call(target, mid, d=d)
        P = call(target, pid, A=A, d=d)
        _finite(Mh)
        p = homogeneous(Af)
        clip = mv(as_fractions(Mh), p)  # the target's matrix, applied exactly
        want = mv(M, p)
        E = mv_err(M, BM, p, [0] * 4)
        if clip[3] == 0:
            raise Violation(f"{mid}(d) [A, 1] has W = 0: {np.asarray(Mh).tolist()}")
        law_R = [x / clip[3] for x in clip[:3]]
        # |P^ - law_R| <= |P^ - P| + |P - law_R| (P = want / want_W exactly)
        bound = [b + quot_err(want[i], E[i], want[3], E[3]) for i, b in enumerate(Bp)]
        return check_bound(abs_err(P, law_R), bound, f"{pid} = {np.asarray(P).tolist()}, matrix then divide = "
                                             f"{[as_float(x) for x in law_R]}")

    return check


_matrix_then_divide("project.perspective", "project.perspective_matrix")
_matrix_then_divide("project.parallel", "project.parallel_matrix")


def _xy_err(Ps, Bs, weights, exact):
    """|sum_k w_k P^_k - exact| per xy component, and its bound sum_k |w_k| B_k."""
    got = [sum((w * as_fractions(P)[i] for w, P in zip(weights, Ps)), Fraction(0)) for i in range(2)]
    bound = [sum((abs(w) * B[i] for w, B in zip(weights, Bs)), MP.mpf(0)) for i in range(2)]
    return abs_err(got, exact), bound


def _moderate(dtype):
    return V(dtype).filter(lambda a: a[2] != 0)


@law("vanishing_point", "project.perspective",
     lambda dtype: st.builds(lambda a, b, d: {"A": a, "A2": b, "d": d}, _moderate(dtype), _moderate(dtype),
                             _nonzero(dtype)),
     "the image of the line through A and A2 (direction v = A2 - A, exact, v_z != 0) passes through the "
     "vanishing point (d v_x / v_z, d v_y / v_z), which depends on v alone: parallel lines meet there. "
     "The 2D cross product (P2 - P1) x (VP - P1) is 0 exactly; the bound carries both points' bounds "
     "through it")
def _vanishing(target, c):
    dt = dtype_of(c)
    A, A2, d = c["A"], c["A2"], c["d"]
    Af, A2f, df = as_fractions(A), as_fractions(A2), as_fractions(d)
    v = vsub(A2f, Af)
    if v[2] == 0:
        raise OutOfDomain("v parallel to the PP: no vanishing point")
    VP = [df * v[0] / v[2], df * v[1] / v[2]]
    B1 = bound_of("project.perspective", target, dt, A=Af, d=df)
    B2 = bound_of("project.perspective", target, dt, A=A2f, d=df)
    P1 = as_fractions(call(target, "project.perspective", A=A, d=d))
    P2 = as_fractions(call(target, "project.perspective", A=A2, d=d))
    X1, X2 = exact_answer("project.perspective", A=Af, d=df), exact_answer("project.perspective", A=A2f, d=df)
    a = [X2[i] - X1[i] for i in range(2)]
    b = [VP[i] - X1[i] for i in range(2)]
    Ea = [as_mp(B1[i]) + as_mp(B2[i]) for i in range(2)]
    Eb = [as_mp(B1[i]) for i in range(2)]
    ah = [P2[i] - P1[i] for i in range(2)]
    bh = [VP[i] - P1[i] for i in range(2)]
    cross = ah[0] * bh[1] - ah[1] * bh[0]
    bound = (abs(as_mp(a[0])) * Eb[1] + Ea[0] * abs(as_mp(b[1])) + Ea[0] * Eb[1]
             + abs(as_mp(a[1])) * Eb[0] + Ea[1] * abs(as_mp(b[0])) + Ea[1] * Eb[0])
    return check_bound([abs(as_mp(cross))], [bound], f"(P2 - P1) x (VP - P1) for P1 = {[as_float(x) for x in P1]}, "
                                              f"P2 = {[as_float(x) for x in P2]}, VP = {[as_float(x) for x in VP]}")


def _mid(A, B):
    with np.errstate(all="ignore"):
        M = (0.5 * A + 0.5 * B).astype(A.dtype)
    _finite(M)
    return M


def _midpoint_law(fid, name, doc):
    strat = _moderate if fid == "project.perspective" else V

    @law(name, fid, lambda dtype: case(A=strat(dtype), B=strat(dtype), d=_nonzero(dtype)), doc)
    def check(target, c):
        dt = dtype_of(c)
        A, B, d = c["A"], c["B"], c["d"]
        M = _mid(A, B)
        skip_if_flushed(target, {"M": M})
        if fid == "project.perspective" and M[2] == 0:
            raise OutOfDomain("the midpoint lies in the plane of the COP")
        df = as_fractions(d)
        pts = [as_fractions(M), as_fractions(A), as_fractions(B)]
        Bs = [bound_of(fid, target, dt, A=p, d=df) for p in pts]
        Ps = [call(target, fid, A=x, d=d) for x in (M, A, B)]
        _finite(*Ps)
        X = [exact_answer(fid, A=p, d=df) for p in pts]
        delta = [X[0][i] - (X[1][i] + X[2][i]) / 2 for i in range(2)]  # exact: 0 for parallel, but for
        # the law's rounding of M (which moves P(M) by exactly that much)
        err, bound = _xy_err(Ps, Bs, [1, Fraction(-1, 2), Fraction(-1, 2)], delta)
        return check_bound(err, bound, f"P(M) - (P(A) + P(B))/2 against the exact {[as_float(x) for x in delta]}")

    return check


_midpoint_law("project.perspective", "midpoint_not_preserved",
              "the image of the midpoint M of A, B is not the midpoint of the images when z_A != z_B: "
              "P(M) - (P(A) + P(B))/2 equals its exact (nonzero) value within the three points' bounds")
_midpoint_law("project.parallel", "midpoint",
              "the image of the midpoint M = as_float((A + B)/2) is the midpoint of the images, up to the exact "
              "effect of rounding M (its xy offset from (A + B)/2), within the three points' bounds")


def _size_law(fid, name, factor, doc):
    def strategy(dtype):
        return st.builds(lambda a, b: {"A": a, "B": cast(dtype, _with_z(b.astype(np.float64), float(a[2]))),
                                       "d": None}, _moderate(dtype), V(dtype)).flatmap(
            lambda c: _nonzero(dtype).map(lambda d: dict(c, d=d)))

    @law(name, fid, strategy, doc)
    def check(target, c):
        dt = dtype_of(c)
        A, B, d = c["A"], c["B"], c["d"]
        with np.errstate(all="ignore"):
            A2, B2 = _with_z(A, A[2] * 2), _with_z(B, B[2] * 2)
        _finite(A2, B2)
        df = as_fractions(d)
        pts = [as_fractions(A2), as_fractions(B2), as_fractions(A), as_fractions(B)]
        Bs = [bound_of(fid, target, dt, A=p, d=df) for p in pts]
        Ps = [call(target, fid, A=x, d=d) for x in (A2, B2, A, B)]
        _finite(*Ps)
        # (P(B2) - P(A2)) - factor (P(B) - P(A)) = 0 exactly
        err, bound = _xy_err(Ps, Bs, [-1, 1, factor, -factor], [0, 0])
        return check_bound(err, bound, f"the segment at depth 2z against {float(factor)} x the one at depth z")

    return check


_size_law("project.perspective", "size_halves", Fraction(1, 2),
          "a segment AB at depth z (z_A = z_B) projects to half its size when moved to depth 2z: "
          "P(B') - P(A') = (P(B) - P(A))/2 exactly, within the four points' bounds")
_size_law("project.parallel", "size_unchanged", Fraction(1),
          "a segment AB at depth z projects to the same vector at depth 2z: the size does not depend "
          "on the distance (within the four points' bounds)")


@law("parallel_lines", "project.parallel",
     lambda dtype: case(A=V(dtype), B=V(dtype), v=V(dtype), d=scalars(dtype)),
     "parallel segments (A, A + v) and (B, B + v) (the sums rounded in the law, exactly accounted for) "
     "project to parallel, indeed equal, vectors: P(A2) - P(A) - (P(B2) - P(B)) = ((A2 - A) - (B2 - B))_xy")
def _parallel_lines(target, c):
    dt = dtype_of(c)
    A, B, v, d = c["A"], c["B"], c["v"], c["d"]
    with np.errstate(all="ignore"):
        A2, B2 = (A + v).astype(dt), (B + v).astype(dt)
    _finite(A2, B2)
    skip_if_flushed(target, {"A2": A2, "B2": B2})
    df = as_fractions(d)
    pts = [as_fractions(A2), as_fractions(A), as_fractions(B2), as_fractions(B)]
    Bs = [bound_of("project.parallel", target, dt, A=p, d=df) for p in pts]
    Ps = [call(target, "project.parallel", A=x, d=d) for x in (A2, A, B2, B)]
    exact = [(pts[0][i] - pts[1][i]) - (pts[2][i] - pts[3][i]) for i in range(2)]
    err, bound = _xy_err(Ps, Bs, [1, -1, -1, 1], exact)
    return check_bound(err, bound, "the two projected directions differ")
