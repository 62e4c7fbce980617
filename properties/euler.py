"""Laws of chapter 6: fixed angles and Euler angles, each for all 24 conventions: angles -> rotation
(euler.to_matrix, euler.to_quat), and the helpers, strategies and shared accuracy check of rotation ->
angles, whose laws (euler.from_matrix, euler.from_quat) are properties.euler_from's.

Angles -> rotation: the oracle (accuracy), chapter 4's elementary rotations multiplied in the
product's order (elementary_product), the seed's reversal (intrinsic s (a, b, c) = extrinsic
reversed(s) (c, b, a)), gimbal lock as a rank condition, the seed's interpolation example, and the
commuting diagrams with chapter 8 (to_quat then quat.to_matrix = to_matrix; quat.from_matrix of
to_matrix = +-to_quat). The rotation strategies draw inputs at the lock, 2^-k and k u (k up to
2 ANGLE_BAND) from it, also with the lock measure carrying rounding noise ~u, where a target's lock
threshold and its reading near the lock show.

Bounds are composed from the spec's bounds of what a law composes, products of the target's float
outputs are formed exactly, and no tolerance is set by hand."""
from __future__ import annotations

import math

import numpy as np
from hypothesis import strategies as st

from cgconform.spec import crmath as cr
from cgconform.spec import euler as S
from cgconform.spec import get
from cgconform.spec.exact import MP, to_fraction, unit_roundoff
from cgconform.spec.quaternions import polar_factor

from .accuracy import call as _call, grid as _grid, compare as _compare  # shared helpers
from .accuracy import geodesic as _geodesic, norm_mp as _fro
from .accuracy import (accuracy_law, as_mp, call_in_domain, check_errors, component_bounds, exact_inputs, exact_of,
                       examples_law, flat, flushes, nan_law, rejects_law, spec_bounds)
from .accuracy import finite_or_out_of_domain as _finite
from .compose import commutes, step
from .law import OutOfDomain, Violation, dtype_of, law
from .quaternions import rotation_matrices, tm_perturbation
from .strategies import cast
from .transforms import angles, madd, product_error

SEQS = S.SEQUENCES
INTRINSIC = S.AXIS_SEQUENCES
TWO_PI = 2 * MP.pi


# --- helpers ------------------------------------------------------------------------------------

def msub(A, B):
    return [[as_mp(a) - as_mp(b) for a, b in zip(ra, rb)] for ra, rb in zip(A, B)]


def wrap(d):
    """d modulo 2 pi, into [-pi, pi]."""
    return d - TWO_PI * MP.nint(d / TWO_PI)


def _matrix(target, dt, angles, seq):
    M = step(target, "euler.to_matrix", dt, angles=angles, seq=seq)
    return M.got, M.rows


def _quat(target, dt, angles, seq):
    q = step(target, "euler.to_quat", dt, angles=angles, seq=seq)
    return q.got, q.bound


def ranges(angles, seq, dt):
    bad = S.canonical(np.asarray(angles).tolist(), seq, dt)
    if bad:
        raise Violation(f"{seq}: {np.asarray(angles).tolist()}: {bad}")


def lock_measure_angles(angles, seq):
    """s = |cos b| (Tait-Bryan) or |sin b| (proper Euler) of exact (float) angles."""
    b = as_mp(to_fraction(angles[1]))
    return abs(MP.cos(b)) if S.is_tait_bryan(seq) else abs(MP.sin(b))




def np_matrix(angles, seq, lock=None):
    """float64 to_matrix by numpy, for building inputs (the laws never trust it). With ``lock`` (0 or 1)
    the middle factor is the exact lock rotation (a signed permutation: R_j(+-pi/2), I or R_j(pi)) times
    R_j(angles[1]): exactly locked for angles[1] = 0, and |sin| of it from the lock otherwise."""
    def R(ax, t):
        c, s = cr.cos(t), cr.sin(t)
        n = "xyz".index(ax)
        i, j = (n + 1) % 3, (n + 2) % 3
        M = np.eye(3)
        M[i, i], M[i, j], M[j, i], M[j, j] = c, -s, s, c
        return M

    f = list(zip(seq.lower(), angles))
    if seq.islower():
        f = f[::-1]
    mid = R(*f[1])
    if lock is not None:
        L = R(f[1][0], 0.0)
        n = "xyz".index(f[1][0])
        i, j = (n + 1) % 3, (n + 2) % 3
        cs = {(0, True): (0.0, 1.0), (1, True): (0.0, -1.0), (0, False): (1.0, 0.0), (1, False): (-1.0, 0.0)}
        c, s = cs[(lock, S.is_tait_bryan(seq))]
        L[i, i], L[i, j], L[j, i], L[j, j] = c, -s, s, c
        mid = cr.matmul(L, mid)
    return cr.matmul(cr.matmul(R(*f[0]), mid), R(*f[2]))


def _noisy(dtype, M, t):
    """(M G) G^T in the dtype, G = 'XYZ' (t, 2t, -t): the rounding gives every entry, the small ones of the
    lock measure too, independent absolute noise ~u, as a computed matrix has (the lock measure's noise
    that LOCK_TOL and GEO_C must cover)."""
    M = cast(dtype, M)
    G = cast(dtype, np_matrix([t, 2 * t, -t], "XYZ"))
    return cr.ieee_matmul(cr.ieee_matmul(M, G), G.T)


# --- strategies ---------------------------------------------------------------------------------

def seqs():
    return st.sampled_from(SEQS)


def lock_middles(seq):
    return [float(x) for x in S.lock_angles(seq)]


def triples(dtype):
    """(seq, angles): any finite angles (chapter 4's angle strategy: near 0, pi/2, pi, 2pi, huge and
    tiny) with the middle one also at and near the drawn sequence's lock (+-pi/2 or 0, pi, rounded,
    and 2^-k off it)."""
    def build(seq, a, b, c, lock, k, sign, where):
        if where == 1:
            b = lock_middles(seq)[lock] + sign * (2.0 ** -k if k < 60 else 0.0)
        return {"angles": cast(dtype, [a, b, c]), "seq": seq}

    return st.builds(build, seqs(), angles(dtype), angles(dtype), angles(dtype), st.integers(0, 1),
                     st.integers(1, 60), st.sampled_from([1.0, -1.0]), st.integers(0, 2))


def canonical_triples(dtype):
    """(seq, angles) inside the canonical ranges: outer in (-pi, pi] (and near +-pi and 0), middle in its
    range, at and near the lock, near the ranges' ends and generic."""
    w = 32 if np.dtype(dtype) == np.float32 else 64
    pi_f = float(cast(dtype, math.pi))
    lim = float(cast(dtype, 3.14159))
    outer = st.one_of(st.floats(-lim, lim, width=w), st.sampled_from([0.0, -0.0, pi_f, 1e-9, -1e-9]),
                      st.builds(lambda k, s: s * (pi_f - 2.0 ** -k), st.integers(1, 40), st.sampled_from([1.0, -1.0])))

    def build(seq, a, c, x, k, lock, where):
        lo, hi = (-math.pi / 2, math.pi / 2) if S.is_tait_bryan(seq) else (0.0, math.pi)
        if where == 0:
            b = lo + (hi - lo) * x
        elif where == 3:  # k u inside the range from the lock (k = 1 .. 2 ANGLE_BAND)
            lk = (lo, hi)[lock]
            b = lk + NEAR_LOCK_K[k % len(NEAR_LOCK_K)] * unit_roundoff(dtype) * (1 if lock == 0 else -1)
        else:  # at the lock (rounded), or 2^-k inside the range from it
            lk = (lo, hi)[lock]
            b = lk + (0.0 if where == 2 else (2.0 ** -k) * (1 if lock == 0 else -1))
        return {"angles": cast(dtype, [a, b, c]), "seq": seq}

    return st.builds(build, seqs(), outer, outer, st.floats(0.0, 1.0), st.integers(1, 50), st.integers(0, 1),
                     st.integers(0, 3)).filter(lambda c: not S.canonical(c["angles"].tolist(), c["seq"],
                                                                         c["angles"].dtype))


NEAR_LOCK_K = (1, 2, 3, 4, 6, 8, 12, 14, 16, 18, 20, 24, 28, 32, 40, 48, 56, 64, 72, 80, 96, 112, 128)


def near_lock_offsets(dtype):
    """+-k u from the lock, k = 1 .. 2 ANGLE_BAND: both sides of LOCK_TOL and of ANGLE_BAND, where a
    target's lock threshold shows (a wider one snaps rotations that are not locked)."""
    u = unit_roundoff(dtype)
    return st.builds(lambda k, sign: sign * k * u, st.sampled_from(NEAR_LOCK_K), st.sampled_from([1.0, -1.0]))


def rotations(dtype):
    """(seq, R): chapter 8's rotation matrices (chapter 4's, half-turns about every kind of axis, traces
    near -1, the identity, signed permutations) and the drawn sequence's own matrices at, near and away
    from its lock (float64, rounded to the dtype)."""
    def locked(seq, a, c, lock, k, sign, mode, d, t):
        if mode == 0:  # the rounded lock angle
            M = np_matrix([a, lock_middles(seq)[lock], c], seq)
        elif mode < 4:  # the exact lock times R_j(d): d = 0, +-2^-k, or +-k u (k up to 2 ANGLE_BAND)
            M = np_matrix([a, (0.0, sign * 2.0 ** -k, d)[mode - 1], c], seq, lock)
        else:  # the same k u or 2^-k, formed as (M G) G^T: the lock measure carries noise ~u
            M = _noisy(dtype, np_matrix([a, d if mode == 4 else sign * 2.0 ** -k, c], seq, lock), t)
        return {"R": cast(dtype, M), "seq": seq}

    outer = st.floats(-math.pi, math.pi)
    at_lock = st.builds(locked, seqs(), outer, outer, st.integers(0, 1), st.integers(1, 52),
                        st.sampled_from([1.0, -1.0]), st.sampled_from([0, 1, 2, 3, 4, 5, 2, 4, 2, 4]),
                        near_lock_offsets(dtype), st.floats(0.1, 3.0))
    general = st.builds(lambda seq, R: {"R": R, "seq": seq}, seqs(), rotation_matrices(dtype))
    return st.one_of(general, at_lock)


def fixed_rotations(dtype):
    """Every convention: the identity, the half-turns about x, y, z and (1, 1, 0)/sqrt 2, a generic
    rotation, and the exact lock matrices of the sequence (both lock angles)."""
    h = np.sqrt(0.5)
    mats = [np.eye(3), np.diag([1.0, -1, -1]), np.diag([-1.0, 1, -1]), np.diag([-1.0, -1, 1]),
            2 * np.outer([h, h, 0], [h, h, 0]) - np.eye(3)]
    out = []
    for seq in SEQS:
        ms = mats + [np_matrix([0.3, 0.7, -1.1], seq)]
        ms += [np_matrix([0.4, b, -0.9], seq) for b in lock_middles(seq)]
        out += [{"R": cast(dtype, M), "seq": seq} for M in ms]
    return out


def _fixed_triples(dtype):
    """The seed's fixed-angle example 'a rotation of 10, 45, 90: P' = R_z(90) R_y(45) R_x(10) P' (degrees, in
    radians), then in every convention a generic triple, both locks, and near-lock and half-turn triples."""
    out = [{"angles": cast(dtype, [float(x) for x in S.degrees(10, 45, 90)]), "seq": "xyz"}]
    for seq in SEQS:
        lk = lock_middles(seq)
        for t in ([0.3, 0.7, -1.1], [0.4, lk[0], -0.9], [-2.5, lk[1], 3.0], [1.0, lk[0] - 1e-5, 0.5],
                  [math.pi, 0.0, math.pi]):
            out.append({"angles": cast(dtype, t), "seq": seq})
    return out


# --- euler.to_matrix ------------------------------------------------------------------------------

accuracy_law("euler.to_matrix", triples, fixed=_fixed_triples,
             doc="agrees with the exact oracle (chapter 4's R_x, R_y, R_z multiplied in the product's order) "
                 "within the spec's bound; first a generic, two lock and a near-lock triple in each of the 24 "
                 "conventions")
nan_law("euler.to_matrix", triples)
examples_law("euler.to_matrix")

BAD_SEQS = ["XyZ", "xYz", "xxy", "XXY", "yzz", "ZZX", "xy", "xyzx", "", "abc", "x-y-z", "ZXZ ", "XYZW"]


def bad_seq_cases(key, value):
    def strategy(dtype):
        return st.sampled_from(BAD_SEQS).map(lambda s: {key: value(dtype), "seq": s})

    return strategy


rejects_law("euler.to_matrix", bad_seq_cases("angles", lambda dt: cast(dt, [0.1, 0.2, 0.3])), "seq", S.SEQ_RULE)


@law("elementary_product", ("euler.to_matrix", "rotation.x", "rotation.y", "rotation.z"), triples,
     "to_matrix(angles, seq) = the product of the target's own chapter-4 rotations in the sequence's order "
     "('XYZ': R_x(a) R_y(b) R_z(c); 'xyz': R_z(c) R_y(b) R_x(a); right-handed and active), formed exactly: "
     "within to_matrix's bound plus the three elementary bounds propagated through the product",
     fixed=_fixed_triples)
def _elementary_product(target, c):
    dt = dtype_of(c)
    a, seq = c["angles"], c["seq"]
    M, B = _matrix(target, dt, a, seq)
    facs = S.rotation_factors(list(range(3)), seq)  # (axis, index of the angle)
    mats, bounds = [], []
    for ax, n in facs:
        t = cast(dt, a[n])
        R = _call(target, f"rotation.{ax}", angle=t)
        _finite(R)
        mats.append(exact_of(R))
        bounds.append(_grid(spec_bounds(f"rotation.{ax}", target, dt, angle=to_fraction(t))))
    AB = S.matmul(mats[0], mats[1])
    eAB = product_error(mats[0], bounds[0], mats[1], bounds[1])
    P = S.matmul(AB, mats[2])
    eP = product_error(AB, eAB, mats[2], bounds[2])
    return _compare(exact_of(M), P, madd(B, eP), f"to_matrix vs R_{facs[0][0]} R_{facs[1][0]} R_{facs[2][0]}")


def _reversal_fixed(dtype):
    """The seed: z-x-z Euler (-60, 30, 45) = z-x-z fixed (45, 30, -60) degrees, and the same angles in
    the other 11 sequences."""
    d = [float(x) for x in S.degrees(-60, 30, 45)]
    return [{"angles": cast(dtype, d), "seq": s} for s in ["ZXZ"] + [s for s in INTRINSIC if s != "ZXZ"]]


@law("reversal", "euler.to_matrix", lambda dtype: triples(dtype).map(lambda c: dict(c, seq=c["seq"].upper())),
     "the seed's 'Euler angle rotations about moving axes written in reverse order are the same as the fixed "
     "axis rotations': intrinsic s with (a, b, c) = extrinsic reversed(s) with (c, b, a), for all 12 sequences "
     "(exact in the oracle): within the two bounds; first the seed's z-x-z (-60, 30, 45) / (45, 30, -60) "
     "degrees, in radians", fixed=_reversal_fixed)
def _reversal(target, c):
    dt = dtype_of(c)
    a, seq = c["angles"], c["seq"]
    M1, B1 = _matrix(target, dt, a, seq)
    M2, B2 = _matrix(target, dt, a[::-1].copy(), S.reversed_seq(seq))
    return _compare(exact_of(M1), exact_of(M2), madd(B1, B2), f"{seq} {a.tolist()} vs {S.reversed_seq(seq)} reversed")


def _lock_cases(dtype):
    def build(seq, a, c, t, lock):
        return {"angles": cast(dtype, [a, lock_middles(seq)[lock], c]), "seq": seq, "t": cast(dtype, t),
                "lock": lock}

    f = st.floats(-3.0, 3.0)
    return st.builds(build, seqs(), f, f, st.one_of(st.floats(0.1, 1.5), st.floats(-1.5, -0.1)), st.integers(0, 1))


def _lock_fixed(dtype):
    return [{"angles": cast(dtype, [0.4, lock_middles(s)[lock], -0.9]), "seq": s, "t": cast(dtype, 0.5),
             "lock": lock} for s in SEQS for lock in (0, 1)]


@law("gimbal_lock", "euler.to_matrix", _lock_cases,
     "gimbal lock: at the lock (Tait-Bryan middle +-pi/2, proper 0 or pi, rounded) the map angles -> R has "
     "rank 2: (a + t, b, c - sigma t) gives the same matrix (sigma = spec.euler.lock_sign: exactly in the "
     "oracle at the exact lock angle; at the rounded one the oracle's difference is below 2 (|da| + |dc|) + "
     "4 |t| s, da and dc the roundings of a + t and c - sigma t, s the lock measure), and "
     "the target's two matrices agree within their bounds plus that difference; 0.5 away from the lock the "
     "same move changes the matrix (rank 3): the target's difference is the oracle's within the bounds",
     fixed=_lock_fixed)
def _gimbal_lock(target, c):
    dt = dtype_of(c)
    seq, a, t = c["seq"], c["angles"], float(c["t"])
    sigma = S.lock_sign(seq, S.lock_angles(seq)[c["lock"]])
    worst = 0.0
    for away in (0.0, 0.5):
        base = cast(dt, [a[0], float(a[1]) + away * (1 if c["lock"] == 0 else -1), a[2]])
        moved = cast(dt, [float(base[0]) + t, base[1], float(base[2]) - sigma * t])
        M0, B0 = _matrix(target, dt, base, seq)
        M1, B1 = _matrix(target, dt, moved, seq)
        O0, O1 = S.to_matrix(exact_of(base), seq), S.to_matrix(exact_of(moved), seq)
        gap = msub(O1, O0)
        if away == 0.0:  # the oracle's own rank 2: only the rounding of a + t, c - sigma t and of b remain
            bf, mf = exact_of(base), exact_of(moved)
            da = abs(mf[0] - bf[0] - to_fraction(c["t"]))
            dc = abs(mf[2] - bf[2] + sigma * to_fraction(c["t"]))
            g = max(abs(x) for x in flat(gap))
            if g > 2 * (da + dc) + 4 * abs(t) * lock_measure_angles(base, seq) + MP.mpf(2) ** -150:  # 200-bit oracle
                raise AssertionError(f"the oracle is not locked at {base.tolist()} ({seq}): {float(g)}")
        worst = max(worst, _compare(msub(exact_of(M1), exact_of(M0)), gap, madd(B0, B1),
                                    f"{seq}: to_matrix(a + t, b, c - {sigma} t) - to_matrix(a, b, c), b "
                                    f"{'at' if away == 0 else '0.5 from'} the lock"))
    return worst


def _interp_fixed(dtype):
    return [{"seq": "xyz", "_dt": cast(dtype, 0.0)}, {"seq": "ZYX", "_dt": cast(dtype, 0.0)}]


def _deg(dt, triple, seq):
    r = cast(dt, [float(x) for x in S.degrees(*triple)])
    return r if seq == "xyz" else r[::-1].copy()


@law("interpolation", "euler.to_matrix", None,
     "the seed's Fixed Angles in Interpolation, fixed x-y-z degrees (0, 90, 0) -> (90, 45, 90) (and the same as "
     "Euler Z-Y-X): on the target's own matrices, (90, 67.5, 90) (the seed's figure) is the geodesic midpoint "
     "(22.5 degrees from either end, half their 45), while the angles interpolated directly, (45, 67.5, 45), "
     "are more than 17 degrees off it (the seed's point: the object leaves the plane), and the seed's text's "
     "'desired result' (90, 22.5, 90) is 45 degrees off it (erratum seed-interpolation-midpoint); within "
     "each matrix's bound (a geodesic angle below 90 degrees moves by at most |dA|_F + |dB|_F)",
     fixed=_interp_fixed)
def _interpolation(target, c):
    dt, seq = c["_dt"].dtype, c["seq"]
    M, B = {}, {}
    for name, tr in (("start", S.INTERP_START), ("end", S.INTERP_END), ("mid", S.INTERP_MIDPOINT),
                     ("lerp", S.INTERP_LERP), ("text", S.INTERP_SEED_TEXT)):
        m, b = _matrix(target, dt, _deg(dt, tr, seq), seq)
        M[name], B[name] = exact_of(m), _fro(b)
    slack = lambda *ns: sum((B[n] for n in ns), MP.mpf(0))  # noqa: E731
    d = lambda x, y: _geodesic(M[x], M[y])  # noqa: E731
    whole = d("start", "end")
    worst = 0.0
    for end in ("start", "end"):
        worst = max(worst, check_errors([abs(d("mid", end) - whole / 2)],
                                        [slack("mid", end) + slack("start", "end") / 2],
                                        f"(90, 67.5, 90) vs the {end}: not half of the whole turn"))
    # the midpoint along the geodesic is the one at half the turn from both ends: its distance to any
    # rotation R is within the triangle inequality; the lerp and the seed's text are far from it
    for name, least in (("lerp", 17), ("text", 44)):
        far = d(name, "mid") + slack(name, "mid")
        if far < MP.radians(least):
            raise Violation(f"{name} is {float(MP.degrees(d(name, 'mid'))):.3g} degrees from the geodesic midpoint, "
                            f"not more than {least}")
    return worst


# --- euler.to_quat --------------------------------------------------------------------------------

accuracy_law("euler.to_quat", triples, fixed=_fixed_triples,
             doc="agrees with the exact oracle (the product of the three half-angle quaternions, plain sign) "
                 "within the spec's bound; first fixed triples in each of the 24 conventions")
nan_law("euler.to_quat", triples)
examples_law("euler.to_quat")
rejects_law("euler.to_quat", bad_seq_cases("angles", lambda dt: cast(dt, [0.1, 0.2, 0.3])), "seq", S.SEQ_RULE)


@law("reversal", "euler.to_quat", lambda dtype: triples(dtype).map(lambda c: dict(c, seq=c["seq"].upper())),
     "intrinsic s with (a, b, c) = extrinsic reversed(s) with (c, b, a) for the quaternions too (the same product "
     "of the same three half-angle quaternions, sign included: exact in the oracle), within the two bounds; "
     "first the seed's z-x-z (-60, 30, 45) / (45, 30, -60) degrees", fixed=_reversal_fixed)
def _tq_reversal(target, c):
    dt = dtype_of(c)
    a, seq = c["angles"], c["seq"]
    q1, b1 = _quat(target, dt, a, seq)
    q2, b2 = _quat(target, dt, a[::-1].copy(), S.reversed_seq(seq))
    return _compare(exact_of(q1), exact_of(q2), [x + y for x, y in zip(b1, b2)],
                    f"{seq} {a.tolist()} vs {S.reversed_seq(seq)} reversed")


@law("matches_matrix", ("euler.to_quat", "quat.to_matrix", "euler.to_matrix"), triples,
     "to_quat then quat.to_matrix = to_matrix (the diagram commutes): within to_matrix's bound, "
     "quat.to_matrix's at the computed q, and to_quat's bound propagated through R(q) (the oracles agree "
     "exactly: R(q(angles)) is the product of the three rotations)", fixed=_fixed_triples)
def _matches_matrix(target, c):
    M, (q, Rq) = commutes(target, c, "euler.to_matrix", "euler.to_quat", "quat.to_matrix", judge_last=True)
    bound = madd(madd(Rq.rows, tm_perturbation(q.exact, q.bound)), M.rows)
    return _compare(Rq.exact, M.exact, bound, "quat.to_matrix(to_quat(a)) vs to_matrix(a)")


@law("from_matrix_commutes", ("euler.to_quat", "quat.from_matrix", "euler.to_matrix"), triples,
     "quat.from_matrix(to_matrix(a)) = +-to_quat(a): min |q1 -+ q2|_2 within |quat.from_matrix's bound|_2 + "
     "|to_quat's bound|_2 + |E|_F (1 + |E|_F) / (2 sqrt 2), E to_matrix's bound (the polar factor of a matrix "
     "within E of a rotation is within |E|_F of it)", fixed=_fixed_triples)
def _from_matrix_commutes(target, c):
    q2, (M, q1) = commutes(target, c, "euler.to_quat", "euler.to_matrix", "quat.from_matrix")
    eF = _fro(M.bound)
    bound = _fro(q1.bound) + _fro(q2.bound) + eF * (1 + eF) / (2 * MP.sqrt(2))
    f1, f2 = q1.exact, q2.exact
    dist = min(_fro([as_mp(x) - as_mp(y) for x, y in zip(f1, f2)]), _fro([as_mp(x) + as_mp(y) for x, y in zip(f1, f2)]))
    return check_errors([dist], [bound], "quat.from_matrix(to_matrix(a)) vs +-to_quat(a)")


# --- rotation -> angles: the shared accuracy check ---------------------------------------------------

def set_check(target, fid, c, exact_rotation, lock_measure):
    """Canonical ranges; the rebuilt rotation within GEO_C u (geodesic) everywhere; the middle angle
    within its bound everywhere; the outer angles (mod 2 pi) within theirs where the exact lock measure
    exceeds ANGLE_BAND u. Returns the worst ratio."""
    f = get(fid)
    dt = dtype_of(c)
    ex = exact_inputs(f, c)
    if not f.domain_for(dt)(**ex):
        raise OutOfDomain("outside the formula's domain")
    got = call_in_domain(target, f, c)
    got = np.asarray(got)
    if got.dtype != dt:
        raise Violation(f"dtype not preserved: {dt} in, {got.dtype} out", math.inf)
    if not np.all(np.isfinite(got)):
        raise Violation(f"{c['seq']}: non-finite angles {got.tolist()}", math.inf)
    u = MP.mpf(unit_roundoff(dt))
    return euler_set_judge(got.tolist(), c["seq"], dt, f.oracle(**ex), component_bounds(f, ex, dt, flushes(target)),
                           exact_rotation(ex), S.GEO_C * u, lock_measure(ex) > S.ANGLE_BAND * u)


def polar(ex):
    return polar_factor(ex["R"])


def fm_lock(ex):
    return S.lock_measure_matrix(ex["R"], ex["seq"])


def fq_rotation(ex):
    return S.quat_rotation(ex["q"])


def fq_lock(ex):
    return S.lock_measure_quat(ex["q"], ex["seq"])


def set_answers(fid, exact_rotation, lock_measure):
    """The vectors' form of set_check: the oracle's angles; the exact rotation rounded to float64 with
    GEO_C u plus that rounding (|Q - fl(Q)|_F bounds its geodesic share) as its tolerance; and whether
    the outer angles are judged (lock measure above ANGLE_BAND u)."""
    def answers(ex, dtype):
        Q = exact_rotation(ex)
        Qr = [[float(as_mp(x)) for x in row] for row in Q]
        rounding = _fro([as_mp(x) - as_mp(to_fraction(y)) for x, y in zip(_flat(Q), _flat(Qr))])
        u = MP.mpf(unit_roundoff(dtype))
        return {"equivalence": "euler-set", "members": [get(fid).oracle(**ex)], "rotation": Qr,
                "rotationTolerance": S.GEO_C * u + rounding, "outerJudged": bool(lock_measure(ex) > S.ANGLE_BAND * u)}

    return answers


def _flat(m):
    return [x for row in m for x in row]


def euler_set_judge(got, seq, dtype, want, tol, rotation, rotation_tol, outer_judged):
    """The Euler set rule, for the accuracy laws (exact want, bounds and rotation) and the vectors
    files' euler-set tests (the same, rounded): canonical ranges, the rebuilt rotation within
    rotation_tol of ``rotation`` (geodesic), the middle angle within tol[1], the outer ones (mod 2 pi)
    within theirs where outer_judged. The worst ratio; Violation above 1."""
    ranges(got, seq, dtype)
    rebuilt = S.to_matrix(exact_of(got), seq)
    Q = [[to_fraction(x) for x in row] for row in rotation]
    worst = check_errors([_geodesic(rebuilt, Q)], [as_mp(rotation_tol)], f"{seq}: the rebuilt rotation of {got}",
                         "radians")
    g = [as_mp(to_fraction(x)) for x in got]
    w = [as_mp(to_fraction(x)) for x in want]
    worst = max(worst, check_errors([abs(g[1] - w[1])], [as_mp(tol[1])], f"{seq}: the middle angle"))
    if outer_judged:
        worst = max(worst, check_errors([abs(wrap(g[n] - w[n])) for n in (0, 2)], [as_mp(tol[0]), as_mp(tol[2])],
                                        f"{seq}: the outer angles {got} vs {[float(x) for x in w]}"))
    return worst


SET_DOC = ("in the canonical ranges; the rebuilt rotation (exact, from the answer) within GEO_C u of the exact "
           "one in the geodesic angle (2 asin(|A - B|_F / (2 sqrt 2))) everywhere, the lock included; the "
           "middle angle within its bound everywhere, and the outer angles (modulo 2 pi) within theirs (kappa "
           "1 + 1/s) where the exact lock measure s exceeds ANGLE_BAND u")
