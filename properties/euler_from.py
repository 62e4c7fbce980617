"""Laws of chapter 6, rotation -> angles: euler.from_matrix and euler.from_quat, each for all 24
conventions.

The canonical ranges, the rebuilt rotation (geodesic angle, computed stably) everywhere, the angles
themselves away from the lock (with the condition 1 + 1/s), the lock convention at exact locks (third
angle 0, the first carrying the turn), and the round trips both ways, for matrices and quaternions.
The rotation and quaternion strategies draw inputs at the lock, 2^-k and k u (k up to 2 ANGLE_BAND)
from it, also with the lock measure carrying rounding noise ~u, where a target's lock threshold and
its reading near the lock show. The shared accuracy check (set_check, euler_set_judge) and the
strategies of angles and rotations are properties.euler's.

Bounds are composed from the spec's bounds of what a law composes, products of the target's float
outputs are formed exactly, and no tolerance is set by hand."""
from __future__ import annotations

import math

import numpy as np
from hypothesis import strategies as st

from cgconform.spec import crmath as cr
from cgconform.spec import euler as S
from cgconform.spec import get
from cgconform.spec import quaternions as SQ
from cgconform.spec.exact import MP, to_fraction, unit_roundoff
from cgconform.spec.quaternions import polar_factor

from .accuracy import call as _call, geodesic as _geodesic, norm_mp as _fro  # shared helpers
from .accuracy import answer_set
from .accuracy import as_mp, call_in_domain, check_errors, exact_inputs, nan_law, rejects_law
from .compose import commutes, round_trip
from .euler import (SEQS, SET_DOC, bad_seq_cases, canonical_triples, fixed_rotations, fm_lock, fq_lock, fq_rotation,
                    lock_measure_angles, lock_middles, msub, near_lock_offsets, np_matrix, polar, ranges, rotations,
                    seqs, set_answers, set_check, wrap)
from .law import OutOfDomain, Violation, dtype_of, law
from .quaternions import not_rotations, not_unit_quaternions, unit_quaternions
from .strategies import cast


# --- euler.from_matrix --------------------------------------------------------------------------------

@law("accuracy", "euler.from_matrix", rotations,
     "agrees with the exact oracle (the angles of R's orthogonal polar factor): " + SET_DOC
     + "; first the identity, half-turns, a generic and the lock matrices in each of the 24 conventions",
     fixed=fixed_rotations)
def _fm_accuracy(target, c):
    return set_check(target, "euler.from_matrix", c, polar, fm_lock)


answer_set("euler.from_matrix")(set_answers("euler.from_matrix", polar, fm_lock))
nan_law("euler.from_matrix", rotations)
rejects_law("euler.from_matrix", lambda dtype: st.builds(lambda R, s: {"R": R, "seq": s},
                                                         st.sampled_from(not_rotations(dtype)), seqs()),
            "R", SQ.ROTATION_RULE)
rejects_law("euler.from_matrix", bad_seq_cases("R", lambda dt: cast(dt, np.eye(3))), "seq", S.SEQ_RULE,
            name="rejects_seq")


@law("canonical_ranges", "euler.from_matrix", rotations,
     "every answer lies in the canonical ranges (Tait-Bryan middle in [-pi/2, pi/2], proper middle in [0, pi], "
     "outer angles in (-pi, pi]; the bounds rounded to the dtype), at the lock, for R = I and for every "
     "180-degree rotation, in each of the 24 conventions", fixed=fixed_rotations)
def _fm_ranges(target, c):
    f = get("euler.from_matrix")
    dt = dtype_of(c)
    if not f.domain_for(dt)(**exact_inputs(f, c)):
        raise OutOfDomain("not a rotation to working precision")
    got = _call(target, "euler.from_matrix", **c)
    ranges(got, c["seq"], dt)


@law("round_trip", ("euler.from_matrix", "euler.to_matrix"), canonical_triples,
     "from_matrix(to_matrix(a)) = a for a inside the canonical ranges, away from the lock: the middle angle "
     "within from_matrix's bound + |E|_F, the outer ones (mod 2 pi, where the lock measure s exceeds "
     "ANGLE_BAND u) within from_matrix's bound + 2 (1 + 1/s) |E|_F (E to_matrix's bound: the polar factor of "
     "the computed matrix is within a turn |E|_F of R(a), and the angles' sensitivity to a turn is at most 1 "
     "for the middle angle and 2 (1 + 1/s) for the outer ones); canonical ranges always")
def _fm_round_trip(target, c):
    M, back = round_trip(target, c, "euler.to_matrix", "euler.from_matrix")
    ranges(back.got, c["seq"], M.dtype)
    return _angles_back(back.got, c["angles"], c["seq"], back.unranged_bound, _fro(M.bound), M.dtype)


def _angles_back(back, a, seq, bfm, rho, dt):
    u = MP.mpf(unit_roundoff(dt))
    g = [as_mp(to_fraction(x)) for x in back]
    w = [as_mp(to_fraction(x)) for x in a]
    worst = check_errors([abs(g[1] - w[1])], [bfm[1] + rho], f"{seq}: the middle angle back")
    s = lock_measure_angles(a, seq)
    if s > S.ANGLE_BAND * u:
        k = 2 * (1 + 1 / s) * rho
        worst = max(worst, check_errors([abs(wrap(g[n] - w[n])) for n in (0, 2)], [bfm[0] + k, bfm[2] + k],
                                        f"{seq}: the outer angles back {back.tolist()} vs {a.tolist()}"))
    return worst


@law("rebuilds", ("euler.from_matrix", "euler.to_matrix"), rotations,
     "to_matrix(from_matrix(R)) = R as rotations, everywhere, at and near the lock included: |M - Q|_F within "
     "to_matrix's |bound|_F + 2 sqrt 2 sin(GEO_C u / 2) (Q the polar factor of R)", fixed=fixed_rotations)
def _fm_rebuilds(target, c):
    A, M = round_trip(target, c, "euler.from_matrix", "euler.to_matrix", whole=False)
    Q = polar_factor(A.given["R"])
    u = MP.mpf(unit_roundoff(A.dtype))
    bound = _fro(M.bound) + 2 * MP.sqrt(2) * MP.sin(S.GEO_C * u / 2)
    return check_errors([_fro(msub(M.exact, Q))], [bound], f"{c['seq']}: to_matrix(from_matrix(R)) vs R")


# --- euler.from_quat -----------------------------------------------------------------------------------

def quats(dtype):
    """(seq, q): chapter 8's unit quaternions (the special rotations, w near 0, angles near 0, pi, 2pi, near
    axes) and the drawn sequence's own at, near and away from its lock (float64, rounded)."""
    def locked(seq, a, c, lock, k, sign, mode, d, neg):
        # the rounded lock angle, 2^-k from it, or k u from it (k up to 2 ANGLE_BAND)
        b = lock_middles(seq)[lock] + (0.0, sign * 2.0 ** -k, d)[mode]
        q = _np_quat([a, b, c], seq)
        return {"q": cast(dtype, -q if neg else q), "seq": seq}

    outer = st.floats(-math.pi, math.pi)
    at_lock = st.builds(locked, seqs(), outer, outer, st.integers(0, 1), st.integers(1, 52),
                        st.sampled_from([1.0, -1.0]), st.sampled_from([0, 1, 2, 2, 2]), near_lock_offsets(dtype),
                        st.booleans())
    general = st.builds(lambda seq, q: {"q": q, "seq": seq}, seqs(), unit_quaternions(dtype))
    return st.one_of(general, at_lock)


def _np_quat(angles, seq):
    def qm(p, q):
        w1, v1, w2, v2 = p[0], p[1:], q[0], q[1:]
        return np.concatenate([[w1 * w2 - cr.dot(v1, v2)], w1 * v2 + w2 * v1 + np.cross(v1, v2)])

    f = list(zip(seq.lower(), angles))
    if seq.islower():
        f = f[::-1]
    out = np.array([1.0, 0, 0, 0])
    for ax, t in f:
        q = np.zeros(4)
        q[0], q[1 + "xyz".index(ax)] = cr.cos(t / 2), cr.sin(t / 2)
        out = qm(out, q)
    return cr.unit(out)


def _fixed_quats(dtype):
    out = []
    for seq in SEQS:
        qs = [[1.0, 0, 0, 0], [0, 1.0, 0, 0], [0, 0, 1.0, 0], [0, 0, 0, -1.0], [0.5, 0.5, 0.5, 0.5],
              _np_quat([0.3, 0.7, -1.1], seq)] + [_np_quat([0.4, b, -0.9], seq) for b in lock_middles(seq)]
        out += [{"q": cast(dtype, q), "seq": seq} for q in qs]
    return out


@law("accuracy", "euler.from_quat", quats,
     "agrees with the exact oracle (the angles of the rotation of q / |q|): " + SET_DOC
     + "; first the special rotations, a generic and the lock quaternions in each of the 24 conventions",
     fixed=_fixed_quats)
def _fq_accuracy(target, c):
    return set_check(target, "euler.from_quat", c, fq_rotation, fq_lock)


answer_set("euler.from_quat")(set_answers("euler.from_quat", fq_rotation, fq_lock))
nan_law("euler.from_quat", quats)
rejects_law("euler.from_quat", lambda dtype: st.builds(lambda q, s: {"q": q, "seq": s},
                                                       st.sampled_from(not_unit_quaternions(dtype)), seqs()),
            "q", SQ.unit_rule("q"))
rejects_law("euler.from_quat", bad_seq_cases("q", lambda dt: cast(dt, [1.0, 0, 0, 0])), "seq", S.SEQ_RULE,
            name="rejects_seq")


def _qnorm(q):
    return _fro(q)


@law("round_trip", ("euler.from_quat", "euler.to_quat"), canonical_triples,
     "from_quat(to_quat(a)) = a inside the canonical ranges away from the lock: as euler.from_matrix:"
     "round_trip with the turn between the rotation of q / |q| (q the computed quaternion) and R(a) at most "
     "rho = 4 |to_quat's bound|_2 (a turn by phi moves a unit q by 2 sin(phi / 4); normalising at most "
     "doubles the perturbation)")
def _fq_round_trip(target, c):
    q, back = round_trip(target, c, "euler.to_quat", "euler.from_quat")
    ranges(back.got, c["seq"], q.dtype)
    return _angles_back(back.got, c["angles"], c["seq"], back.unranged_bound, 4 * _fro(q.bound), q.dtype)


@law("rebuilds", ("euler.from_quat", "euler.to_quat"), quats,
     "to_quat(from_quat(q)) = +-q / |q| everywhere, the lock included: min |q' -+ q / |q||_2 within "
     "|to_quat's bound|_2 + 2 sin(GEO_C u / 4) (a turn by phi moves a unit quaternion by 2 sin(phi / 4))",
     fixed=_fixed_quats)
def _fq_rebuilds(target, c):
    A, q2 = round_trip(target, c, "euler.from_quat", "euler.to_quat", whole=False)
    n = _qnorm(A.given["q"])
    qn = [as_mp(x) / n for x in A.given["q"]]
    f2 = q2.exact
    dist = min(_fro([as_mp(x) - y for x, y in zip(f2, qn)]), _fro([as_mp(x) + y for x, y in zip(f2, qn)]))
    u = MP.mpf(unit_roundoff(A.dtype))
    return check_errors([dist], [_fro(q2.bound) + 2 * MP.sin(S.GEO_C * u / 4)],
                        f"{c['seq']}: to_quat(from_quat(q)) vs +-q")


@law("matches_from_matrix", ("euler.from_quat", "euler.from_matrix", "quat.to_matrix"), quats,
     "from_quat(q) = from_matrix(quat.to_matrix(q)) as rotations (the diagram commutes, at the lock too): the "
     "two answers' rebuilt rotations within 2 GEO_C u of each other plus the turn between quat.to_matrix's "
     "answer's polar factor and the rotation of q / |q| (at most its |bound|_F plus the exact |R(q) - R(q / "
     "|q|)|_F of the formula at a q unit only to within rounding)", fixed=_fixed_quats)
def _fq_matches(target, c):
    seq = c["seq"]
    A1, (M, A2) = commutes(target, c, "euler.from_quat", "quat.to_matrix", "euler.from_matrix", whole=False)
    qf = A1.given["q"]
    gap = _fro(msub(SQ.to_matrix(qf), S.quat_rotation(qf)))
    u = MP.mpf(unit_roundoff(A1.dtype))
    R1, R2 = S.to_matrix(A1.exact, seq), S.to_matrix(A2.exact, seq)
    bound = 2 * S.GEO_C * u + _fro(M.bound) + gap
    return check_errors([_geodesic(R1, R2)], [bound], f"{seq}: from_quat(q) vs from_matrix(quat.to_matrix(q))")


# --- the lock convention -------------------------------------------------------------------------------

def _lock_rotations(dtype):
    """(seq, R) exactly at the lock: R_i(a) L R_k(c) with L the exact lock rotation (s = 0 in the input and
    in its polar factor), a away from 0 so that the convention shows."""
    def build(seq, a, c, lock):
        return {"R": cast(dtype, np_matrix([a, 0.0, c], seq, lock)), "seq": seq}

    f = st.one_of(st.floats(0.2, 3.0), st.floats(-3.0, -0.2))
    return st.builds(build, seqs(), f, f, st.integers(0, 1))


def _lock_rotations_fixed(dtype):
    return [{"R": cast(dtype, np_matrix([0.4, 0.0, -0.9], s, lock)), "seq": s} for s in SEQS for lock in (0, 1)]


def _lock_quat(a, seq, lock):
    """q of (a, lock, 0) exactly at the lock: the middle half-angle quaternion unnormalised ([1, +-e_j],
    or [1, 0], [0, e_j]: exact) times q_i(a), one term per component (exact), then scaled by fl(sqrt 1/2)
    for Tait-Bryan: equal magnitudes stay equal, so the rotation of q / |q| is exactly locked."""
    i, j, k, intrinsic = S.axes_of(seq)
    first = np.zeros(4)
    first[0], first[1 + i] = cr.cos(a / 2), cr.sin(a / 2)
    mid = np.zeros(4)
    if S.is_tait_bryan(seq):
        mid[0], mid[1 + j] = 1.0, (1.0 if lock == 0 else -1.0)
    else:
        mid[0 if lock == 0 else 1 + j] = 1.0
    w1, v1, w2, v2 = (first[0], first[1:], mid[0], mid[1:]) if intrinsic else (mid[0], mid[1:], first[0], first[1:])
    q = np.concatenate([[w1 * w2 - cr.dot(v1, v2)], w1 * v2 + w2 * v1 + np.cross(v1, v2)])
    return q * math.sqrt(0.5) if S.is_tait_bryan(seq) else q


def _lock_quats(dtype):
    """(seq, q) exactly at the lock (_lock_quat: s = 0 for the rotation of q / |q|)."""
    def build(seq, a, lock, neg):
        q = _lock_quat(a, seq, lock)
        return {"q": cast(dtype, -q if neg else q), "seq": seq}

    f = st.one_of(st.floats(0.2, 3.0), st.floats(-3.0, -0.2))
    return st.builds(build, seqs(), f, st.integers(0, 1), st.booleans())


def _lock_quats_fixed(dtype):
    return [{"q": cast(dtype, _lock_quat(0.4, s, lock)), "seq": s} for s in SEQS for lock in (0, 1)]


def _lock_check(target, fid, c, exact_rotation, lock_measure):
    f = get(fid)
    dt = dtype_of(c)
    ex = exact_inputs(f, c)
    if not f.domain_for(dt)(**ex):
        raise OutOfDomain("outside the formula's domain")
    u = MP.mpf(unit_roundoff(dt))
    s = lock_measure(ex)
    if s > u:
        raise OutOfDomain(f"lock measure {float(s / u):.3g} u: not at the lock")
    got = np.asarray(call_in_domain(target, f, c))
    seq = c["seq"]
    if not np.all(np.isfinite(got)):
        raise Violation(f"{seq}: non-finite angles {got.tolist()}", math.inf)
    ranges(got, seq, dt)
    if got[2] != 0:
        raise Violation(f"{seq}: at the lock the third angle is 0, got {got.tolist()}", math.inf)
    want = S.angles_of(exact_rotation(ex), seq, lock_below=s)[0]
    return check_errors([abs(wrap(as_mp(to_fraction(got[0])) - want[0]))], [S.LOCK_FIRST_C * u],
                        f"{seq}: the first angle at the lock {got.tolist()} vs {[float(w) for w in want]}")


LOCK_DOC = ("the lock convention (spec.euler LOCK_NOTE): at an exact lock (the exact lock measure s <= u, far "
            "below LOCK_TOL) the third angle is 0 and the first carries the whole turn: within LOCK_FIRST_C u "
            "(LOCK_FIRST_WHY) of the exact rotation's lock reading (modulo 2 pi); canonical ranges")


@law("lock_convention", "euler.from_matrix", _lock_rotations,
     LOCK_DOC + "; R = R_i(a) L R_k(c), L the exact lock rotation; first a = 0.4, c = -0.9 at both locks of "
     "each of the 24 conventions", fixed=_lock_rotations_fixed)
def _fm_lock_convention(target, c):
    return _lock_check(target, "euler.from_matrix", c, polar, fm_lock)


@law("lock_convention", "euler.from_quat", _lock_quats,
     LOCK_DOC + "; q the product of the three half-angle quaternions at the lock angle; first a = 0.4, c = -0.9 "
     "at both locks of each of the 24 conventions", fixed=_lock_quats_fixed)
def _fq_lock_convention(target, c):
    return _lock_check(target, "euler.from_quat", c, fq_rotation, fq_lock)
