"""Laws of chapter 9: slerp, Euclidean and spherical Bezier curves.

slerp: exact endpoints, unit norm, constant angular velocity (the angle from q1 to slerp(u) is
u theta, measured stably), the shorter arc (never more than pi/2 from q1 in 4D, and on the arc from
q1 to q2'), q / -q (slerp(q1, -q2) is the same rotation), slerp(q, q, u) = q, on the great circle
through q1 and q2, and slerp(q1, q2, u) = slerp(q2, q1, 1 - u) as rotations. Euclidean Bezier: the
matrix form is De Casteljau's curve, both interpolate p0 and p3, affine invariance, the endpoint
derivatives and C1 across two segments. Spherical: Bisect is unit and equidistant from p and q,
q is the midpoint of p and Double(p, q), the controls give C1 (equal angular velocity at q_n,
from the oracle's derivative) and, for keys equally spaced on a great circle, slerp at constant speed
(constant_speed), quat.bezier interpolates its endpoints, is unit and is slerp when
the controls lie on the slerp arc at 1/3 and 2/3.

Bounds are composed from the spec's bounds, plus the exact difference of the two sides at the float
inputs where they are equal only for exactly unit quaternions (or exactly rounded controls). Where
q1 . q2 is within its rounding error of 0 the shorter arc is not decided by the inputs; laws that
need the branch say so and skip those cases (quat.slerp:accuracy accepts either branch there)."""
from __future__ import annotations

from fractions import Fraction

import numpy as np
from hypothesis import strategies as st

from cgconform.spec import crmath as cr
from cgconform.spec import get
from cgconform.spec import interpolation as S
from cgconform.spec.exact import MP, to_fraction, to_mp, unit_roundoff

from .accuracy import call as _call, need as _need  # shared helpers
from .accuracy import answer_set
from .accuracy import (accuracy_law, as_mp, call_in_domain, check_errors, exact_inputs, exact_of, examples_law,
                       flat, flushes, in_domain, measure, nan_law, rejects_law, spec_bounds)
from .accuracy import finite_or_out_of_domain as _finite
from .law import OutOfDomain, Violation, dtype_of, law
from .quaternions import SPECIAL, not_unit_quaternions, rounded_unit, unit_quaternions
from .strategies import cast, floats, vectors

HALF_PI = MP.pi / 2


# --- helpers ------------------------------------------------------------------------------------

def _mpv(v):
    if isinstance(v, np.ndarray):
        v = exact_of(v)
    return [as_mp(x) for x in flat(v)]


def _norm(v):
    return MP.sqrt(sum((x * x for x in _mpv(v)), MP.mpf(0)))


def _angle(a, b):
    """The angle between two nonzero 4-vectors, 2 atan2(|a^ - b^|, |a^ + b^|) (stable at 0 and pi)."""
    a, b = _mpv(a), _mpv(b)
    na, nb = _norm(a), _norm(b)
    if na == 0 or nb == 0:  # only a target's answer can be 0 (every exact quaternion here is unit)
        zero = [float(x) for x in (a if na == 0 else b)]
        raise Violation(f"the zero vector {zero} is no rotation", severity="wrong answer")
    a, b = [x / na for x in a], [x / nb for x in b]
    return 2 * MP.atan2(_norm([x - y for x, y in zip(a, b)]), _norm([x + y for x, y in zip(a, b)]))


def _dot(a, b):
    return sum((x * y for x, y in zip(_mpv(a), _mpv(b))), MP.mpf(0))


def _ambiguous(q1, q2, dtype):
    """q1 . q2 within the rounding error of a computed dot product (gamma_4 sum |q1_i q2_i|, 5u): the
    sign a target sees may be either."""
    d = _dot(q1, q2)
    D = sum((abs(x * y) for x, y in zip(_mpv(q1), _mpv(q2))), MP.mpf(0))
    return abs(d) <= 5 * unit_roundoff(dtype) * D


def _up_to_sign(a, b):
    """min over s = +-1 of |a - s b|_2 (mpf)."""
    a, b = _mpv(a), _mpv(b)
    return min(_norm([x - y for x, y in zip(a, b)]), _norm([x + y for x, y in zip(a, b)]))


def _cmp_sign(got, want, bound, what):
    """got against want up to sign, componentwise within bound (list)."""
    g, w = _mpv(got), _mpv(want)
    best = None
    for s in (1, -1):
        err = [abs(x - s * y) for x, y in zip(g, w)]
        try:
            r = check_errors(err, [as_mp(b) for b in flat(bound)], what)
        except Violation as v:
            best = best or v
            continue
        return r
    raise best


def _chord_angle(beta, n):
    """A bound on the angle between r and r + e for |e| <= beta where both |r| and |r + e| are >= n - beta:
    asin(beta / (n - beta)) (the largest angle e can turn a vector of length m by is asin(beta / m));
    pi where beta >= n / 2."""
    if beta >= n / 2:
        return MP.pi
    return MP.asin(beta / (n - beta))


# --- strategies ---------------------------------------------------------------------------------

def _tilted(q, r, eps, dtype):
    """unit(q + eps r) (float64 then rounded): a quaternion at about eps from q."""
    q = np.asarray(q, dtype=np.float64)
    return rounded_unit(q + eps * np.asarray(r, dtype=np.float64), dtype)


def _perp(q, dtype):
    """[-b, a, -d, c] of q = [a, b, c, d]: exactly perpendicular to q (in any precision)."""
    a, b, c, d = np.asarray(q, dtype=np.float64)
    return cast(dtype, [-b, a, -d, c])


def quat_pairs(dtype):
    """Pairs of unit quaternions: independent, equal, negated (q . q' = -1), nearly equal and nearly
    antipodal (4D angles 2^-k, k up to 60: 1e-8, 1e-18 and below the dtype's resolution), exactly
    perpendicular (q1 . q2 = 0: the tie), nearly perpendicular on either side, and q1 . q2 < 0."""
    uq = unit_quaternions(dtype)
    dirs = st.lists(st.floats(-1.0, 1.0), min_size=4, max_size=4).filter(lambda v: cr.norm(v) > 1e-3)
    k = st.integers(3, 60).map(lambda e: 2.0 ** -e)
    sign = st.sampled_from((1.0, -1.0))
    independent = st.tuples(uq, uq)
    equal = uq.map(lambda q: (q, q.copy()))
    negated = uq.map(lambda q: (q, -q))
    near = st.builds(lambda q, r, e, s: (q, s * _tilted(q, r, e, dtype)), uq, dirs, k, sign)
    perp = st.builds(lambda q, s: (q, s * _perp(q, dtype)), uq, sign)
    near_perp = st.builds(
        lambda q, e, s: (q, rounded_unit(np.asarray(_perp(q, np.float64)) + s * e * np.asarray(q, float), dtype)),
        uq, k, sign)
    negative = st.tuples(uq, uq).map(lambda p: (p[0], p[1] if cr.dot(p[0], p[1]) < 0 else -p[1]))
    return st.one_of(independent, equal, negated, near, perp, near_perp, negative).filter(
        lambda p: np.all(np.isfinite(p[0])) and np.all(np.isfinite(p[1])))


def params(dtype):
    """u in [0, 1]: the endpoints, tiny (down to subnormal) and near 1 (1 - 2^-k), thirds and halves,
    and uniform."""
    p = 24 if np.dtype(dtype) == np.float32 else 53
    fi = np.finfo(dtype)
    edges = [0.0, 1.0, 0.5, 1.0 / 3.0, 2.0 / 3.0, float(fi.smallest_subnormal), 1.0 - 2.0 ** -p]
    tiny = st.integers(1, 2 * p).map(lambda e: 2.0 ** -e)
    near1 = st.integers(1, p).map(lambda e: 1.0 - 2.0 ** -e)
    return st.one_of(st.sampled_from(edges), tiny, near1, st.floats(0.0, 1.0)).map(lambda u: cast(dtype, u))


def _at_angle(q, r, phi, dtype):
    """cos(phi) q + sin(phi) e (e the unit part of r orthogonal to q), float64 then rounded: a quaternion
    at 4D angle phi from q (to the dtype's rounding)."""
    q = np.asarray(q, dtype=np.float64)
    e = np.asarray(r, dtype=np.float64)
    e = e - cr.dot(e, q) * q
    if cr.norm(e) < 1e-6:  # r (nearly) along q: any direction orthogonal to q
        e = np.asarray(_perp(q, np.float64), dtype=np.float64)
    e = e / cr.norm(e)
    return rounded_unit(cr.cos(phi) * q + cr.sin(phi) * e, dtype)


def moderate_pairs(dtype):
    """Pairs at a log-uniform 4D angle in [1e-6, 0.2] (either sign of q2): the small-to-moderate angles
    where engines switch to nlerp ('q1 . q2 > 0.9995', an angle below 0.032) and where a series or
    threshold branch is wrong by 1e-8 .. 1e-16."""
    dirs = st.lists(st.floats(-1.0, 1.0), min_size=4, max_size=4).filter(lambda v: cr.norm(v) > 1e-3)
    phi = st.floats(cr.log(1e-6), cr.log(0.2)).map(cr.exp)
    sign = st.sampled_from((1.0, -1.0))
    return st.builds(lambda q, r, f, s: (q, s * _at_angle(q, r, f, dtype)), unit_quaternions(dtype), dirs, phi, sign)


def generic_u(dtype):
    """u well inside (0, 1), where an error in the weights is not hidden by an endpoint."""
    return st.floats(0.05, 0.95).map(lambda u: cast(dtype, u))


def _slerp_cases(dtype):
    make = lambda pq, u: {"q1": pq[0], "q2": pq[1], "u": u}  # noqa: E731
    return st.one_of(st.builds(make, quat_pairs(dtype), params(dtype)),
                     st.builds(make, moderate_pairs(dtype), generic_u(dtype)))


def _slerp_fixed(dtype):
    e = [cast(dtype, q) for q in SPECIAL]
    out = []
    for a, b in [(0, 2), (0, 1), (2, 6), (9, 10), (0, 9), (4, 3)]:
        for u in (0.0, 1.0, 0.5, 1.0 / 3.0):
            out.append({"q1": e[a], "q2": e[b], "u": cast(dtype, u)})
    q = rounded_unit([0.3, -0.5, 0.7, 0.4], dtype)
    out.append({"q1": q, "q2": _tilted(q, [1, 2, -1, 0.5], 1e-8, dtype), "u": cast(dtype, 0.25)})
    return out


# --- quat.slerp ---------------------------------------------------------------------------------

def _slerp_options(q1, q2, u, dtype):
    """The exact answers a target may give: the shorter arc's, and where q1 . q2 is within rounding of
    0, the other's as well."""
    opts = [S.slerp_exact(q1, q2, u)]
    if _ambiguous(q1, q2, dtype):
        opts.append(S.slerp_exact(q1, [-x for x in q2], u, shortest=False))
        opts.append(S.slerp_exact(q1, q2, u, shortest=False))
    return opts


@law("accuracy", "quat.slerp", _slerp_cases,
     "agrees with the exact oracle within the spec's bound; where q1 . q2 is within its rounding error "
     "of 0 (both arcs equally short to working precision), with either arc's answer", fixed=_slerp_fixed)
def _slerp_accuracy(target, c):
    f = get("quat.slerp")
    dt = dtype_of(c)
    ex = exact_inputs(f, c)
    if not in_domain(f, ex, dt):
        raise OutOfDomain("outside the formula's domain")
    got = call_in_domain(target, f, c)
    opts = _slerp_options(ex["q1"], ex["q2"], ex["u"], dt)
    best = None
    for o in opts:
        try:
            return measure(f, c, got, expected=o, flush=flushes(target))
        except Violation as v:
            best = best or v
    raise best


@answer_set("quat.slerp")
def _slerp_answers(ex, dtype):
    opts = _slerp_options(ex["q1"], ex["q2"], ex["u"], dtype)
    return {"equivalence": "any-of" if len(opts) > 1 else "none", "members": opts}


nan_law("quat.slerp", _slerp_cases)
examples_law("quat.slerp")


def _bad_unit_cases(dtype, which, others):
    good = rounded_unit([0.3, -0.5, 0.7, 0.4], dtype)
    out = []
    for q in not_unit_quaternions(dtype):
        case = {k: good for k in others}
        case[which] = q
        out.append(case)
    return out


def _fixed_cases(cases):
    return lambda dtype: st.sampled_from(range(len(cases(dtype)))).map(lambda i: cases(dtype)[i])


def _with_u(cases, u=0.5):
    return lambda dtype: [dict(c, u=cast(dtype, u)) for c in cases(dtype)]


rejects_law("quat.slerp", _fixed_cases(_with_u(lambda dt: _bad_unit_cases(dt, "q1", ("q1", "q2")))), "q1",
            S.unit_rule("q1"), name="rejects_q1")
rejects_law("quat.slerp", _fixed_cases(_with_u(lambda dt: _bad_unit_cases(dt, "q2", ("q1", "q2")))), "q2",
            S.unit_rule("q2"), name="rejects_q2")


def _bad_u(dtype):
    p = 24 if np.dtype(dtype) == np.float32 else 53
    return [-2.0 ** -p, -0.5, 1.0 + 2.0 ** (1 - p), 1.5, -1e30, 1e30, -float(np.finfo(dtype).smallest_subnormal)]


rejects_law("quat.slerp", lambda dtype: st.sampled_from(_bad_u(dtype)).map(
    lambda u: {"q1": rounded_unit([0.3, -0.5, 0.7, 0.4], dtype), "q2": rounded_unit([0.1, 0.2, -0.9, 0.3], dtype),
               "u": cast(dtype, u)}), "u", S.U_RULE, name="rejects_u")


def _slerp(target, dt, q1, q2, u):
    r = _call(target, "quat.slerp", q1=q1, q2=q2, u=u)
    _finite(r)
    ex = dict(q1=exact_of(q1), q2=exact_of(q2), u=exact_of(u))
    return r, spec_bounds("quat.slerp", target, dt, **ex), ex


@law("endpoints", "quat.slerp", lambda dtype: quat_pairs(dtype).map(lambda p: {"q1": p[0], "q2": p[1]}),
     "u = 0 gives q1 and u = 1 gives q2 or -q2, exactly (bit for bit up to the sign of zeros)",
     fixed=lambda dtype: [{"q1": c["q1"], "q2": c["q2"]} for c in _slerp_fixed(dtype)])
def _slerp_endpoints(target, c):
    dt = dtype_of(c)
    q1, q2 = c["q1"], c["q2"]
    _need("quat.slerp", dt, q1=exact_of(q1), q2=exact_of(q2), u=Fraction(0))
    r0 = _call(target, "quat.slerp", q1=q1, q2=q2, u=cast(dt, 0.0))
    r1 = _call(target, "quat.slerp", q1=q1, q2=q2, u=cast(dt, 1.0))
    if exact_of(r0) != exact_of(q1):
        raise Violation(f"slerp(q1, q2, 0) = {r0.tolist()}, not q1 = {q1.tolist()}")
    if exact_of(r1) != exact_of(q2) and exact_of(r1) != exact_of(-q2):
        raise Violation(f"slerp(q1, q2, 1) = {r1.tolist()}, not +-q2 = {q2.tolist()}")


@law("unit_norm", "quat.slerp", _slerp_cases,
     "| |slerp| - 1 | within |bound|_2 plus the exact | |S| - 1 | of the oracle at q1, q2 unit only to "
     "within rounding", fixed=_slerp_fixed)
def _slerp_unit(target, c):
    dt = dtype_of(c)
    r, b, ex = _slerp(target, dt, c["q1"], c["q2"], c["u"])
    worst = None
    for o in _slerp_options(ex["q1"], ex["q2"], ex["u"], dt):
        gap = abs(_norm(o) - 1)
        try:
            return check_errors([abs(_norm(r) - 1)], [_norm(b) + gap], "|slerp| vs 1")
        except Violation as v:
            worst = worst or v
    raise worst


def _decided(ex, dt):
    if _ambiguous(ex["q1"], ex["q2"], dt):
        raise OutOfDomain("q1 . q2 within rounding of 0: the arc is not decided")


@law("constant_velocity", "quat.slerp", _slerp_cases,
     "the angle from q1 to slerp(q1, q2, u) is u theta (theta the angle from q1 to q2'), measured stably "
     "(2 atan2 of the normalised difference and sum): within the angle the bound can turn the answer "
     "by, plus the exact gap of the oracle at inputs unit only to within rounding", fixed=_slerp_fixed)
def _slerp_velocity(target, c):
    dt = dtype_of(c)
    r, b, ex = _slerp(target, dt, c["q1"], c["q2"], c["u"])
    _decided(ex, dt)
    q1, q2p = ex["q1"], S.flip(ex["q1"], ex["q2"])
    if _norm(r) == 0:
        raise Violation("slerp is 0")
    want = as_mp(ex["u"]) * _angle(q1, q2p)
    Sx = S.slerp_exact(q1, ex["q2"], ex["u"])
    gap = abs(_angle(q1, Sx) - want)
    return check_errors([abs(_angle(q1, r) - want)], [_chord_angle(_norm(b), _norm(Sx)) + gap],
                        "angle(q1, slerp) vs u theta")


@law("shortest_path", "quat.slerp", _slerp_cases,
     "the shorter arc: slerp(u) is never more than pi/2 from q1 in 4D (a rotation by at most pi), and it "
     "lies on the arc from q1 to q2' (angle(q1, r) + angle(r, q2') = angle(q1, q2')), within twice the "
     "angle the bound can turn r by plus the oracle's exact gap", fixed=_slerp_fixed)
def _slerp_shortest(target, c):
    dt = dtype_of(c)
    r, b, ex = _slerp(target, dt, c["q1"], c["q2"], c["u"])
    _decided(ex, dt)
    q1, q2p = ex["q1"], S.flip(ex["q1"], ex["q2"])
    Sx = S.slerp_exact(q1, ex["q2"], ex["u"])
    e = _chord_angle(_norm(b), _norm(Sx))
    a1 = check_errors([max(MP.mpf(0), _angle(q1, r) - HALF_PI)], [e + MP.mpf(2) ** -200],
                      "angle(q1, slerp) beyond pi/2")
    gap = abs(_angle(q1, Sx) + _angle(Sx, q2p) - _angle(q1, q2p))
    a2 = check_errors([abs(_angle(q1, r) + _angle(r, q2p) - _angle(q1, q2p))], [2 * e + gap],
                      "slerp not on the arc from q1 to q2'")
    return max(a1, a2)


@law("sign_invariant", "quat.slerp", _slerp_cases,
     "q and -q are one rotation: slerp(q1, -q2, u) = slerp(q1, q2, u) up to sign, within the two bounds "
     "(away from q1 . q2 = 0, where the two arcs are equally short and the tie rule keeps q2 as given)",
     fixed=_slerp_fixed)
def _slerp_sign(target, c):
    dt = dtype_of(c)
    r, b, ex = _slerp(target, dt, c["q1"], c["q2"], c["u"])
    _decided(ex, dt)
    s, bs, _ = _slerp(target, dt, c["q1"], -c["q2"], c["u"])
    return _cmp_sign(r, s, [x + y for x, y in zip(b, bs)], "slerp(q1, q2) vs slerp(q1, -q2)")


@law("identical", "quat.slerp", lambda dtype: st.builds(lambda q, u, s: {"q1": q, "q2": s * q, "u": u},
                                                          unit_quaternions(dtype), params(dtype),
                                                          st.sampled_from((1.0, -1.0))),
     "slerp(q, q, u) = q and slerp(q, -q, u) = q (theta = 0: no division by sin 0), within the bound")
def _slerp_identical(target, c):
    dt = dtype_of(c)
    r = _call(target, "quat.slerp", **c)
    if not np.all(np.isfinite(r)):
        raise Violation(f"slerp(q, +-q, u) = {r.tolist()}: not finite (a division by sin 0?)", severity="NaN or inf")
    ex = dict(q1=exact_of(c["q1"]), q2=exact_of(c["q2"]), u=exact_of(c["u"]))
    b = spec_bounds("quat.slerp", target, dt, **ex)
    gap = [abs(as_mp(x) - as_mp(y)) for x, y in zip(S.slerp_exact(ex["q1"], ex["q2"], ex["u"]), ex["q1"])]
    err = [abs(as_mp(x) - as_mp(y)) for x, y in zip(exact_of(r), ex["q1"])]
    return check_errors(err, [x + y for x, y in zip(b, gap)], "slerp(q, +-q, u) vs q")


def _off_span(r, q1, q2):
    """|r - its projection onto span(q1, q2)|_2 (Gram-Schmidt at 200 bits)."""
    r, a, b = _mpv(r), _mpv(q1), _mpv(q2)
    na = _norm(a)
    e1 = [x / na for x in a]
    bb = [y - _dot(b, e1) * x for x, y in zip(e1, b)]
    basis = [e1]
    if _norm(bb) > MP.mpf(2) ** -150:
        nb = _norm(bb)
        basis.append([x / nb for x in bb])
    res = list(r)
    for e in basis:
        d = _dot(res, e)
        res = [x - d * y for x, y in zip(res, e)]
    return _norm(res)


@law("great_circle", "quat.slerp", _slerp_cases,
     "slerp(q1, q2, u) lies in span(q1, q2) (on the great circle through them): the part of the answer "
     "off the plane is within |bound|_2 (the oracle's is 0: projection is a contraction)", fixed=_slerp_fixed)
def _slerp_circle(target, c):
    dt = dtype_of(c)
    r, b, ex = _slerp(target, dt, c["q1"], c["q2"], c["u"])
    return check_errors([_off_span(r, ex["q1"], ex["q2"])], [_norm(b)], "slerp off the plane of q1, q2")


@law("reversal", "quat.slerp", _slerp_cases,
     "slerp(q1, q2, u) = slerp(q2, q1, 1 - u) as rotations (up to sign), 1 - u rounded in the dtype: within "
     "the two bounds plus the exact gap the rounding of 1 - u makes", fixed=_slerp_fixed)
def _slerp_reversal(target, c):
    dt = dtype_of(c)
    r, b, ex = _slerp(target, dt, c["q1"], c["q2"], c["u"])
    _decided(ex, dt)
    v = cast(dt, 1 - c["u"])
    s, bs, exs = _slerp(target, dt, c["q2"], c["q1"], v)
    gap = _up_to_sign(S.slerp_exact(ex["q1"], ex["q2"], ex["u"]), S.slerp_exact(ex["q2"], ex["q1"], exs["u"]))
    return _cmp_sign(r, s, [x + y + gap for x, y in zip(b, bs)], "slerp(q1, q2, u) vs slerp(q2, q1, 1 - u)")


# --- Euclidean Bezier ----------------------------------------------------------------------------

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
    return st.sampled_from(_bad_u(dtype)).map(lambda u: {"points": P, "u": cast(dtype, u)})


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


# --- Bisect and Double -------------------------------------------------------------------------------

def _pq_cases(dtype):
    return quat_pairs(dtype).map(lambda p: {"p": p[0], "q": p[1]})


def _pq_fixed(dtype):
    return [{"p": c["q1"], "q": c["q2"]} for c in _slerp_fixed(dtype)[::4]]


accuracy_law("quat.bisect", _pq_cases, fixed=_pq_fixed)
nan_law("quat.bisect", _pq_cases)
examples_law("quat.bisect")
rejects_law("quat.bisect", _fixed_cases(lambda dt: _bad_unit_cases(dt, "p", ("p", "q"))), "p", S.unit_rule("p"),
            name="rejects_p")
rejects_law("quat.bisect", _fixed_cases(lambda dt: _bad_unit_cases(dt, "q", ("p", "q"))), "q", S.unit_rule("q"),
            name="rejects_q")
rejects_law("quat.bisect", lambda dtype: st.sampled_from(SPECIAL).map(
    lambda q: {"p": cast(dtype, q), "q": -cast(dtype, q)}), "q", S.ANTIPODAL_RULE, name="rejects_antipodal")


def _bisected(target, dt, p, q):
    r = _call(target, "quat.bisect", p=p, q=q)
    _finite(r)
    return r, spec_bounds("quat.bisect", target, dt, p=exact_of(p), q=exact_of(q))


@law("unit", "quat.bisect", _pq_cases, "|Bisect(p, q)| = 1 within |bound|_2 (the oracle is exactly unit)",
     fixed=_pq_fixed)
def _bisect_unit(target, c):
    dt = dtype_of(c)
    _need("quat.bisect", dt, p=exact_of(c["p"]), q=exact_of(c["q"]))
    r, b = _bisected(target, dt, c["p"], c["q"])
    return check_errors([abs(_norm(r) - 1)], [_norm(b)], "|Bisect| vs 1")


@law("equidistant", "quat.bisect", _pq_cases,
     "Bisect(p, q) is as far from p as from q (the arc's midpoint): the two angles within twice the "
     "angle the bound can turn the answer by, plus the oracle's exact gap (p, q unit only to within "
     "rounding)", fixed=_pq_fixed)
def _bisect_equidistant(target, c):
    dt = dtype_of(c)
    pf, qf = exact_of(c["p"]), exact_of(c["q"])
    _need("quat.bisect", dt, p=pf, q=qf)
    r, b = _bisected(target, dt, c["p"], c["q"])
    M = S.bisect(pf, qf)
    gap = abs(_angle(pf, M) - _angle(M, qf))
    e = _chord_angle(_norm(b), MP.mpf(1))
    return check_errors([abs(_angle(pf, r) - _angle(r, qf))], [2 * e + gap], "angle(p, m) vs angle(m, q)")


accuracy_law("quat.double", _pq_cases, fixed=_pq_fixed)
nan_law("quat.double", _pq_cases)
examples_law("quat.double")
rejects_law("quat.double", _fixed_cases(lambda dt: _bad_unit_cases(dt, "p", ("p", "q"))), "p", S.unit_rule("p"),
            name="rejects_p")
rejects_law("quat.double", _fixed_cases(lambda dt: _bad_unit_cases(dt, "q", ("p", "q"))), "q", S.unit_rule("q"),
            name="rejects_q")


@law("reflection", "quat.double", _pq_cases,
     "Double(p, q) is p reflected through q: q is the midpoint of p and Double(p, q), i.e. (p + r) / |p + r| "
     "= +-q (formed exactly from the target's r), within |bound of r|_2 / |p + r| plus the oracle's exact "
     "gap; skipped where p . q is within rounding of 0 (p + r = 2 (p . q) q vanishes)", fixed=_pq_fixed)
def _double_reflection(target, c):
    dt = dtype_of(c)
    pf, qf = exact_of(c["p"]), exact_of(c["q"])
    _need("quat.double", dt, p=pf, q=qf)
    if abs(_dot(pf, qf)) < MP.mpf(2) ** -8:
        raise OutOfDomain("p . q near 0: p + Double(p, q) near 0")
    r = _call(target, "quat.double", p=c["p"], q=c["q"])
    _finite(r)
    b = spec_bounds("quat.double", target, dt, p=pf, q=qf)
    s = [as_mp(x) + as_mp(y) for x, y in zip(pf, exact_of(r))]
    ns = _norm(s)
    if ns == 0:
        raise Violation(f"p + Double(p, q) = 0 with p . q = {float(_dot(pf, qf)):.3g}: Double is not p's reflection")
    exact_m = S.bisect(pf, S.double(pf, qf))
    gap = _up_to_sign(exact_m, qf)
    return check_errors([_up_to_sign([x / ns for x in s], qf)], [2 * _norm(b) / ns + gap],
                        "midpoint of p and Double(p, q) vs q")


# --- the control points -------------------------------------------------------------------------------

def _triples(dtype):
    """(q_prev, q, q_next): independent, neighbours within a small turn of q (an animation's keys), on
    one great circle equally spaced, with a repeated key, and with q_next negated."""
    uq = unit_quaternions(dtype)
    dirs = st.lists(st.floats(-1.0, 1.0), min_size=4, max_size=4).filter(lambda v: cr.norm(v) > 1e-3)
    k = st.integers(1, 40).map(lambda e: 2.0 ** -e)
    independent = st.tuples(uq, uq, uq)
    near = st.builds(lambda q, r1, r2, e: (_tilted(q, r1, e, dtype), q, _tilted(q, r2, e, dtype)), uq, dirs, dirs, k)

    def circle(q, r, t):
        q = np.asarray(q, dtype=np.float64)
        e = np.asarray(r, dtype=np.float64)
        e = e - cr.dot(e, q) * q
        e = e / cr.norm(e)
        return tuple(rounded_unit(cr.cos(s) * q + cr.sin(s) * e, dtype) for s in (-t, 0.0, t))

    great = st.builds(circle, uq.map(lambda q: q.astype(np.float64)), dirs, st.floats(1e-3, 1.2))
    repeated = st.tuples(uq, uq).map(lambda ab: (ab[0], ab[0], ab[1]))
    negated = st.tuples(uq, uq, uq).map(lambda t: (t[0], t[1], -t[2]))
    return st.one_of(independent, near, great, repeated, negated).filter(
        lambda t: all(np.all(np.isfinite(x)) for x in t))


def _controls_cases(dtype):
    return _triples(dtype).map(lambda t: {"q_prev": t[0], "q": t[1], "q_next": t[2]})


accuracy_law("quat.bezier_controls", _controls_cases)
nan_law("quat.bezier_controls", _controls_cases)
for _arg in ("q_prev", "q", "q_next"):
    rejects_law("quat.bezier_controls",
                _fixed_cases(lambda dt, _a=_arg: _bad_unit_cases(dt, _a, ("q_prev", "q", "q_next"))),
                _arg, S.unit_rule(_arg), name=f"rejects_{_arg}")
rejects_law("quat.bezier_controls", lambda dtype: st.sampled_from(SPECIAL).map(
    lambda q: {"q_prev": cast(dtype, q), "q": cast(dtype, q), "q_next": -cast(dtype, q)}), "q_next",
    S.CONTROL_RULE, name="rejects_antipodal")


def _omega(q0, a, b, q1, u):
    """The angular velocity 2 conj(p) p'(u) of the exact spherical curve (sign-invariant), p' by a
    central difference at 200 bits with step 2^-70 (error O(step^2), far below any bound)."""
    h = MP.mpf(2) ** -70
    u = as_mp(u)
    pa = S.sph_bezier(q0, a, b, q1, u + h)
    pb = S.sph_bezier(q0, a, b, q1, u - h)
    p = S.sph_bezier(q0, a, b, q1, u)
    dp = [(x - y) / (2 * h) for x, y in zip(pa, pb)]
    from cgconform.spec.quaternions import conj, qmul

    return [2 * x for x in qmul(conj(p), dp)]


@law("c1", ("quat.bezier_controls",), _controls_cases,
     "C1 at q_n: with the target's [a_n, b_n], the curve (X, Y, b_n, q_n) ends and (q_n, a_n, X', Y') starts "
     "with the same angular velocity 2 p* p' (the exact curves' derivatives, by central differences at "
     "200 bits): |omega_L - omega_R| within 8 (|bound a|_2 + |bound b|_2) (omega = 6 log of the end legs, "
     "Lipschitz 1.2 for legs up to pi/2) plus the exact gap of the oracle's controls")
def _controls_c1(target, c):
    dt = dtype_of(c)
    ex = {k: exact_of(c[k]) for k in ("q_prev", "q", "q_next")}
    _need("quat.bezier_controls", dt, **ex)
    r = _call(target, "quat.bezier_controls", **c)
    _finite(r)
    bnd = spec_bounds("quat.bezier_controls", target, dt, **ex)
    a, b = exact_of(r[0]), exact_of(r[1])
    q = ex["q"]
    X, Y = ex["q_prev"], ex["q_next"]
    for x, y in ((X, b), (a, Y), (q, a), (b, q)):  # the construction must be away from its flips
        if abs(_dot(x, y)) < MP.mpf(2) ** -6:
            raise OutOfDomain("a leg of the test curves is near a quarter turn in 4D")
    ea, eb = S.controls(ex["q_prev"], q, ex["q_next"])
    if abs(_dot(q, ea)) < MP.mpf(2) ** -6 or abs(_dot(eb, q)) < MP.mpf(2) ** -6:
        raise OutOfDomain("the exact controls are near a quarter turn from q")
    wl = _omega(X, X, b, q, 1)
    wr = _omega(q, a, Y, Y, 0)
    gap = _norm([x - y for x, y in zip(_omega(X, X, eb, q, 1), _omega(q, ea, Y, Y, 0))])
    bound = 8 * (_norm(bnd[:4]) + _norm(bnd[4:])) + gap
    return check_errors([_norm([x - y for x, y in zip(wl, wr)])], [bound], "angular velocity at q_n, left vs right")


def _circle_keys(dtype):
    """Four keys k_j = cos(j t) q + sin(j t) e equally spaced on one great circle (float64, then rounded),
    4D spacing t log-uniform in [1e-4, 1.2] (the seed's example: 0.4), and u well inside (0, 1)."""
    dirs = st.lists(st.floats(-1.0, 1.0), min_size=4, max_size=4).filter(lambda v: cr.norm(v) > 1e-3)
    t = st.one_of(st.just(0.4), st.floats(cr.log(1e-4), cr.log(1.2)).map(cr.exp))

    def keys(q, r, t):
        return np.stack([_at_angle(q, r, j * t, dtype) if j else cast(dtype, q) for j in range(4)]).astype(dtype)

    return st.builds(lambda k, u: {"keys": k, "u": np.asarray(u, dtype=dtype)},
                     st.builds(keys, unit_quaternions(dtype), dirs, t),
                     st.lists(generic_u(dtype), min_size=3, max_size=3))


@law("constant_speed", ("quat.bezier_controls",), _circle_keys,
     "keys k0..k3 equally spaced on one great circle: with the target's a_1 (at k1) and b_2 (at k2), the "
     "segment's exact curve bezier(k1, a_1, b_2, k2, u) is slerp(k1, k2, u) (constant angular speed) at "
     "three generic u, up to sign: within 1.05 (s_a |bound a|_2 + s_b |bound b|_2), s the curve's "
     "sensitivity to the control along the slerps' paths (a: p1 -> p12 -> p and p2 -> p12, p23 -> p) "
     "from spec.interpolation.slerp_lipschitz (about 3 u (1 - u)^2 for small arcs), plus the exact gap "
     "of the oracle's controls at the rounded keys")
def _controls_constant_speed(target, c):
    dt = dtype_of(c)
    K = c["keys"]
    ex = [exact_of(k) for k in K]
    tri_a, tri_b = dict(q_prev=ex[0], q=ex[1], q_next=ex[2]), dict(q_prev=ex[1], q=ex[2], q_next=ex[3])
    _need("quat.bezier_controls", dt, **tri_a)
    _need("quat.bezier_controls", dt, **tri_b)
    ra = _call(target, "quat.bezier_controls", q_prev=K[0], q=K[1], q_next=K[2])
    rb = _call(target, "quat.bezier_controls", q_prev=K[1], q=K[2], q_next=K[3])
    _finite(ra)
    _finite(rb)
    ba = spec_bounds("quat.bezier_controls", target, dt, **tri_a)
    bb = spec_bounds("quat.bezier_controls", target, dt, **tri_b)
    a, b = exact_of(ra[0]), exact_of(rb[1])
    ea, eb = S.controls(**tri_a)[0], S.controls(**tri_b)[1]
    worst = 0.0
    for u in c["u"]:
        uf = exact_of(np.asarray(u))
        # the curve's sensitivity to a and b along the six slerps' paths (slerp_lipschitz at the exact
        # chain): a enters p1 (as y) and p2 (as x), b enters p2 (as y) and p3 (as x)
        L = [S.slerp_lipschitz(x, y, uf) for x, y, _ in S.sph_chain(ex[1], ea, eb, ex[2], uf)]
        via2 = L[3][1] * L[5][0] + L[4][0] * L[5][1]
        sa = L[0][1] * L[3][0] * L[5][0] + L[1][0] * via2
        sb = L[1][1] * via2 + L[2][0] * L[4][1] * L[5][1]
        lip = MP.mpf("1.05") * (sa * _norm(ba[:4]) + sb * _norm(bb[4:]))
        want = S.slerp_exact(ex[1], ex[2], uf)
        got = S.sph_bezier(ex[1], a, b, ex[2], uf)
        gap = _up_to_sign(S.sph_bezier(ex[1], ea, eb, ex[2], uf), want)
        worst = max(worst, check_errors([_up_to_sign(got, want)], [lip + gap],
                                        f"bezier(k1, a_1, b_2, k2, {float(u):.3g}) vs slerp(k1, k2, u)"))
    return worst


# --- the spherical Bezier curve -------------------------------------------------------------------------

def _sph_cases(dtype):
    """Control points: independent, near one another (a smooth animation), all equal, on one great
    circle (collinear), a segment whose a and b are the spec's quat.bezier_controls on random or near
    keys (rounded; see _segment), and a small curve at a log-uniform 4D angle in [1e-6, 0.2] with controls
    near its chord; the last two also with u well inside (0, 1)."""
    uq = unit_quaternions(dtype)
    dirs = st.lists(st.floats(-1.0, 1.0), min_size=4, max_size=4).filter(lambda v: cr.norm(v) > 1e-3)
    k = st.integers(2, 40).map(lambda e: 2.0 ** -e)
    independent = st.tuples(uq, uq, uq, uq)
    near = st.builds(lambda q, r1, r2, r3, e: (q, _tilted(q, r1, e, dtype), _tilted(q, r2, e, dtype),
                                               _tilted(q, r3, e, dtype)), uq, dirs, dirs, dirs, k)
    equal = uq.map(lambda q: (q, q, q, q))

    def circle(q, r, t, s):
        q = np.asarray(q, dtype=np.float64)
        e = np.asarray(r, dtype=np.float64)
        e = e - cr.dot(e, q) * q
        e = e / cr.norm(e)
        return tuple(rounded_unit(cr.cos(x) * q + cr.sin(x) * e, dtype) for x in (0.0, s[0] * t, s[1] * t, t))

    collinear = st.builds(circle, uq, dirs, st.floats(1e-3, 1.5), st.sampled_from([(1 / 3, 2 / 3), (0.5, 0.5),
                                                                                   (0.1, 0.9), (0.0, 1.0)]))
    # a segment of an animation: keys k0..k3 (independent, or within a log-uniform 4D angle in [1e-6, 0.5]
    # of one another, either sign), a from the spec's controls at k1, b from those at k2 (rounded)
    phi = st.floats(cr.log(1e-6), cr.log(0.5)).map(cr.exp)
    near_keys = st.builds(lambda q, rs, f, s: (_at_angle(q, rs[0], f, dtype), q, s * _at_angle(q, rs[1], f, dtype),
                                               s * _at_angle(q, rs[2], 2 * f, dtype)),
                          uq, st.lists(dirs, min_size=3, max_size=3), phi, st.sampled_from((1.0, -1.0)))
    ctrl = st.one_of(st.tuples(uq, uq, uq, uq), near_keys).map(lambda k: _segment(k, dtype)).filter(
        lambda t: t is not None)
    moderate = st.builds(lambda pq, r1, r2: (pq[0], _at_angle(pq[0], r1, 0.4 * _angle(pq[0], pq[1]), dtype),
                                             _at_angle(pq[1], r2, 0.4 * _angle(pq[0], pq[1]), dtype), pq[1]),
                         moderate_pairs(dtype).map(lambda pq: (pq[0], pq[1] if cr.dot(pq[0], pq[1]) > 0 else -pq[1])),
                         dirs, dirs)
    parts = st.one_of(independent, near, equal, collinear, ctrl).filter(
        lambda t: all(np.all(np.isfinite(x)) for x in t))
    make = lambda t, u: {"q0": t[0], "a": t[1], "b": t[2], "q1": t[3], "u": u}  # noqa: E731
    return st.one_of(st.builds(make, parts, params(dtype)), st.builds(make, moderate, generic_u(dtype)),
                     st.builds(make, ctrl, generic_u(dtype)))


def _segment(keys, dtype):
    """(k1, a, b, k2) with a the spec's a_n at k1 (from k0, k1, k2) and b its b_n at k2 (from k1, k2, k3),
    rounded to the dtype; None where the controls are undefined or not unit after rounding."""
    k = [exact_of(x) for x in keys]
    try:
        a = S.controls(k[0], k[1], k[2])[0]
        b = S.controls(k[1], k[2], k[3])[1]
    except (ZeroDivisionError, ValueError):
        return None
    a, b = (cast(dtype, [float(x) for x in v]) for v in (a, b))
    if not all(np.isfinite(v).all() and abs(cr.norm(v.astype(np.float64)) - 1) < 1e-3 for v in (a, b)):
        return None
    return (keys[1], a, b, keys[2])


def _sph_fixed(dtype):
    e = [cast(dtype, q) for q in SPECIAL]
    g = rounded_unit([0.3, -0.5, 0.7, 0.4], dtype)
    return [{"q0": e[0], "a": e[9], "b": g, "q1": e[2], "u": cast(dtype, u)} for u in (0.0, 1.0, 0.5, 1 / 3)]


accuracy_law("quat.bezier", _sph_cases, fixed=_sph_fixed)
nan_law("quat.bezier", _sph_cases)
_SPH = ("q0", "a", "b", "q1")
for _arg in _SPH:
    rejects_law("quat.bezier", _fixed_cases(_with_u(lambda dt, _a=_arg: _bad_unit_cases(dt, _a, _SPH))), _arg,
                S.unit_rule(_arg), name=f"rejects_{_arg}")
rejects_law("quat.bezier", lambda dtype: st.sampled_from(_bad_u(dtype)).map(
    lambda u: dict(_sph_fixed(dtype)[0], u=cast(dtype, u))), "u", S.U_RULE, name="rejects_u")


@law("endpoints", "quat.bezier", lambda dtype: _sph_cases(dtype).map(lambda c: {k: c[k] for k in _SPH}),
     "u = 0 gives q0 and u = 1 gives +-q1, exactly (every slerp at u = 0 or 1 returns one of its ends)",
     fixed=lambda dtype: [{k: c[k] for k in _SPH} for c in _sph_fixed(dtype)[:1]])
def _sph_endpoints(target, c):
    dt = dtype_of(c)
    if not all(get("quat.slerp").domain_for(dt)(q1=exact_of(c[k]), q2=exact_of(c[k]), u=0) for k in _SPH):
        raise OutOfDomain("not unit")
    # two scalar calls, not one batched: eager jax compiles every primitive anew for each new shape
    r0 = _call(target, "quat.bezier", **c, u=cast(dt, 0.0))
    r1 = _call(target, "quat.bezier", **c, u=cast(dt, 1.0))
    if exact_of(r0) != exact_of(c["q0"]):
        raise Violation(f"p(0) = {r0.tolist()}, not q0 = {c['q0'].tolist()}")
    if exact_of(r1) != exact_of(c["q1"]) and exact_of(r1) != exact_of(-c["q1"]):
        raise Violation(f"p(1) = {r1.tolist()}, not +-q1 = {c['q1'].tolist()}")


@law("unit_norm", "quat.bezier", _sph_cases,
     "| |p(u)| - 1 | within |bound|_2 plus the exact | |p| - 1 | of the oracle (inputs unit to within rounding)",
     fixed=_sph_fixed)
def _sph_unit(target, c):
    f = get("quat.bezier")
    dt = dtype_of(c)
    ex = exact_inputs(f, c)
    _need("quat.bezier", dt, **ex)
    r = _call(target, "quat.bezier", **c)
    _finite(r)
    b = spec_bounds("quat.bezier", target, dt, **ex)
    gap = abs(_norm(f.oracle(**ex)) - 1)
    return check_errors([abs(_norm(r) - 1)], [_norm(b) + gap], "|p(u)| vs 1")


@law("reduces_to_slerp", "quat.bezier", lambda dtype: _slerp_cases(dtype).map(
    lambda c: {"q0": c["q1"], "q1": c["q2"], "u": c["u"]}),
     "with a = slerp(q0, q1, 1/3) and b = slerp(q0, q1, 2/3) (exact, rounded to the dtype), quat.bezier(q0, a, "
     "b, q1, u) = slerp(q0, q1, u) up to sign: within quat.bezier's bound plus the exact gap the rounding "
     "of a and b makes")
def _sph_slerp(target, c):
    dt = dtype_of(c)
    q0f, q1f, uf = exact_of(c["q0"]), exact_of(c["q1"]), exact_of(c["u"])
    if _ambiguous(q0f, q1f, dt):
        raise OutOfDomain("q0 . q1 within rounding of 0")
    a = cast(dt, [float(x) for x in S.slerp_exact(q0f, q1f, Fraction(1, 3))])
    b = cast(dt, [float(x) for x in S.slerp_exact(q0f, q1f, Fraction(2, 3))])
    case = {"q0": c["q0"], "a": a, "b": b, "q1": c["q1"], "u": c["u"]}
    ex = {k: exact_of(v) for k, v in case.items()}
    _need("quat.bezier", dt, **ex)
    r = _call(target, "quat.bezier", **case)
    _finite(r)
    bnd = spec_bounds("quat.bezier", target, dt, **ex)
    want = S.slerp_exact(q0f, q1f, uf)
    gap = _up_to_sign(S.sph_bezier(**ex), want)
    return _cmp_sign(r, want, [x + gap for x in bnd], "bezier on the slerp arc vs slerp")
