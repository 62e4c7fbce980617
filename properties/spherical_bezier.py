"""Laws of chapter 9: the spherical Bezier curves (quat.bisect, quat.double, quat.bezier_controls,
quat.bezier).

Spherical: Bisect is unit and equidistant from p and q, q is the midpoint of p and Double(p, q), the
controls give C1 (equal angular velocity at q_n, from the oracle's derivative) and, for keys equally
spaced on a great circle, slerp at constant speed (constant_speed), quat.bezier interpolates its
endpoints, is unit and is slerp when the controls lie on the slerp arc at 1/3 and 2/3.

Bounds are composed from the spec's bounds, plus the exact difference of the two sides at the float
inputs where they are equal only for exactly unit quaternions (or exactly rounded controls). Where
q1 . q2 is within its rounding error of 0 the shorter arc is not decided by the inputs; laws that
need the branch say so and skip those cases."""
from __future__ import annotations

from fractions import Fraction

import numpy as np
from hypothesis import strategies as st

from cgconform.spec import crmath as cr
from cgconform.spec import get
from cgconform.spec import interpolation as S
from cgconform.spec.exact import MP

from .accuracy import call as _call, need as _need  # shared helpers
from .accuracy import (accuracy_law, as_mp, check_errors, exact_inputs, exact_of, examples_law, nan_law, rejects_law,
                       spec_bounds)
from .accuracy import finite_or_out_of_domain as _finite
from .interpolation import (ambiguous, angle, at_angle, bad_u, bad_unit_cases, chord_angle, cmp_sign, dot, fixed_cases,
                            generic_u, moderate_pairs, norm, params, quat_pairs, slerp_cases, slerp_fixed, tilted,
                            up_to_sign, with_u)
from .law import OutOfDomain, Violation, dtype_of, law
from .quaternions import SPECIAL, rounded_unit, unit_quaternions
from .strategies import cast


# --- Bisect and Double -------------------------------------------------------------------------------

def _pq_cases(dtype):
    return quat_pairs(dtype).map(lambda p: {"p": p[0], "q": p[1]})


def _pq_fixed(dtype):
    return [{"p": c["q1"], "q": c["q2"]} for c in slerp_fixed(dtype)[::4]]


accuracy_law("quat.bisect", _pq_cases, fixed=_pq_fixed)
nan_law("quat.bisect", _pq_cases)
examples_law("quat.bisect")
rejects_law("quat.bisect", fixed_cases(lambda dt: bad_unit_cases(dt, "p", ("p", "q"))), "p", S.unit_rule("p"),
            name="rejects_p")
rejects_law("quat.bisect", fixed_cases(lambda dt: bad_unit_cases(dt, "q", ("p", "q"))), "q", S.unit_rule("q"),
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
    return check_errors([abs(norm(r) - 1)], [norm(b)], "|Bisect| vs 1")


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
    gap = abs(angle(pf, M) - angle(M, qf))
    e = chord_angle(norm(b), MP.mpf(1))
    return check_errors([abs(angle(pf, r) - angle(r, qf))], [2 * e + gap], "angle(p, m) vs angle(m, q)")


accuracy_law("quat.double", _pq_cases, fixed=_pq_fixed)
nan_law("quat.double", _pq_cases)
examples_law("quat.double")
rejects_law("quat.double", fixed_cases(lambda dt: bad_unit_cases(dt, "p", ("p", "q"))), "p", S.unit_rule("p"),
            name="rejects_p")
rejects_law("quat.double", fixed_cases(lambda dt: bad_unit_cases(dt, "q", ("p", "q"))), "q", S.unit_rule("q"),
            name="rejects_q")


@law("reflection", "quat.double", _pq_cases,
     "Double(p, q) is p reflected through q: q is the midpoint of p and Double(p, q), i.e. (p + r) / |p + r| "
     "= +-q (formed exactly from the target's r), within |bound of r|_2 / |p + r| plus the oracle's exact "
     "gap; skipped where p . q is within rounding of 0 (p + r = 2 (p . q) q vanishes)", fixed=_pq_fixed)
def _double_reflection(target, c):
    dt = dtype_of(c)
    pf, qf = exact_of(c["p"]), exact_of(c["q"])
    _need("quat.double", dt, p=pf, q=qf)
    if abs(dot(pf, qf)) < MP.mpf(2) ** -8:
        raise OutOfDomain("p . q near 0: p + Double(p, q) near 0")
    r = _call(target, "quat.double", p=c["p"], q=c["q"])
    _finite(r)
    b = spec_bounds("quat.double", target, dt, p=pf, q=qf)
    s = [as_mp(x) + as_mp(y) for x, y in zip(pf, exact_of(r))]
    ns = norm(s)
    if ns == 0:
        raise Violation(f"p + Double(p, q) = 0 with p . q = {float(dot(pf, qf)):.3g}: Double is not p's reflection")
    exact_m = S.bisect(pf, S.double(pf, qf))
    gap = up_to_sign(exact_m, qf)
    return check_errors([up_to_sign([x / ns for x in s], qf)], [2 * norm(b) / ns + gap],
                        "midpoint of p and Double(p, q) vs q")


# --- the control points -------------------------------------------------------------------------------

def _triples(dtype):
    """(q_prev, q, q_next): independent, neighbours within a small turn of q (an animation's keys), on
    one great circle equally spaced, with a repeated key, and with q_next negated."""
    uq = unit_quaternions(dtype)
    dirs = st.lists(st.floats(-1.0, 1.0), min_size=4, max_size=4).filter(lambda v: cr.norm(v) > 1e-3)
    k = st.integers(1, 40).map(lambda e: 2.0 ** -e)
    independent = st.tuples(uq, uq, uq)
    near = st.builds(lambda q, r1, r2, e: (tilted(q, r1, e, dtype), q, tilted(q, r2, e, dtype)), uq, dirs, dirs, k)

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
                fixed_cases(lambda dt, _a=_arg: bad_unit_cases(dt, _a, ("q_prev", "q", "q_next"))),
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
        if abs(dot(x, y)) < MP.mpf(2) ** -6:
            raise OutOfDomain("a leg of the test curves is near a quarter turn in 4D")
    ea, eb = S.controls(ex["q_prev"], q, ex["q_next"])
    if abs(dot(q, ea)) < MP.mpf(2) ** -6 or abs(dot(eb, q)) < MP.mpf(2) ** -6:
        raise OutOfDomain("the exact controls are near a quarter turn from q")
    wl = _omega(X, X, b, q, 1)
    wr = _omega(q, a, Y, Y, 0)
    gap = norm([x - y for x, y in zip(_omega(X, X, eb, q, 1), _omega(q, ea, Y, Y, 0))])
    bound = 8 * (norm(bnd[:4]) + norm(bnd[4:])) + gap
    return check_errors([norm([x - y for x, y in zip(wl, wr)])], [bound], "angular velocity at q_n, left vs right")


def _circle_keys(dtype):
    """Four keys k_j = cos(j t) q + sin(j t) e equally spaced on one great circle (float64, then rounded),
    4D spacing t log-uniform in [1e-4, 1.2] (the seed's example: 0.4), and u well inside (0, 1)."""
    dirs = st.lists(st.floats(-1.0, 1.0), min_size=4, max_size=4).filter(lambda v: cr.norm(v) > 1e-3)
    t = st.one_of(st.just(0.4), st.floats(cr.log(1e-4), cr.log(1.2)).map(cr.exp))

    def keys(q, r, t):
        return np.stack([at_angle(q, r, j * t, dtype) if j else cast(dtype, q) for j in range(4)]).astype(dtype)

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
        lip = MP.mpf("1.05") * (sa * norm(ba[:4]) + sb * norm(bb[4:]))
        want = S.slerp_exact(ex[1], ex[2], uf)
        got = S.sph_bezier(ex[1], a, b, ex[2], uf)
        gap = up_to_sign(S.sph_bezier(ex[1], ea, eb, ex[2], uf), want)
        worst = max(worst, check_errors([up_to_sign(got, want)], [lip + gap],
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
    near = st.builds(lambda q, r1, r2, r3, e: (q, tilted(q, r1, e, dtype), tilted(q, r2, e, dtype),
                                               tilted(q, r3, e, dtype)), uq, dirs, dirs, dirs, k)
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
    near_keys = st.builds(lambda q, rs, f, s: (at_angle(q, rs[0], f, dtype), q, s * at_angle(q, rs[1], f, dtype),
                                               s * at_angle(q, rs[2], 2 * f, dtype)),
                          uq, st.lists(dirs, min_size=3, max_size=3), phi, st.sampled_from((1.0, -1.0)))
    ctrl = st.one_of(st.tuples(uq, uq, uq, uq), near_keys).map(lambda k: _segment(k, dtype)).filter(
        lambda t: t is not None)
    moderate = st.builds(lambda pq, r1, r2: (pq[0], at_angle(pq[0], r1, 0.4 * angle(pq[0], pq[1]), dtype),
                                             at_angle(pq[1], r2, 0.4 * angle(pq[0], pq[1]), dtype), pq[1]),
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
    rejects_law("quat.bezier", fixed_cases(with_u(lambda dt, _a=_arg: bad_unit_cases(dt, _a, _SPH))), _arg,
                S.unit_rule(_arg), name=f"rejects_{_arg}")
rejects_law("quat.bezier", lambda dtype: st.sampled_from(bad_u(dtype)).map(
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
    gap = abs(norm(f.oracle(**ex)) - 1)
    return check_errors([abs(norm(r) - 1)], [norm(b) + gap], "|p(u)| vs 1")


@law("reduces_to_slerp", "quat.bezier", lambda dtype: slerp_cases(dtype).map(
    lambda c: {"q0": c["q1"], "q1": c["q2"], "u": c["u"]}),
     "with a = slerp(q0, q1, 1/3) and b = slerp(q0, q1, 2/3) (exact, rounded to the dtype), quat.bezier(q0, a, "
     "b, q1, u) = slerp(q0, q1, u) up to sign: within quat.bezier's bound plus the exact gap the rounding "
     "of a and b makes")
def _sph_slerp(target, c):
    dt = dtype_of(c)
    q0f, q1f, uf = exact_of(c["q0"]), exact_of(c["q1"]), exact_of(c["u"])
    if ambiguous(q0f, q1f, dt):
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
    gap = up_to_sign(S.sph_bezier(**ex), want)
    return cmp_sign(r, want, [x + gap for x in bnd], "bezier on the slerp arc vs slerp")
