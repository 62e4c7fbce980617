"""Laws of chapter 9: slerp (quat.slerp), with the helpers and strategies the chapter's other law
modules share: the Euclidean Bezier curves' laws are in properties/bezier.py, the spherical ones (Bisect,
Double, the control points and quat.bezier) in properties/spherical_bezier.py.

slerp: exact endpoints, unit norm, constant angular velocity (the angle from q1 to slerp(u) is
u theta, measured stably), the shorter arc (never more than pi/2 from q1 in 4D, and on the arc from
q1 to q2'), q / -q (slerp(q1, -q2) is the same rotation), slerp(q, q, u) = q, on the great circle
through q1 and q2, and slerp(q1, q2, u) = slerp(q2, q1, 1 - u) as rotations.

Bounds are composed from the spec's bounds, plus the exact difference of the two sides at the float
inputs where they are equal only for exactly unit quaternions. Where q1 . q2 is within its rounding
error of 0 the shorter arc is not decided by the inputs; laws that need the branch say so and skip
those cases (quat.slerp:accuracy accepts either branch there)."""
from __future__ import annotations

from fractions import Fraction

import numpy as np
from hypothesis import strategies as st

from cgconform.spec import crmath as cr
from cgconform.spec import get
from cgconform.spec import interpolation as S
from cgconform.spec.exact import MP, unit_roundoff

from .accuracy import call as _call, need as _need  # shared helpers
from .accuracy import answer_set
from .accuracy import (as_mp, call_in_domain, check_errors, exact_inputs, exact_of, examples_law, flat, flushes,
                       in_domain, measure, nan_law, rejects_law, spec_bounds)
from .accuracy import finite_or_out_of_domain as _finite
from .law import OutOfDomain, Violation, dtype_of, law
from .quaternions import SPECIAL, not_unit_quaternions, rounded_unit, unit_quaternions
from .strategies import cast

HALF_PI = MP.pi / 2


# --- helpers ------------------------------------------------------------------------------------

def _mpv(v):
    if isinstance(v, np.ndarray):
        v = exact_of(v)
    return [as_mp(x) for x in flat(v)]


def norm(v):
    return MP.sqrt(sum((x * x for x in _mpv(v)), MP.mpf(0)))


def angle(a, b):
    """The angle between two nonzero 4-vectors, 2 atan2(|a^ - b^|, |a^ + b^|) (stable at 0 and pi)."""
    a, b = _mpv(a), _mpv(b)
    na, nb = norm(a), norm(b)
    if na == 0 or nb == 0:  # only a target's answer can be 0 (every exact quaternion here is unit)
        zero = [float(x) for x in (a if na == 0 else b)]
        raise Violation(f"the zero vector {zero} is no rotation", severity="wrong answer")
    a, b = [x / na for x in a], [x / nb for x in b]
    return 2 * MP.atan2(norm([x - y for x, y in zip(a, b)]), norm([x + y for x, y in zip(a, b)]))


def dot(a, b):
    return sum((x * y for x, y in zip(_mpv(a), _mpv(b))), MP.mpf(0))


def ambiguous(q1, q2, dtype):
    """q1 . q2 within the rounding error of a computed dot product (gamma_4 sum |q1_i q2_i|, 5u): the
    sign a target sees may be either."""
    d = dot(q1, q2)
    D = sum((abs(x * y) for x, y in zip(_mpv(q1), _mpv(q2))), MP.mpf(0))
    return abs(d) <= 5 * unit_roundoff(dtype) * D


def up_to_sign(a, b):
    """min over s = +-1 of |a - s b|_2 (mpf)."""
    a, b = _mpv(a), _mpv(b)
    return min(norm([x - y for x, y in zip(a, b)]), norm([x + y for x, y in zip(a, b)]))


def cmp_sign(got, want, bound, what):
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


def chord_angle(beta, n):
    """A bound on the angle between r and r + e for |e| <= beta where both |r| and |r + e| are >= n - beta:
    asin(beta / (n - beta)) (the largest angle e can turn a vector of length m by is asin(beta / m));
    pi where beta >= n / 2."""
    if beta >= n / 2:
        return MP.pi
    return MP.asin(beta / (n - beta))


# --- strategies ---------------------------------------------------------------------------------

def tilted(q, r, eps, dtype):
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
    near = st.builds(lambda q, r, e, s: (q, s * tilted(q, r, e, dtype)), uq, dirs, k, sign)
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


def at_angle(q, r, phi, dtype):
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
    return st.builds(lambda q, r, f, s: (q, s * at_angle(q, r, f, dtype)), unit_quaternions(dtype), dirs, phi, sign)


def generic_u(dtype):
    """u well inside (0, 1), where an error in the weights is not hidden by an endpoint."""
    return st.floats(0.05, 0.95).map(lambda u: cast(dtype, u))


def slerp_cases(dtype):
    make = lambda pq, u: {"q1": pq[0], "q2": pq[1], "u": u}  # noqa: E731
    return st.one_of(st.builds(make, quat_pairs(dtype), params(dtype)),
                     st.builds(make, moderate_pairs(dtype), generic_u(dtype)))


def slerp_fixed(dtype):
    e = [cast(dtype, q) for q in SPECIAL]
    out = []
    for a, b in [(0, 2), (0, 1), (2, 6), (9, 10), (0, 9), (4, 3)]:
        for u in (0.0, 1.0, 0.5, 1.0 / 3.0):
            out.append({"q1": e[a], "q2": e[b], "u": cast(dtype, u)})
    q = rounded_unit([0.3, -0.5, 0.7, 0.4], dtype)
    out.append({"q1": q, "q2": tilted(q, [1, 2, -1, 0.5], 1e-8, dtype), "u": cast(dtype, 0.25)})
    return out


# --- quat.slerp ---------------------------------------------------------------------------------

def _slerp_options(q1, q2, u, dtype):
    """The exact answers a target may give: the shorter arc's, and where q1 . q2 is within rounding of
    0, the other's as well."""
    opts = [S.slerp_exact(q1, q2, u)]
    if ambiguous(q1, q2, dtype):
        opts.append(S.slerp_exact(q1, [-x for x in q2], u, shortest=False))
        opts.append(S.slerp_exact(q1, q2, u, shortest=False))
    return opts


@law("accuracy", "quat.slerp", slerp_cases,
     "agrees with the exact oracle within the spec's bound; where q1 . q2 is within its rounding error "
     "of 0 (both arcs equally short to working precision), with either arc's answer", fixed=slerp_fixed)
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


nan_law("quat.slerp", slerp_cases)
examples_law("quat.slerp")


def bad_unit_cases(dtype, which, others):
    good = rounded_unit([0.3, -0.5, 0.7, 0.4], dtype)
    out = []
    for q in not_unit_quaternions(dtype):
        case = {k: good for k in others}
        case[which] = q
        out.append(case)
    return out


def fixed_cases(cases):
    return lambda dtype: st.sampled_from(range(len(cases(dtype)))).map(lambda i: cases(dtype)[i])


def with_u(cases, u=0.5):
    return lambda dtype: [dict(c, u=cast(dtype, u)) for c in cases(dtype)]


rejects_law("quat.slerp", fixed_cases(with_u(lambda dt: bad_unit_cases(dt, "q1", ("q1", "q2")))), "q1",
            S.unit_rule("q1"), name="rejects_q1")
rejects_law("quat.slerp", fixed_cases(with_u(lambda dt: bad_unit_cases(dt, "q2", ("q1", "q2")))), "q2",
            S.unit_rule("q2"), name="rejects_q2")


def bad_u(dtype):
    p = 24 if np.dtype(dtype) == np.float32 else 53
    return [-2.0 ** -p, -0.5, 1.0 + 2.0 ** (1 - p), 1.5, -1e30, 1e30, -float(np.finfo(dtype).smallest_subnormal)]


rejects_law("quat.slerp", lambda dtype: st.sampled_from(bad_u(dtype)).map(
    lambda u: {"q1": rounded_unit([0.3, -0.5, 0.7, 0.4], dtype), "q2": rounded_unit([0.1, 0.2, -0.9, 0.3], dtype),
               "u": cast(dtype, u)}), "u", S.U_RULE, name="rejects_u")


def _slerp(target, dt, q1, q2, u):
    r = _call(target, "quat.slerp", q1=q1, q2=q2, u=u)
    _finite(r)
    ex = dict(q1=exact_of(q1), q2=exact_of(q2), u=exact_of(u))
    return r, spec_bounds("quat.slerp", target, dt, **ex), ex


@law("endpoints", "quat.slerp", lambda dtype: quat_pairs(dtype).map(lambda p: {"q1": p[0], "q2": p[1]}),
     "u = 0 gives q1 and u = 1 gives q2 or -q2, exactly (bit for bit up to the sign of zeros)",
     fixed=lambda dtype: [{"q1": c["q1"], "q2": c["q2"]} for c in slerp_fixed(dtype)])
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


@law("unit_norm", "quat.slerp", slerp_cases,
     "| |slerp| - 1 | within |bound|_2 plus the exact | |S| - 1 | of the oracle at q1, q2 unit only to "
     "within rounding", fixed=slerp_fixed)
def _slerp_unit(target, c):
    dt = dtype_of(c)
    r, b, ex = _slerp(target, dt, c["q1"], c["q2"], c["u"])
    worst = None
    for o in _slerp_options(ex["q1"], ex["q2"], ex["u"], dt):
        gap = abs(norm(o) - 1)
        try:
            return check_errors([abs(norm(r) - 1)], [norm(b) + gap], "|slerp| vs 1")
        except Violation as v:
            worst = worst or v
    raise worst


def _decided(ex, dt):
    if ambiguous(ex["q1"], ex["q2"], dt):
        raise OutOfDomain("q1 . q2 within rounding of 0: the arc is not decided")


@law("constant_velocity", "quat.slerp", slerp_cases,
     "the angle from q1 to slerp(q1, q2, u) is u theta (theta the angle from q1 to q2'), measured stably "
     "(2 atan2 of the normalised difference and sum): within the angle the bound can turn the answer "
     "by, plus the exact gap of the oracle at inputs unit only to within rounding", fixed=slerp_fixed)
def _slerp_velocity(target, c):
    dt = dtype_of(c)
    r, b, ex = _slerp(target, dt, c["q1"], c["q2"], c["u"])
    _decided(ex, dt)
    q1, q2p = ex["q1"], S.flip(ex["q1"], ex["q2"])
    if norm(r) == 0:
        raise Violation("slerp is 0")
    want = as_mp(ex["u"]) * angle(q1, q2p)
    Sx = S.slerp_exact(q1, ex["q2"], ex["u"])
    gap = abs(angle(q1, Sx) - want)
    return check_errors([abs(angle(q1, r) - want)], [chord_angle(norm(b), norm(Sx)) + gap],
                        "angle(q1, slerp) vs u theta")


@law("shortest_path", "quat.slerp", slerp_cases,
     "the shorter arc: slerp(u) is never more than pi/2 from q1 in 4D (a rotation by at most pi), and it "
     "lies on the arc from q1 to q2' (angle(q1, r) + angle(r, q2') = angle(q1, q2')), within twice the "
     "angle the bound can turn r by plus the oracle's exact gap", fixed=slerp_fixed)
def _slerp_shortest(target, c):
    dt = dtype_of(c)
    r, b, ex = _slerp(target, dt, c["q1"], c["q2"], c["u"])
    _decided(ex, dt)
    q1, q2p = ex["q1"], S.flip(ex["q1"], ex["q2"])
    Sx = S.slerp_exact(q1, ex["q2"], ex["u"])
    e = chord_angle(norm(b), norm(Sx))
    a1 = check_errors([max(MP.mpf(0), angle(q1, r) - HALF_PI)], [e + MP.mpf(2) ** -200],
                      "angle(q1, slerp) beyond pi/2")
    gap = abs(angle(q1, Sx) + angle(Sx, q2p) - angle(q1, q2p))
    a2 = check_errors([abs(angle(q1, r) + angle(r, q2p) - angle(q1, q2p))], [2 * e + gap],
                      "slerp not on the arc from q1 to q2'")
    return max(a1, a2)


@law("sign_invariant", "quat.slerp", slerp_cases,
     "q and -q are one rotation: slerp(q1, -q2, u) = slerp(q1, q2, u) up to sign, within the two bounds "
     "(away from q1 . q2 = 0, where the two arcs are equally short and the tie rule keeps q2 as given)",
     fixed=slerp_fixed)
def _slerp_sign(target, c):
    dt = dtype_of(c)
    r, b, ex = _slerp(target, dt, c["q1"], c["q2"], c["u"])
    _decided(ex, dt)
    s, bs, _ = _slerp(target, dt, c["q1"], -c["q2"], c["u"])
    return cmp_sign(r, s, [x + y for x, y in zip(b, bs)], "slerp(q1, q2) vs slerp(q1, -q2)")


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
    na = norm(a)
    e1 = [x / na for x in a]
    bb = [y - dot(b, e1) * x for x, y in zip(e1, b)]
    basis = [e1]
    if norm(bb) > MP.mpf(2) ** -150:
        nb = norm(bb)
        basis.append([x / nb for x in bb])
    res = list(r)
    for e in basis:
        d = dot(res, e)
        res = [x - d * y for x, y in zip(res, e)]
    return norm(res)


@law("great_circle", "quat.slerp", slerp_cases,
     "slerp(q1, q2, u) lies in span(q1, q2) (on the great circle through them): the part of the answer "
     "off the plane is within |bound|_2 (the oracle's is 0: projection is a contraction)", fixed=slerp_fixed)
def _slerp_circle(target, c):
    dt = dtype_of(c)
    r, b, ex = _slerp(target, dt, c["q1"], c["q2"], c["u"])
    return check_errors([_off_span(r, ex["q1"], ex["q2"])], [norm(b)], "slerp off the plane of q1, q2")


@law("reversal", "quat.slerp", slerp_cases,
     "slerp(q1, q2, u) = slerp(q2, q1, 1 - u) as rotations (up to sign), 1 - u rounded in the dtype: within "
     "the two bounds plus the exact gap the rounding of 1 - u makes", fixed=slerp_fixed)
def _slerp_reversal(target, c):
    dt = dtype_of(c)
    r, b, ex = _slerp(target, dt, c["q1"], c["q2"], c["u"])
    _decided(ex, dt)
    v = cast(dt, 1 - c["u"])
    s, bs, exs = _slerp(target, dt, c["q2"], c["q1"], v)
    gap = up_to_sign(S.slerp_exact(ex["q1"], ex["q2"], ex["u"]), S.slerp_exact(ex["q2"], ex["q1"], exs["u"]))
    return cmp_sign(r, s, [x + y + gap for x, y in zip(b, bs)], "slerp(q1, q2, u) vs slerp(q2, q1, 1 - u)")
