"""Laws of chapter 7: the rotation vector (rotvec.to_matrix, rotvec.to_quat, rotvec.from_quat) and
quat.to_axis_angle.

The log map from a quaternion against the exact oracle as a set (at pi either sign), the round trips
and commuting diagrams between matrices, rotation vectors and quaternions. rotvec.from_matrix's laws
are properties.axis_angle's, with axis_angle.from_matrix's (they share its answer sets), as are the
helpers and strategies used here.

Bounds are composed from the spec's bounds of what a law composes (impl's outputs are formed
exactly where a law multiplies or compares them), plus exact gaps where the two sides agree only
for exactly unit inputs. No hand-set tolerances."""
from __future__ import annotations

import math

import numpy as np
from hypothesis import strategies as st

from cgconform.spec import axis_angle as S
from cgconform.spec import crmath as cr
from cgconform.spec import get
from cgconform.spec import quaternions as SQ
from cgconform.spec.exact import MP, to_mp
from cgconform.spec.planes import unit_rule

from .accuracy import call as _call, compare as _compare, norm_mp as _norm2, need as _need  # shared helpers
from .accuracy import finite_or_out_of_domain as _finite
from .accuracy import answer_set
from .accuracy import (accuracy_law, as_mp, call_in_domain, exact_inputs, exact_of, examples_law, in_domain,
                       nan_law, rejects_law, spec_bounds)
from .axis_angle import (aa_members, aa_unit_quaternions, best, canonical_rv, rotation_vectors, rv_candidates,
                         rv_members, tm_cases)
from .compose import commutes, round_trip
from .law import OutOfDomain, Violation, dtype_of, law
from .quaternions import not_unit_quaternions, tm_perturbation
from .strategies import cast
from .transforms import mabs, madd

PI = math.pi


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
    canonical_rv(back.exact, bound)
    return best(back.exact, rv_candidates(rf, theta, axis), bound, "from_matrix(to_matrix(r)) vs r")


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
    canonical_rv(back.exact, bound)
    return best(back.exact, rv_candidates(rf, theta, axis), bound, "from_quat(to_quat(r)) vs r")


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
        return best(exact_of(got), cands(want, ex), bound, f"{fid} vs the exact answer")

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
examples_law("rotvec.from_quat", rv_members)
rejects_law("rotvec.from_quat", _bad_q, "q", unit_rule("q"))
nan_law("quat.to_axis_angle", _uq_cases)
examples_law("quat.to_axis_angle", aa_members)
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
        return best(exact_of(a), [bf, [-x for x in bf]], bound, "from_quat(q) vs from_quat(-q)")
    return _compare(exact_of(a), bf, bound, "from_quat(q) vs from_quat(-q)")


@law("round_trip", ("rotvec.from_quat", "rotvec.to_quat"), _uq_cases,
     "quat -> rotvec -> quat gives q back up to sign: to_quat's bound at the computed r, |from_quat's "
     "bound|_2 / 2 (|dq/dr| <= 1/2) and | |q| - 1 | (the exact answer is q / |q|)", fixed=_uq_fixed)
def _fq_round_trip(target, c):
    r, back = round_trip(target, c, "rotvec.from_quat", "rotvec.to_quat")
    qf = r.given["q"]
    extra = _norm2(r.bound) / 2 + abs(SQ.qnorm(qf) - 1)
    bound = [as_mp(b) + extra for b in back.bound]
    return best(back.exact, [qf, [-x for x in qf]], bound, "to_quat(from_quat(q)) vs +-q")


@law("inverts_from_axis_angle", ("quat.to_axis_angle", "quat.from_axis_angle"), tm_cases,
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
