"""Laws of chapter 7: axis-angle and the rotation vector, from and to a matrix (axis_angle.to_matrix,
axis_angle.from_matrix, rotvec.from_matrix), with the helpers and strategies the chapter's law modules
share (properties.rotvec: rotvec.to_matrix, rotvec.to_quat, rotvec.from_quat, quat.to_axis_angle;
properties.directions: axis_angle.interpolate, rotation.align).

Rodrigues against chapter 4's R_x, R_y, R_z and against chapter 8 (quat.to_matrix o
quat.from_axis_angle), orthonormality, theta and 2 pi - theta about -a; the log maps from a matrix
against the exact oracle as sets (at pi either sign, at 0 any axis), their commuting diagrams with
quat.from_matrix, and the round trip matrix -> rotation vector -> matrix.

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
from .accuracy import answer_set, component_bounds
from .accuracy import (accuracy_law, as_mp, call_in_domain, check_errors, exact_inputs, exact_of, examples_law,
                       flat, in_domain, nan_law, rejects_law, spec_bounds)
from .compose import commutes, round_trip
from .law import Measured, OutOfDomain, Violation, dtype_of, law
from .quaternions import bad_axis_cases, not_rotations, rotation_matrices, tm_perturbation
from .quaternions import unit_quaternions as _unit_quaternions
from .strategies import cast, unit_vectors, vectors
from .transforms import angles, mabs, madd

PI = math.pi


# --- helpers ------------------------------------------------------------------------------------

def best(got, candidates, bound, what):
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


def canonical_rv(got, bound):
    """|r| <= pi (within |bound|_2)."""
    n, b = _norm2(got), _norm2(bound)
    if n > MP.pi + b:
        raise Violation(f"|r| = {float(n)} is outside the canonical ball |r| <= pi",
                        Measured(float((n - MP.pi) / b), float(n - MP.pi), float(b)))


def rv_members(r):
    """r, and -r where |r| = pi (a half-turn: either sign is right)."""
    n = MP.sqrt(sum((to_mp(x) ** 2 for x in r), MP.mpf(0)))
    return [r, [-x for x in r]] if abs(n - MP.pi) < MP.mpf(2) ** -100 else [r]


def aa_members(aa):
    """[theta, a], and [theta, -a] where theta = pi."""
    return [aa, [aa[0]] + [-x for x in aa[1:]]] if abs(to_mp(aa[0]) - MP.pi) < MP.mpf(2) ** -100 else [aa]


def _aa_candidates(aa):
    """The representatives of [theta, a]: itself, and [2 pi - theta, -a] (equal only at pi)."""
    t, a = aa[0], aa[1:]
    return [aa, [2 * MP.pi - t] + [-x for x in a]]


def rv_candidates(r, theta, axis):
    """r and r - 2 pi a (the same rotation; near pi both canonical to within rounding)."""
    return [r, [as_mp(x) - 2 * MP.pi * as_mp(y) for x, y in zip(r, axis)]]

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


def _fixed_cases(cases):
    return lambda dtype: st.sampled_from(range(len(cases(dtype)))).map(lambda i: cases(dtype)[i])


# --- axis_angle.to_matrix -----------------------------------------------------------------------

def tm_cases(dtype):
    return st.fixed_dictionaries({"axis": _axes(dtype), "angle": aa_angles(dtype)})


def _tm_fixed(dtype):
    out = []
    for a in ([1.0, 0, 0], [0, 1.0, 0], [0, 0, 1.0], [0.6, 0.8, 0.0], [0.0, -0.6, 0.8]):
        for t in (0.0, 1e-8, PI / 2, PI, PI - 1e-7, 3.0, -1.0, 7.0):
            out.append({"axis": cast(dtype, a), "angle": cast(dtype, t)})
    return out


accuracy_law("axis_angle.to_matrix", tm_cases, fixed=_tm_fixed)
nan_law("axis_angle.to_matrix", tm_cases)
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


@law("matches_quaternion", ("axis_angle.to_matrix", "quat.from_axis_angle", "quat.to_matrix"), tm_cases,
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


@law("orthonormal", "axis_angle.to_matrix", tm_cases,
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
        (_canonical_aa if fid == "axis_angle.from_matrix" else canonical_rv)(exact_of(got), bound)
        return best(exact_of(got), candidates(want, ex), bound, f"{fid} vs the exact answer")

    return check


def _aa_fm_candidates(want, ex):
    return _aa_candidates(want)


def _rv_fm_candidates(want, ex):
    aa = S.aa_of_matrix(ex["R"])
    return rv_candidates(want, aa[0], aa[1:])


law("accuracy", "axis_angle.from_matrix", _fm_cases,
    "agrees with the exact oracle (the axis and angle of R's orthogonal polar factor) within the spec's "
    "bound, as a set: [theta, a] or [2 pi - theta, -a] (equal only at pi); at theta = 0 any unit axis; first "
    "the identity, the half-turns about the coordinate axes and diagonals", fixed=_special)(
    _set_accuracy("axis_angle.from_matrix", _aa_fm_candidates))
nan_law("axis_angle.from_matrix", _fm_cases)
examples_law("axis_angle.from_matrix", aa_members)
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
examples_law("rotvec.from_matrix", rv_members)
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
    w1 = best(a.exact, cands, a.bound, f"{direct} vs exact")
    w2 = best(b.exact, cands, B2, f"{via}(quat.from_matrix) vs exact")
    return max(w1, w2)


def _aa_members_of_matrix(ex):
    want = S.aa_of_matrix(ex["R"])
    if want[0] == 0:
        raise OutOfDomain("theta = 0: any axis")
    return _aa_candidates(want)


def _rv_members_of_matrix(ex):
    aa = S.aa_of_matrix(ex["R"])
    return rv_candidates(S.rv_of_matrix(ex["R"]), aa[0], aa[1:])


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
                               canonical_rv)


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
