"""Laws of chapter 7: axis-angle and the rotation vector.

Rodrigues against chapter 4's R_x, R_y, R_z and against chapter 8 (quat.to_matrix o
quat.from_axis_angle), orthonormality, theta and 2 pi - theta about -a; the log maps (from a
matrix, from a quaternion) against the exact oracle as sets (at pi either sign, at 0 any axis),
the round trips and commuting diagrams between matrices, rotation vectors and quaternions; the
seed's interpolation (endpoints, unit and in the plane, the angle k phi); and the rotation between
two directions (R a^ = b^, its angle, its axis).

Bounds are composed from the spec's bounds of what a law composes (impl's outputs are formed
exactly where a law multiplies or compares them), plus exact gaps where the two sides agree only
for exactly unit inputs. No hand-set tolerances."""
from __future__ import annotations

import math
from fractions import Fraction

import numpy as np
from hypothesis import strategies as st

from cgconform.spec import axis_angle as S
from cgconform.spec import crmath as cr
from cgconform.spec import exact as EX
from cgconform.spec import get
from cgconform.spec import quaternions as SQ
from cgconform.spec import transforms as T
from cgconform.spec.exact import MP, to_fraction, to_mp
from cgconform.spec.planes import unit_rule

from .accuracy import (call as _call, grid as _grid, compare as _compare, norm_mp as _norm2,
                       need as _need)  # shared helpers
from .accuracy import finite_or_out_of_domain as _finite
from .accuracy import answer_set, component_bounds, oracle_of
from .accuracy import (accuracy_law, as_mp, call_in_domain, check_errors, exact_inputs, exact_of, examples_law,
                       flat, in_domain, nan_law, rejects_law, spec_bounds)
from .compose import commutes, round_trip
from .law import Measured, OutOfDomain, Violation, dtype_of, law
from .quaternions import bad_axis_cases, not_rotations, not_unit_quaternions, rotation_matrices, tm_perturbation
from .quaternions import unit_quaternions as _unit_quaternions
from .strategies import cast, pairs, unit_vectors, vectors
from .transforms import angles, mabs, madd

PI = math.pi


# --- helpers ------------------------------------------------------------------------------------

def _best(got, candidates, bound, what):
    """got against the nearest of several exact representatives of one answer (a set)."""
    best, err = None, None
    for c in candidates:
        try:
            r = _compare(got, c, bound, what)
        except Violation as e:
            err = err or e
            continue
        best = r if best is None else min(best, r)
    if best is None:
        raise err
    return best


def _canonical_aa(got, bound):
    """theta in [0, pi] (within theta's bound): the other representative is canonical only at pi."""
    t, b = as_mp(got[0]), as_mp(bound[0])
    if t < -b or t > MP.pi + b:
        out = -t if t < 0 else t - MP.pi  # how far outside, in units of theta's bound
        raise Violation(f"theta = {float(t)} is outside the canonical [0, pi]",
                        Measured(float(out / b), float(out), float(b)))


def _canonical_rv(got, bound):
    """|r| <= pi (within |bound|_2)."""
    n, b = _norm2(got), _norm2(bound)
    if n > MP.pi + b:
        raise Violation(f"|r| = {float(n)} is outside the canonical ball |r| <= pi",
                        Measured(float((n - MP.pi) / b), float(n - MP.pi), float(b)))


def _rv_members(r):
    """r, and -r where |r| = pi (a half-turn: either sign is right)."""
    n = MP.sqrt(sum((to_mp(x) ** 2 for x in r), MP.mpf(0)))
    return [r, [-x for x in r]] if abs(n - MP.pi) < MP.mpf(2) ** -100 else [r]


def _aa_members(aa):
    """[theta, a], and [theta, -a] where theta = pi."""
    return [aa, [aa[0]] + [-x for x in aa[1:]]] if abs(to_mp(aa[0]) - MP.pi) < MP.mpf(2) ** -100 else [aa]


def _aa_candidates(aa):
    """The representatives of [theta, a]: itself, and [2 pi - theta, -a] (equal only at pi)."""
    t, a = aa[0], aa[1:]
    return [aa, [2 * MP.pi - t] + [-x for x in a]]


def _rv_candidates(r, theta, axis):
    """r and r - 2 pi a (the same rotation; near pi both canonical to within rounding)."""
    return [r, [as_mp(x) - 2 * MP.pi * as_mp(y) for x, y in zip(r, axis)]]


def _rot_angle_of(Rf):
    """The rotation angle of a (nearly orthonormal) 3x3, atan2(|vee(R - R^T)| / 2, (tr R - 1) / 2), mpf."""
    y = [(to_mp(Rf[2][1]) - to_mp(Rf[1][2])) / 2, (to_mp(Rf[0][2]) - to_mp(Rf[2][0])) / 2,
         (to_mp(Rf[1][0]) - to_mp(Rf[0][1])) / 2]
    x = (to_mp(Rf[0][0]) + to_mp(Rf[1][1]) + to_mp(Rf[2][2]) - 1) / 2
    return MP.atan2(_norm2(y), x), y


# --- strategies ---------------------------------------------------------------------------------

def aa_angles(dtype):
    """Angles where axis-angle code breaks: 0, 1e-8, tiny (down to subnormal), pi - 1e-7, pi - 2^-k,
    the float nearest pi and its neighbours, pi/2; plus chapter 4's angles (near every multiple of
    pi/2, huge, generic)."""
    p = float(cast(dtype, PI))
    fixed = [0.0, 1e-8, 2.0 ** -30, 1e-300, 5e-324, 1e-40, PI / 2, PI - 1e-7, PI - 1e-4, p,
             float(np.nextafter(cast(dtype, p), cast(dtype, 0))), float(np.nextafter(cast(dtype, p), cast(dtype, 4))),
             -1e-8, 2 * PI - 1e-7]
    near_pi = st.integers(1, 52).map(lambda k: PI - 2.0 ** -k)
    near_0 = st.integers(1, 1070).map(lambda k: 2.0 ** -k)
    return st.one_of(st.sampled_from(fixed), near_pi, near_0, angles(dtype)).map(lambda a: cast(dtype, a)).filter(
        lambda a: np.isfinite(a))


def _axes(dtype):
    return unit_vectors(dtype)


def rotation_vectors(dtype):
    """r = theta a for the angles above and axes on, near and off the coordinate axes and planes
    (rounded to the dtype), r = 0, and vectors of any length (tiny, huge)."""
    def rv(a, t):
        return cast(dtype, np.asarray(a, dtype=np.float64) * float(t))

    return st.one_of(st.builds(rv, unit_vectors(np.float64), aa_angles(np.float64)),
                     st.just(cast(dtype, [0.0, 0.0, 0.0])), vectors(dtype)).filter(lambda r: np.all(np.isfinite(r)))


def _rodrigues64(a, t):
    a = np.asarray(a, dtype=np.float64)
    K = np.array([[0, -a[2], a[1]], [a[2], 0, -a[0]], [-a[1], a[0], 0]])
    h = cr.sin(t / 2)
    return np.eye(3) + cr.sin(t) * K + 2 * (h * h) * cr.matmul(K, K)


def aa_rotations(dtype):
    """Rotation matrices: chapter 8's (half-turns, traces near -1, signed permutations, generic), and
    Rodrigues matrices (float64, rounded) at the angles above: near 0, near and at pi, about every
    kind of axis."""
    rod = st.builds(lambda a, t: cast(dtype, _rodrigues64(a, float(t))), unit_vectors(np.float64),
                    aa_angles(np.float64).filter(lambda t: abs(t) <= 4))
    return st.one_of(rotation_matrices(dtype), rod)


def aa_unit_quaternions(dtype):
    """Chapter 8's unit quaternions (w near 0, the special ones, generic) and near the identity:
    [1, v] with |v| from 1e-4 down to subnormal (normalised in float64, rounded)."""
    def near_id(a, e, s):
        return cr.unit(np.concatenate([[s], np.asarray(a, dtype=np.float64) * 2.0 ** -e]), dtype)

    ident = st.builds(near_id, unit_vectors(np.float64), st.integers(12, 1060), st.sampled_from([1.0, -1.0]))
    return st.one_of(_unit_quaternions(dtype), ident).filter(lambda q: np.all(np.isfinite(q)))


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


def _fixed_cases(cases):
    return lambda dtype: st.sampled_from(range(len(cases(dtype)))).map(lambda i: cases(dtype)[i])


# --- axis_angle.to_matrix -----------------------------------------------------------------------

def _tm_cases(dtype):
    return st.fixed_dictionaries({"axis": _axes(dtype), "angle": aa_angles(dtype)})


def _tm_fixed(dtype):
    out = []
    for a in ([1.0, 0, 0], [0, 1.0, 0], [0, 0, 1.0], [0.6, 0.8, 0.0], [0.0, -0.6, 0.8]):
        for t in (0.0, 1e-8, PI / 2, PI, PI - 1e-7, 3.0, -1.0, 7.0):
            out.append({"axis": cast(dtype, a), "angle": cast(dtype, t)})
    return out


accuracy_law("axis_angle.to_matrix", _tm_cases, fixed=_tm_fixed)
nan_law("axis_angle.to_matrix", _tm_cases)
examples_law("axis_angle.to_matrix")
rejects_law("axis_angle.to_matrix", lambda dtype: st.sampled_from(bad_axis_cases(dtype)), "axis", unit_rule("axis"))


def _tm(target, dt, axis, angle):
    R = _call(target, "axis_angle.to_matrix", axis=axis, angle=angle)
    _finite(R)
    return R, _grid(spec_bounds("axis_angle.to_matrix", target, dt, axis=exact_of(axis), angle=exact_of(angle)))


@law("matches_axis_rotations", "axis_angle.to_matrix", lambda dtype: st.fixed_dictionaries({"angle": aa_angles(dtype)}),
     "Rodrigues about e_x, e_y, e_z is chapter 4's R_x, R_y, R_z (spec.transforms.rotation3, exact), within "
     "axis_angle.to_matrix's bound (the two exact matrices are equal: 1 - 2 sin^2(t/2) = cos t)")
def _matches_axes(target, c):
    dt = dtype_of(c)
    worst = 0.0
    for k, name in enumerate("xyz"):
        e = cast(dt, np.eye(3)[k])
        R, B = _tm(target, dt, e, c["angle"])
        slack = MP.mpf(2) ** -150  # the two mp evaluations' own rounding (200 bits)
        worst = max(worst, _compare(exact_of(R), T.rotation3(name, to_fraction(c["angle"])),
                                    [[b + slack for b in row] for row in B], f"Rodrigues(e_{name}) vs R_{name}"))
    return worst


@law("matches_quaternion", ("axis_angle.to_matrix", "quat.from_axis_angle", "quat.to_matrix"), _tm_cases,
     "Rodrigues(a, t) = quat.to_matrix(quat.from_axis_angle(a, t)) (chapter 8: the same rotation written two "
     "ways), within both bounds, from_axis_angle's bound propagated through R(q), and the exact gap of the two "
     "formulas at an axis unit only to within rounding")
def _matches_quaternion(target, c):
    R, (q, Rq) = commutes(target, c, "axis_angle.to_matrix", "quat.from_axis_angle", "quat.to_matrix",
                          judge_last=True)
    af, tf = R.given["axis"], R.given["angle"]
    gap = mabs([[as_mp(x) - as_mp(y) for x, y in zip(r1, r2)] for r1, r2 in
                zip(SQ.to_matrix(SQ.from_axis_angle(af, tf)), S.to_matrix(af, tf))])
    bound = madd(madd(R.rows, Rq.rows), madd(tm_perturbation(q.exact, q.bound), gap))
    return _compare(R.exact, Rq.exact, bound, "Rodrigues vs quat.to_matrix(quat.from_axis_angle)")


@law("orthonormal", "axis_angle.to_matrix", _tm_cases,
     "R^T R = I and det R > 0 for the target's R (formed exactly): |R^T R - I| within the product's "
     "propagated bound (|B|^T |R| + |R|^T |B| + |B|^T |B|) plus the exact formula's own gap at an axis unit "
     "only to within rounding")
def _orthonormal(target, c):
    dt = dtype_of(c)
    axis, angle = c["axis"], c["angle"]
    af, tf = exact_of(axis), exact_of(angle)
    _need("axis_angle.to_matrix", dt, axis=af, angle=tf)
    R, B = _tm(target, dt, axis, angle)
    Rf = exact_of(R)
    G = T.matmul(T.transpose(Rf), Rf)
    Ex = S.to_matrix(af, tf)
    Gx = T.matmul(T.transpose(Ex), Ex)
    A = mabs(Rf)
    Bm = [[as_mp(b) for b in row] for row in B]
    bound = [[sum((Bm[k][i] * A[k][j] + A[k][i] * Bm[k][j] + Bm[k][i] * Bm[k][j] for k in range(3)), MP.mpf(0))
              + abs(Gx[i][j] - (1 if i == j else 0)) for j in range(3)] for i in range(3)]
    err = [[abs(to_mp(G[i][j]) - (1 if i == j else 0)) for j in range(3)] for i in range(3)]
    w = check_errors(flat(err), flat(bound), "R^T R vs I")
    det = (Rf[0][0] * (Rf[1][1] * Rf[2][2] - Rf[1][2] * Rf[2][1])
           - Rf[0][1] * (Rf[1][0] * Rf[2][2] - Rf[1][2] * Rf[2][0])
           + Rf[0][2] * (Rf[1][0] * Rf[2][1] - Rf[1][1] * Rf[2][0]))
    if not det > 0:
        raise Violation(f"det R = {float(det)}: not a rotation", severity="wrong answer")
    return w


def _complement_cases(dtype):
    return st.fixed_dictionaries({"axis": _axes(dtype), "angle": aa_angles(dtype).filter(lambda t: abs(t) < 8)})


@law("two_pi_complement", "axis_angle.to_matrix", _complement_cases,
     "theta about a and 2 pi - theta about -a are one rotation (the seed's [0, pi] is a canonical range, "
     "not a limit on inputs): within both bounds plus the rounding of 2 pi - theta times |dR/dt| <= |K| + |K^2|")
def _two_pi(target, c):
    dt = dtype_of(c)
    axis, angle = c["axis"], c["angle"]
    t2 = cast(dt, 2 * PI - float(angle))
    R1, B1 = _tm(target, dt, axis, angle)
    R2, B2 = _tm(target, dt, -axis, t2)
    delta = abs(2 * MP.pi - to_mp(to_fraction(angle)) - to_mp(to_fraction(t2)))
    af = exact_of(axis)
    K, K2 = S.skew(af), S.skew2(af)
    d = [[delta * (abs(as_mp(K[i][j])) + abs(as_mp(K2[i][j]))) for j in range(3)] for i in range(3)]
    return _compare(exact_of(R1), exact_of(R2), madd(madd(B1, B2), d), "R(a, t) vs R(-a, 2 pi - t)")


# --- the log maps: axis_angle.from_matrix, rotvec.from_matrix -----------------------------------

def _fm_cases(dtype):
    return st.fixed_dictionaries({"R": aa_rotations(dtype)})


# Rotations a little short of a half-turn (|w| = 1 / |q| about 0.02 to 0.04) whose largest vector
# component is negative: a Shepperd branch that makes that component positive returns w < 0 there,
# so a log map that reads theta = 2 atan2(|v|, w) without the sign fix gives theta > pi. Half the
# generated near-pi cases are like this, but the derandomised draws need not reach one.
_NEAR_HALF_TURNS = ((1, -40, -10, -25), (1, 3, -50, 20), (1, 5, 7, -60), (-1, 30, 2, -20))


def _special(dtype):
    Ms = [np.eye(3), np.diag([1.0, -1, -1]), np.diag([-1.0, 1, -1]), np.diag([-1.0, -1, 1]),
          [[0, 1.0, 0], [1.0, 0, 0], [0, 0, -1.0]], [[0, 0, 1.0], [0, -1.0, 0], [1.0, 0, 0]]]
    for q in _NEAR_HALF_TURNS:  # the exact rational rotation I + (R(q) - I) / |q|^2, rounded once
        n = Fraction(sum(c * c for c in q))
        Ms.append([[float((i == j) + (e - (i == j)) / n) for j, e in enumerate(row)]
                   for i, row in enumerate(SQ.to_matrix([Fraction(c) for c in q]))])
    return [{"R": cast(dtype, M)} for M in Ms]


def _set_accuracy(fid, candidates):
    """Accuracy of a set-valued log map: within the spec's bound of one representative of the exact
    answer (at pi: either sign; at theta = 0 for axis_angle: any unit axis)."""
    f = get(fid)

    def check(target, c):
        dt = dtype_of(c)
        ex = exact_inputs(f, c)
        if not in_domain(f, ex, dt):
            raise OutOfDomain("outside the formula's domain")
        got = call_in_domain(target, f, c)
        if not np.all(np.isfinite(got)):
            raise Violation(f"{np.asarray(got).tolist()} is not finite", severity="NaN or inf")
        want = f.oracle(**ex)
        bound = spec_bounds(fid, target, dt, **ex)
        if fid == "axis_angle.from_matrix" and want[0] == 0:
            gf = exact_of(got)
            w = _compare(gf[:1], want[:1], bound[:1], "theta")
            n = _norm2(gf[1:])
            return max(w, check_errors([abs(n - 1)], [MP.mpf(8 * EX.unit_roundoff(dt))], "|axis| at theta = 0"))
        (_canonical_aa if fid == "axis_angle.from_matrix" else _canonical_rv)(exact_of(got), bound)
        return _best(exact_of(got), candidates(want, ex), bound, f"{fid} vs the exact answer")

    return check


def _aa_fm_candidates(want, ex):
    return _aa_candidates(want)


def _rv_fm_candidates(want, ex):
    aa = S.aa_of_matrix(ex["R"])
    return _rv_candidates(want, aa[0], aa[1:])


law("accuracy", "axis_angle.from_matrix", _fm_cases,
    "agrees with the exact oracle (the axis and angle of R's orthogonal polar factor) within the spec's "
    "bound, as a set: [theta, a] or [2 pi - theta, -a] (equal only at pi); at theta = 0 any unit axis; first "
    "the identity, the half-turns about the coordinate axes and diagonals", fixed=_special)(
    _set_accuracy("axis_angle.from_matrix", _aa_fm_candidates))
nan_law("axis_angle.from_matrix", _fm_cases)
examples_law("axis_angle.from_matrix", _aa_members)
rejects_law("axis_angle.from_matrix", lambda dtype: st.sampled_from([{"R": R} for R in not_rotations(dtype)]),
            "R", SQ.ROTATION_RULE)

def _canonical_members(members, ok):
    return [m for m in members if ok(m)]


@answer_set("axis_angle.from_matrix")
def _aa_fm_answers(ex, dtype):
    """As the accuracy law: [theta, a], and [2 pi - theta, -a] where an answer within theta's bound
    of it can be canonical within that bound (2 pi - theta <= pi + 2 b); at theta = 0 any unit axis
    (the axis' norm within 8 u of 1)."""
    want = get("axis_angle.from_matrix").oracle(**ex)
    if want[0] == 0:
        return {"equivalence": "unit-axis", "members": [want], "axisNormTolerance": 8 * EX.unit_roundoff(dtype)}
    b0 = component_bounds(get("axis_angle.from_matrix"), ex, dtype)[0]
    return {"equivalence": "any-of",
            "members": _canonical_members(_aa_candidates(want), lambda m: as_mp(m[0]) <= MP.pi + 2 * b0)}


@answer_set("rotvec.from_matrix")
def _rv_fm_answers(ex, dtype):
    """r, and r - 2 pi a where an answer within the bound of it can be canonical (|r| <= pi within
    the bound's 2-norm)."""
    f = get("rotvec.from_matrix")
    b = _norm2(component_bounds(f, ex, dtype))
    return {"equivalence": "any-of",
            "members": _canonical_members(_rv_fm_candidates(f.oracle(**ex), ex), lambda m: _norm2(m) <= MP.pi + 2 * b)}


law("accuracy", "rotvec.from_matrix", _fm_cases,
    "agrees with the exact oracle within the spec's bound, as a set: r or r - 2 pi a (the same rotation; "
    "both canonical only at pi)", fixed=_special)(_set_accuracy("rotvec.from_matrix", _rv_fm_candidates))
nan_law("rotvec.from_matrix", _fm_cases)
examples_law("rotvec.from_matrix", _rv_members)
rejects_law("rotvec.from_matrix", lambda dtype: st.sampled_from([{"R": R} for R in not_rotations(dtype)]),
            "R", SQ.ROTATION_RULE)


def _through_quaternion(target, c, direct, via, candidates, canonical):
    """direct(R) and via(quat.from_matrix(R)), each within its bound of the exact answer (a set:
    ``candidates(ex)`` its members, OutOfDomain where the law does not judge). The second's bound is
    via's at the computed q plus direct's (from_matrix's quaternion error carried as in the spec's
    derivation)."""
    a, (_, b) = commutes(target, c, direct, "quat.from_matrix", via)
    cands = candidates(a.given)
    B2 = [x + y for x, y in zip(a.bound, b.bound)]
    canonical(a.exact, a.bound)
    canonical(b.exact, B2)
    w1 = _best(a.exact, cands, a.bound, f"{direct} vs exact")
    w2 = _best(b.exact, cands, B2, f"{via}(quat.from_matrix) vs exact")
    return max(w1, w2)


def _aa_members_of_matrix(ex):
    want = S.aa_of_matrix(ex["R"])
    if want[0] == 0:
        raise OutOfDomain("theta = 0: any axis")
    return _aa_candidates(want)


def _rv_members_of_matrix(ex):
    aa = S.aa_of_matrix(ex["R"])
    return _rv_candidates(S.rv_of_matrix(ex["R"]), aa[0], aa[1:])


@law("matches_quaternion", ("axis_angle.from_matrix", "quat.to_axis_angle", "quat.from_matrix"), _fm_cases,
     "axis_angle.from_matrix(R) = quat.to_axis_angle(quat.from_matrix(R)) as sets: both within their bounds "
     "of the exact answer (the second's bound: to_axis_angle's at the computed q plus from_matrix's "
     "quaternion error carried as in the spec's derivation, i.e. the from_matrix bound)")
def _fm_matches_quat(target, c):
    return _through_quaternion(target, c, "axis_angle.from_matrix", "quat.to_axis_angle", _aa_members_of_matrix,
                               _canonical_aa)


@law("matches_quaternion", ("rotvec.from_matrix", "rotvec.from_quat", "quat.from_matrix"), _fm_cases,
     "rotvec.from_matrix(R) = rotvec.from_quat(quat.from_matrix(R)) (as rotations at pi): both within the "
     "bound of rotvec.from_matrix (plus from_quat's own at the computed q for the second) of the exact r")
def _rv_matches_quat(target, c):
    return _through_quaternion(target, c, "rotvec.from_matrix", "rotvec.from_quat", _rv_members_of_matrix,
                               _canonical_rv)


@law("round_trip", ("rotvec.from_matrix", "rotvec.to_matrix"), _fm_cases,
     "matrix -> rotvec -> matrix gives R back: |to_matrix(r) - R| within to_matrix's bound at the computed r, "
     "sqrt 2 |from_matrix's bound|_2 (the exponential map is 1-Lipschitz in the geodesic angle, and |dR|_F <= "
     "sqrt 2 angle), and the exact gap between R and its polar factor")
def _fm_round_trip(target, c):
    r, R2 = round_trip(target, c, "rotvec.from_matrix", "rotvec.to_matrix")
    R = r.given["R"]
    gap = mabs([[to_mp(x) - y for x, y in zip(r1, r2)] for r1, r2 in zip(R, SQ.polar_factor(R))])
    lip = MP.sqrt(2) * _norm2(r.bound)
    Bt = R2.rows
    bound = [[as_mp(Bt[i][j]) + lip + gap[i][j] for j in range(3)] for i in range(3)]
    return _compare(R2.exact, R, bound, "to_matrix(from_matrix(R)) vs R")


# --- rotvec.to_matrix, rotvec.to_quat -----------------------------------------------------------

def _rv_cases(dtype):
    return st.fixed_dictionaries({"r": rotation_vectors(dtype)})


def _rv_fixed(dtype):
    out = [[0.0, 0, 0], [-0.0, 0.0, -0.0], [1e-8, 0, 0], [0, 0, PI], [0, PI - 1e-7, 0], [PI / 2, 0, 0],
           [1e-300, 2e-300, 0], [5e-324, 0, 0], [1e300, 1e300, -1e300], [3.0, 4.0, 0.0], [1e-5, -2e-5, 3e-5]]
    return [{"r": cast(dtype, r)} for r in out if np.all(np.isfinite(cast(dtype, r)))]


accuracy_law("rotvec.to_matrix", _rv_cases, fixed=_rv_fixed)
nan_law("rotvec.to_matrix", _rv_cases)
examples_law("rotvec.to_matrix")
accuracy_law("rotvec.to_quat", _rv_cases, fixed=_rv_fixed)
nan_law("rotvec.to_quat", _rv_cases)
examples_law("rotvec.to_quat")


@law("matches_quaternion", ("rotvec.to_matrix", "rotvec.to_quat", "quat.to_matrix"), _rv_cases,
     "the commuting diagram rotvec.to_matrix = quat.to_matrix o rotvec.to_quat, within both bounds, to_quat's "
     "bound propagated through R(q), and the exact gap of the two formulas (200-bit rounding only: q(r) is "
     "exactly unit)", fixed=_rv_fixed)
def _rv_diagram(target, c):
    R, (q, Rq) = commutes(target, c, "rotvec.to_matrix", "rotvec.to_quat", "quat.to_matrix", judge_last=True)
    rf = R.given["r"]
    gap = mabs([[as_mp(x) - as_mp(y) for x, y in zip(r1, r2)] for r1, r2 in
                zip(SQ.to_matrix(S.rv_to_quat(rf)), S.rv_to_matrix(rf))])
    bound = madd(madd(R.rows, Rq.rows), madd(tm_perturbation(q.exact, q.bound), gap))
    return _compare(R.exact, Rq.exact, bound, "rotvec.to_matrix vs quat.to_matrix(rotvec.to_quat)")


def _ball_cases(dtype):
    """Rotation vectors inside the canonical ball |r| <= pi."""
    return _rv_cases(dtype).filter(lambda c: cr.norm(c["r"].astype(np.float64)) <= PI)


def _log_factor(theta):
    """(theta/2) / sin(theta/2): the largest stretch of the log map at angle theta (pi/2 at pi)."""
    h = to_mp(theta) / 2
    return MP.mpf(1) if h == 0 else h / MP.sin(h)


@law("round_trip", ("rotvec.to_matrix", "rotvec.from_matrix"), _ball_cases,
     "rotvec -> matrix -> rotvec gives r back for |r| <= pi (either representative at pi): from_matrix's "
     "bound at the computed R plus the log map's stretch (theta/2)/sin(theta/2) <= pi/2 times the geodesic "
     "angle between the polar factor of the computed R and R(r) (<= 2 asin(|2 B|_F / (2 sqrt 2)), B "
     "to_matrix's bound)", fixed=lambda dtype: [c for c in _rv_fixed(dtype)
                                                if cr.norm(c["r"].astype(np.float64)) <= PI])
def _rv_round_trip(target, c):
    R, back = round_trip(target, c, "rotvec.to_matrix", "rotvec.from_matrix")
    rf = R.given["r"]
    ang = 2 * MP.asin(min(MP.mpf(1), 2 * _norm2(R.bound) / (2 * MP.sqrt(2))))
    theta = _norm2(rf)
    stretch = _log_factor(min(theta + ang, MP.pi))
    bound = [as_mp(b) + stretch * ang for b in back.bound]
    axis = [to_mp(x) / theta for x in rf] if theta != 0 else [MP.mpf(0)] * 3
    _canonical_rv(back.exact, bound)
    return _best(back.exact, _rv_candidates(rf, theta, axis), bound, "from_matrix(to_matrix(r)) vs r")


def _q_stretch(theta):
    """|dr| / |dq| for r = rotvec.from_quat(q) at angle theta: 2 (1 + theta / sin(theta/2))."""
    h = to_mp(theta) / 2
    return 2 * (1 + (to_mp(theta) / MP.sin(h) if h != 0 else 2))


@law("round_trip", ("rotvec.to_quat", "rotvec.from_quat"), _ball_cases,
     "rotvec -> quat -> rotvec gives r back for |r| <= pi (either representative at pi): from_quat's bound at "
     "the computed q plus 2 (1 + theta/sin(theta/2)) |to_quat's bound|_2 (r's stretch under a perturbation of "
     "q)", fixed=lambda dtype: [c for c in _rv_fixed(dtype) if cr.norm(c["r"].astype(np.float64)) <= PI])
def _tq_round_trip(target, c):
    q, back = round_trip(target, c, "rotvec.to_quat", "rotvec.from_quat")
    rf = q.given["r"]
    theta = _norm2(rf)
    beta = _norm2(q.bound) + abs(SQ.qnorm(q.exact) - 1)
    bound = [as_mp(b) + _q_stretch(min(theta + 4 * beta, MP.pi)) * beta for b in back.bound]
    axis = [to_mp(x) / theta for x in rf] if theta != 0 else [MP.mpf(0)] * 3
    _canonical_rv(back.exact, bound)
    return _best(back.exact, _rv_candidates(rf, theta, axis), bound, "from_quat(to_quat(r)) vs r")


# --- rotvec.from_quat, quat.to_axis_angle ---------------------------------------------------------

def _uq_cases(dtype):
    return st.fixed_dictionaries({"q": aa_unit_quaternions(dtype)})


def _uq_fixed(dtype):
    from .quaternions import SPECIAL
    return [{"q": cast(dtype, q)} for q in SPECIAL]


def _bad_q(dtype):
    return st.sampled_from([{"q": q} for q in not_unit_quaternions(dtype)])


def _w0_candidates(fid):
    """At w = 0 exactly (theta = pi) q's rotation vector is a set {r, -r} (axis-angle: {[pi, a], [pi, -a]}):
    q and -q are the same rotation and neither has w > 0. Elsewhere the one answer w >= 0 picks."""
    def cands(want, ex):
        if ex["q"][0] != 0:
            return [want]
        if fid == "rotvec.from_quat":
            return [want, [-x for x in want]]
        return [want, [want[0]] + [-x for x in want[1:]]]

    return cands


def _q_set_accuracy(fid):
    """Accuracy against the oracle within the spec's bound, as a set at w = 0 (the bound is per component
    and symmetric under the sign change, so it serves either representative)."""
    f = get(fid)
    cands = _w0_candidates(fid)

    def check(target, c):
        dt = dtype_of(c)
        ex = exact_inputs(f, c)
        if not in_domain(f, ex, dt):
            raise OutOfDomain("outside the formula's domain")
        got = np.asarray(call_in_domain(target, f, c))
        if got.dtype != dt:
            raise Violation(f"dtype not preserved: {dt} in, {got.dtype} out")
        if not np.all(np.isfinite(got)):
            raise Violation(f"{got.tolist()} is not finite", severity="NaN or inf")
        want = f.oracle(**ex)
        bound = spec_bounds(fid, target, dt, **ex)
        return _best(exact_of(got), cands(want, ex), bound, f"{fid} vs the exact answer")

    return check


def _w0_answers(fid):
    cands = _w0_candidates(fid)
    return lambda ex, dtype: {"equivalence": "any-of", "members": cands(get(fid).oracle(**ex), ex)}


for _fid in ("rotvec.from_quat", "quat.to_axis_angle"):
    answer_set(_fid)(_w0_answers(_fid))
    law("accuracy", _fid, _uq_cases,
        "agrees with the exact oracle within the spec's bound; at w = 0 exactly (theta = pi) as a set: r or -r "
        "(axis-angle: [pi, a] or [pi, -a]), both right, since q and -q are one rotation", fixed=_uq_fixed)(
        _q_set_accuracy(_fid))
nan_law("rotvec.from_quat", _uq_cases)
examples_law("rotvec.from_quat", _rv_members)
rejects_law("rotvec.from_quat", _bad_q, "q", unit_rule("q"))
nan_law("quat.to_axis_angle", _uq_cases)
examples_law("quat.to_axis_angle", _aa_members)
rejects_law("quat.to_axis_angle", _bad_q, "q", unit_rule("q"))


@law("sign_invariant", "rotvec.from_quat", _uq_cases,
     "q and -q give the same rotation vector (w >= 0 chosen): within the two bounds; at w = 0 (theta = pi) "
     "r or -r for either (both right)", fixed=_uq_fixed)
def _fq_sign(target, c):
    dt = dtype_of(c)
    q = c["q"]
    qf = exact_of(q)
    _need("rotvec.from_quat", dt, q=qf)
    a = _call(target, "rotvec.from_quat", q=q)
    b = _call(target, "rotvec.from_quat", q=-q)
    _finite(a, b)
    ba = spec_bounds("rotvec.from_quat", target, dt, q=qf)
    bb = spec_bounds("rotvec.from_quat", target, dt, q=[-x for x in qf])
    bf = exact_of(b)
    bound = [x + y for x, y in zip(ba, bb)]
    if qf[0] == 0:  # a half-turn: r and -r are both right for either of q and -q
        return _best(exact_of(a), [bf, [-x for x in bf]], bound, "from_quat(q) vs from_quat(-q)")
    return _compare(exact_of(a), bf, bound, "from_quat(q) vs from_quat(-q)")


@law("round_trip", ("rotvec.from_quat", "rotvec.to_quat"), _uq_cases,
     "quat -> rotvec -> quat gives q back up to sign: to_quat's bound at the computed r, |from_quat's "
     "bound|_2 / 2 (|dq/dr| <= 1/2) and | |q| - 1 | (the exact answer is q / |q|)", fixed=_uq_fixed)
def _fq_round_trip(target, c):
    r, back = round_trip(target, c, "rotvec.from_quat", "rotvec.to_quat")
    qf = r.given["q"]
    extra = _norm2(r.bound) / 2 + abs(SQ.qnorm(qf) - 1)
    bound = [as_mp(b) + extra for b in back.bound]
    return _best(back.exact, [qf, [-x for x in qf]], bound, "to_quat(from_quat(q)) vs +-q")


@law("inverts_from_axis_angle", ("quat.to_axis_angle", "quat.from_axis_angle"), _tm_cases,
     "quat.to_axis_angle(quat.from_axis_angle(a, t)) is (t, a) up to the equivalences: the same rotation, "
     "compared through Rodrigues: |R(a', t') - R(a, t)| within 2 sqrt 2 (|to_axis_angle's bound|_2 + 2 |from_"
     "axis_angle's bound|_2) (the angle of the relative rotation) plus the gap of a non-unit axis")
def _inverts(target, c):
    dt = dtype_of(c)
    axis, angle = c["axis"], c["angle"]
    af, tf = exact_of(axis), exact_of(angle)
    _need("quat.from_axis_angle", dt, axis=af, angle=tf)
    q = _call(target, "quat.from_axis_angle", axis=axis, angle=angle)
    _finite(q)
    qf = exact_of(q)
    _need("quat.to_axis_angle", dt, q=qf)
    aa = _call(target, "quat.to_axis_angle", q=q)
    _finite(aa)
    b1 = spec_bounds("quat.to_axis_angle", target, dt, q=qf)
    b2 = spec_bounds("quat.from_axis_angle", target, dt, axis=af, angle=tf)
    aaf = exact_of(aa)
    got = S.to_matrix(aaf[1:], aaf[0])
    want = S.to_matrix(af, tf)
    gap = abs(_norm2(af) - 1) * 4 + abs(_norm2(aaf[1:]) - 1) * 4  # |K|, |K^2| grow with |a|
    e = 2 * MP.sqrt(2) * (_norm2(b1) + 2 * _norm2(b2)) + gap
    return _compare(got, want, [[e] * 3] * 3, "R(to_axis_angle(from_axis_angle(a, t))) vs R(a, t)")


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
