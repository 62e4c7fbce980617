"""Laws of chapter 7: the laws of two directions, axis_angle.interpolate and rotation.align.

The seed's interpolation (endpoints, unit and in the plane, the angle k phi); and the rotation between
two directions (R a^ = b^, its angle, its axis).

Bounds are composed from the spec's bounds of what a law composes (impl's outputs are formed
exactly where a law multiplies or compares them), plus exact gaps where the two sides agree only
for exactly unit inputs. No hand-set tolerances."""
from __future__ import annotations

import math

import numpy as np
from hypothesis import strategies as st

from cgconform.spec import axis_angle as S
from cgconform.spec import crmath as cr
from cgconform.spec import exact as EX
from cgconform.spec import get
from cgconform.spec.exact import MP, to_mp
from cgconform.spec.planes import unit_rule

from .accuracy import (call as _call, grid as _grid, compare as _compare, norm_mp as _norm2,
                       need as _need)  # shared helpers
from .accuracy import finite_or_out_of_domain as _finite
from .accuracy import answer_set, oracle_of
from .accuracy import (accuracy_law, as_mp, check_errors, exact_inputs, exact_of, examples_law, flat, nan_law,
                       rejects_law, spec_bounds)
from .axis_angle import aa_angles
from .law import OutOfDomain, Violation, dtype_of, law
from .quaternions import bad_axis_cases
from .strategies import cast, pairs, unit_vectors

PI = math.pi


# --- helpers ------------------------------------------------------------------------------------

def _rot_angle_of(Rf):
    """The rotation angle of a (nearly orthonormal) 3x3, atan2(|vee(R - R^T)| / 2, (tr R - 1) / 2), mpf."""
    y = [(to_mp(Rf[2][1]) - to_mp(Rf[1][2])) / 2, (to_mp(Rf[0][2]) - to_mp(Rf[2][0])) / 2,
         (to_mp(Rf[1][0]) - to_mp(Rf[0][1])) / 2]
    x = (to_mp(Rf[0][0]) + to_mp(Rf[1][1]) + to_mp(Rf[2][2]) - 1) / 2
    return MP.atan2(_norm2(y), x), y


# --- strategies ---------------------------------------------------------------------------------

def axis_pairs(dtype):
    """Unit axis pairs: independent, equal, exactly antiparallel, nearly parallel and nearly
    antiparallel (2^-k apart), antiparallel but for a few ulps of one component (where a plain cross
    product is all rounding noise), perpendicular coordinate axes."""
    u = unit_vectors(np.float64)

    def unit(v):
        return cr.unit(np.asarray(v, dtype=np.float64), dtype)

    def near(a, d, k, sign):
        return (unit(a), unit(sign * (np.asarray(a) + np.asarray(d) * 2.0 ** -k)))

    independent = st.tuples(u, u).map(lambda p: (unit(p[0]), unit(p[1])))
    same = u.map(lambda a: (unit(a), unit(a)))
    anti = u.map(lambda a: (unit(a), -unit(a)))
    nearly = st.builds(near, u, st.lists(st.floats(-1, 1), min_size=3, max_size=3), st.integers(4, 50),
                       st.sampled_from([1.0, -1.0]))
    def ulp_anti(a, i, n):
        a1 = unit(a)
        a2 = -a1.copy()
        for _ in range(n):
            a2[i] = np.nextafter(a2[i], a2.dtype.type(0))
        return (a1, a2)

    ulps = st.builds(ulp_anti, u, st.integers(0, 2), st.integers(1, 4))
    coord = st.sampled_from([(0, 1), (1, 2), (2, 0), (0, 0)]).map(
        lambda ij: (cast(dtype, np.eye(3)[ij[0]]), cast(dtype, np.eye(3)[ij[1]])))
    return st.one_of(independent, same, anti, nearly, ulps, coord).filter(
        lambda p: np.all(np.isfinite(p[0])) and np.all(np.isfinite(p[1])))


def _ks(dtype):
    return st.one_of(st.sampled_from([0.0, 1.0, 0.5, 0.25, 1e-8, 1 - 2.0 ** -20]), st.floats(0.0, 1.0)).map(
        lambda k: cast(dtype, k))


def _interp_cases(dtype):
    return st.builds(lambda p, t1, t2, k: {"a1": p[0], "theta1": t1, "a2": p[1], "theta2": t2, "k": k},
                     axis_pairs(dtype), aa_angles(dtype), aa_angles(dtype), _ks(dtype))


# --- axis_angle.interpolate -----------------------------------------------------------------------

def _ulp_antiparallel(dtype):
    """[0.36, -0.48, 0.8] and its negation with one component one ulp nearer 0: |a1 x a2| ~ u."""
    a1 = cast(dtype, [0.36, -0.48, 0.8])
    out = []
    for i in range(3):
        a2 = -a1.copy()
        a2[i] = np.nextafter(a2[i], a2.dtype.type(0))
        out.append((a1, a2))
    return out


def _interp_fixed(dtype):
    e = np.eye(3)
    out = [{"a1": a1, "theta1": cast(dtype, 0.5), "a2": a2, "theta2": cast(dtype, 1.0), "k": cast(dtype, k)}
           for a1, a2 in _ulp_antiparallel(dtype) for k in (0.5, 0.25)]
    for a1, a2 in ((e[0], e[1]), (e[0], e[0]), (e[0], -e[0]), (e[2], -e[2]), ([0.6, 0.8, 0], [0.8, 0.6, 0])):
        for k in (0.0, 0.5, 1.0):
            out.append({"a1": cast(dtype, a1), "theta1": cast(dtype, 0.5), "a2": cast(dtype, a2),
                        "theta2": cast(dtype, PI), "k": cast(dtype, k)})
    return out


accuracy_law("axis_angle.interpolate", _interp_cases, fixed=_interp_fixed)
nan_law("axis_angle.interpolate", _interp_cases)


def _interp_bad(dtype):
    good = {"a1": cast(dtype, [1.0, 0, 0]), "theta1": cast(dtype, 0.5), "a2": cast(dtype, [0, 1.0, 0]),
            "theta2": cast(dtype, 1.0), "k": cast(dtype, 0.5)}
    bad_axes = [b["axis"] for b in bad_axis_cases(dtype)]
    return {"a1": [dict(good, a1=a) for a in bad_axes], "a2": [dict(good, a2=a) for a in bad_axes],
            "k": [dict(good, k=cast(dtype, k)) for k in (-0.5, 1.5, -2.0 ** -20, 1 + 2.0 ** -20, 1e30)]}


# the rules named explicitly (the record's bad_input also holds the finite rule of every argument)
for _arg, _name, _rule in (("a1", "rejects", unit_rule("a1")), ("a2", "rejects_a2", unit_rule("a2")),
                           ("k", "rejects_k", S.K_RULE)):
    rejects_law("axis_angle.interpolate", (lambda a: lambda dtype: st.sampled_from(_interp_bad(dtype)[a]))(_arg),
                _arg, _rule, name=_name)


def _interp(target, c):
    dt = dtype_of(c)
    ex = exact_inputs(get("axis_angle.interpolate"), c)
    _need("axis_angle.interpolate", dt, **ex)
    got = _call(target, "axis_angle.interpolate", **c)
    _finite(got)
    return exact_of(got), spec_bounds("axis_angle.interpolate", target, dt, **ex), ex


@law("endpoints", "axis_angle.interpolate", lambda dtype: st.builds(
    lambda c, k: dict(c, k=cast(dtype, k)), _interp_cases(dtype), st.sampled_from([0.0, 1.0])),
     "k = 0 gives (theta1, A1) exactly; k = 1 gives theta2 exactly and A2's direction within the bound (plus "
     "the exact gap | |A1| A2/|A2| - A2 | of axes unit only to within rounding)",
     fixed=lambda dtype: [c for c in _interp_fixed(dtype) if c["k"] in (0, 1)])
def _endpoints(target, c):
    g, B, ex = _interp(target, c)
    if ex["k"] == 0:
        if g != [ex["theta1"]] + list(ex["a1"]):
            raise Violation(f"k = 0 gives {[float(x) for x in g]}, not (theta1, A1) exactly")
        return 0.0
    if g[0] != ex["theta2"]:
        raise Violation(f"k = 1 gives theta {float(g[0])}, not theta2 = {float(ex['theta2'])}")
    a1, a2 = ex["a1"], ex["a2"]
    n1, n2 = _norm2(a1), _norm2(a2)
    want = [to_mp(x) * n1 / n2 for x in a2]
    gap = [abs(w - to_mp(x)) for w, x in zip(want, a2)]
    return _compare(g[1:], [to_mp(x) for x in a2], [as_mp(b) + d for b, d in zip(B[1:], gap)], "A_1 vs A2")


# The norm of A_k and its angle from A1 do not depend on the plane of A1, A2 (ill-conditioned near
# antiparallel, which is what the accuracy bound's |sin(k phi)| / |A1 x A2| term is for): a correct method
# keeps them within a few u at every angle. A_k = cos(k phi) A1 + sin(k phi) w, w = B x A1 with B unit and
# perpendicular to A1 within 4u (a x b from exact products, normalised: its component along A1 is |dc| /
# |c| <= 3u), so |w| = 1 and w . A1 = 0 within 5u whatever B's direction in the plane normal to A1; phi
# within 6u, k phi within 6u + u k phi; cos, sin within 2u plus that share; two products and a sum
# (3u): | |A_k| - |A1| | <= 10u and the angle within 10u + u k phi, below 16u (1 + k phi). The slerp form
# (d >= 0: sin((1-k) phi)/sin phi A1 + sin(k phi)/sin phi A2 |A1|/|A2|, weights <= 1 within 6u + u k phi
# each, |A1|/|A2| within 3u) is inside the same. No gap for axes unit only to within rounding: the exact
# A_k has |A_k| = |A1| and the angle k phi from A1 for any lengths.
TIGHT_C = 16


def _tight(ex, dt):
    u = MP.mpf(EX.unit_roundoff(dt))
    kp = to_mp(ex["k"]) * MP.atan2(_norm2(EX.vcross(ex["a1"], ex["a2"])), to_mp(EX.vdot(ex["a1"], ex["a2"])))
    return TIGHT_C * u * (1 + kp)


@law("unit_and_plane", "axis_angle.interpolate", _interp_cases,
     "A_k stays unit (|A_k| = |A1| exactly) within 16u (1 + k phi) (at every angle: the norm does not depend "
     "on the plane of A1, A2), and in the plane of A1, A2 (A_k . B = 0, B the "
     "unit normal a1 x a2 / |a1 x a2|) within sum |B_i| bound_i (the accuracy bound: the plane is "
     "ill-conditioned near antiparallel)", fixed=_interp_fixed)
def _unit_plane(target, c):
    g, B, ex = _interp(target, c)
    A = g[1:]
    b = [as_mp(x) for x in B[1:]]
    w = check_errors([abs(_norm2(A) - _norm2(ex["a1"]))], [_tight(ex, dtype_of(c))], "|A_k| vs |A1|")
    cr = EX.vcross(ex["a1"], ex["a2"])
    n = _norm2(cr)
    if n == 0:
        return w
    N = [to_mp(x) / n for x in cr]
    dot = sum((as_mp(x) * y for x, y in zip(A, N)), MP.mpf(0))
    return max(w, check_errors([abs(dot)], [sum((abs(y) * z for y, z in zip(N, b)), MP.mpf(0))], "A_k . B"))


@law("angle_fraction", "axis_angle.interpolate", _interp_cases,
     "the angle between A1 and A_k is k phi, phi the angle between A1 and A2 (from the exact atan2): within "
     "2 (16u (1 + k phi)) / |A1| at every angle (it does not depend on the plane of A1, A2), and A_k . A1 = "
     "cos(k phi) |A1|^2 within |A1| 16u (1 + k phi)", fixed=_interp_fixed)
def _angle_fraction(target, c):
    g, B, ex = _interp(target, c)
    A = g[1:]
    a1 = ex["a1"]
    ang = MP.atan2(_norm2(EX.vcross(a1, A)), to_mp(EX.vdot(a1, A)))
    phi = MP.atan2(_norm2(EX.vcross(a1, ex["a2"])), to_mp(EX.vdot(a1, ex["a2"])))
    kp = to_mp(ex["k"]) * phi
    beta = _tight(ex, dtype_of(c))
    n1 = _norm2(a1)
    slack = MP.mpf(2) ** -150  # the mp evaluations' own rounding (200 bits)
    w = check_errors([abs(ang - kp)], [2 * beta / n1 + slack], "angle(A1, A_k) vs k phi")
    dot = sum((as_mp(x) * to_mp(y) for x, y in zip(A, a1)), MP.mpf(0))
    return max(w, check_errors([abs(dot - MP.cos(kp) * n1 ** 2)], [n1 * beta + slack], "A_k . A1 vs cos(k phi) |A1|^2"))


# --- rotation.align -------------------------------------------------------------------------------

def _align_cases(dtype):
    return pairs(dtype).filter(lambda pq: np.any(pq[0] != 0) and np.any(pq[1] != 0)).map(
        lambda pq: {"a": pq[0], "b": pq[1]})


def _align_fixed(dtype):
    e = np.eye(3)
    vs = [(e[0], e[1]), (e[0], -e[0]), (e[2], -e[2] * 3), (e[1], e[1] * 0.5), ([1.0, 2, 3], [-1.0, -2, -3]),
          ([1.0, 2, 3], [1.0, 2, 3 + 1e-9]), ([1.0, 2, 3], [-1.0, -2, -3 + 1e-9]),
          ([0.36, -0.48, 0.8], [-1.08, 1.44, -2.4]), ([3.0, 0, 0], [-1.7e38, 0, 3.0e15])]
    out = [{"a": cast(dtype, a), "b": cast(dtype, b)} for a, b in vs]
    # antiparallel but for an ulp (a x b is rounding noise unless formed from exact products)
    return out + [{"a": a, "b": b * cast(dtype, 3.0)} for a, b in _ulp_antiparallel(dtype)]


def _align_bad(dtype, which):
    z = [cast(dtype, v) for v in ([0.0, 0, 0], [-0.0, 0.0, -0.0], [0.0, -0.0, 0.0], [-0.0, -0.0, -0.0])]
    g = cast(dtype, [1.0, 2.0, 3.0])
    return [{"a": x, "b": g} for x in z] if which == "a" else [{"a": g, "b": x} for x in z]


accuracy_law("rotation.align", _align_cases, fixed=_align_fixed)
nan_law("rotation.align", _align_cases)
examples_law("rotation.align")
rejects_law("rotation.align", lambda dtype: st.sampled_from(_align_bad(dtype, "a")), "a", S.NONZERO_RULE)
rejects_law("rotation.align", lambda dtype: st.sampled_from(_align_bad(dtype, "b")), "b", S.NONZERO_RULE,
            name="rejects_b")


def _aligned(target, c):
    dt = dtype_of(c)
    ex = exact_inputs(get("rotation.align"), c)
    _need("rotation.align", dt, **ex)
    R = _call(target, "rotation.align", **c)
    _finite(R)
    return exact_of(R), _grid([as_mp(b) for b in spec_bounds("rotation.align", target, dt, **ex)]), ex


def _unit_mp(v):
    n = _norm2(v)
    return [to_mp(x) / n for x in v]


# R a^ = b^ does not depend on the rotation's axis (ill-conditioned near antiparallel, which is what the
# accuracy bound's 2 tan(phi/2) is for): R = Rodrigues(B', phi') + E with phi' within 6u, B' perpendicular to
# a^ within 3u (a x b from exact products) and within 4u / sin phi of B in the plane normal to a^; R' a^ =
# cos phi' a^ + sin phi' (B' x a^) + V (B' . a^) B' is within 6u + 4u + 2 (3u) = 16u of b^; E (Rodrigues'
# rounding, 9u of |R_ij| + |K_ij| + 2 |K2_ij|) adds 9u (sum_j |R_ij| |a^_j| + 3) (rows of K, K^2 of norm <= 1).
# The d >= 0 form I + [c]_x + [c]_x^2 / (1 + d) (a^, b^ normalised within 2u, c within 4u, d within 4u,
# 1 + d >= 1) is inside the same. c = 24 on sum_j |R_ij| |a^_j| + 2 (>= 9 sum + 43).
MAPS_C = 24


@law("maps_a_to_b", "rotation.align", _align_cases,
     "R a/|a| = b/|b| (formed exactly from the target's R): within 24u (sum_j |R_ij| |a^_j| + 2) at every "
     "angle (R a^ does not depend on the axis, ill-conditioned near antiparallel)", fixed=_align_fixed)
def _maps(target, c):
    Rf, B, ex = _aligned(target, c)
    ah, bh = _unit_mp(ex["a"]), _unit_mp(ex["b"])
    u = MP.mpf(EX.unit_roundoff(dtype_of(c)))
    Ra = [sum((to_mp(Rf[i][j]) * ah[j] for j in range(3)), MP.mpf(0)) for i in range(3)]
    bound = [MAPS_C * u * (sum((abs(to_mp(Rf[i][j])) * abs(ah[j]) for j in range(3)), MP.mpf(0)) + 2)
             + MP.mpf(2) ** -150 for i in range(3)]
    return _compare(Ra, bh, bound, "R a^ vs b^")


# The vectors' rule for the same fact (crosscheck/vectors.RULES "trace"): near antiparallel the axis, and
# with it every entry, may move across the range, but the angle may not, nor may the answer leave the
# rotations. In the model above (R = Rodrigues(B', phi') + E, |E_ij| <= 10u (|R_ij| + 3) <= 40u + O(u^2),
# phi' within 6u of phi), tr R = 1 + 2 cos phi' + tr E is within 2 (6u) + 3 (40u) = 132u of 1 + 2 cos phi;
# c = 136 leaves 4u for |R_ii| over 1 and the file's rounding of the trace. det R > 0 for the same R.
TRACE_C = 136


@answer_set("rotation.align")
def _align_answers(ex, dtype):
    """The oracle's rotation, with its trace 1 + 2 cos(angle(a, b)) (to the nearest double) and that
    trace's tolerance, TRACE_C u: the vectors judge the angle and det > 0 beside the entries."""
    a, b = ex["a"], ex["b"]
    cos = to_mp(EX.vdot(a, b)) / (_norm2(a) * _norm2(b))
    return {"equivalence": "none", "members": [oracle_of(get("rotation.align"), dtype, ex)],
            "trace": float(1 + 2 * cos), "traceTolerance": TRACE_C * EX.unit_roundoff(dtype)}


@law("angle_and_axis", "rotation.align", _align_cases,
     "the smallest rotation: its angle atan2(|vee(R - R^T)|/2, (tr R - 1)/2) is the angle between a and b "
     "at every angle (it does not depend on the axis): within 6u + s / (2 - s), s = sum_ij 10u (|R_ij| + 3) "
     "(Rodrigues' rounding per entry, atan2's Lipschitz constant near the unit circle, phi's own 6u); and its "
     "axis vee(R - R^T) is perpendicular to a and b (within sum_i |a^_i| (B_jk + B_kj) / 2, the accuracy "
     "bound: the axis is ill-conditioned near antiparallel)", fixed=_align_fixed)
def _angle_axis(target, c):
    Rf, B, ex = _aligned(target, c)
    u = MP.mpf(EX.unit_roundoff(dtype_of(c)))
    sE = sum((10 * u * (abs(to_mp(x)) + 3) for x in flat(Rf)), MP.mpf(0))
    if sE >= 1:
        raise OutOfDomain("bound too large to speak about the angle")
    got, y = _rot_angle_of(Rf)
    a, b = ex["a"], ex["b"]
    want = MP.atan2(_norm2(EX.vcross(a, b)), to_mp(EX.vdot(a, b)))
    w = check_errors([abs(got - want)], [6 * u + sE / (2 - sE) + MP.mpf(2) ** -150], "angle of R vs angle(a, b)")
    for name, v in (("a", a), ("b", b)):
        vh = _unit_mp(v)
        dot = sum((yi * vi for yi, vi in zip(y, vh)), MP.mpf(0))
        pairs_ = [(2, 1), (0, 2), (1, 0)]
        bound = sum((abs(vh[i]) * (B[j][k] + B[k][j]) / 2 for i, (j, k) in enumerate(pairs_)), MP.mpf(0))
        w = max(w, check_errors([abs(dot)], [bound + MP.mpf(2) ** -150], f"axis of R . {name}^"))
    return w
