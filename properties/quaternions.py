"""Laws of chapter 8: quaternions.

Hamilton's algebra (the seed's table, ijk = -1, associativity, the commutator pq - qp = 2 v1 x v2,
|pq| = |p||q|, (pq)* = q* p*, q q^-1 = 1), unit quaternions as rotations (rotate = to_matrix v,
|v'| = |v|, right-handedness, composition R(pq) = R(p) R(q), R_x(t) = R(from_axis_angle(e_x, t)))
and the q / -q equivalence (rotate, to_matrix, and from_matrix's round trip up to sign).

Bounds are composed from the spec's bounds of what a law composes, plus the exact difference of
the two sides at the float inputs where they are equal only for exactly unit quaternions; products
of the target's float outputs are formed exactly. No hand-set tolerances."""
from __future__ import annotations

from fractions import Fraction

import numpy as np
from hypothesis import strategies as st

from cgconform.spec import crmath as cr
from cgconform.spec import exact as EX
from cgconform.spec import get
from cgconform.spec import quaternions as S
from cgconform.spec import transforms as T
from cgconform.spec.exact import MP, to_fraction, to_mp
from cgconform.spec.planes import is_unit

from .accuracy import (call as _call, grid as _grid, compare as _compare, norm_mp as _norm2,
                       need as _need)  # shared helpers
from .accuracy import finite_or_out_of_domain as _finite
from .accuracy import answer_set
from .accuracy import (accuracy_law, as_mp, call_in_domain, check_errors, exact_inputs, exact_of, examples_law,
                       flat, flushes, in_domain, measure, nan_law, rejects_law, spec_bounds)
from .compose import round_trip
from .law import OutOfDomain, Violation, dtype_of, law
from .strategies import cast, floats, nonzero_vectors, unit_vectors, vectors
from .transforms import angles, mabs, madd, positive_angles, product_error, rotations3

ONE = Fraction(1)


# --- helpers ------------------------------------------------------------------------------------



# monomials (index pairs) of each entry of R(q), times 2: R_ii = 1 - 2(..), R_ij = 2(.. -+ ..)
_MONOMIALS = {(0, 0): [(2, 2), (3, 3)], (1, 1): [(1, 1), (3, 3)], (2, 2): [(1, 1), (2, 2)],
              (0, 1): [(1, 2), (0, 3)], (1, 0): [(1, 2), (0, 3)], (0, 2): [(1, 3), (0, 2)],
              (2, 0): [(1, 3), (0, 2)], (1, 2): [(2, 3), (0, 1)], (2, 1): [(2, 3), (0, 1)]}


def tm_perturbation(qh, b):
    """Bound on |R(qh) - R(q)| entrywise when |qh - q| <= b componentwise (R the exact formula)."""
    a = [abs(as_mp(x)) for x in qh]
    b = [as_mp(x) for x in b]
    m = lambda i, j: b[i] * a[j] + a[i] * b[j] + b[i] * b[j]  # noqa: E731
    return [[2 * sum((m(i, j) for i, j in _MONOMIALS[(r, c)]), MP.mpf(0)) for c in range(3)] for r in range(3)]


def _mul_prop(x_bound, y):
    """Bound on |m(xh, y) - m(x, y)| when |xh - x| <= x_bound (m bilinear): the mul scale at (b, |y|)."""
    return S.mul_scale([as_mp(v) for v in x_bound], [abs(as_mp(v)) for v in y])


# --- strategies ---------------------------------------------------------------------------------

def quaternions(dtype):
    """Nonzero quaternions: generic (edge-biased components: signed zeros, tiny, huge, subnormal),
    on and near the axes 1, i, j, k, in coordinate planes, and scaled to tiny or huge magnitude."""
    return nonzero_vectors(dtype, 4)


def rounded_unit(q, dtype):
    return cr.unit(np.asarray(q, dtype=np.float64), dtype)


SPECIAL = [[1.0, 0, 0, 0], [-1.0, 0, 0, 0], [0, 1.0, 0, 0], [0, -1.0, 0, 0], [0, 0, 1.0, 0], [0, 0, -1.0, 0],
           [0, 0, 0, 1.0], [0, 0, 0, -1.0], [-0.0, 1.0, -0.0, 0.0], [0.5, 0.5, 0.5, 0.5], [0.5, -0.5, -0.5, 0.5]]


GENERIC = [[1.0 / 3.0, -0.7, 1.1, 2.3], [-0.45, 0.2, -1.7, 0.9]]
GENERIC_UNIT = [[-0.3, 0.5, 0.7, -0.4], [0.8, -0.1, 0.3, 0.5]]  # normalised in float64, then rounded


def _extremes(dtype):
    """Generic quaternions scaled far up and down: where |q|^2 over- or underflows."""
    e = 100 if np.dtype(dtype) == np.float32 else 600
    return [cast(dtype, np.asarray(GENERIC[0]) * 2.0 ** k) for k in (e, -e)]


def _generic_pairs(dtype):
    g = [cast(dtype, x) for x in GENERIC]
    return [{"p": g[0], "q": g[1]}]


def _generic_unit(dtype):
    return [rounded_unit(x, dtype) for x in GENERIC_UNIT]


def unit_quaternions(dtype):
    """Unit quaternions (rounded to the dtype): the special rotations (+-1, +-i, +-j, +-k, signed
    zeros), from axes on, near and off the coordinate axes and planes with angles near 0, pi and 2pi
    (w near 0: traces near -1), w tiny against a unit vector part, and generic directions in 4D."""
    special = st.sampled_from(SPECIAL).map(lambda q: cast(dtype, q))
    ax = unit_vectors(np.float64)

    def from_aa(a, t):
        return rounded_unit(np.concatenate([[cr.cos(t / 2)], cr.sin(t / 2) * np.asarray(a, dtype=np.float64)]), dtype)

    aa = st.builds(from_aa, ax, st.one_of(angles(np.float64).map(float), st.floats(-7.0, 7.0)))
    near_pi = st.builds(lambda a, k, s: rounded_unit(np.concatenate([[s * 2.0 ** -k], np.asarray(a, np.float64)]),
                                                     dtype), ax, st.integers(1, 60), st.sampled_from([1.0, -1.0]))
    generic = st.lists(st.floats(-1.0, 1.0), min_size=4, max_size=4).filter(
        lambda v: cr.norm(v) > 1e-3).map(lambda v: rounded_unit(v, dtype))
    return st.one_of(special, aa, near_pi, generic).filter(lambda q: np.all(np.isfinite(q)))


def not_unit_quaternions(dtype):
    """Fixed non-unit quaternions: scaled by 1 +- 2^-k (k well above the unit rule), doubled, halved,
    zero (both signs), tiny."""
    p = 24 if np.dtype(dtype) == np.float32 else 53
    base = [[1.0, 0, 0, 0], [0, 0, 1.0, 0], [0.5, 0.5, 0.5, 0.5], [0.6, 0.0, -0.8, 0.0]]
    cases = [cast(dtype, np.asarray(b) * f) for b in base
             for f in (1 + 2.0 ** -(p - 8), 1 - 2.0 ** -(p - 8), 1 + 2.0 ** -10, 2.0, 0.5)]
    cases += [cast(dtype, [0.0, 0, 0, 0]), cast(dtype, [-0.0, 0.0, -0.0, 0.0]), cast(dtype, [1e-20, 0, 0, 0])]
    return cases


def rotation_matrices(dtype):
    """Rotation matrices: chapter 4's (generic, near an axis, half-turns, signed permutations) and
    those of unit quaternions (rounded to the dtype): 180-degree turns about every kind of axis,
    traces near -1, the identity."""
    def tm(q):
        w, x, y, z = cr.unit(np.asarray(q, dtype=np.float64))
        R = np.array([[1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
                      [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
                      [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)]])
        return cast(dtype, R)

    return st.one_of(rotations3(dtype), unit_quaternions(np.float64).map(tm))


def not_rotations(dtype):
    """Fixed bad matrices: rotations scaled by 1 + 2^-k, sheared, zero; reflections (det -1: a
    negated row, diag(1, 1, -1), -I, a rotation times -1)."""
    p = 24 if np.dtype(dtype) == np.float32 else 53
    R = np.array([[0.36, 0.48, -0.8], [-0.8, 0.6, 0.0], [0.48, 0.64, 0.6]])  # exactly orthonormal in rationals
    out = []
    for k in (2, 10, p - 12):
        out.append(R * (1 + 2.0 ** -k))
        S_ = R.copy()
        S_[0, 1] += 2.0 ** -k
        out.append(S_)
    out += [np.zeros((3, 3)), np.diag([1.0, 1.0, -1.0]), -np.eye(3), -R, R[[1, 0, 2]], np.diag([1.0, 1.0, 2.0])]
    return [cast(dtype, M) for M in out]


def _fixed(cases, key):
    return lambda dtype: st.sampled_from(range(len(cases(dtype)))).map(lambda i: {key: cases(dtype)[i]})


# --- quat.mul -----------------------------------------------------------------------------------

def _mul_cases(dtype):
    return st.fixed_dictionaries({"p": quaternions(dtype), "q": quaternions(dtype)})


def _moderate_quaternions(dtype):
    return st.one_of(unit_quaternions(dtype), st.lists(floats(dtype, -4.0, 4.0), min_size=4, max_size=4).map(
        lambda v: cast(dtype, v)), quaternions(dtype))


accuracy_law("quat.mul", _mul_cases, fixed=_generic_pairs)
nan_law("quat.mul", _mul_cases)
examples_law("quat.mul")


def _mul(target, dt, p, q):
    """The target's pq and its spec bound (at the exact inputs)."""
    m = _call(target, "quat.mul", p=p, q=q)
    _finite(m)
    return m, spec_bounds("quat.mul", target, dt, p=exact_of(p), q=exact_of(q))


def _ijk_cases(dtype):
    return [{"a": a, "b": b, "c": c, "_dt": cast(dtype, 0.0)} for a, b, c in
            [("i", "j", "k"), ("j", "k", "i"), ("k", "i", "j"), ("i", "i", "i"), ("k", "j", "i")]]


@law("ijk", "quat.mul", None,
     "Hamilton's i^2 = j^2 = k^2 = ijk = -1 whichever way the triple product is grouped (exactly: "
     "products of basis elements are exact); jki = kij = -1, iii = -i, kji = +1",
     fixed=_ijk_cases)
def _ijk(target, c):
    dt = c["_dt"].dtype
    E = {k: cast(dt, [float(x) for x in v]) for k, v in S.E.items()}
    a, b, cc = E[c["a"]], E[c["b"]], E[c["c"]]
    want = S.qmul(S.qmul(S.E[c["a"]], S.E[c["b"]]), S.E[c["c"]])
    left = _call(target, "quat.mul", p=_call(target, "quat.mul", p=a, q=b), q=cc)
    right = _call(target, "quat.mul", p=a, q=_call(target, "quat.mul", p=b, q=cc))
    for name, got in (("(ab)c", left), ("a(bc)", right)):
        if exact_of(got) != want:
            raise Violation(f"{name} for {c['a']}{c['b']}{c['c']} = {got.tolist()}, not {[float(x) for x in want]}")


@law("associative", "quat.mul", lambda dtype: st.fixed_dictionaries(
    {"p": _moderate_quaternions(dtype), "q": _moderate_quaternions(dtype), "r": _moderate_quaternions(dtype)}),
     "(pq)r = p(qr): both ways within their composed bounds of the exact pqr (|m(xh, r) - m(x, r)| <= "
     "the product's scale at (bound of xh, |r|))",
     fixed=lambda dtype: [dict(_generic_pairs(dtype)[0], r=cast(dtype, GENERIC_UNIT[0]))])
def _associative(target, c):
    dt = dtype_of(c)
    p, q, r = c["p"], c["q"], c["r"]
    pq, bpq = _mul(target, dt, p, q)
    qr, bqr = _mul(target, dt, q, r)
    L, bL = _mul(target, dt, pq, r)
    R, bR = _mul(target, dt, p, qr)
    eL = [x + y for x, y in zip(bL, _mul_prop(bpq, exact_of(r)))]
    eR = [x + y for x, y in zip(bR, S.mul_scale([abs(to_mp(v)) for v in exact_of(p)], bqr))]
    return _compare(exact_of(L), exact_of(R), [x + y for x, y in zip(eL, eR)], "(pq)r vs p(qr)")


@law("commutator", "quat.mul", lambda dtype: st.fixed_dictionaries(
    {"p": _moderate_quaternions(dtype), "q": _moderate_quaternions(dtype)}),
     "not commutative: pq - qp = [0, 2 v1 x v2] exactly, within the two products' bounds (a product with "
     "v2 x v1, or a commutative one, fails wherever v1 x v2 != 0)", fixed=_generic_pairs)
def _commutator(target, c):
    dt = dtype_of(c)
    p, q = c["p"], c["q"]
    pq, b1 = _mul(target, dt, p, q)
    qp, b2 = _mul(target, dt, q, p)
    pf, qf = exact_of(p), exact_of(q)
    want = [Fraction(0)] + [2 * x for x in EX.vcross(pf[1:], qf[1:])]
    got = [a - b for a, b in zip(exact_of(pq), exact_of(qp))]
    return _compare(got, want, [x + y for x, y in zip(b1, b2)], "pq - qp vs [0, 2 v1 x v2]")


@law("norm_multiplicative", ("quat.mul", "quat.norm"), _mul_cases,
     "|pq| = |p||q|: the target's norm of its product against the product of its norms, within the norm's "
     "bounds and the product's (| |mh| - |m| | <= |mh - m|_2)", fixed=_generic_pairs)
def _norm_multiplicative(target, c):
    dt = dtype_of(c)
    p, q = c["p"], c["q"]
    m, bm = _mul(target, dt, p, q)
    mf, pf, qf = exact_of(m), exact_of(p), exact_of(q)
    n_m = _call(target, "quat.norm", q=m)
    n_p = _call(target, "quat.norm", q=p)
    n_q = _call(target, "quat.norm", q=q)
    _finite(n_m, n_p, n_q)
    [b_m] = spec_bounds("quat.norm", target, dt, q=mf)
    [b_p] = spec_bounds("quat.norm", target, dt, q=pf)
    [b_q] = spec_bounds("quat.norm", target, dt, q=qf)
    hp, hq = as_mp(to_fraction(n_p)), as_mp(to_fraction(n_q))
    got = as_mp(to_fraction(n_m)) - hp * hq
    bound = b_m + _norm2(bm) + b_p * S.qnorm(qf) + hp * b_q
    return check_errors([abs(got)], [bound], "|pq| vs |p||q|")


# --- conjugate, norm, inverse ---------------------------------------------------------------------

def _q_cases(dtype):
    return st.fixed_dictionaries({"q": quaternions(dtype)})


accuracy_law("quat.conjugate", _q_cases)
nan_law("quat.conjugate", _q_cases)


@law("reverses_products", ("quat.conjugate", "quat.mul"), _mul_cases,
     "(pq)* = q* p*: the target's conjugate of its product against its product of the conjugates, within "
     "the two products' bounds (the conjugate is exact)", fixed=_generic_pairs)
def _reverses(target, c):
    dt = dtype_of(c)
    p, q = c["p"], c["q"]
    m, bm = _mul(target, dt, p, q)
    left = _call(target, "quat.conjugate", q=m)
    cq, cp = _call(target, "quat.conjugate", q=q), _call(target, "quat.conjugate", q=p)
    right, br = _mul(target, dt, cq, cp)
    return _compare(exact_of(left), exact_of(right), [x + y for x, y in zip(bm, br)], "(pq)* vs q* p*")


accuracy_law("quat.norm", _q_cases, fixed=lambda dtype: [{"q": q} for q in _extremes(dtype)])
nan_law("quat.norm", _q_cases)

accuracy_law("quat.inverse", _q_cases, fixed=lambda dtype: [{"q": q} for q in _extremes(dtype)])
nan_law("quat.inverse", _q_cases)
rejects_law("quat.inverse", _fixed(lambda dt: [cast(dt, [0.0, 0, 0, 0]), cast(dt, [-0.0, 0.0, -0.0, -0.0]),
                                               cast(dt, [0.0, -0.0, 0.0, 0.0]), cast(dt, [-0.0, -0.0, -0.0, -0.0])],
                                        "q"),
            "q", S.ZERO_RULE)  # a batch with one zero in it: tests/test_quaternions.py


@law("inverse", "quat.inverse", _q_cases,
     "q q^-1 = q^-1 q = [1, 0, 0, 0], formed exactly from the target's q^-1: |q xh - 1| <= the product's "
     "scale at (|q|, bound of xh)", fixed=lambda dtype: [{"q": cast(dtype, GENERIC[0])}])
def _inverse_law(target, c):
    dt = dtype_of(c)
    qf = exact_of(c["q"])
    _need("quat.inverse", dt, q=qf)
    b = spec_bounds("quat.inverse", target, dt, q=qf)
    x = _call(target, "quat.inverse", **c)
    _finite(x)
    xf = exact_of(x)
    one = [ONE, 0, 0, 0]
    aq = [abs(to_mp(v)) for v in qf]
    w1 = _compare(S.qmul(qf, xf), one, S.mul_scale(aq, b), "q q^-1 vs 1")
    w2 = _compare(S.qmul(xf, qf), one, S.mul_scale(b, aq), "q^-1 q vs 1")
    return max(w1, w2)


# --- from_axis_angle ------------------------------------------------------------------------------

def _aa_cases(dtype):
    return st.fixed_dictionaries({"axis": unit_vectors(dtype), "angle": angles(dtype)})


def bad_axis_cases(dtype):
    p = 24 if np.dtype(dtype) == np.float32 else 53
    axes = [[0.0, 0, 0], [-0.0, 0.0, -0.0], [2.0, 0, 0], [0, 1 + 2.0 ** -(p - 8), 0], [0.6, 0.8, 2.0 ** -8],
            [1.0, 1.0, 1.0], [1e-30, 0, 0]]
    return [{"axis": cast(dtype, a), "angle": cast(dtype, t)} for a in axes for t in (0.5, 0.0)]


accuracy_law("quat.from_axis_angle", _aa_cases)
nan_law("quat.from_axis_angle", _aa_cases)
examples_law("quat.from_axis_angle")
rejects_law("quat.from_axis_angle", lambda dtype: st.sampled_from(bad_axis_cases(dtype)), "axis",
            S.unit_rule("axis"))


@law("matches_axis_rotations", ("quat.from_axis_angle", "quat.to_matrix"),
     lambda dtype: st.fixed_dictionaries({"angle": angles(dtype)}),
     "to_matrix(from_axis_angle(e_x, t)) = chapter 4's R_x(t) (rotation.x's exact matrix), and likewise "
     "for y and z: within to_matrix's bound plus from_axis_angle's bound propagated through R(q)")
def _matches_axis(target, c):
    dt = dtype_of(c)
    t = to_fraction(c["angle"])
    worst = 0.0
    for k, name in enumerate("xyz"):
        e = cast(dt, [1.0 if i == k else 0.0 for i in range(3)])
        ef = exact_of(e)
        q = _call(target, "quat.from_axis_angle", axis=e, angle=c["angle"])
        _finite(q)
        bq = spec_bounds("quat.from_axis_angle", target, dt, axis=ef, angle=t)
        qf = exact_of(q)
        if not is_unit(qf, EX.unit_roundoff(dt)):
            raise Violation(f"from_axis_angle(e_{name}, {float(t)}) = {q.tolist()} is not unit")
        R = _call(target, "quat.to_matrix", q=q)
        B = _grid(spec_bounds("quat.to_matrix", target, dt, q=qf))
        bound = madd(B, tm_perturbation(qf, bq))
        worst = max(worst, _compare(exact_of(R), T.rotation3(name, t), bound, f"R(q(e_{name}, t)) vs R_{name}(t)"))
    return worst


# --- rotate ---------------------------------------------------------------------------------------

def _rotate_cases(dtype):
    return st.fixed_dictionaries({"q": unit_quaternions(dtype), "v": vectors(dtype)})


def _special_rotate(dtype):
    vs = [[1.0, 0, 0], [0, 1.0, 0], [0, 0, 1.0], [1.0, 2.0, 3.0]]
    return ([{"q": cast(dtype, q), "v": cast(dtype, v)} for q in SPECIAL[:8] for v in vs]
            + [{"q": q, "v": cast(dtype, vs[3])} for q in _generic_unit(dtype)])


accuracy_law("quat.rotate", _rotate_cases, fixed=_special_rotate,
             doc="agrees with the exact oracle within the spec's bound; first the seed's table of special "
                 "rotations (+-1, +-i, +-j, +-k: identity and the half-turns about x, y, z) on the axes")
nan_law("quat.rotate", _rotate_cases)
rejects_law("quat.rotate", lambda dtype: st.sampled_from(
    [{"q": q, "v": cast(dtype, [1.0, -2.0, 0.5])} for q in not_unit_quaternions(dtype)]), "q", S.unit_rule("q"))


def _rotated(target, dt, q, v):
    r = _call(target, "quat.rotate", q=q, v=v)
    _finite(r)
    return r, spec_bounds("quat.rotate", target, dt, q=exact_of(q), v=exact_of(v))


@law("matches_matrix", ("quat.rotate", "quat.to_matrix"), _rotate_cases,
     "rotate(q, v) = to_matrix(q) v (formed exactly from the target's matrix): within rotate's bound plus "
     "|B| |v| (B to_matrix's bound; the two oracles are the same polynomial)")
def _matches_matrix(target, c):
    dt = dtype_of(c)
    q, v = c["q"], c["v"]
    qf, vf = exact_of(q), exact_of(v)
    _need("quat.rotate", dt, q=qf, v=vf)
    r, br = _rotated(target, dt, q, v)
    R = _call(target, "quat.to_matrix", q=q)
    B = _grid(spec_bounds("quat.to_matrix", target, dt, q=qf))
    Rv = T.matvec(exact_of(R), vf)
    bound = [b + sum((as_mp(B[i][j]) * abs(to_mp(vf[j])) for j in range(3)), MP.mpf(0)) for i, b in enumerate(br)]
    return _compare(exact_of(r), Rv, bound, "rotate(q, v) vs to_matrix(q) v")


@law("preserves_length", "quat.rotate", _rotate_cases,
     "|rotate(q, v)| = |v| (a rotation), within |bound|_2 plus the exact | |R(q) v| - |v| | of the formula "
     "at a q unit only to within rounding")
def _preserves_length(target, c):
    dt = dtype_of(c)
    q, v = c["q"], c["v"]
    qf, vf = exact_of(q), exact_of(v)
    _need("quat.rotate", dt, q=qf, v=vf)
    r, br = _rotated(target, dt, q, v)
    exact = S.rotate(qf, vf)
    gap = abs(MP.sqrt(to_mp(EX.vdot(exact, exact))) - MP.sqrt(to_mp(EX.vdot(vf, vf))))
    rf = exact_of(r)
    got = MP.sqrt(to_mp(EX.vdot(rf, rf))) - MP.sqrt(to_mp(EX.vdot(vf, vf)))
    return check_errors([abs(got)], [_norm2(br) + gap], "|v'| vs |v|")


@law("right_handed", ("quat.rotate", "quat.from_axis_angle"), lambda dtype: st.fixed_dictionaries(
    {"angle": positive_angles(dtype)}),
     "for an angle in (0, pi), the rotation about e_z turns e_x towards +e_y (about e_x: e_y towards +z; "
     "about e_y: e_z towards +x): the right-hand rule, which q^-1 v q (passive) or a transposed matrix flips")
def _right_handed(target, c):
    dt = dtype_of(c)
    for k in range(3):
        i, j = (k + 1) % 3, (k + 2) % 3
        e = cast(dt, [1.0 if n == k else 0.0 for n in range(3)])
        ei = cast(dt, [1.0 if n == i else 0.0 for n in range(3)])
        q = _call(target, "quat.from_axis_angle", axis=e, angle=c["angle"])
        r = _call(target, "quat.rotate", q=q, v=ei)
        if not r[j] > 0:
            raise Violation(f"angle {float(c['angle'])} about e_{'xyz'[k]} takes e_{'xyz'[i]} to {r.tolist()}: "
                            f"component {'xyz'[j]} should be positive")


@law("sign_invariant", "quat.rotate", _rotate_cases,
     "q and -q are the same rotation: rotate(q, v) = rotate(-q, v), within the two bounds (the oracle is "
     "even in q)")
def _rotate_sign(target, c):
    dt = dtype_of(c)
    q, v = c["q"], c["v"]
    _need("quat.rotate", dt, q=exact_of(q), v=exact_of(v))
    a, ba = _rotated(target, dt, q, v)
    b, bb = _rotated(target, dt, -q, v)
    return _compare(exact_of(a), exact_of(b), [x + y for x, y in zip(ba, bb)], "rotate(q, v) vs rotate(-q, v)")


# --- to_matrix ------------------------------------------------------------------------------------

def _uq_cases(dtype):
    return st.fixed_dictionaries({"q": unit_quaternions(dtype)})


accuracy_law("quat.to_matrix", _uq_cases)
nan_law("quat.to_matrix", _uq_cases)
examples_law("quat.to_matrix")
rejects_law("quat.to_matrix", lambda dtype: st.sampled_from([{"q": q} for q in not_unit_quaternions(dtype)]), "q",
            S.unit_rule("q"))


def _matrix(target, dt, q):
    R = _call(target, "quat.to_matrix", q=q)
    _finite(R)
    return R, _grid(spec_bounds("quat.to_matrix", target, dt, q=exact_of(q)))


@law("sign_invariant", "quat.to_matrix", _uq_cases,
     "q and -q are the same rotation: to_matrix(q) = to_matrix(-q), within the two bounds (the oracle is "
     "even in q)")
def _tm_sign(target, c):
    dt = dtype_of(c)
    q = c["q"]
    _need("quat.to_matrix", dt, q=exact_of(q))
    A, bA = _matrix(target, dt, q)
    B, bB = _matrix(target, dt, -q)
    return _compare(exact_of(A), exact_of(B), madd(bA, bB), "to_matrix(q) vs to_matrix(-q)")


@law("composition", ("quat.to_matrix", "quat.mul"), lambda dtype: st.fixed_dictionaries(
    {"p": unit_quaternions(dtype), "q": unit_quaternions(dtype)}),
     "R(pq) = R(p) R(q): applying q then p is the product, within to_matrix's bound at the computed pq, "
     "the product's bound propagated through R, the matrices' product error, and the exact difference "
     "of the two sides at p, q unit only to within rounding",
     fixed=lambda dtype: [dict(zip("pq", _generic_unit(dtype)))])
def _composition(target, c):
    dt = dtype_of(c)
    p, q = c["p"], c["q"]
    pf, qf = exact_of(p), exact_of(q)
    _need("quat.to_matrix", dt, q=pf)
    _need("quat.to_matrix", dt, q=qf)
    m, bm = _mul(target, dt, p, q)
    mf = exact_of(m)
    if not get("quat.to_matrix").domain_for(dt)(q=mf):
        raise OutOfDomain("pq not unit to working precision")
    Rm, Bm = _matrix(target, dt, m)
    Rp, Bp = _matrix(target, dt, p)
    Rq, Bq = _matrix(target, dt, q)
    gap = mabs([[a - b for a, b in zip(r1, r2)] for r1, r2 in
                zip(S.to_matrix(S.qmul(pf, qf)), T.matmul(S.to_matrix(pf), S.to_matrix(qf)))])
    bound = madd(madd(Bm, tm_perturbation(mf, bm)), madd(product_error(exact_of(Rp), Bp, exact_of(Rq), Bq), gap))
    return _compare(exact_of(Rm), T.matmul(exact_of(Rp), exact_of(Rq)), bound, "R(pq) vs R(p) R(q)")


# --- from_matrix ----------------------------------------------------------------------------------

def _fm_cases(dtype):
    return st.fixed_dictionaries({"R": rotation_matrices(dtype)})


def _special_matrices(dtype):
    return [{"R": cast(dtype, ex.inputs["R"])} for ex in get("quat.from_matrix").examples]


def _up_to_sign(got, exact):
    """exact's sign flipped to the side of got (q . q' >= 0)."""
    s = sum((as_mp(to_fraction(g)) * as_mp(x) for g, x in zip(got, exact)), MP.mpf(0))
    return [x if s >= 0 else -x for x in exact]


def _geodesic(a, b):
    """The rotation angle between quaternions a and b: 2 atan2(|v|, |w|) of a* b (norms cancel)."""
    r = S.qmul(S.conj([as_mp(x) for x in a]), [as_mp(x) for x in b])
    return 2 * MP.atan2(MP.sqrt(r[1] ** 2 + r[2] ** 2 + r[3] ** 2), abs(r[0]))


@law("accuracy", "quat.from_matrix", _fm_cases,
     "agrees with the exact oracle (the quaternion of R's orthogonal polar factor) up to sign: componentwise "
     "within the spec's bound for the representative nearest the answer, and in the geodesic angle "
     "2 atan2(|v|, |w|) of the relative quaternion within 2 asin(|bound|_2); first the seed's table of "
     "special rotations", fixed=_special_matrices)
def _fm_accuracy(target, c):
    f = get("quat.from_matrix")
    dt = dtype_of(c)
    ex = exact_inputs(f, c)
    if not in_domain(f, ex, dt):
        raise OutOfDomain("outside the formula's domain")
    got = call_in_domain(target, f, c)
    exact = f.oracle(**ex)
    want = _up_to_sign(flat(np.asarray(got).tolist()), exact) if np.all(np.isfinite(got)) else exact
    ratio = measure(f, c, got, expected=want, flush=flushes(target))
    bound = spec_bounds("quat.from_matrix", target, dt, **ex)
    beta = _norm2(bound)
    angle = _geodesic(exact_of(got), want)
    return max(ratio, check_errors([angle], [2 * MP.asin(min(beta, MP.mpf(1)))], "geodesic angle"))


answer_set("quat.from_matrix")(lambda ex, dtype: {"equivalence": "sign",
                                                  "members": [get("quat.from_matrix").oracle(**ex)]})
nan_law("quat.from_matrix", _fm_cases)
rejects_law("quat.from_matrix", lambda dtype: st.sampled_from([{"R": R} for R in not_rotations(dtype)]), "R",
            S.ROTATION_RULE)


@law("special_rotations", "quat.from_matrix", None,
     "the seed's table: the identity gives +-1, the half-turns about x, y, z give +-i, +-j, +-k exactly "
     "(either sign: the answer is a set)", fixed=_special_matrices)
def _fm_special(target, c):
    got = _call(target, "quat.from_matrix", **c)
    want = {tuple(float(x) for x in ex.expected) for ex in get("quat.from_matrix").examples
            if np.array_equal(np.asarray(ex.inputs["R"], dtype=float), c["R"])}
    (w,) = want
    if got.tolist() != list(w) and got.tolist() != [-x for x in w]:
        raise Violation(f"R = {c['R'].tolist()} gives {got.tolist()}, not +-{list(w)}")


@law("round_trip", ("quat.from_matrix", "quat.to_matrix"), _uq_cases,
     "from_matrix(to_matrix(q)) = q up to sign: min |qh -+ q|_2 within |from_matrix's bound|_2 + "
     "|E|_F (1 + |E|_F) / (2 sqrt 2) + | |q| - 1 |, E = to_matrix's bound plus the exact gap between R(q) "
     "and the rotation of q / |q| (a matrix within E of a rotation has a polar factor whose quaternion is "
     "that close: |U - U'|_F <= |E|_F, and a turn by alpha moves q by 2 sin(alpha / 4))")
def _round_trip(target, c):
    R, back = round_trip(target, c, "quat.to_matrix", "quat.from_matrix")
    qf = R.given["q"]
    nq = S.qnorm(qf)
    qn = [to_mp(x) / nq for x in qf]
    gap = mabs([[to_mp(a) - b_ for a, b_ in zip(r1, r2)] for r1, r2 in zip(S.to_matrix(qf), S.to_matrix(qn))])
    E = madd(R.rows, gap)
    eF = _norm2(flat(E))
    bound = _norm2(back.bound) + eF * (1 + eF) / (2 * MP.sqrt(2)) + abs(nq - 1)
    bf = back.exact
    dist = min(_norm2([to_mp(x) - to_mp(y) for x, y in zip(bf, qf)]),
               _norm2([to_mp(x) + to_mp(y) for x, y in zip(bf, qf)]))
    return check_errors([dist], [bound], "from_matrix(to_matrix(q)) vs +-q")
