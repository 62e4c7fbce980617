"""Laws of chapter 3: the parametric plane and the normal form, membership, mirroring and
reflection, distances from a plane (plane.parametric, plane.residual, plane.contains,
plane.mirror_about_normal, plane.reflect, plane.point_distance); with the helpers and strategies
that the chapter's other law modules (lines, polygons) share.

Every bound below is the sum of the spec bounds of what the law composes (``_bound``: the spec's
c (u scale + eta) per component, at the exact inputs that were actually used), plus the exact
effect of what the law itself rounds or of a unit vector that is unit only to within rounding
(eps = |n|^2 - 1, computed exactly). No hand-set tolerances."""
from __future__ import annotations

import numpy as np
from hypothesis import strategies as st

from cgconform.spec import crmath as cr
from cgconform.spec import exact as EX
from cgconform.spec import get
from cgconform.spec.exact import MP, to_fraction, to_mp, unit_roundoff, vcross, vdot, vnorm, vsub

from .accuracy import finite_or_out_of_domain as _finite
from .accuracy import (accuracy_law, call_in_domain, flushes, nan_law,
                       rejects_law, skip_if_flushed)
from .law import OutOfDomain, Violation, dtype_of, law
from .accuracy import abs_errors as _err, as_mp as _mp, check_errors as _check, exact_of as _fr, spec_bounds as _bound
from .strategies import case, cast, exp_range, floats, pairs, parameters, scalars, unit_vectors, vectors

V = vectors
U = unit_vectors


# --- helpers --------------------------------------------------------------------------------

def mpnorm(xs):
    return MP.sqrt(sum((_mp(x) ** 2 for x in xs), MP.mpf(0)))




def _eps(nf):
    """|n|^2 - 1, exactly: how far a float 'unit' vector is from unit."""
    return vdot(nf, nf) - 1


def rounding_of_step(B, t, d, dtype):
    """Q = fl(B + fl(t d)), computed here in numpy (gradual underflow). Returns Q and, per
    component, a bound on |Q_i - B_i - t d_i|: u|t d_i| + eta for the product, u(1 + u)|Q_i| for
    the sum (the exact sum is Q_i / (1 + delta))."""
    with np.errstate(all="ignore"):
        Q = (B + t * d).astype(dtype)
    _finite(Q)
    u = to_mp(EX.unit_roundoff(dtype))
    eta = to_mp(EX.eta(dtype))
    tf, df, Qf = to_fraction(t), _fr(d), _fr(Q)
    e = [u * _mp(abs(tf * x)) + eta + u * (1 + u) * _mp(abs(q)) for x, q in zip(df, Qf)]
    return Q, e


def _scalar(x, dtype):
    return np.asarray(x, dtype=dtype)


# --- strategies -----------------------------------------------------------------------------

def non_unit(dtype):
    """Vectors clearly not unit: ||n| - 1| >= 64u (impl's check rejects beyond ~12u), zero,
    scaled unit vectors (2, 1/2, 1 +- 2^-j) and generic vectors."""
    p = EX.fmt(dtype)[0]  # 53, 24: -log2 u
    u = unit_roundoff(dtype)
    factor = st.one_of(st.sampled_from([0.0, 2.0, 0.5, -3.0, 1e3, 1e-3]),
                       st.integers(2, p - 7).flatmap(lambda j: st.sampled_from([1 + 2.0 ** -j, 1 - 2.0 ** -j])))
    scaled = st.builds(lambda n, f: cast(dtype, n.astype(np.float64) * f), U(dtype), factor)

    def far(v):
        with np.errstate(all="ignore"):
            return np.all(np.isfinite(v)) and not abs(cr.norm(v.astype(np.float64)) - 1) < 64 * u

    return st.one_of(scaled, V(dtype)).filter(far)


def _in_plane_vector(dtype, n, which, k):
    """A nonzero float vector exactly orthogonal to n (checked exactly), or None; and the index of
    a zero component (None for the three-term one). which: (n_y, -n_x, 0), (0, n_z, -n_y),
    (-n_z, 0, n_x), or n x sign(n), whose components are differences of same-signed components
    (exact by Sterbenz when they are within a factor 2 of each other, as for near-diagonal n)
    and whose three products with n round differently."""
    nx, ny, nz = (float(c) for c in n)
    s = 2.0 ** k
    with np.errstate(all="ignore"):
        if which < 3:
            a, b, c, zero = ((ny, -nx, 0.0, 2), (0.0, nz, -ny, 0), (-nz, 0.0, nx, 1))[which]
        else:
            sx, sy, sz = (1.0 if x >= 0 else -1.0 for x in (nx, ny, nz))
            a, b, c = (float(cast(dtype, x)) for x in (ny * sz - nz * sy, nz * sx - nx * sz, nx * sy - ny * sx))
            zero = None
        D = cast(dtype, np.array([a, b, c]) * s)
    if not np.all(np.isfinite(D)) or not np.any(D != 0):
        return None, None
    if vdot(_fr(D), _fr(n)) != 0:
        return None, None
    return D, zero


def _diagonal_units(dtype):
    """Unit vectors near a diagonal (+-1, +-1, +-1)/sqrt(3), components distinct in magnitude
    but within a factor 2 of each other."""
    def unit(signs, order, d):
        v = np.asarray(signs) * (1 + np.array([0.0, 0.125, 0.25])[list(order)] + 0.1 * np.asarray(d))
        return cr.unit(v, dtype)

    return st.builds(unit, st.tuples(*[st.sampled_from([1.0, -1.0])] * 3), st.permutations([0, 1, 2]),
                     st.lists(floats(np.float64, -0.3, 0.3), min_size=3, max_size=3))


def _in_plane(dtype):
    """(n, D): D a nonzero vector exactly orthogonal to the unit vector n, at several scales."""
    lo, hi = exp_range(dtype)
    k = st.one_of(st.integers(-8, 8), st.integers(lo + 60, hi - 4))
    axis_zero = st.tuples(U(dtype), st.integers(0, 2), k)
    three_term = st.tuples(_diagonal_units(dtype), st.just(3), k)
    return st.one_of(three_term, axis_zero).map(lambda t: (t[0], *_in_plane_vector(dtype, *t))).filter(
        lambda t: t[1] is not None)


def _on_plane(dtype):
    """Points X exactly on the plane (A, n): X - A = D exactly, D exactly orthogonal to n. A is
    anything along the axis where D is 0 (so that A + D is exact), or 0, D, -D."""
    def build(t, alpha, pick):
        n, D, zero = t
        if zero is not None:
            A = np.zeros(3, dtype=dtype)
            A[zero] = alpha
        else:
            A = cast(dtype, [D, -D, np.zeros(3)][pick % 3])
        with np.errstate(all="ignore"):
            X = (A + D).astype(dtype)
        if not np.all(np.isfinite(X)) or vdot(vsub(_fr(X), _fr(A)), _fr(n)) != 0:
            return None
        return {"X": X, "A": A, "n": n}

    return st.builds(build, _in_plane(dtype), floats(dtype), st.integers(0, 2)).filter(lambda c: c is not None)


def _near_plane(dtype):
    """X = A + D + t n, D orthogonal to n up to rounding, |t| from |D| down to far below its
    rounding: the membership test's boundary."""
    def build(n, A, m, k, sign):
        with np.errstate(all="ignore"):
            n64 = n.astype(np.float64)
            D = np.cross(n64, m.astype(np.float64))
            t = sign * 2.0 ** -k * cr.norm(D)
            X = cast(dtype, A.astype(np.float64) + D + t * n64)
        return {"X": X, "A": A, "n": n}

    return st.builds(build, U(dtype), V(dtype), V(dtype), st.integers(0, 70), st.sampled_from([1.0, -1.0, 0.0])).filter(
        lambda c: np.all(np.isfinite(c["X"])))


def _plane_cases(dtype, names=("X", "A", "n"), exactly_on=True):
    """Generic, exactly-on-plane and near-plane cases. ``exactly_on=False`` leaves the exact ones
    out: accuracy.measure() crashes (OverflowError in float(error / ulp(0))) formatting its
    message when the exact result is 0 and the computed one is not, which is the normal case
    there; the zero_on_plane law checks them against the same spec bound."""
    a, b, n = names

    def rename(c):
        return {a: c["X"], b: c["A"], n: c["n"]}

    generic = case(X=V(dtype), A=V(dtype), n=U(dtype))
    parts = (generic, _on_plane(dtype), _near_plane(dtype)) if exactly_on else (generic, _near_plane(dtype))
    return st.one_of(*parts).map(rename)


def line_parameters(dtype):
    return st.one_of(parameters(dtype, -4.0, 4.0), scalars(dtype))


# --- plane.parametric -----------------------------------------------------------------------

def _parametric_cases(dtype):
    return st.builds(lambda A, pq, u, v: {"A": A, "P": pq[0], "Q": pq[1], "u": u, "v": v},
                     V(dtype), pairs(dtype), line_parameters(dtype), line_parameters(dtype))


accuracy_law("plane.parametric", _parametric_cases)
nan_law("plane.parametric", _parametric_cases)


@law("corners", "plane.parametric", lambda dtype: case(A=V(dtype), P=V(dtype), Q=V(dtype)),
     "R(0, 0) = A, R(1, 0) = A + P and R(0, 1) = A + Q, bit for bit (each one correctly rounded sum)")
def _corners(target, c):
    A, P, Q = c["A"], c["P"], c["Q"]
    dt = A.dtype
    with np.errstate(all="ignore"):
        want = {(0, 0): A, (1, 0): (A + P).astype(dt), (0, 1): (A + Q).astype(dt)}
    for (u, v), w in want.items():
        if flushes(target) and np.any((w != 0) & (np.abs(w) < np.finfo(dt).tiny)):
            raise OutOfDomain("a subnormal sum on a target that flushes subnormals")
        got = target.call("plane.parametric", A=A, P=P, Q=Q, u=_scalar(u, dt), v=_scalar(v, dt))
        if not np.array_equal(got, w):
            raise Violation(f"R({u}, {v}) = {np.asarray(got).tolist()}, not {w.tolist()}")


@law("normal_form", ("plane.parametric", "plane.residual", "euclid.cross", "euclid.normalize"),
     _parametric_cases,
     "every R(u, v) lies in the plane (A, n), n = normalize(P x Q): its residual is within the "
     "residual's bound, plus the parametric bound weighted by |n_i|, plus |uP + vQ| times the "
     "direction error of n (normalize's bound + 2 |cross error| / |P x Q|)")
def _normal_form(target, c):
    dt = dtype_of(c)
    A, P, Q, u, v = c["A"], c["P"], c["Q"], c["u"], c["v"]
    Af, Pf, Qf, uf, vf = _fr(A), _fr(P), _fr(Q), _fr(u), _fr(v)
    cx = vcross(Pf, Qf)
    if all(x == 0 for x in cx):
        raise OutOfDomain("P and Q are parallel: they span no plane")
    B_R = _bound("plane.parametric", target, dt, A=Af, P=Pf, Q=Qf, u=uf, v=vf)
    B_c = _bound("euclid.cross", target, dt, P=Pf, Q=Qf)
    R = call_in_domain(target, get("plane.parametric"), c)
    C = call_in_domain(target, get("euclid.cross"), {"P": P, "Q": Q})
    _finite(R, C)
    if not np.any(C != 0):
        raise OutOfDomain("the computed cross product is 0")  # |P x Q| below its own bound
    N = call_in_domain(target, get("euclid.normalize"), {"P": C})
    _finite(N)
    B_n = _bound("euclid.normalize", target, dt, P=_fr(C))
    B_r = _bound("plane.residual", target, dt, X=_fr(R), A=Af, n=_fr(N))[0]
    r = call_in_domain(target, get("plane.residual"), {"X": R, "A": A, "n": N})
    span = mpnorm([uf * p + vf * q for p, q in zip(Pf, Qf)])
    direction = mpnorm(B_n) + 2 * mpnorm(B_c) / vnorm(cx)
    bound = B_r + sum((abs(_mp(x)) * b for x, b in zip(_fr(N), B_R)), MP.mpf(0)) + span * direction
    return _check(_err(r, [0]), [bound], f"residual of R(u, v) = {np.asarray(R).tolist()}")


# --- plane.residual -------------------------------------------------------------------------

accuracy_law("plane.residual", lambda dtype: _plane_cases(dtype, exactly_on=False))
nan_law("plane.residual", _plane_cases)
rejects_law("plane.residual", lambda dtype: case(X=V(dtype), A=V(dtype), n=non_unit(dtype)), "n",
            "must be a unit vector")


@law("antisymmetric", "plane.residual", lambda dtype: case(X=V(dtype), A=V(dtype), n=U(dtype)),
     "swapping X and A negates the residual: |r(X, A) + r(A, X)| within the sum of their bounds")
def _antisymmetric(target, c):
    dt = dtype_of(c)
    X, A, n = c["X"], c["A"], c["n"]
    b1 = _bound("plane.residual", target, dt, X=_fr(X), A=_fr(A), n=_fr(n))[0]
    b2 = _bound("plane.residual", target, dt, X=_fr(A), A=_fr(X), n=_fr(n))[0]
    f = get("plane.residual")
    r1 = call_in_domain(target, f, {"X": X, "A": A, "n": n})
    r2 = call_in_domain(target, f, {"X": A, "A": X, "n": n})
    _finite(r2)
    return _check(_err(r1, [-to_fraction(float(r2))]), [b1 + b2], f"r(X, A) = {float(r1)!r}, r(A, X) = {float(r2)!r}")


@law("zero_on_plane", "plane.residual", _on_plane,
     "a point exactly on the plane (X - A exactly orthogonal to n) has residual 0 within the bound")
def _zero_on_plane(target, c):
    dt = dtype_of(c)
    b = _bound("plane.residual", target, dt, X=_fr(c["X"]), A=_fr(c["A"]), n=_fr(c["n"]))
    r = call_in_domain(target, get("plane.residual"), c)
    return _check(_err(r, [0]), b, "residual on the plane")


# --- plane.contains -------------------------------------------------------------------------

# Points exactly on the plane (X . n = 0 exactly) whose computed residual rounds away from 0:
# a membership test by residual == 0 says "not on the plane" for them
_ON_PLANE_ROUNDING = {
    "float32": ([-0.06699913740158081, 0.07963156700134277, -0.14663070440292358],
                [0.6496515870094299, -0.5030208826065063, -0.5700200200080872]),
    "float64": ([-0.12150364321305762, 0.0720243520546563, -0.04947929115840133],
                [0.5827059216662429, 0.6321852128246442, -0.5106815696115866]),
}


def _on_plane_rounding(dtype):
    X, n = _ON_PLANE_ROUNDING[np.dtype(dtype).name]
    return [{"X": cast(dtype, X), "A": np.zeros(3, dtype=dtype), "n": cast(dtype, n)}]


accuracy_law("plane.contains", _plane_cases, fixed=_on_plane_rounding)
nan_law("plane.contains", _plane_cases)
rejects_law("plane.contains", lambda dtype: case(X=V(dtype), A=V(dtype), n=non_unit(dtype)), "n",
            "must be a unit vector")


@law("on_plane", "plane.contains", _on_plane,
     "points exactly on the plane are contained (their computed residual is rarely exactly 0)")
def _on_plane_law(target, c):
    got = call_in_domain(target, get("plane.contains"), c)
    if not bool(np.asarray(got)):
        raise Violation(f"X = {c['X'].tolist()} lies exactly on the plane (A = {c['A'].tolist()}, "
                        f"n = {c['n'].tolist()}) but is not contained")


def along_normal(dtype, names=("A", "n", "t")):
    a, n, t = names
    lo, hi = exp_range(dtype)
    mag = st.one_of(st.integers(-30, 30), st.integers(lo + 40, hi - 4))
    tt = st.builds(lambda m, e, s: float(cast(dtype, s * m * 2.0 ** e)), floats(dtype, 1.0, 2.0), mag,
                   st.sampled_from([1.0, -1.0]))
    return case(**{a: V(dtype), n: U(dtype), t: tt.map(lambda x: cast(dtype, x))})


@law("off_plane", "plane.contains", along_normal,
     "X = A + t n, |t| beyond twice the tolerance (the oracle decides False), is not contained, "
     "at every scale")
def _off_plane(target, c):
    A, n, t = c["A"], c["n"], c["t"]
    with np.errstate(all="ignore"):
        X = (A + t * n).astype(A.dtype)
    _finite(X)
    case_ = {"X": X, "A": A, "n": n}
    skip_if_flushed(target, case_)
    f = get("plane.contains")
    if f.oracle_for(A.dtype)(X=_fr(X), A=_fr(A), n=_fr(n)) is not False:
        raise OutOfDomain("t within rounding of |A|: the spec accepts either answer")
    if bool(np.asarray(call_in_domain(target, f, case_))):
        raise Violation(f"X = A + t n with t = {float(t)!r} is reported on the plane")


# --- mirroring and reflection ---------------------------------------------------------------

def _vn(dtype):
    return case(v=V(dtype), n=U(dtype))


for _fid in ("plane.mirror_about_normal", "plane.reflect"):
    accuracy_law(_fid, _vn)
    nan_law(_fid, _vn)
    rejects_law(_fid, lambda dtype: case(v=V(dtype), n=non_unit(dtype)), "n", "must be a unit vector")


def _involution(fid):
    @law("involution", fid, _vn,
         "applying it twice gives v back: |F(F(v)) - v|_i <= 4|eps||n.v||n_i| (F^2 = I + 4 eps nn^T "
         "for |n|^2 = 1 + eps) + the first bound carried through F (|e_i| + 2|n_i| sum_j |n_j||e_j|) "
         "+ the second bound")
    def check(target, c):
        dt = dtype_of(c)
        v, n = c["v"], c["n"]
        vf, nf = _fr(v), _fr(n)
        B1 = _bound(fid, target, dt, v=vf, n=nf)
        f = get(fid)
        r1 = call_in_domain(target, f, c)
        _finite(r1)
        B2 = _bound(fid, target, dt, v=_fr(r1), n=nf)
        r2 = call_in_domain(target, f, {"v": r1, "n": n})
        eps, s = abs(_mp(_eps(nf))), abs(_mp(vdot(nf, vf)))
        carried = sum((abs(_mp(x)) * b for x, b in zip(nf, B1)), MP.mpf(0))
        bound = [4 * eps * s * abs(_mp(x)) + b1 + 2 * abs(_mp(x)) * carried + b2 for x, b1, b2 in zip(nf, B1, B2)]
        return _check(_err(r2, vf), bound, f"F(F(v)) = {np.asarray(r2).tolist()} for v = {v.tolist()}")

    return check


def _preserves_length(fid):
    @law("preserves_length", fid, _vn,
         "|F(v)| = |v|: off by at most the bound's 2-norm plus 4 (n.v)^2 |eps| / |v| (|F v|^2 = "
         "|v|^2 + 4 eps (n.v)^2 for |n|^2 = 1 + eps)")
    def check(target, c):
        dt = dtype_of(c)
        v, n = c["v"], c["n"]
        vf, nf = _fr(v), _fr(n)
        if not any(x != 0 for x in vf):
            raise OutOfDomain("the zero vector")
        B1 = _bound(fid, target, dt, v=vf, n=nf)
        r = call_in_domain(target, get(fid), c)
        _finite(r)
        nv = vnorm(vf)
        bound = mpnorm(B1) + 4 * _mp(vdot(nf, vf)) ** 2 * abs(_mp(_eps(nf))) / nv
        return _check([abs(mpnorm(_fr(r)) - nv)], [bound], f"|F(v)| = {float(mpnorm(_fr(r)))!r}, |v| = {float(nv)!r}")

    return check


def _on_normal(fid, sign, name, doc):
    """F(s n) = sign (1 + 2 eps) s n exactly (s a power of two): within 2|eps||s n_i| + the bound."""
    @law(name, fid, lambda dtype: case(n=U(dtype), k=st.integers(-20, 20)), doc)
    def check(target, c):
        n = c["n"]
        dt = n.dtype
        v = cast(dt, n.astype(np.float64) * 2.0 ** c["k"])
        vf, nf = _fr(v), _fr(n)
        if vf != [x * to_fraction(2.0 ** c["k"]) for x in nf]:
            raise OutOfDomain("s n is not exact")
        B1 = _bound(fid, target, dt, v=vf, n=nf)
        r = call_in_domain(target, get(fid), {"v": v, "n": n})
        eps = abs(_mp(_eps(nf)))
        bound = [2 * eps * abs(_mp(x)) + b for x, b in zip(vf, B1)]
        want = [sign * x for x in vf]
        return _check(_err(r, want), bound, f"F({v.tolist()}) = {np.asarray(r).tolist()}")

    return check


def _in_plane_law(fid, sign, name, doc):
    @law(name, fid, lambda dtype: _in_plane(dtype).map(lambda t: {"n": t[0], "v": t[1]}), doc)
    def check(target, c):
        dt = dtype_of(c)
        vf, nf = _fr(c["v"]), _fr(c["n"])
        B1 = _bound(fid, target, dt, v=vf, n=nf)
        r = call_in_domain(target, get(fid), c)
        return _check(_err(r, [sign * x for x in vf]), B1,
                      f"F({c['v'].tolist()}) = {np.asarray(r).tolist()}, n = {c['n'].tolist()}")

    return check


def _det3(cols):
    (a, b, c), (d, e, f), (g, h, i) = cols  # columns; det is the same for the transpose
    return a * (e * i - f * h) - d * (b * i - c * h) + g * (b * f - c * e)


def _det_law(fid, sign, name):
    @law(name, fid, lambda dtype: case(n=U(dtype)),
         f"the linear map's determinant (of its images of e1, e2, e3) is {'+' if sign > 0 else '-'}1: "
         f"{'2|n|^2 - 1' if sign > 0 else '1 - 2|n|^2'} exactly, within prod(|m_j| + |E_j|) - prod|m_j| "
         "(multilinearity and Hadamard's inequality; m_j the exact columns, |E_j| the bounds' 2-norms)")
    def check(target, c):
        n = c["n"]
        dt = n.dtype
        nf = _fr(n)
        eye = np.eye(3, dtype=dt)
        f = get(fid)
        cols, pad, base = [], MP.mpf(1), MP.mpf(1)
        for j in range(3):
            ef = _fr(eye[j])
            r = call_in_domain(target, f, {"v": eye[j].copy(), "n": n})
            _finite(r)
            cols.append(_fr(r))
            mj = vnorm(f.oracle(v=ef, n=nf))
            pad *= mj + mpnorm(_bound(fid, target, dt, v=ef, n=nf))
            base *= mj
        q = vdot(nf, nf)
        want = 2 * q - 1 if sign > 0 else 1 - 2 * q
        got = _det3(cols)
        return _check([abs(_mp(got - want))], [pad - base], f"det = {float(got)!r}, exact {float(want)!r}")

    return check


for _fid in ("plane.mirror_about_normal", "plane.reflect"):
    _involution(_fid)
    _preserves_length(_fid)

_on_normal("plane.mirror_about_normal", 1, "fixes_normal",
           "the half-turn about n fixes n (and its multiples): M(s n) = (1 + 2 eps) s n")
_on_normal("plane.reflect", -1, "negates_normal",
           "the reflection in the plane negates the normal: R(s n) = -(1 + 2 eps) s n")
_in_plane_law("plane.mirror_about_normal", -1, "negates_in_plane",
              "the half-turn about n negates vectors of the plane (exactly orthogonal to n), within the bound")
_in_plane_law("plane.reflect", 1, "fixes_in_plane",
              "the reflection in the plane fixes vectors of the plane (exactly orthogonal to n), within the bound")
_det_law("plane.mirror_about_normal", 1, "det_plus_one")
_det_law("plane.reflect", -1, "det_minus_one")


@law("is_minus_mirror", ("plane.reflect", "plane.mirror_about_normal"), _vn,
     "the plane's reflection is the negative of the seed's mirroring (erratum seed-mirror-is-half-turn): "
     "|R(v) + M(v)| within the sum of their bounds")
def _is_minus_mirror(target, c):
    dt = dtype_of(c)
    ex = {"v": _fr(c["v"]), "n": _fr(c["n"])}
    bR = _bound("plane.reflect", target, dt, **ex)
    bM = _bound("plane.mirror_about_normal", target, dt, **ex)
    r = call_in_domain(target, get("plane.reflect"), c)
    m = call_in_domain(target, get("plane.mirror_about_normal"), c)
    _finite(r, m)
    return _check(_err(r, [-x for x in _fr(m)]), [a + b for a, b in zip(bR, bM)],
                  f"R(v) = {np.asarray(r).tolist()}, M(v) = {np.asarray(m).tolist()}")


# --- plane.point_distance -------------------------------------------------------------------

def _distance_cases(dtype):
    return _plane_cases(dtype, ("Q", "B", "n"))


accuracy_law("plane.point_distance", lambda dtype: _plane_cases(dtype, ("Q", "B", "n"), exactly_on=False))
nan_law("plane.point_distance", _distance_cases)
rejects_law("plane.point_distance", lambda dtype: case(Q=V(dtype), B=V(dtype), n=non_unit(dtype)), "n",
            "must be a unit vector")


@law("signed_across", "plane.point_distance", lambda dtype: along_normal(dtype, ("B", "n", "t")),
     "Q = B + t n (rounded) is at signed distance t, on either side: |dist - t| <= the bound + "
     "|t||eps| + sum |n_i| |Q_i - B_i - t n_i| (the rounding of Q, bounded a priori)")
def _signed_across(target, c):
    B, n, t = c["B"], c["n"], c["t"]
    dt = B.dtype
    Q, e = rounding_of_step(B, t, n, dt)
    skip_if_flushed(target, {"Q": Q})
    nf = _fr(n)
    b = _bound("plane.point_distance", target, dt, Q=_fr(Q), B=_fr(B), n=nf)[0]
    d = call_in_domain(target, get("plane.point_distance"), {"Q": Q, "B": B, "n": n})
    tf = to_fraction(t)
    bound = b + abs(_mp(tf)) * abs(_mp(_eps(nf))) + sum((abs(_mp(x)) * ei for x, ei in zip(nf, e)), MP.mpf(0))
    return _check(_err(d, [tf]), [bound], f"dist(B + t n) = {float(d)!r} for t = {float(t)!r}")


@law("equals_residual", ("plane.point_distance", "plane.residual"), _distance_cases,
     "the signed distance of Q from (B, n) is the residual (Q - B) . n, within the sum of both bounds")
def _equals_residual(target, c):
    dt = dtype_of(c)
    Qf, Bf, nf = _fr(c["Q"]), _fr(c["B"]), _fr(c["n"])
    bd = _bound("plane.point_distance", target, dt, Q=Qf, B=Bf, n=nf)[0]
    br = _bound("plane.residual", target, dt, X=Qf, A=Bf, n=nf)[0]
    d = call_in_domain(target, get("plane.point_distance"), c)
    r = call_in_domain(target, get("plane.residual"), {"X": c["Q"], "A": c["B"], "n": c["n"]})
    _finite(r)
    return _check(_err(d, [to_fraction(float(r))]), [bd + br], f"dist = {float(d)!r}, residual = {float(r)!r}")
